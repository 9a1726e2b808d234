"""The reviewer's force-deflection curves of the impactor cases (issue 21): discretisation on the 2.5 mm
grid, the split at the maximum deflection, the CFC filter, the files and figures, the regeneration."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from typer.testing import CliRunner

from pedcert.cli import app
from pedcert.vehicles.fd_review import CaseCurves, read_history_csv, write_case_outputs, write_overview
from pedcert.vehicles.impactor import curves_from_history, discretise
from pedcert.vehicles.tables import load_thesis_medians

runner = CliRunner()


def _triangle_history(k=0.8, dmax=11.3, d_end=3.7, n_load=41, n_unload=23):
    """Loading F = k d along d = dmax sin(pi t / 2 t1) (uneven deflection steps) up to dmax at t1 = 5 ms,
    then linear unloading F = k dmax (d - d_end) / (dmax - d_end) along d falling linearly in time to
    d_end at 9 ms. Both branches are linear in d, so their values on any grid are closed form."""
    t_load = np.linspace(0.0, 5.0, n_load)
    t_un = np.linspace(5.0, 9.0, n_unload)[1:]
    d = np.concatenate(
        [dmax * np.sin(0.5 * np.pi * t_load / 5.0), dmax - (dmax - d_end) * (t_un - 5.0) / 4.0]
    )
    d[n_load - 1] = dmax  # sin(pi / 2) to the last bit
    f = np.where(np.arange(len(d)) < n_load, k * d, k * dmax * (d - d_end) / (dmax - d_end))
    return np.concatenate([t_load, t_un]), d, f


def test_discretisation_of_a_closed_form_curve_is_exact_on_the_grid():
    """k = 0.8 kN/mm to 11.3 mm, unloading linear to zero force at 3.7 mm: loading on 0, 2.5, 5, 7.5, 10 mm
    gives 0, 2, 4, 6, 8 kN; unloading on 10, 7.5, 5 mm gives k dmax (g - 3.7) / 7.6 = 7.494, 4.520,
    1.546 kN (the grid points of each branch, nothing added at 11.3 or 3.7 mm)."""
    k, dmax, d_end = 0.8, 11.3, 3.7
    t, d, f = _triangle_history(k, dmax, d_end)
    fd = curves_from_history(t, d, f, step=2.5)
    np.testing.assert_array_equal(fd.loading[:, 0], [0.0, 2.5, 5.0, 7.5, 10.0])
    np.testing.assert_allclose(fd.loading[:, 1], [0.0, 2.0, 4.0, 6.0, 8.0], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(fd.unloading[:, 0], [10.0, 7.5, 5.0])
    expect = k * dmax * (np.array([10.0, 7.5, 5.0]) - d_end) / (dmax - d_end)
    np.testing.assert_allclose(fd.unloading[:, 1], expect, rtol=0, atol=1e-12)
    assert fd.unloading[:, 1] == pytest.approx([7.493684, 4.52, 1.546316], abs=1e-6)


def test_branches_split_at_the_sample_of_maximum_deflection():
    """The maximum deflection (11.3 mm at 5 ms, sample 40) ends loading and starts unloading; the loading
    work is k dmax^2 / 2 = 51.076 J (the trapezoid rule is exact for a linear force); a run that ends
    while still loading has no unloading grid point."""
    t, d, f = _triangle_history()
    fd = curves_from_history(t, d, f)
    assert fd.i_max == 40 and t[fd.i_max] == 5.0 and fd.max_deflection == 11.3
    assert fd.work_loading == pytest.approx(0.5 * 0.8 * 11.3**2, rel=1e-12)
    assert fd.unloading[0, 0] <= fd.max_deflection < fd.unloading[0, 0] + 2.5
    early = curves_from_history(t[:30], d[:30], f[:30])
    assert early.i_max == 29 and early.unloading.shape == (0, 2)


def test_a_branch_that_steps_back_is_read_at_its_first_crossing():
    """Deflection 0, 3, 2, 6 mm with force 0, 3, 100, 6 kN: 2.5 mm is first reached between the first two
    samples (2.5 kN); 5 mm between the last two, (5 - 2) / (6 - 2) of the way: 100 - 0.75 * 94 = 29.5 kN.
    The same path travelled back, as an unloading branch, is read the same way from its start."""
    out = discretise([0.0, 3.0, 2.0, 6.0], [0.0, 3.0, 100.0, 6.0], 2.5)
    np.testing.assert_allclose(out, [[0.0, 0.0], [2.5, 2.5], [5.0, 29.5]], rtol=0, atol=1e-12)
    up = discretise([6.0, 2.0, 3.0, 0.0], [6.0, 100.0, 3.0, 0.0], 2.5, falling=True)
    np.testing.assert_allclose(
        up, [[5.0, 6.0 + 0.25 * 94.0], [2.5, 6.0 + 0.875 * 94.0], [0.0, 0.0]], atol=1e-12
    )
    # a rebound past the start (-4 mm) is not read below zero deflection, the impactor's initial position
    back = discretise([5.0, 0.0, -4.0], [1.0, 0.0, 0.0], 2.5, falling=True)
    np.testing.assert_allclose(back, [[5.0, 1.0], [2.5, 0.5], [0.0, 0.0]], rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="deflection step must be positive"):
        discretise([0.0, 1.0], [0.0, 1.0], 0.0)


def test_cfc_filter_of_a_constant_force_gives_the_constant():
    """A constant 5 kN over 20 ms at 0.1 ms through CFC 180: 5 kN everywhere, on both branches' grids."""
    t = np.arange(201) * 0.1
    d = 30.0 * np.sin(np.pi * t / 20.0)
    fd = curves_from_history(t, d, np.full_like(t, 5.0), cfc=180.0)
    np.testing.assert_allclose(fd.force_filtered, 5.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fd.loading_filtered[:, 1], 5.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fd.unloading_filtered[:, 1], 5.0, rtol=0, atol=1e-12)
    assert len(fd.loading_filtered) >= 12 and len(fd.unloading_filtered) >= 11  # 0 .. 30 mm


def test_thesis_medians_are_the_two_numbers_of_the_text(tmp_path):
    m = load_thesis_medians()
    assert m.median_max_deflection("FCR", 7) == (99.0, "3.2.3")
    assert m.median_max_deflection("SUV", 8) == (99.0, "3.2.3")
    assert m.median_max_deflection("RDS", 8) == (68.0, "3.2.3")
    assert m.median_max_deflection("FCR", 3) is None
    assert len(m.max_deflection) == 8 and m.figures[3] == "Fig. 19-22, 25"
    bad = tmp_path / "m.toml"
    bad.write_text('[[median_max_deflection]]\ncases = [9]\nshapes = ["VAN"]\nvalue_mm = 1.0\nwhere = "x"\n')
    with pytest.raises(ValueError, match=r"m.toml: \[\[median_max_deflection\]\] number 1: .* got VAN, 9"):
        load_thesis_medians(bad)


def _spring_case_outputs(folder, shape="FCR", case_id=7, cfc=180.0):
    """An impactor on a spring k = 0.05 kN/mm (d_max = 121.2 mm), unloading twice as stiff (to 60.6 mm, then
    free flight), samples every 0.04 ms."""
    from tests.unit.test_gv_impactor import _spring_history

    t, d, acc, _ = _spring_history(0.05, 0.1, 5.95, 11.11, n=601)
    fd = curves_from_history(t, d, -5.95 * acc, cfc=cfc)
    curves = CaseCurves(shape, case_id, "bonnet", fd)
    write_case_outputs(curves, folder, f"{shape} impactor case {case_id} (bonnet), thesis table 5")
    return curves


def test_case_files_have_the_documented_names_and_columns(tmp_path):
    """History, curves and figure per case, the overview per vehicle; the curves CSV names how it was made
    and the thesis median of the case (99 mm for FCR case 7)."""
    curves = _spring_case_outputs(tmp_path)
    write_overview("FCR", [curves], tmp_path)
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [
        "FCR_case7_fd.csv",
        "FCR_case7_fd.png",
        "FCR_case7_history.csv",
        "FCR_impactor_fd.png",
    ]
    hist = (tmp_path / "FCR_case7_history.csv").read_text().splitlines()
    assert hist[0] == "# FCR impactor case 7 (bonnet), thesis table 5"
    assert hist[1] == "t_ms,deflection_mm,force_kN,force_cfc180_kN,branch"
    branches = [row.rsplit(",", 1)[1] for row in hist[2:]]
    assert branches.count("max") == 1 and branches.index("max") == curves.fd.i_max
    text = (tmp_path / "FCR_case7_fd.csv").read_text()
    assert "# thesis 3.2.3: median maximum deflection 99 mm; median curve in Fig. 23, 25 only" in text
    assert "# filtered: CFC 180 (SAE J211-1, pedcert.cfc) on the force time history before the split" in text
    rows = list(csv.DictReader(ln for ln in text.splitlines() if not ln.startswith("#")))
    assert {r["phase"] for r in rows} == {"loading", "unloading", "loading_cfc180", "unloading_cfc180"}
    assert sum(r["phase"] == "unloading_cfc180" for r in rows) == len(curves.fd.unloading_filtered) > 20
    for name in ("FCR_case7_fd.png", "FCR_impactor_fd.png"):
        assert (tmp_path / name).stat().st_size > 20000


def test_figure_draws_the_median_the_text_gives_and_names_the_missing_curve():
    """Case 7: a vertical line at 99 mm labelled as the text's median maximum deflection; case 3: no
    such line, the legend names Fig. 19-22, 25 as where the median curve is."""
    from pedcert.vehicles.plot import case_curves_figure

    t, d, f = _triangle_history()
    fd = curves_from_history(t, d, f, cfc=180.0)
    medians = load_thesis_medians()
    ax = case_curves_figure(CaseCurves("FCR", 7, "bonnet", fd), medians).axes[0]
    line = next(ln for ln in ax.lines if "median max. deflection" in ln.get_label())
    assert list(line.get_xdata()) == [99.0, 99.0]
    assert line.get_label() == "thesis 3.2.3 median max. deflection 99 mm (text)"
    ax3 = case_curves_figure(CaseCurves("FCR", 3, "bumper", fd), medians).axes[0]
    labels = [t.get_text() for t in ax3.get_legend().get_texts()]
    assert not any("median max." in s for s in labels)
    assert "thesis median curve: Fig. 19-22, 25 only, not in the text" in labels
    assert ax3.get_xlabel() == "deflection (mm)" and ax3.get_ylabel() == "force (kN)"


def test_gv_curves_regenerates_the_files_from_the_histories(tmp_path):
    """Curves CSV rebuilt from the history alone equals the one written with the run, byte for byte;
    another CFC class renames the filtered phases; the history's 17 digits read back exactly."""
    curves = _spring_case_outputs(tmp_path)
    first = (tmp_path / "FCR_case7_fd.csv").read_text()
    for name in ("FCR_case7_fd.csv", "FCR_case7_fd.png"):
        (tmp_path / name).unlink()
    r = runner.invoke(app, ["gv", "curves", str(tmp_path)])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "FCR_case7_fd.csv").read_text() == first
    assert (tmp_path / "FCR_case7_fd.png").is_file() and (tmp_path / "FCR_impactor_fd.png").is_file()
    assert "FCR    7 bonnet" in r.output and "1 case(s)" in r.output
    _, t, d, f = read_history_csv(tmp_path / "FCR_case7_history.csv")
    assert t.tobytes() == curves.fd.t.tobytes() and f.tobytes() == curves.fd.force.tobytes()
    assert d.tobytes() == curves.fd.deflection.tobytes()
    r = runner.invoke(app, ["gv", "curves", str(tmp_path), "--cfc", "60"])
    assert r.exit_code == 0, r.output
    text = (tmp_path / "FCR_case7_fd.csv").read_text()
    assert "unloading_cfc60," in text and "cfc180" not in text
    assert "force_cfc60_kN" in (tmp_path / "FCR_case7_history.csv").read_text()


def test_gv_curves_bad_input_is_named(tmp_path):
    r = runner.invoke(app, ["gv", "curves", str(tmp_path)])
    assert r.exit_code == 2 and "no <SHAPE>_case<k>_history.csv" in r.output
    r = runner.invoke(app, ["gv", "curves", str(tmp_path / "nowhere")])
    assert r.exit_code == 2 and "not a folder" in r.output
    bad = tmp_path / "FCR_case3_history.csv"
    bad.write_text("# x\nt_ms,deflection_mm,force_kN\n0,0,0\n0.1,1,abc\n0.2,2,2\n")
    r = runner.invoke(app, ["gv", "curves", str(tmp_path)])
    assert (
        r.exit_code == 2
        and "FCR_case3_history.csv:4: column force_kN: expected a number, got 'abc'" in r.output
    )
    bad.write_text("t_ms,force_kN\n0,0\n")
    r = runner.invoke(app, ["gv", "curves", str(tmp_path)])
    assert r.exit_code == 2 and "FCR_case3_history.csv:1: column(s) deflection_mm missing" in r.output
    r = runner.invoke(app, ["gv", "curves", str(tmp_path), "--cfc", "nan"])
    assert r.exit_code == 2 and "--cfc nan Hz: expected a finite number" in r.output
