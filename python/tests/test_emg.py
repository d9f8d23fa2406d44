"""cosim.emg against `cosim emg process` and `cosim emg cycles` on the same recordings."""
import numpy as np
import pytest

import cosim
from conftest import read_sto_numpy


def test_real_c3d_emg_equals_the_cli(src, cli, tmp_path):
    c3d = src / "examples/box_lift/data/Vicon.c3d"
    cli("emg", "process", "--input", c3d, "--channels", "Supra.EMG9,Infra.EMG10", "--types", "indwelling,indwelling",
        "--combine", "deltoid=Delt_ant.EMG1+Delt_med.EMG2+Delt_post.EMG3", "--normalise", "trial-peak",
        "--out", tmp_path / "env.sto")
    env = cosim.emg.process(str(c3d), channels=["Supra.EMG9", "Infra.EMG10"],
                            combine={"deltoid": ["Delt_ant.EMG1", "Delt_med.EMG2", "Delt_post.EMG3"]},
                            types={"Supra.EMG9": "indwelling", "Infra.EMG10": "indwelling"}, normalise="trial-peak")
    labels, time, data = read_sto_numpy(tmp_path / "env.sto")
    assert env.names == labels
    np.testing.assert_allclose(env.time, time, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(env.values.T, data)  # the .sto holds shortest round-trip numbers
    assert env.channel("deltoid").max() == pytest.approx(1.0, abs=0.05)  # its own trial peak (0.5 s average) is 1


def test_synthetic_csv_with_mvc_and_resampling(cli, tmp_path):
    rng = np.random.default_rng(7)
    fs = 1000.0
    t = np.arange(0, 3, 1 / fs)
    burst = 0.5 * (1 + np.sin(2 * np.pi * 0.5 * t))
    a = burst * rng.standard_normal(t.size)
    b = 0.3 * rng.standard_normal(t.size)
    trial = tmp_path / "trial.csv"
    np.savetxt(trial, np.column_stack([t, a, b]), delimiter=",", header="time,A,B", comments="", fmt="%.17g")
    mvc = tmp_path / "mvc.csv"
    np.savetxt(mvc, np.column_stack([t, 2 * rng.standard_normal(t.size), rng.standard_normal(t.size)]),
               delimiter=",", header="time,A,B", comments="", fmt="%.17g")
    cli("emg", "process", "--input", trial, "--channels", "A,B", "--mvc", mvc, "--band", "20,400",
        "--out-rate", "100", "--out", tmp_path / "env.sto")
    env = cosim.emg.process(str(trial), channels=["A", "B"], mvc=[str(mvc)], band=(20, 400)).resample(100)
    labels, time, data = read_sto_numpy(tmp_path / "env.sto")
    np.testing.assert_array_equal(env.values.T, data)
    # an Analog built in Python gives the same as the file
    an = cosim.emg.analog(t, {"A": a, "B": b})
    env2 = cosim.emg.process(an, channels=["A", "B"], mvc=[str(mvc)], band=(20, 400)).resample(100)
    np.testing.assert_allclose(env2.values, env.values, rtol=1e-13, atol=1e-15)


def test_cycles_equal_the_cli(cli, tmp_path):
    fs = 240.0
    t = np.arange(0, 6, 1 / fs)
    torque = 10 * np.sin(2 * np.pi * t / 1.4) - 2.0  # pushes where the sine is above 2 / 10
    f = tmp_path / "wheel.csv"
    np.savetxt(f, np.column_stack([t, torque]), delimiter=",", header="time,Mz", comments="", fmt="%.17g")
    out = cli("emg", "cycles", "--input", f, "--torque", "Mz", "--threshold", "0.5").stdout.splitlines()
    rows = np.array([[float(x) for x in l.split(",")] for l in out[1:]])
    cyc = cosim.emg.detect_cycles(t, torque, threshold=0.5)
    assert len(cyc) == len(rows) >= 3
    got = np.array([[c.push_start, c.push_end, c.end] for c in cyc])
    np.testing.assert_allclose(got, rows[:, 1:4], atol=5e-7)  # the CLI prints 6 decimals


def test_a_missing_channel_raises_the_cli_message(src, cli, tmp_path):
    c3d = src / "examples/box_lift/data/Vicon.c3d"
    with pytest.raises(ValueError) as e:
        cosim.emg.process(str(c3d), channels=["Nope"])
    r = cli("emg", "process", "--input", c3d, "--channels", "Nope", "--out", tmp_path / "e.sto", check=False)
    assert r.returncode != 0 and str(e.value) in r.stderr
