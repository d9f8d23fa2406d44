"""cosim.coupling: the co-simulation stepped from Python with supplied bone motions and
activation, against `cosim run` of the same motions and activation given as load curves;
a trial's dry run against `cosim trial run --dry-run`."""
import numpy as np
import pytest

import cosim
from conftest import read_csv_numpy, read_sto_numpy

BLOCK = """<cosim_problem version="1" title="block between two bones">
  <generate type="box" nx="2" ny="2" nz="4" lx="10" ly="10" lz="40"/>
  <element formulation="tet10"/>
  <materials>
    <material name="muscle" preset="muscle" ogden_convention="febio" density="1.06e-9"/>
  </materials>
  <regions><region name="solid" material="muscle"/></regions>
  <fibers uniform="0 0 1" region="solid"/>
  {curves}
  <boundary>
    <rigid name="origin" node_set="zmin"/>
    <rigid name="insertion" node_set="zmax">{motion}</rigid>
  </boundary>
  {activation}
  <step analysis="static" end_time="2" dt="1" dt_min="1e-4" dt_max="1" max_iterations="25"/>
  <output vtu="false"/>
  <reactions node_set="zmax"/>
</cosim_problem>
"""


def test_supplied_motion_and_activation_equal_the_curves(cli, tmp_path):
    # CLI: the insertion moves 4 mm along the fibres over [0, 1] s, activation 0 -> 0.5 over [1, 2] s.
    with_curves = BLOCK.format(
        curves='<load_curves><curve name="stretch">0,0; 1,1; 2,1</curve><curve name="act">0,0; 1,0; 2,0.5</curve>'
               '</load_curves>',
        motion='<translation value="0 0 4" curve="stretch"/>', activation='<activation region="solid" curve="act"/>')
    (tmp_path / "curves.xml").write_text(with_curves)
    cli("run", tmp_path / "curves.xml", "--out", tmp_path / "cli", "--quiet", "--threads", "1")
    rz = read_csv_numpy(tmp_path / "cli/reactions_zmax.csv")
    # Python: the same motions and activation supplied at the ends of two co-simulation steps.
    p = cosim.fem.parse_problem(BLOCK.format(curves="", motion="", activation=""), source="block.xml")
    loop = cosim.coupling.CoSimulation(p, str(tmp_path / "py"), bones={"origin": ["origin"], "insertion": ["insertion"]},
                                       muscles={"muscle": ["solid"]})
    I = np.eye(4)
    T = np.eye(4)
    T[2, 3] = 4.0
    r1 = loop.advance(1.0, {"origin": I, "insertion": T}, {"muscle": 0.0})
    assert r1.converged, r1.reason
    f1, _ = loop.reaction("zmax")
    assert f1[2] == pytest.approx(rz["Fz"][rz["time"] == 1.0][0], rel=1e-6)
    r2 = loop.advance(2.0, {"origin": I, "insertion": T}, {"muscle": 0.5})
    assert r2.converged and loop.activation == [0.5]
    f2, _ = loop.reaction("zmax")
    assert f2[2] == pytest.approx(rz["Fz"][-1], rel=1e-6)
    fo, _ = loop.reaction("zmin")
    np.testing.assert_allclose(fo + f2, 0, atol=1e-6 * abs(f2[2]))  # the block is in equilibrium
    with pytest.raises(ValueError, match="not a rotation"):
        bad = np.eye(4)
        bad[0, 0] = 2
        loop.advance(3.0, {"origin": bad, "insertion": T}, {"muscle": 0.5})


def test_trial_dry_run_equals_the_cli(src, cli, tmp_path):
    trial = src / "examples/box_lift/box_lift.xml"
    cli("trial", "run", trial, "--out", tmp_path / "cli", "--dry-run", "--quiet")
    r = cosim.coupling.run_trial(str(trial), str(tmp_path / "py"), dry_run=True)
    assert r.cycle_start == pytest.approx(0.6) and r.cycle_end == pytest.approx(3.1)
    for f in ("ik.mot", "excitation.sto", "ik_marker_errors.sto"):
        a, b = read_sto_numpy(tmp_path / "cli" / f), read_sto_numpy(tmp_path / "py" / f)
        assert a[0] == b[0]
        np.testing.assert_array_equal(a[1], b[1])
        np.testing.assert_array_equal(a[2], b[2])
    ik = cosim.mocap.read_sto(str(tmp_path / "py/ik.mot"))
    assert len(ik.time) > 100 and ik.labels == read_sto_numpy(tmp_path / "cli/ik.mot")[0]
