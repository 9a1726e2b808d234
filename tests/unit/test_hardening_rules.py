"""Issue 20, findings 1, 2, 7, 10: trust flags, NaN in trajectories, stale outputs, units per axis."""

import h5py
import numpy as np
import pytest

from pedcert.rules.corridors import load_corridor_set, write_corridor_set
from pedcert.testing import corridor_set_around, synthetic_result_set


@pytest.mark.parametrize("flag", ["no", "false", "0", "yes", 1, np.int64(0)])
def test_official_flag_must_be_a_real_boolean(tmp_path, flag):
    """Finding 1: a string "no" is truthy in Python; the loader must refuse it, not read it as official."""
    p = write_corridor_set(corridor_set_around(synthetic_result_set(["FCR40"]), ["HC_z"]), tmp_path / "c.h5")
    with h5py.File(p, "r+") as fh:
        fh.attrs["official"] = flag
    with pytest.raises(
        ValueError, match=r"root attribute 'official' must be a boolean \(true/false\)"
    ) as err:
        load_corridor_set(p)
    assert str(p) in str(err.value)


@pytest.mark.parametrize("flag", [True, False, np.bool_(True), np.bool_(False)])
def test_official_flag_real_booleans_are_read(tmp_path, flag):
    p = write_corridor_set(corridor_set_around(synthetic_result_set(["FCR40"]), ["HC_z"]), tmp_path / "c.h5")
    with h5py.File(p, "r+") as fh:
        fh.attrs["official"] = flag
    assert load_corridor_set(p).official is bool(flag)


def test_certified_banner_names_its_corridor_set():
    """Finding 1: the CERTIFIED banner says which corridor set (name, official or not) it rests on."""
    from pedcert.rules.verdict import Verdict

    v = Verdict(
        passed=True, rule_set={"name": "r"}, corridor_set={"name": "my-set", "official": False}, cases={}
    )
    assert "corridor set my-set (not official)" in v.headline
    v.corridor_set = {"name": "EuroNCAP", "official": True}
    assert "corridor set EuroNCAP (official)" in v.headline


def _check(results, cset=None):
    from pedcert.rules.checks import check_result_set
    from pedcert.rules.ruleset import load_ruleset

    return check_result_set(results, load_ruleset(), cset)


def test_one_nan_row_late_in_hc_is_a_finding_not_a_crash():
    """Finding 2: one NaN in row 500 of HC (n, 3): a flat index 1500+ used on time_ms crashed."""
    rs = synthetic_result_set(["FCR40"])
    case = rs.cases["FCR40"]
    hc = np.array(case.sensors["HC"], dtype=float)
    row = hc.shape[0] - 5
    hc[row, 2] = np.nan
    case.sensors["HC"] = hc
    v = _check(rs)
    msgs = [f.message for f in v.cases["FCR40"].findings if f.channel == "sensors/HC" and f.kind == "nan"]
    t = float(np.asarray(case.time_ms)[row])
    assert msgs == [f"channel sensors/HC has 1 NaN/inf sample(s), first at t = {t:g} ms"]


def test_nan_rows_counted_as_rows_with_their_time():
    """Finding 2: 20 rows (each with x, y, z NaN) from row 400: "20 samples, first at t[400]",
    not 60 samples at the time of flat index 1200."""
    rs = synthetic_result_set(["FCR40"])
    case = rs.cases["FCR40"]
    hc = np.array(case.sensors["HC"], dtype=float)
    hc[400:420, :] = np.nan
    case.sensors["HC"] = hc
    v = _check(rs)
    msgs = [f.message for f in v.cases["FCR40"].findings if f.channel == "sensors/HC" and f.kind == "nan"]
    t = float(np.asarray(case.time_ms)[400])
    assert msgs == [f"channel sensors/HC has 20 NaN/inf sample(s), first at t = {t:g} ms"]


@pytest.mark.parametrize(("axis", "name"), [(2, "z"), (0, "x")])
def test_one_axis_in_metres_is_a_units_finding(axis, name):
    """Finding 10: HC with one axis in metres (x or z divided by 1000) while the others are in mm.
    The old check fired only when every coordinate was below 20 mm."""
    rs = synthetic_result_set(["FCR40"])
    case = rs.cases["FCR40"]
    hc = np.array(case.sensors["HC"], dtype=float)
    hc[:, axis] /= 1000.0
    case.sensors["HC"] = hc
    v = _check(rs)
    units = [f for f in v.cases["FCR40"].findings if f.kind == "units"]
    assert [f.channel for f in units] == ["sensors/HC"]
    assert f"sensors/HC {name}" in units[0].message and "looks like metres" in units[0].message
    assert v.cases["FCR40"].status == "failed"


def test_mm_sensors_give_no_units_finding():
    v = _check(synthetic_result_set(["FCR40"]))
    assert not [f for f in v.cases["FCR40"].findings if f.kind == "units"]


def _write_results(tmp_path):
    from pedcert.results.hdf5 import write_results

    p = tmp_path / "results.h5"
    write_results(synthetic_result_set(["FCR40"]), p)
    return p


def test_failed_pdf_write_leaves_no_verdict_or_dossier(tmp_path, monkeypatch):
    """Finding 7: when one output fails (here the PDF), none of that run's outputs is left."""
    import pedcert.report.dossier as dossier
    from pedcert.rules.pipeline import check_and_report

    def boom(verdict, cset, path, html=None):
        raise OSError(f"cannot write {path}: disk full")

    monkeypatch.setattr(dossier, "render_pdf", boom)
    monkeypatch.setattr("pedcert.report.pdf.require_pdf", lambda: None)  # with or without WeasyPrint
    out = tmp_path / "out"
    with pytest.raises(OSError, match="disk full"):
        check_and_report(
            synthetic_result_set(["FCR40"]),
            input_paths=[],
            out=out,
            only_case="FCR40",
            json_path=tmp_path / "v.json",
            pdf=True,
        )
    assert not out.exists() or sorted(p.name for p in out.iterdir()) == []
    assert not (tmp_path / "v.json").exists()


def test_failed_check_marks_an_earlier_verdict_stale(tmp_path):
    """Finding 7: a passing verdict.json of an earlier run must not sit in OUT after a failed check."""
    from typer.testing import CliRunner

    from pedcert.cli import app

    res_path = _write_results(tmp_path)
    out = tmp_path / "out"
    ok = CliRunner().invoke(app, ["check", str(res_path), "--case", "FCR40", "--out", str(out), "--no-pdf"])
    assert ok.exit_code in (0, 1), ok.output
    assert (out / "verdict.json").exists() and (out / "dossier.html").exists()
    bad = CliRunner().invoke(app, ["check", str(tmp_path / "missing.h5"), "--out", str(out), "--no-pdf"])
    assert bad.exit_code == 2
    assert not (out / "verdict.json").exists() and not (out / "dossier.html").exists()
    assert (out / "verdict.json.stale").exists() and (out / "dossier.html.stale").exists()
    assert "earlier outputs renamed *.stale" in bad.output
