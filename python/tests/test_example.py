"""examples/python/activation_sweep.py: runs, draws its PNG, and its numbers are the CLI
sweep's (examples/sweep/activation_sweep.xml, the same 15 cases through `cosim sweep`)."""
import os
import subprocess
import sys

import numpy as np

from conftest import read_csv_numpy


def test_the_python_activation_sweep_equals_the_cli_sweep(src, cli, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")
    r = subprocess.run([sys.executable, str(src / "examples/python/activation_sweep.py"), "--out", str(tmp_path / "py")],
                       env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    png = (tmp_path / "py/activation_sweep.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000
    cli("sweep", src / "examples/sweep/activation_sweep.xml", "--out", tmp_path / "cli", "--quiet")
    py = read_csv_numpy(tmp_path / "py/activation_sweep.csv")
    sw = read_csv_numpy(tmp_path / "cli/summary.csv")
    for c in ("stretch_mm", "activation", "status", "steps"):
        np.testing.assert_array_equal(py[c], sw[c])
    for c in ("passive_Fz_N", "total_Fz_N"):  # the CLI's reactions CSV has 10 significant digits
        np.testing.assert_allclose(py[c], sw[c], rtol=1e-9, atol=1e-12)


def test_compare_paths_gives_the_slope_and_correlation_of_a_known_run(src, tmp_path):
    """examples/abduction/compare_paths.py on a made-up run: the FE MTU shortens half as fast as
    the 1D path (slope 0.5, r = 1), over 0-90 deg of elevation."""
    run = tmp_path / "run"
    run.mkdir()
    t = np.linspace(0.0, 3.0, 13)
    ele = 30.0 * t  # deg
    with open(run / "ik.mot", "w") as f:
        f.write("Coordinates\nversion=1\nnRows=%d\nnColumns=2\ninDegrees=yes\nendheader\ntime\tshoulder_ele\n" % len(t))
        for a, b in zip(t, ele):
            f.write("%.6f\t%.6f\n" % (a, b))
    with open(run / "muscle_paths.csv", "w") as f:
        f.write("# test\ntime,muscle,mtu_length,path_length,mtu_stretch,path_stretch\n")
        for a in t:
            p = 100.0 - 4.0 * a
            f.write("%g,m1,%g,%g,1,1\n" % (a, 120.0 + 0.5 * (p - 100.0), p))
    r = subprocess.run([sys.executable, "-B", str(src / "examples/abduction/compare_paths.py"), str(run)],
                       env=dict(os.environ, MPLBACKEND="Agg"), capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    out = read_csv_numpy(run / "path_comparison.csv")
    assert out["muscle"][0] == "m1"
    np.testing.assert_allclose(out["slope"][0], 0.5, rtol=1e-6)
    np.testing.assert_allclose(out["r"][0], 1.0, rtol=1e-6)
    np.testing.assert_allclose(out["dL_path"][0], -12.0, rtol=1e-6)
    np.testing.assert_allclose(out["dL_fe"][0], -6.0, rtol=1e-6)
    np.testing.assert_allclose(out["elevation_end"][0], 90.0, rtol=1e-6)
    # A run without muscle_paths.csv: a clear message and a non-zero exit.
    (tmp_path / "empty").mkdir()
    r = subprocess.run([sys.executable, "-B", str(src / "examples/abduction/compare_paths.py"), str(tmp_path / "empty")],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "muscle_paths.csv: missing" in r.stderr
