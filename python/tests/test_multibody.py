"""cosim.multibody against `cosim ik` and `cosim scale` on OpenSim's bone-pin shoulder trial."""
import numpy as np
import pytest

import cosim
from conftest import read_sto_numpy


def test_ik_equals_the_cli(src, cli, tmp_path):
    td = src / "multibody/testdata"
    model, trc, setup = td / "subject1_abdbonepin.osim", td / "abdbonepin_every5th.trc", td / "setup_ik_abdbonepin.xml"
    cli("ik", "--model", model, "--markers", trc, "--setup", setup, "--end", "1.0", "--out", tmp_path / "q.mot")
    sys = cosim.multibody.System(cosim.multibody.read_model(str(model)))
    ik = cosim.multibody.ik(sys, str(trc), setup=str(setup), end=1.0)
    labels, time, q_deg = read_sto_numpy(tmp_path / "q.mot")
    assert ik.coordinates == labels
    np.testing.assert_array_equal(ik.time, time)
    table = ik.coordinates_table()  # rotations in degrees, as the CLI writes them
    np.testing.assert_array_equal(table.data, q_deg)
    _, _, err = read_sto_numpy(tmp_path / "q_errors.sto")
    np.testing.assert_array_equal(ik.rms_error, err[:, 0])
    assert ik.q.base is not None and not ik.q.flags.writeable  # a view of the result
    # bone poses: the spline through the IK samples passes through them, and at a sample
    # time the skeleton's pose is forward kinematics of the CLI's coordinates
    sk = cosim.multibody.Skeleton(sys, ik)
    k = 7
    q_cli = np.array(ik.q[k])  # radians | metres; the CLI's file has the rotations in degrees
    rot = np.abs(table.data[k] - q_cli) > 1e-12
    assert rot.any()
    np.testing.assert_allclose(np.deg2rad(q_deg[k][rot]), q_cli[rot], rtol=1e-14)
    fk = sys.body_poses(q_cli)
    spl = sk.poses_at(time[k])
    for body, pose in fk.items():
        np.testing.assert_allclose(spl[body], pose, atol=1e-12)
        assert spl[body].shape == (4, 4)


def test_scale_writes_the_clis_model(src, cli, tmp_path):
    td = src / "multibody/testdata"
    model, trc = td / "subject1_abdbonepin.osim", td / "abdbonepin_every5th.trc"
    cli("scale", "--model", model, "--static", trc, "--start", "0", "--end", "0.2", "--out", tmp_path / "cli.osim")
    r = cosim.multibody.scale(cosim.multibody.read_model(str(model)), str(trc), start=0.0, end=0.2)
    cosim.multibody.write_osim(r.model, str(tmp_path / "py.osim"))
    assert (tmp_path / "py.osim").read_text() == (tmp_path / "cli.osim").read_text()
    assert r.report() == (tmp_path / "cli.osim.report.txt").read_text()
    assert set(r.body_scale) <= set(r.model.bodies) and len(r.body_scale) > 0


def test_a_missing_model_raises_the_cli_message(tmp_path, cli):
    bad = tmp_path / "broken.osim"
    bad.write_text("<OpenSimDocument Version=\"40000\"><Model name=\"m\"><BodySet><objects><Body name=\"b\">"
                   "<mass>x</mass></Body></objects></BodySet></Model></OpenSimDocument>\n")
    with pytest.raises(cosim.ModelError) as e:
        cosim.multibody.read_model(str(bad))
    r = cli("ik", "--model", bad, "--markers", tmp_path / "none.trc", "--out", tmp_path / "q.mot", check=False)
    assert r.returncode == 1 and str(e.value) in r.stderr and str(bad) in str(e.value)
