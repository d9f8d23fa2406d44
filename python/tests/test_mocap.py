"""cosim.mocap against `cosim mocap info` (counts, valid frames) and against numpy's own
parse of the same text files (values)."""
import re

import numpy as np
import pytest

import cosim
from conftest import read_sto_numpy


def info_counts(text):
    """{marker or column: valid count} from `cosim mocap info`."""
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^  (\S+)\s+(\d+) / \d+ (?:frames valid|rows finite)", text, re.M)}


def test_trc_matches_the_cli_and_the_text(src, cli):
    path = src / "mocap/testdata/abdbonepin_first200.trc"
    m = cosim.mocap.read_trc(str(path))
    out = cli("mocap", "info", path).stdout
    assert re.search(rf"markers: {len(m.names)} at {m.rate_hz:g} Hz, {m.num_frames} frames, file units {m.source_units}", out)
    counts = info_counts(out)
    assert list(counts) == m.names
    for k, name in enumerate(m.names):
        assert counts[name] == int(np.isfinite(m.positions[:, k, 0]).sum())
    # the values: the file's rows (mm) read by numpy
    rows = np.loadtxt(path.read_text().splitlines()[5:], ndmin=2)
    np.testing.assert_array_equal(m.time, rows[:, 1])
    np.testing.assert_allclose(m.positions.reshape(len(rows), -1), rows[:, 2:] / 1000.0, rtol=1e-15, atol=0)
    np.testing.assert_array_equal(m.marker("ij"), m.positions[:, m.names.index("ij"), :])
    assert m.warnings and "NumFrames is 3514 but the file has 200 data rows" in m.warnings[0]
    assert m.warnings[0] in out  # the same quirk message as the CLI


def test_sto_matches_the_cli_and_the_text(src, cli):
    path = src / "mocap/testdata/std_subject1_abdbonepin_IK_first300.mot"
    t = cosim.mocap.read_sto(str(path))
    labels, time, data = read_sto_numpy(path)
    assert t.labels == labels and t.in_degrees
    np.testing.assert_array_equal(t.time, time)
    np.testing.assert_array_equal(t.data, data)
    np.testing.assert_array_equal(t.column("clav_prot"), data[:, labels.index("clav_prot")])
    # no copy: the arrays view the table's memory and keep it alive
    d = t.data
    assert d.base is not None and not d.flags.writeable
    del t
    np.testing.assert_array_equal(d, data)
    out = cli("mocap", "info", path).stdout
    assert f"{len(time)} rows, {len(labels)} columns" in out


def test_sto_written_from_python_reads_in_the_cli(tmp_path, cli):
    time = np.linspace(0, 1, 11)
    data = np.column_stack([np.sin(time), np.cos(time)])
    t = cosim.mocap.Table(["a", "b"], time, data, in_degrees=False, name="py")
    cosim.mocap.write_sto(str(tmp_path / "t.sto"), t)
    out = cli("mocap", "info", tmp_path / "t.sto").stdout
    assert "OpenSim table 'py', 11 rows, 2 columns" in out
    labels, tt, dd = read_sto_numpy(tmp_path / "t.sto")
    np.testing.assert_array_equal(tt, time)  # shortest round-trip numbers: exact
    np.testing.assert_array_equal(dd, data)


def test_c3d_matches_the_cli(src, cli):
    path = src / "examples/box_lift/data/Vicon.c3d"
    f = cosim.mocap.read_c3d(str(path))
    out = cli("mocap", "info", path).stdout
    m = f.markers
    assert f"frames {f.first_frame} to {f.last_frame}" in out
    assert f"markers: {len(m.names)} at {m.rate_hz:g} Hz, {m.num_frames} frames" in out
    counts = info_counts(out)
    for k, name in enumerate(m.names):
        assert counts[name] == int(np.isfinite(m.positions[:, k, 0]).sum()), name
    assert f.parameter("POINT:RATE") == [m.rate_hz]
    chans = cli("emg", "channels", "--input", path).stdout
    a = f.analog
    assert f"{len(a.names)} analog channels at {a.rate_hz:g} Hz" in chans
    assert a.samples.shape == (len(a.names), a.samples.shape[1])
    assert f"{a.samples.shape[1]} samples" in chans


def test_a_corrupt_file_raises_the_cli_message(tmp_path, cli):
    bad = tmp_path / "bad.trc"
    bad.write_text("PathFileType\t4\t(X/Y/Z)\tbad.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
                   "100\t100\t1\tx\tmm\n")
    with pytest.raises(cosim.MocapError) as e:
        cosim.mocap.read_trc(str(bad))
    r = cli("mocap", "info", bad, check=False)
    assert r.returncode == 1
    assert str(e.value) in r.stderr and str(bad) in str(e.value)
