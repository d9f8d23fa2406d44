"""cosim.sweep against `cosim sweep`: the cases and each case's input file."""
import pytest

import cosim


def test_cases_and_inputs_equal_the_cli(src, cli, tmp_path):
    f = src / "examples/sweep/activation_sweep.xml"
    s = cosim.sweep.read_sweep(str(f))
    listed = cli("sweep", f, "--list").stdout.splitlines()
    assert listed[0] == "case," + ",".join(s.parameters)
    assert [l.split(",")[1:] for l in listed[1:]] == s.cases
    cli("sweep", f, "--out", tmp_path / "out", "--slurm")  # prepares every case folder
    for i in (0, 7, 14):
        written = (tmp_path / "out" / cosim.sweep.case_name(i) / "active_block.xml").read_text()
        assert written == s.case_input(i)
    assert 'scale="0.5"' in s.case_input(7)


def test_a_bad_path_raises_the_cli_message(tmp_path, cli, src):
    bad = tmp_path / "bad.xml"
    bad.write_text(f'<cosim_sweep version="1">\n<base file="{src}/examples/sweep/active_block.xml"/>\n'
                   '<parameters><parameter name="a" path="activation/@nope" values="1"/></parameters>\n'
                   '<outputs><output name="F" file="reactions_zmax.csv" column="Fz"/></outputs>\n</cosim_sweep>\n')
    with pytest.raises(cosim.SweepError) as e:
        cosim.sweep.read_sweep(str(bad))
    r = cli("sweep", bad, "--out", tmp_path / "o", check=False)
    assert r.returncode == 1 and r.stderr.strip() == f"cosim sweep: error: {e.value}"
    assert f"{bad}:3:" in str(e.value)
