"""Regression tests for the findings of the second review of `pedcert check` (issues 9, 10).

Each test states the expected answer; each fails on the code before its fix.
"""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.results.case import ResultSet
from pedcert.rules.checks import check_case, check_result_set
from pedcert.rules.ruleset import load_ruleset
from pedcert.testing import synthetic_case, synthetic_result_set


@pytest.fixture(scope="module")
def rs():
    return load_ruleset()


def _rule(cv, rule):
    return next(c for c in cv.checks if c.rule == rule)


# --- 1. HIT on a printed limit -------------------------------------------------------------


@pytest.mark.parametrize("offset_samples", [2, 7])  # raw C at 2.2 ms and 2.7 ms of solver time
@pytest.mark.parametrize("bound", ["max", "min"])
def test_hit_exactly_on_a_printed_limit_passes(rs, offset_samples, bound):
    """FCR30, table 7: limits [160.2, 178.4] ms. A submission on the 0.1 ms grid whose H - C is
    exactly 1784 (1602) samples has HIT = 178.4 (160.2) ms: inside (the limits are inclusive),
    margin 0.0. In float, t[h] - t[c] with solver time starting at 0.2 ms gives
    178.40000000000003, which the raw comparison judged outside."""
    lim = rs.hit_limits["FCR30"]
    target = lim.max_ms if bound == "max" else lim.min_ms
    cr = synthetic_case("FCR30", target, time_base="raw", c_raw_ms=0.0)
    cr.time_ms = np.arange(offset_samples, cr.n + offset_samples) * 0.1
    cv = check_case(cr, rs, None)
    hit = _rule(cv, "HIT")
    assert hit.state == "passed", hit.message
    assert hit.value == target and cv.hit_ms == target
    assert hit.margin == 0.0


def test_hit_one_sample_outside_still_fails(rs):
    """FCR30 with HIT 178.5 ms (one 0.1 ms sample above 178.4): failed, margin -0.1 ms."""
    cr = synthetic_case("FCR30", 178.5, time_base="raw", c_raw_ms=0.0)
    cr.time_ms = np.arange(2, cr.n + 2) * 0.1
    hit = _rule(check_case(cr, rs, None), "HIT")
    assert hit.state == "failed" and hit.margin == pytest.approx(-0.1, abs=1e-9)


# --- 2. C from HBM_BUMPER only with ARMS_GV zero ------------------------------------------


def _bumper_only(case="SUV30", hit=125.7):
    cr = synthetic_case(case, hit)
    for g in ("LEGS_BUMPER", "STRUCK_LEG_BUMPER", "STRUCK_LEG_GV"):
        cr.forces.pop(g, None)
    return cr


def test_c_from_hbm_bumper_with_arm_contact_is_not_evaluated(rs):
    """SUV30, true HIT 125.7 ms (below the limit 126.9). Only HBM_BUMPER is submitted and the hand
    touches the bumper 1.5 ms before the leg (ARMS_GV non-zero then). Thesis 2.4.2: upper-
    extremity contact does not define C, so the bumper force cannot give C: HIT is not evaluated,
    an error finding names forces/HBM_BUMPER, the case fails. Before the fix C was the hand
    contact and HIT 127.2 ms passed."""
    cr = _bumper_only()
    t = cr.time_ms
    hand = (t >= -1.5) & (t < -1.0)
    cr.forces["HBM_BUMPER"] = cr.forces["HBM_BUMPER"] + np.where(hand, 0.05, 0.0)
    cr.forces["ARMS_GV"] = np.where(hand, 0.05, 0.0)
    cv = check_case(cr, rs, None)
    hit = _rule(cv, "HIT")
    assert hit.state == "not evaluated" and "upper-extremity" in hit.message
    assert cv.status == "failed" and cv.hit_ms is None
    errs = [f for f in cv.findings if f.severity == "error" and f.channel == "forces/HBM_BUMPER"]
    assert errs and "ARMS_GV is non-zero from t = -1.5 ms" in errs[0].message
    assert _rule(cv, "HC_x").state == "not evaluated"


def test_c_from_hbm_bumper_without_arms_channel_is_not_evaluated(rs):
    """Only HBM_BUMPER, and no ARMS_GV: nothing shows the first bumper contact is a leg, so HIT is
    not evaluated (error finding 'forces/ARMS_GV is not in the result')."""
    cr = _bumper_only()
    del cr.forces["ARMS_GV"]
    cv = check_case(cr, rs, None)
    assert _rule(cv, "HIT").state == "not evaluated" and cv.status == "failed"
    assert any("ARMS_GV is not in the result" in f.message for f in cv.findings if f.severity == "error")


def test_c_from_hbm_bumper_with_arms_zero_is_allowed_with_a_note(rs):
    """Only HBM_BUMPER, ARMS_GV present and zero up to C: C is the leg contact, HIT = 125.7 ms is
    evaluated (and fails: below 126.9 ms), with a warning note naming ARMS_GV."""
    cv = check_case(_bumper_only(), rs, None)
    hit = _rule(cv, "HIT")
    assert hit.state == "failed" and hit.value == 125.7
    assert any("ARMS_GV zero up to C" in f.message and f.severity == "warning" for f in cv.findings)


def test_legs_bumper_defines_c(rs):
    """LEGS_BUMPER (lower extremities-bumper) is the rule set's first C group: C from it, no
    fallback note; an earlier HBM_BUMPER (arm) contact does not move C. HIT = 138.1 ms."""
    cr = synthetic_case("FCR40")
    t = cr.time_ms
    cr.forces["HBM_BUMPER"] = cr.forces["HBM_BUMPER"] + np.where((t >= -1.0) & (t < -0.5), 0.05, 0.0)
    cv = check_case(cr, rs, None)
    assert cv.hit_ms == 138.1 and _rule(cv, "HIT").state == "passed"
    assert not [f for f in cv.findings if f.kind == "detection"]


# --- 3. ISO-MME: the REFERENCES.md codes and unknown codes ----------------------------------


def test_isomme_new_codes_and_unknown_code_is_a_warning(tmp_path, rs):
    """A pack with torso-bumper 10BUMP0700VHFOR0, relative added mass 00MINCSU00VHSE00, HBM
    hourglass 10EHOUSU00VHEN00 (table ??EHOUSU00VHEN00), HBM added mass 10MINCSU00VHMA00 and one
    unknown code 99XXXX0000XXXX00 reads: the four land in forces/TORSO_BUMPER, added_mass_rel,
    energy/hbm_hourglass, hbm/added_mass_kg; the unknown one is a warning finding of the case,
    the case still passes (HIT 138.1 ms)."""
    from pedcert.results.isomme import read_isomme_set, write_isomme_set

    cr = synthetic_case("FCR40")
    n = cr.n
    cr.forces["TORSO_BUMPER"] = np.full(n, 0.0)
    cr.added_mass_rel = np.full(n, 0.5 / 77.0)
    cr.energy["hbm_hourglass"] = np.full(n, 7.0)
    cr.hbm_added_mass_kg = np.full(n, 0.25)
    folder = write_isomme_set(ResultSet({"FCR40": cr}), tmp_path) / "FCR_40kph_AM50"
    chan = folder / "Channel"
    for f in sorted(chan.glob("FCR_40kph_AM50.[0-9]*")):
        txt = f.read_text()
        txt = txt.replace("??EHOUSU00VHEN00", "10EHOUSU00VHEN00")
        txt = txt.replace("??MINCSU00VHMA00", "10MINCSU00VHMA00")
        f.write_text(txt)
    last = sorted(chan.glob("FCR_40kph_AM50.[0-9]*"))[-1]
    k = int(last.suffix[1:]) + 1
    lines = [
        "Channel code                :99XXXX0000XXXX00" if ln.startswith("Channel code") else ln
        for ln in last.read_text().splitlines()
    ]
    (chan / f"FCR_40kph_AM50.{k:03d}").write_text("\n".join(lines) + "\n")
    back = read_isomme_set(tmp_path).cases["FCR40"]
    np.testing.assert_array_equal(back.forces["TORSO_BUMPER"], 0.0)
    np.testing.assert_allclose(back.added_mass_rel, 0.5 / 77.0)
    np.testing.assert_array_equal(back.energy["hbm_hourglass"], 7.0)
    np.testing.assert_array_equal(back.hbm_added_mass_kg, 0.25)
    cv = check_case(back, rs, None)
    warn = [f for f in cv.findings if f.kind == "reader"]
    assert len(warn) == 1 and warn[0].severity == "warning" and "99XXXX0000XXXX00" in warn[0].message
    assert cv.hit_ms == 138.1 and _rule(cv, "HIT").state == "passed"


def test_isomme_right_leg_bumper_code_is_struck_leg_bumper():
    """REFERENCES.md §2: 10BUMP0200VHFOR0 is right leg-bumper, i.e. STRUCK_LEG_BUMPER; STRUCK_LEG_GV
    (right leg against the whole GV) has its own (pedcert) code."""
    from pedcert.results.isomme import channel_table

    codes = {c.signal: c.code for c in channel_table()}
    assert codes["forces/STRUCK_LEG_BUMPER"] == "10BUMP0200VHFOR0"
    assert codes["forces/TORSO_BUMPER"] == "10BUMP0700VHFOR0"
    assert codes["forces/STRUCK_LEG_GV"] != "10BUMP0200VHFOR0"
    assert codes["added_mass_rel"] == "00MINCSU00VHSE00"


def test_synthetic_set_still_passes(rs):
    """Sanity: the twelve synthetic cases at the table 7 references pass HIT with C from LEGS_BUMPER."""
    v = check_result_set(synthetic_result_set(), rs)
    assert all(_rule(cv, "HIT").state == "passed" for cv in v.cases.values())


# --- 4. output interval (thesis 4.1.5: every 0.1 ms) ----------------------------------------


def _decimate(cr, k):
    import dataclasses

    sl = slice(None, None, k)
    return dataclasses.replace(
        cr,
        time_ms=cr.time_ms[sl],
        sensors={s: v[sl] for s, v in cr.sensors.items()},
        forces={g: v[sl] for g, v in cr.forces.items()},
        head={h: v[sl] for h, v in cr.head.items()},
        energy={e: v[sl] for e, v in cr.energy.items()},
        added_mass_kg=cr.added_mass_kg[sl],
        timestep_ms=cr.timestep_ms[sl],
        vehicle_x_mm=cr.vehicle_x_mm[sl],
        vehicle_vx=cr.vehicle_vx[sl],
    )


def test_one_ms_output_is_an_error_even_inside_every_corridor(rs):
    """FCR40 inside every corridor at 0.1 ms, then written every 1 ms (every 10th sample, C and H
    still on samples): median interval 1.0 ms > 0.1 ms * 1.01, an error finding on time_ms, the
    case fails although every evaluated rule passes. At 0.1 ms: no such finding, case passes."""
    from pedcert.testing import corridor_set_around

    signals = list(rs.value("trajectory.signals")) + list(rs.value("force.signals"))
    fine = ResultSet({"FCR40": synthetic_case("FCR40", 138.0)})
    cs = corridor_set_around(fine, signals)
    ok = check_case(fine.cases["FCR40"], rs, cs)
    assert ok.status == "passed" and not [f for f in ok.findings if f.kind == "sample_interval"]
    coarse = check_case(_decimate(fine.cases["FCR40"], 10), rs, cs)
    f = [f for f in coarse.findings if f.kind == "sample_interval"]
    assert len(f) == 1 and f[0].severity == "error" and "1 ms" in f[0].message
    assert all(c.passed for c in coarse.checks if c.rule in signals)
    assert coarse.status == "failed"


def test_lsdyna_source_interval_survives_resampling(tmp_path):
    """An LS-DYNA run written every 0.5 ms is resampled to 0.1 ms by the reader; the reader keeps
    source_interval_ms = 0.5 for nodout and rcforc, and the check makes each an error finding
    (glstat/matsum/sleout coarser than 0.1 ms: warnings)."""
    from pedcert.results.lsdyna.convert import read_lsdyna_results
    from tests.unit._lsdyna_synth import mapping_text, synthetic_run, write_run

    write_run(tmp_path / "FCR40", synthetic_run(40 / 3.6, dt=0.5))
    (tmp_path / "map.toml").write_text(mapping_text())
    c = read_lsdyna_results(tmp_path / "FCR40", tmp_path / "map.toml", None)["FCR40"]
    assert c.source_interval_ms["nodout"] == pytest.approx(0.5) and c.source_interval_ms["rcforc"] == 0.5
    from pedcert.rules.checks import _interval_findings

    fd = {f.channel: f.severity for f in _interval_findings(c, load_ruleset())}
    assert fd["source/nodout"] == "error" and fd["source/rcforc"] == "error"
    assert "time_ms" not in fd and fd.get("source/glstat") == "warning"


# --- 5. release gate: channels in one set only, NaN ------------------------------------------


def test_compare_gate_counts_missing_and_nan_channels(rs):
    """OLD: FCR40 synthetic. NEW: the same with sensors/HC and forces/HBM_GV deleted and T12 all
    NaN. With --max-distance and --max-force-delta set, the gate has exactly three violations:
    HC only in OLD, T12 NaN in NEW, HBM_GV only in OLD. Without limits: none."""
    from pedcert.rules.compare import compare_result_sets, gate_violations

    old = ResultSet({"FCR40": synthetic_case("FCR40")})
    new_case = synthetic_case("FCR40")
    del new_case.sensors["HC"], new_case.forces["HBM_GV"]
    new_case.sensors["T12"] = np.full_like(new_case.sensors["T12"], np.nan)
    c = compare_result_sets(old, ResultSet({"FCR40": new_case}), rs)
    v = gate_violations(c, 0.1, 1.0, 0.1)
    assert len(v) == 3, v
    assert any("sensors/HC only in OLD" in x for x in v)
    assert any("sensors/T12: NaN/inf in NEW" in x for x in v)
    assert any("forces/HBM_GV only in OLD" in x for x in v)
    assert gate_violations(c, None, None, None) == []
    # identical sets: zero deltas, no violations
    same = compare_result_sets(old, ResultSet({"FCR40": synthetic_case("FCR40")}), rs)
    assert gate_violations(same, 0.0, 0.0, 0.0) == []


# --- 9. quality figures -----------------------------------------------------------------------


def _quality(cv, name):
    return _rule(cv, f"quality.{name}")


def test_negative_initial_contact_energy_counts_by_magnitude(rs):
    """E_tot = 80 000 J; contact energy -1 200 J in the first ms: |E_c| / E_tot = 1.5 % > 1 %:
    quality.initial_contact fails (value 0.015), and a warning names the negative sliding
    energy. Before the fix the signed max (0 J) passed."""
    cr = synthetic_case("FCR40")
    ce = cr.energy["contact"].copy()
    ce[(cr.time_ms >= -2.0) & (cr.time_ms <= -1.5)] = -1200.0
    cr.energy["contact"] = ce
    cr.energy["kinetic"] = cr.energy["kinetic"] - ce + synthetic_case("FCR40").energy["contact"]
    cv = check_case(cr, rs, None)
    q = _quality(cv, "initial_contact")
    assert q.state == "failed" and q.value == pytest.approx(0.015)
    assert any(f.severity == "warning" and "negative contact" in f.message for f in cv.findings)


def test_hbm_only_hourglass_share_is_reported_as_info(rs):
    """hbm_hourglass 10 J, hbm_kinetic 300 J, hbm_internal 190 J: HBM-only share 10/500 = 2 %,
    an info finding; the rule's figure stays the whole-setup share 1 % (passed)."""
    cr = synthetic_case("FCR40")
    n = cr.n
    cr.energy.update(
        hbm_hourglass=np.full(n, 10.0), hbm_kinetic=np.full(n, 300.0), hbm_internal=np.full(n, 190.0)
    )
    cv = check_case(cr, rs, None)
    info = [f for f in cv.findings if f.severity == "info"]
    assert len(info) == 1 and "max 2 %" in info[0].message
    assert _quality(cv, "hourglass").value == pytest.approx(0.01) and cv.status == "passed"


def test_deleted_solids_are_a_quality_warning_and_in_the_dossier(rs, tmp_path):
    """1.2 g deleted from t = 5 ms (PSFAIL) of a 77 kg HBM: a warning of kind quality naming 1.2 g, 0.0016 %
    and the time; no check row (thesis 2.2.5 has no limit), the case still passes; the dossier lists it
    beside the quality table. A zero series or none: no note."""
    from pedcert.report.dossier import render_html

    cr = synthetic_case("FCR40")
    t = np.asarray(cr.time_ms)
    cr.deleted_mass_kg = np.where(t >= 5.0, 1.2e-3, 0.0)
    cv = check_case(cr, rs, None)
    (w,) = [f for f in cv.findings if f.channel == "deleted_mass_kg"]
    assert w.severity == "warning" and w.kind == "quality"
    assert "1.2 g" in w.message and "0.0016 %" in w.message and f"t = {t[t >= 5.0][0]:g} ms" in w.message
    assert cv.status == "passed" and not any("deleted" in c.rule for c in cv.checks)
    res = synthetic_result_set(["FCR40"])
    res.cases["FCR40"] = cr
    html = render_html(check_result_set(res, rs, None), None, tmp_path / "d.xhtml").read_text()
    quality = html[html.index('id="quality"') : html.index('id="posture"')]
    assert "deleted_mass_kg" in quality and "1.2 g" in quality
    cr.deleted_mass_kg = np.zeros_like(t)
    assert not [f for f in check_case(cr, rs, None).findings if f.channel == "deleted_mass_kg"]


@pytest.mark.parametrize("mass", [0.077, 77000.0])
def test_implausible_hbm_mass_is_a_unit_finding(rs, mass):
    """model_mass_kg 0.077 (t) or 77 000 (g): outside [1, 500] kg, so the added-mass share is not
    formed; an error finding of kind 'units' and quality.added_mass failed (before: 0.5/0.077 =
    649 % failed silently as a quality problem, or 0.5/77000 = 0.0006 % passed)."""
    cr = synthetic_case("FCR40")
    cr.model_mass_kg = mass
    cv = check_case(cr, rs, None)
    assert _quality(cv, "added_mass").state == "failed" and _quality(cv, "added_mass").value is None
    assert any(f.kind == "units" and "plausible HBM mass" in f.message for f in cv.findings)


def test_hbm_added_mass_preferred(rs):
    """Whole-model added mass 0.5 kg, HBM's own 1.54 kg, HBM 77 kg: share 1.54/77 = 2 % from the
    HBM channel (passed), message names hbm_added_mass_kg."""
    cr = synthetic_case("FCR40")
    cr.hbm_added_mass_kg = np.full(cr.n, 1.54)
    q = _quality(check_case(cr, rs, None), "added_mass")
    assert q.value == pytest.approx(0.02) and "hbm_added_mass_kg" in q.message


# --- 10. one C channel across formats ---------------------------------------------------------


def test_legs_bumper_travels_through_every_format(tmp_path, rs):
    """forces/LEGS_BUMPER survives HDF5, CSV, ISO-MME and the LS-DYNA road (export + reader with
    its mapping) unchanged; in each C comes from it (no fallback note) and HIT = 138.1 ms.
    An earlier HBM_BUMPER (arm) contact 1 ms before the legs moves C in none of them."""
    from pedcert.results.csv_io import read_csv_set, write_csv_set
    from pedcert.results.hdf5 import read_results_h5, write_results
    from pedcert.results.isomme import read_isomme_set, write_isomme_set
    from pedcert.results.lsdyna.convert import read_lsdyna_results
    from pedcert.results.lsdyna.export import write_case_as_lsdyna

    cr = synthetic_case("FCR40")
    t = cr.time_ms
    cr.forces["HBM_BUMPER"] = cr.forces["HBM_BUMPER"] + np.where((t >= -1.0) & (t < -0.5), 0.05, 0.0)
    one = ResultSet({"FCR40": cr})
    back = {
        "hdf5": read_results_h5(write_results(one, tmp_path / "r.h5")),
        "csv": read_csv_set(write_csv_set(one, tmp_path / "csv") or tmp_path / "csv"),
        "isomme": read_isomme_set(write_isomme_set(one, tmp_path / "mme")),
        "lsdyna": read_lsdyna_results(write_case_as_lsdyna(cr, tmp_path / "ls" / "FCR40").parent, None, None),
    }
    for fmt, res in back.items():
        c = res.cases["FCR40"]
        assert "LEGS_BUMPER" in c.forces, fmt
        cv = check_case(c, rs, None)
        assert cv.hit_ms == pytest.approx(138.1, abs=1e-6), fmt
        assert not [f for f in cv.findings if f.kind == "detection"], fmt


# --- 12. small things ---------------------------------------------------------------------------


def test_dossier_of_a_case_with_a_3d_sensor_array_renders_without_warnings(tmp_path, rs):
    """sensors/HC given as (n, 3, 1): the check drops it with a shape finding, and the dossier
    renders (pytest runs with filterwarnings = error, so a matplotlib UserWarning fails this)."""
    from pedcert.report.dossier import render_html

    cr = synthetic_case("FCR40")
    cr.sensors["HC"] = cr.sensors["HC"][:, :, None]
    v = check_result_set(ResultSet({"FCR40": cr}), rs)
    assert any(f.kind == "shape" and f.channel == "sensors/HC" for f in v.cases["FCR40"].findings)
    assert render_html(v, None, tmp_path / "d.html").is_file()


def test_corridor_set_to_an_impossible_path_names_it(tmp_path):
    """-o /dev/null/x.h5: ValueError 'cannot write the corridor set /dev/null/x.h5: /dev/null is
    not a folder' (was: '[Errno 17] File exists: /dev/null')."""
    from pedcert.rules.corridors import write_corridor_set
    from pedcert.testing import corridor_set_around

    cs = corridor_set_around(ResultSet({"FCR40": synthetic_case("FCR40")}), ["HC_x"])
    with pytest.raises(
        ValueError, match=r"cannot write the corridor set /dev/null/x.h5: /dev/null is not a folder"
    ):
        write_corridor_set(cs, "/dev/null/x.h5")


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            lambda g: g["forces"].create_dataset("BAD", data=np.array([b"a", b"b"])),
            r"/cases/FCR40/forces/BAD: expected numbers",
        ),
        (lambda g: g["forces"].create_group("GRP"), r"/cases/FCR40/forces/GRP: expected a dataset"),
        (
            lambda g: g.attrs.__setitem__("c_ms", "two"),
            r"/cases/FCR40: attribute c_ms = 'two' is not a number",
        ),
    ],
)
def test_hdf5_reader_errors_name_file_and_dataset(tmp_path, edit, message):
    """A string dataset, a group where a dataset belongs, a non-numeric attribute: one ValueError
    naming results.h5 and the dataset (was: a bare numpy/h5py error)."""
    import h5py

    from pedcert.results.hdf5 import read_results_h5, write_results

    p = write_results(ResultSet({"FCR40": synthetic_case("FCR40")}), tmp_path / "results.h5")
    with h5py.File(p, "a") as fh:
        edit(fh["cases/FCR40"])
    with pytest.raises(ValueError, match=str(p) + ":" + message):
        read_results_h5(p)


def test_excursion_between_one_ms_samples(rs):
    """HC z raised by 30 mm (beyond the +/-20 mm band) only for 50.1-50.9 ms: at 0.1 ms output
    HC_z fails with 9 samples outside; the same record at 1 ms output misses the excursion, HC_z
    passes, and only the interval finding (error) keeps the case from passing."""
    from pedcert.testing import corridor_set_around

    signals = list(rs.value("trajectory.signals")) + list(rs.value("force.signals"))
    base = synthetic_case("FCR40", 138.0)
    cs = corridor_set_around(ResultSet({"FCR40": base}), signals)
    t = np.round(base.time_ms, 6)
    hc = base.sensors["HC"].copy()
    hc[(t > 50.01) & (t < 50.99), 2] += 30.0
    base.sensors["HC"] = hc
    fine = check_case(base, rs, cs)
    assert _rule(fine, "HC_z").state == "failed" and _rule(fine, "HC_z").samples_outside == 9
    coarse = check_case(_decimate(base, 10), rs, cs)
    assert _rule(coarse, "HC_z").state == "passed"
    assert coarse.status == "failed"
    assert [f.kind for f in coarse.findings if f.severity == "error"] == ["sample_interval"]
