"""Checks on synthetic result sets with known answers (issue 9, "Tests")."""

import dataclasses

import numpy as np
import pytest

from pedcert.rules.checks import NO_LANDMARKS, check_result_set
from pedcert.rules.ruleset import load_ruleset
from pedcert.testing import corridor_set_around, synthetic_case, synthetic_result_set

BAND_MM, BAND_KN = 20.0, 0.5


@pytest.fixture(scope="module")
def rs():
    return load_ruleset()


@pytest.fixture(scope="module")
def signals(rs):
    return list(rs.value("trajectory.signals")) + list(rs.value("force.signals"))


def _check(results, rs, cset=None):
    return check_result_set(results, rs, cset)


def _by_rule(cv):
    return {c.rule: c for c in cv.checks}


def test_inside_every_corridor(rs, signals):
    res = synthetic_result_set()
    v = _check(res, rs, corridor_set_around(res, signals, band_mm=BAND_MM, band_kn=BAND_KN))
    # posture without landmarks is "not evaluated": every evaluated rule passed, but incomplete
    assert v.passed and not v.complete and not v.certified
    assert list(v.not_evaluated()) == [NO_LANDMARKS]
    for cv in v.cases.values():
        checks = _by_rule(cv)
        assert all(checks[s].passed for s in signals)
        assert checks["HC_z"].margin == pytest.approx(BAND_MM)
        assert checks["HBM_GV"].margin == pytest.approx(BAND_KN)
        assert checks["posture"].message == NO_LANDMARKS
        assert cv.findings == []


@pytest.mark.parametrize(
    ("hit", "passed", "margin"),
    [(143.0, True, 0.0), (143.1, False, -0.1), (128.4, True, 0.0), (128.3, False, -0.1)],
)
def test_hit_limits_to_one_sample(rs, hit, passed, margin):
    """FCR40 limits 128.4 .. 143.0 ms (table 7): on the limit passes, 0.1 ms beyond fails."""
    res = synthetic_result_set(["FCR40"], hits={"FCR40": hit})
    rs1 = dataclasses.replace(rs, hit_limits={"FCR40": rs.hit_limits["FCR40"]})
    cv = _check(res, rs1).cases["FCR40"]
    hc = _by_rule(cv)["HIT"]
    assert hc.passed is passed
    assert hc.value == pytest.approx(hit, abs=1e-9)
    assert hc.margin == pytest.approx(margin, abs=1e-9)
    assert cv.status == ("passed" if passed else "failed")


def test_one_trajectory_sample_outside(rs, signals):
    res = synthetic_result_set(["FCR40"])
    cset = corridor_set_around(res, signals, band_mm=BAND_MM, band_kn=BAND_KN)
    cr = res.cases["FCR40"]
    i = 820  # t = 80.0 ms
    cr.sensors["T12"][i, 2] += BAND_MM + 1.0
    rs1 = dataclasses.replace(rs, hit_limits={"FCR40": rs.hit_limits["FCR40"]})
    cv = _check(res, rs1, cset).cases["FCR40"]
    c = _by_rule(cv)["T12_z"]
    assert c.passed is False and c.samples_outside == 1
    assert c.first_exceedance_ms == pytest.approx(80.0) and c.worst_time_ms == pytest.approx(80.0)
    assert c.margin == pytest.approx(-1.0)
    assert all(_by_rule(cv)[s].passed for s in signals if s != "T12_z")
    # The same sample is tolerated with an allowance of one sample.
    params = dict(rs1.params)
    key = "window.exceedance_allowance_samples"
    params[key] = dataclasses.replace(params[key], value=1)
    cv2 = _check(res, dataclasses.replace(rs1, params=params), cset).cases["FCR40"]
    assert _by_rule(cv2)["T12_z"].passed is True


def test_force_spike_outside_and_after_h(rs, signals):
    res = synthetic_result_set(["MPV50"])
    cset = corridor_set_around(res, signals, band_mm=BAND_MM, band_kn=BAND_KN)
    cr = res.cases["MPV50"]
    rs1 = dataclasses.replace(rs, hit_limits={"MPV50": rs.hit_limits["MPV50"]})
    cr.forces["HBM_GV"][-3] += 5.0  # after H: outside the evaluation window
    assert _by_rule(_check(res, rs1, cset).cases["MPV50"])["HBM_GV"].passed is True
    cr.forces["HBM_GV"][520] += 5.0  # t = 50 ms
    c = _by_rule(_check(res, rs1, cset).cases["MPV50"])["HBM_GV"]
    assert c.passed is False and c.samples_outside == 1
    assert c.first_exceedance_ms == pytest.approx(50.0)
    assert c.margin == pytest.approx(BAND_KN - 5.0)
    assert c.window_ms[1] == pytest.approx(100.8)


def test_missing_case_fails_the_verdict(rs):
    res = synthetic_result_set()
    del res.cases["RDS30"]
    v = _check(res, rs)
    assert v.passed is False
    cv = v.cases["RDS30"]
    assert cv.status == "missing" and cv.findings[0].kind == "missing_case"
    assert sum(c.status == "passed" for c in v.cases.values()) == 11


def test_nan_is_a_finding_naming_case_and_channel(rs, signals):
    res = synthetic_result_set(["SUV30"])
    cset = corridor_set_around(res, signals)
    res.cases["SUV30"].sensors["HC"][300:310, 0] = np.nan
    res.cases["SUV30"].energy["hourglass"][5] = np.nan
    rs1 = dataclasses.replace(rs, hit_limits={"SUV30": rs.hit_limits["SUV30"]})
    cv = _check(res, rs1, cset).cases["SUV30"]
    f = [x for x in cv.findings if x.channel == "sensors/HC"]
    assert f and f[0].kind == "nan" and "10 NaN" in f[0].message and f[0].case == "SUV30"
    checks = _by_rule(cv)
    assert checks["HC_x"].passed is False and checks["HC_z"].passed is False
    assert checks["T12_x"].passed is True and checks["HIT"].passed is True
    assert checks["quality.hourglass"].passed is False
    assert cv.status == "failed"


def test_nan_in_head_force_fails_hit_not_crash(rs):
    res = synthetic_result_set(["SUV30"])
    res.cases["SUV30"].forces["HEAD_GV"][:] = np.nan
    rs1 = dataclasses.replace(rs, hit_limits={"SUV30": rs.hit_limits["SUV30"]})
    cv = _check(res, rs1).cases["SUV30"]
    assert _by_rule(cv)["HIT"].passed is False and "forces/HEAD_GV" in _by_rule(cv)["HIT"].message


def test_metres_instead_of_mm(rs, signals):
    res = synthetic_result_set(["RDS50"])
    cset = corridor_set_around(res, signals)
    res.cases["RDS50"].sensors["AC"] = res.cases["RDS50"].sensors["AC"] / 1000.0
    rs1 = dataclasses.replace(rs, hit_limits={"RDS50": rs.hit_limits["RDS50"]})
    cv = _check(res, rs1, cset).cases["RDS50"]
    f = [x for x in cv.findings if x.kind == "units"]
    assert len(f) == 1 and f[0].channel == "sensors/AC" and "metres" in f[0].message
    checks = _by_rule(cv)
    assert checks["AC_x"].passed is False and checks["AC_z"].passed is False and checks["HC_z"].passed


def test_non_monotonic_time(rs):
    res = synthetic_result_set(["FCR50"])
    t = res.cases["FCR50"].time_ms
    t[100], t[101] = t[101], t[100]
    rs1 = dataclasses.replace(rs, hit_limits={"FCR50": rs.hit_limits["FCR50"]})
    cv = _check(res, rs1).cases["FCR50"]
    assert cv.findings[0].kind == "time" and "index 101" in cv.findings[0].message
    assert all(c.passed is False for c in cv.checks if c.rule != "posture")


def test_no_corridor_set_is_a_named_state(rs, signals):
    v = _check(
        synthetic_result_set(["FCR30"]), dataclasses.replace(rs, hit_limits={"FCR30": rs.hit_limits["FCR30"]})
    )
    checks = _by_rule(v.cases["FCR30"])
    assert {checks[s].state for s in signals} == {"no corridor set"}
    assert checks["HIT"].passed and v.passed and not v.complete
    assert v.corridor_set == {"name": None, "official": False, "state": "no corridor set"}


def test_raw_time_base_gives_the_same_verdict(rs, signals):
    ref = synthetic_result_set(["MPV30"])
    cset = corridor_set_around(ref, signals)
    raw = synthetic_result_set(["MPV30"])
    raw.cases["MPV30"] = synthetic_case("MPV30", time_base="raw", c_raw_ms=7.3)
    rs1 = dataclasses.replace(rs, hit_limits={"MPV30": rs.hit_limits["MPV30"]})
    a, b = _check(ref, rs1, cset).cases["MPV30"], _check(raw, rs1, cset).cases["MPV30"]
    assert b.c_ms == pytest.approx(7.3)
    assert [(c.rule, c.state) for c in a.checks] == [(c.rule, c.state) for c in b.checks]
    assert b.hit_ms == pytest.approx(a.hit_ms, abs=1e-9)


def test_declared_hit_mismatch_is_a_warning(rs):
    res = synthetic_result_set(["SUV40"])
    res.cases["SUV40"].hit_ms = 111.0
    rs1 = dataclasses.replace(rs, hit_limits={"SUV40": rs.hit_limits["SUV40"]})
    cv = _check(res, rs1).cases["SUV40"]
    f = [x for x in cv.findings if x.kind == "declared_hit"]
    assert f and f[0].severity == "warning" and "111" in f[0].message
    assert cv.hit_ms == pytest.approx(109.0, abs=1e-9)


def test_no_head_impact(rs):
    res = synthetic_result_set(["FCR30"])
    res.cases["FCR30"].forces["HEAD_GV"][:] = 0.0
    res.cases["FCR30"].status = "no_head_impact"
    rs1 = dataclasses.replace(rs, hit_limits={"FCR30": rs.hit_limits["FCR30"]})
    cv = _check(res, rs1).cases["FCR30"]
    assert "no head impact" in _by_rule(cv)["HIT"].message and cv.status == "failed"


def test_seconds_and_newtons_are_unit_findings(rs):
    res = synthetic_result_set(["FCR40"])
    cr = res.cases["FCR40"]
    cr.forces["HBM_GV"] = cr.forces["HBM_GV"] * 1000.0  # N instead of kN
    rs1 = dataclasses.replace(rs, hit_limits={"FCR40": rs.hit_limits["FCR40"]})
    cv = _check(res, rs1).cases["FCR40"]
    f = [x for x in cv.findings if x.kind == "units"]
    assert [x.channel for x in f] == ["forces/HBM_GV"] and "looks like N" in f[0].message
    cr.forces["HBM_GV"] = cr.forces["HBM_GV"] / 1000.0
    cr.time_ms = cr.time_ms / 1000.0  # s instead of ms
    cv = _check(res, rs1).cases["FCR40"]
    f = [x for x in cv.findings if x.kind == "units"]
    assert [x.channel for x in f] == ["time_ms"] and "seconds" in f[0].message
    assert cv.status == "failed" and _by_rule(cv)["HIT"].passed is False  # HIT 0.1381 "ms"


def test_missing_channel_fails_its_rule(rs, signals):
    res = synthetic_result_set(["FCR40"])
    cset = corridor_set_around(res, signals)
    del res.cases["FCR40"].forces["HBM_GV"]
    del res.cases["FCR40"].sensors["T12"]
    rs1 = dataclasses.replace(rs, hit_limits={"FCR40": rs.hit_limits["FCR40"]})
    cv = _check(res, rs1, cset).cases["FCR40"]
    checks = _by_rule(cv)
    for rule, channel in (("HBM_GV", "forces/HBM_GV"), ("T12_x", "sensors/T12"), ("T12_z", "sensors/T12")):
        assert checks[rule].passed is False and f"channel {channel} missing" in checks[rule].message
    assert {f.channel for f in cv.findings if f.kind == "missing_channel"} == {"forces/HBM_GV", "sensors/T12"}


def test_posture_from_landmarks(rs):
    """The reference AM50 (issue 7) meets every table C-3 line; HC 30 mm high fails HCz only."""
    from pedcert.pedestrian.builder import build_am50, place_in_vehicle
    from pedcert.pedestrian.landmarks import model_landmarks

    marks = model_landmarks(place_in_vehicle(build_am50(), x_ac=250.0))
    res = synthetic_result_set(["FCR40"])
    res.cases["FCR40"].landmarks = {k: np.asarray(v, dtype=float) for k, v in marks.items()}
    rs1 = dataclasses.replace(rs, hit_limits={"FCR40": rs.hit_limits["FCR40"]})
    cv = _check(res, rs1).cases["FCR40"]
    post = [c for c in cv.checks if c.rule.startswith("posture.")]
    assert len(post) == 15 and all(c.passed for c in post)
    assert _by_rule(cv)["posture.HCz"].value == pytest.approx(1692.0, abs=1e-6)
    res.cases["FCR40"].landmarks["HC"] = res.cases["FCR40"].landmarks["HC"] + np.array([0.0, 0.0, 30.0])
    cv = _check(res, rs1).cases["FCR40"]
    failed = [c.rule for c in cv.checks if c.rule.startswith("posture.") and c.passed is False]
    assert failed == ["posture.HCz"] and cv.status == "failed"
    del res.cases["FCR40"].landmarks["HMr"]
    c = _by_rule(_check(res, rs1).cases["FCR40"])["posture.V"]
    assert c.state == "not evaluated" and "HMr" in c.message


def _corrupt_sensor_2d(cr):
    cr.sensors["HC"] = cr.sensors["HC"][:, :2]


def _corrupt_short_force(cr):
    cr.forces["HEAD_GV"] = cr.forces["HEAD_GV"][:-5]


def _corrupt_energy_text(cr):
    cr.energy["total"] = ["a"] * cr.n


def _corrupt_added_mass_2d(cr):
    cr.added_mass_kg = np.zeros((cr.n, 2))


def _corrupt_all_nan_head(cr):
    for k in cr.head:
        cr.head[k][:] = np.nan


@pytest.mark.parametrize(
    ("corrupt", "channel"),
    [
        (_corrupt_sensor_2d, "sensors/HC"),
        (_corrupt_short_force, "forces/HEAD_GV"),
        (_corrupt_energy_text, "energy/total"),
        (_corrupt_added_mass_2d, "added_mass_kg"),
        (_corrupt_all_nan_head, None),
    ],
)
def test_malformed_channels_are_findings_not_crashes(rs, signals, corrupt, channel):
    res = synthetic_result_set(["RDS30"])
    cset = corridor_set_around(res, signals)
    corrupt(res.cases["RDS30"])
    rs1 = dataclasses.replace(rs, hit_limits={"RDS30": rs.hit_limits["RDS30"]})
    cv = _check(res, rs1, cset).cases["RDS30"]
    if channel is None:  # NaN head signals: HIVel unknown, nothing else affected
        assert cv.hivel is None and "not finite" in cv.hivel_method
        assert cv.status == "passed"
    else:
        assert any(f.channel == channel and f.kind == "shape" for f in cv.findings)
        assert cv.status == "failed"


def test_record_not_covering_the_window_fails(rs, signals):
    """The corridor check itself (after alignment): a record from 5 ms, and one ending at 50 ms."""
    from pedcert.rules.checks import _corridor_check

    res = synthetic_result_set(["FCR40"])
    cset = corridor_set_around(res, signals)
    cr = res.cases["FCR40"]
    for sel, words in (
        (cr.time_ms >= 5.0 - 1e-9, "record starts at 5"),
        (cr.time_ms <= 50.0 + 1e-9, "record ends at 50"),
    ):
        part = dataclasses.replace(cr, time_ms=cr.time_ms[sel], sensors={"HC": cr.sensors["HC"][sel]})
        c = _corridor_check(part, "HC_z", cset, 138.1, rs, {})
        assert c.passed is False and c.message.startswith(words)


def test_quality_limits_are_read_once_for_checks_run_report_and_study(rs):
    """Thesis 2.2.5: hourglass < 10 %, energy deviation < 15 %, initial contact < 1 %, added mass < 3 %;
    the window of 'the simulation start' is pedcert's 1 ms. The run report and the study table read
    the same numbers through the same method."""
    from pedcert.loadcase.report import quality_limits

    want = ({"hourglass": 0.10, "total_energy": 0.15, "initial_contact": 0.01, "added_mass": 0.03}, 1.0)
    assert rs.quality_limits() == want
    assert quality_limits() == want
