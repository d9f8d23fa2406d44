"""cosim.experiments against `cosim experiment run` and `cosim material check` (small meshes)."""
import numpy as np
import pytest

import cosim
from conftest import read_csv_numpy

SPINDLE = ('<spindle length="100" tendon_length="8" belly_radius="20" tendon_radius="18" n_cross="1" '
           'n_tendon="1" n_belly="4"/>\n  <muscle calibrate_force="410.7" ogden_convention="febio"/>\n')


def test_force_length_equals_the_cli(cli, tmp_path):
    f = tmp_path / "fl.xml"
    f.write_text('<cosim_experiment type="force-length">\n  ' + SPINDLE +
                 '  <stretches values="0.95 1 1.05"/>\n  <cylinder radius="10" length="40" n_cross="1" n_axial="2"/>\n'
                 '</cosim_experiment>\n')
    cli("experiment", "run", f, "--out", tmp_path / "cli")
    ex = cosim.experiments.read_experiment(str(f))
    assert ex.type == "force-length" and ex.ogden_convention == "febio" and ex.has_cylinder
    for cylinder, csv in ((False, "force_length_spindle.csv"), (True, "force_length_cylinder.csv")):
        r = cosim.experiments.force_length(ex, cylinder=cylinder)
        c = read_csv_numpy(tmp_path / "cli" / csv)
        assert not r.failed_stretches
        np.testing.assert_array_equal(r.stretch, c["stretch"])
        # the CLI writes 8 significant digits
        for mine, theirs in ((r.passive, "passive_N"), (r.total, "total_N"), (r.active, "active_N"),
                             (r.active_normalised, "active_normalised")):
            np.testing.assert_allclose(mine, c[theirs], rtol=1e-7, atol=1e-6)
    cyl = cosim.experiments.force_length(str(f), cylinder=True)
    closed = [cosim.experiments.cylinder_closed_form(ex.effective_tau_max, s) for s in cyl.stretch]
    np.testing.assert_allclose(cyl.active_normalised, closed, rtol=1e-12)


def test_transverse_equals_the_cli(cli, tmp_path):
    f = tmp_path / "tr.xml"
    f.write_text('<cosim_experiment type="transverse">\n  ' + SPINDLE + '  <loads percent="6"/>\n</cosim_experiment>\n')
    cli("experiment", "run", f, "--out", tmp_path / "cli")
    r = cosim.experiments.transverse(str(f))
    c = read_csv_numpy(tmp_path / "cli/transverse.csv")
    for mine, theirs in ((r.load, "load_N"), (r.indentation, "indentation_mm"), (r.passive_force, "passive_N"),
                         (r.f_loaded, "f_loaded_N"), (r.dF, "dF"), (r.lift, "lift_mm")):
        np.testing.assert_allclose(mine, c[theirs], rtol=1e-7, atol=1e-9)
    f_iso = float((tmp_path / "cli/transverse.csv").read_text().split("F_iso = ")[1].split()[0])
    assert r.f_iso == pytest.approx(f_iso, rel=1e-7)


def test_calibration_and_material_check_equal_the_cli(cli, tmp_path):
    out = cli("experiment", "calibrate", "--force", "410.7", "--area", "1256.6").stdout
    tau = cosim.experiments.calibrate_tau_max(410.7, 1256.6)
    assert tau == pytest.approx(float(out.split("tau_max = ")[1].split()[0]), rel=2e-6)  # printed with 6 significant digits
    for preset, conv in (("muscle", "classic"), ("tendon", "febio")):
        csv = tmp_path / f"{preset}.csv"
        r = cli("material", "check", "--preset", preset, "--ogden-convention", conv, "--csv", csv, check=False)
        scans = cosim.experiments.material_check(preset=preset, ogden_convention=conv)
        assert r.returncode == (0 if all(s["elliptic"] for s in scans) else 3)
        rows = [l.split(",") for l in csv.read_text().splitlines()[1:]]
        for s in scans:
            mine = [row for row in rows if row[1] == s["path"]]
            np.testing.assert_allclose(s["stretch"], [float(x[2]) for x in mine], rtol=1e-9)
            np.testing.assert_allclose(s["min_eigenvalue"], [float(x[3]) for x in mine], rtol=1e-9, atol=1e-14)
    # Table 1 read classically is not strongly elliptic in uniaxial tension above 1.356 (the README)
    muscle = cosim.experiments.material_check(preset="muscle")
    assert not all(s["elliptic"] for s in muscle)
