"""cosim.fem against `cosim run` on the same problem: the files written, the reactions, the
fields of the VTU output and, at the integration points, the CLI's element fields."""
import re

import numpy as np
import pytest

import cosim
from conftest import read_csv_numpy


def test_run_writes_what_the_cli_writes(src, cli, tmp_path):
    prob = src / "examples/uniaxial_block.xml"
    cli("run", prob, "--out", tmp_path / "cli", "--quiet", "--threads", "1")
    p = cosim.fem.read_problem(str(prob))
    sim = cosim.fem.Simulation(p, out_dir=str(tmp_path / "py"), threads=1)
    seen = []
    r = sim.run(lambda state, report: seen.append((state.time, report.iterations, state.displacement.copy())))
    assert r.completed and r.steps == len(seen) == 10
    # byte-equal outputs: reactions and every VTU (summary.txt differs in wall times only)
    for f in sorted((tmp_path / "cli").iterdir()):
        if f.name != "summary.txt":
            assert (tmp_path / "py" / f.name).read_bytes() == f.read_bytes(), f.name
    cli_sum = (tmp_path / "cli/summary.txt").read_text()
    py_sum = (tmp_path / "py/summary.txt").read_text()
    steps = lambda s: re.search(r"completed: (\d+) steps", s).group(1)
    iters = lambda s: re.search(r"(\d+) Newton iterations", s).group(1)
    assert steps(py_sum) == steps(cli_sum) and iters(py_sum) == iters(cli_sum)
    # the callback saw every converged step: the CSV's times, and the final displacement
    rx = read_csv_numpy(tmp_path / "cli/reactions_xmax.csv")
    np.testing.assert_allclose([t for t, _, _ in seen], rx["time"][1:], rtol=1e-9)
    vtu = cosim.fem.read_vtu(str(tmp_path / "cli/uniaxial_block_000010.vtu"))
    np.testing.assert_allclose(seen[-1][2], vtu["point_data"]["displacement"], rtol=0, atol=1e-12)
    f, m = sim.reaction("xmax")
    np.testing.assert_allclose(f, [rx["Fx"][-1], rx["Fy"][-1], rx["Fz"][-1]], rtol=1e-9, atol=1e-9)
    # the fields the CLI wrote at the last step
    fields = sim.fields()
    for name in ("J", "stress", "von_mises"):
        np.testing.assert_allclose(fields[name], vtu["cell_data"][name], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(fields["displacement"], vtu["point_data"]["displacement"], rtol=0, atol=1e-12)


def test_stepping_by_hand_reaches_the_cli_answer(src, cli, tmp_path):
    prob = src / "examples/uniaxial_block.xml"
    cli("run", prob, "--out", tmp_path / "cli", "--quiet", "--threads", "1")
    sim = cosim.fem.Simulation(cosim.fem.read_problem(str(prob)), threads=1)  # the file's dt = dt_max = 0.1
    for k in range(10):
        rep = sim.step(0.1)
        assert rep.converged, rep.reason
    assert abs(sim.time - 1.0) < 1e-12
    rx = read_csv_numpy(tmp_path / "cli/reactions_xmax.csv")
    f, _ = sim.reaction("xmax")
    assert f[0] == pytest.approx(rx["Fx"][-1], rel=1e-9)
    state = sim.state
    u = state.displacement
    assert u.shape == (sim.problem.num_nodes, 3) and not u.flags.writeable and u.base is not None


def test_problem_arrays_are_views_of_the_model(src):
    p = cosim.fem.read_problem(str(src / "examples/uniaxial_block.xml"))
    nodes, elems = p.nodes, p.elements
    assert nodes.shape == (p.num_nodes, 3) and elems.shape == (p.num_elements, 10)
    assert nodes.base is not None and not nodes.flags.owndata and not nodes.flags.writeable
    assert nodes.max() == 10.0 and elems.max() == p.num_nodes - 1
    assert sorted(p.node_sets) == ["xmax", "xmin", "ymax", "ymin", "zmax", "zmin"]


def test_a_problem_built_from_arrays_runs_like_the_file(src, cli, tmp_path):
    prob = src / "examples/uniaxial_block.xml"
    cli("run", prob, "--out", tmp_path / "cli", "--quiet", "--threads", "1")
    ref = cosim.fem.read_problem(str(prob))
    text = prob.read_text()
    body = text[text.index("<materials>"):text.index("</cosim_problem>")]
    p = cosim.fem.build_problem(np.array(ref.nodes), np.array(ref.elements), node_sets=ref.node_sets,
                                region_names=["solid"], body=body)
    assert p.num_elements == ref.num_elements and p.element_type == "tet10"
    sim = cosim.fem.Simulation(p, out_dir=str(tmp_path / "py"), threads=1)
    assert sim.run().completed
    assert (tmp_path / "py/reactions_xmax.csv").read_bytes() == (tmp_path / "cli/reactions_xmax.csv").read_bytes()
    with pytest.raises(ValueError, match=r"elements\[0, 3\] = 999: no such node"):
        bad = np.array(ref.elements)
        bad[0, 3] = 999
        cosim.fem.build_problem(np.array(ref.nodes), bad, body=body)


def test_supplied_activation_equals_the_files_curve(src, cli, tmp_path):
    """The active block: the CLI's activation curve, and Python supplying the same values per step."""
    base = src / "examples/sweep/active_block.xml"
    text = base.read_text().replace('<output every="5" vtu="false" times="0.5"/>',
                                    '<output every="1" fields="J,fiber_stretch"/>')
    prob = tmp_path / "active_block.xml"
    prob.write_text(text)
    cli("run", prob, "--out", tmp_path / "cli", "--quiet", "--threads", "1")
    no_curve = re.sub(r"<activation [^>]*/>", "", text)
    p = cosim.fem.parse_problem(no_curve, source="no_activation.xml", base_dir=str(tmp_path))
    sim = cosim.fem.Simulation(p, threads=1)
    for k in range(1, 11):
        t = 0.1 * k
        a = max(0.0, (t - 0.5) / 0.5)  # the file's curve "activate": 0 until 0.5 s, then to 1 at 1 s
        assert sim.step(0.1, activation=[a]).converged
    rz = read_csv_numpy(tmp_path / "cli/reactions_zmax.csv")
    f, _ = sim.reaction("zmax")
    assert f[2] == pytest.approx(rz["Fz"][-1], rel=1e-9)
    # integration points: a homogeneous state, so every point has the CLI's element J and fibre stretch
    ip = sim.integration_points()
    vtu = cosim.fem.read_vtu(str(tmp_path / "cli/active_block_000010.vtu"))
    np.testing.assert_allclose(ip["fiber_stretch"], np.repeat(vtu["cell_data"]["fiber_stretch"][:, None], 4, axis=1),
                               rtol=1e-12)
    assert ip["F"].shape == (p.num_elements, 4, 3, 3)
    np.testing.assert_allclose(ip["J"], np.repeat(vtu["cell_data"]["J"][:, None], 4, axis=1), rtol=1e-12)
    np.testing.assert_allclose(ip["fiber_stretch"], 22.0 / 20.0, rtol=1e-12)  # zmax moved by 2 mm of 20
    np.testing.assert_allclose(ip["weight"].sum(), 10 * 10 * 20, rtol=1e-12)


def test_a_malformed_problem_raises_the_cli_message(tmp_path, cli):
    bad = tmp_path / "bad.xml"
    bad.write_text('<cosim_problem version="1">\n  <generate type="box" nx="2"/>\n  <materials>\n'
                   '    <material name="m"><neo_hookean mu="abc"/><volumetric K="1"/></material>\n'
                   '  </materials>\n</cosim_problem>\n')
    with pytest.raises(cosim.ProblemError) as e:
        cosim.fem.read_problem(str(bad))
    assert isinstance(e.value, cosim.Error) and isinstance(e.value, RuntimeError)
    r = cli("run", bad, "--out", tmp_path / "out", check=False)
    assert r.returncode == 1
    assert r.stderr.strip() == f"cosim run: error: {e.value}"
    assert f"{bad}:4:" in str(e.value) and "'mu'" in str(e.value)
