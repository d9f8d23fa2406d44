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
