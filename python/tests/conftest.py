"""Shared fixtures of the cosim Python tests.

Every test compares a result of the Python module with the cosim command-line tool
(COSIM_EXE, default build/cosim) run on the same case in the test's own temporary folder
(pytest's tmp_path); nothing is written into the source or build trees.
Run: PYTHONPATH=build/python /usr/bin/python3 -m pytest -q -p no:cacheprovider python/tests
"""
import os
import pathlib
import subprocess

# One thread everywhere (OpenMP assembly, OpenBLAS in CHOLMOD), in this process before the
# module is loaded and in the CLI runs: the same arithmetic, so outputs compare byte for byte.
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"

import numpy as np  # noqa: E402
import pytest  # noqa: E402

SRC = pathlib.Path(os.environ.get("COSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXE = pathlib.Path(os.environ.get("COSIM_EXE", SRC / "build" / "cosim"))


@pytest.fixture(scope="session")
def src():
    return SRC


def run_cli(*args, cwd=None, check=True):
    """Runs `cosim ARGS...`; returns the CompletedProcess (stdout and stderr as text)."""
    env = dict(os.environ)
    env.setdefault("OMP_NUM_THREADS", "1")
    r = subprocess.run([str(EXE), *map(str, args)], cwd=cwd, env=env, capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"cosim {' '.join(map(str, args))}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


@pytest.fixture(scope="session")
def cli():
    assert EXE.exists(), f"{EXE} is not built"
    return run_cli


def read_sto_numpy(path):
    """An OpenSim .sto/.mot read with numpy alone (independent of cosim's reader):
    (labels without time, time, data)."""
    lines = pathlib.Path(path).read_text().splitlines()
    end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    labels = lines[end + 1].split("\t")
    data = np.loadtxt(lines[end + 2:], ndmin=2)
    return labels[1:], data[:, 0], data[:, 1:]


def read_csv_numpy(path):
    """A CSV with a header line ('#' lines skipped): {column: array}; numeric columns as floats
    (an empty cell is NaN), others as strings."""
    lines = [l for l in pathlib.Path(path).read_text().splitlines() if l.strip() and not l.startswith("#")]
    header = [h.strip() for h in lines[0].split(",")]
    cells = [[c.strip() for c in l.split(",")] for l in lines[1:]]
    out = {}
    for i, h in enumerate(header):
        col = [row[i] for row in cells]
        try:
            out[h] = np.array([float(c) if c else np.nan for c in col])
        except ValueError:
            out[h] = np.array(col)
    return out
