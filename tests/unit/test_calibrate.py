"""Kinematic targets, objective, sensitivity and response-surface proposal (pedcert.study.calibrate)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pedcert.study.calibrate import (
    MISSING,
    check_targets,
    collision_speed_ms,
    fit_surface,
    load_targets,
    objective,
    propose,
    sensitivity,
    sensitivity_markdown,
)
from pedcert.study.spec import Factor


def at_targets(t, cases):
    """Responses exactly at every target centre: HIT = table 7 reference, the thesis values, and
    HIVel / WAD comfortably above their one-sided limits elsewhere."""
    out = {}
    for c in cases:
        out[c] = {
            "hit_ms": t.table7[c]["hit_ref_ms"],
            "hivel": t.hivel_value.get(c, 1.2 * collision_speed_ms(c)),
            "wad_mm": t.wad_value.get(c, t.wad_above_mm + 100.0),
        }
    return out


def test_targets_are_the_thesis_numbers():
    """Thesis 5.2: FCR40 HIVel 13.6 m/s; SUV WAD 1784 (30 km/h) and 1904 mm (50 km/h); initial head
    height 1692 mm (table C-3); table 7 for HIT."""
    t = load_targets()
    assert t.hivel_value == {"FCR40": 13.6} and t.hivel_tol == {"FCR40": 0.15}
    assert t.wad_value == {"SUV30": 1784.0, "SUV50": 1904.0} and t.wad_above_mm == 1692.0
    assert t.hivel_above == ("FCR", "MPV", "RDS") and t.hit_band == 0.03 and t.hit_min_in_band == 9
    assert t.table7["FCR40"]["hit_ref_ms"] == 138.1


@pytest.mark.parametrize(
    "edit, words",
    [
        (("band = 0.03", "band = 3"), "'hit.band' = 3.0; expected a fraction"),
        (('above_collision_speed = ["FCR", "MPV", "RDS"]', 'above_collision_speed = ["BUS"]'),
         "'BUS' is not a vehicle of table 7"),
        (("FCR40 = 13.6", "FCR41 = 13.6"), "'hivel.value.FCR41': not a table 7 load case"),
        (("SUV50 = 100.0", "SUV50 = -1.0"), "'wad.tolerance_mm.SUV50' has -1.0; expected a positive number"),
        (("above_mm = 1692.0", ""), "key 'wad.above_mm' missing"),
    ],
)  # fmt: skip
def test_bad_targets_file_names_the_key(tmp_path, edit, words):
    from pedcert.data import reference_file

    text = reference_file("pedestrian", "kinematic_targets.toml").read_text()
    assert edit[0] in text
    p = tmp_path / "t.toml"
    p.write_text(text.replace(edit[0], edit[1], 1))
    with pytest.raises(ValueError) as e:
        load_targets(p)
    assert str(p) in str(e.value) and words in str(e.value), str(e.value)


def test_objective_is_zero_at_the_targets_and_one_per_band():
    """At the centres the objective is 0; HIT 3 % late in one case (one band) adds exactly 1; FCR40 HIVel
    15 % low adds 1; SUV30 WAD 100 mm short adds 1 (still above 1692); HIVel 10 % below the collision
    speed in MPV40 adds 1 + its missing 20 % share above: ((v-target)/..)^2 is not applied there, only
    the one-sided term; a case without head impact adds MISSING."""
    t = load_targets()
    cases = list(t.table7)
    r = at_targets(t, cases)
    assert objective(r, t) == 0.0
    r["FCR50"]["hit_ms"] = 1.03 * t.table7["FCR50"]["hit_ref_ms"]
    assert objective(r, t) == pytest.approx(1.0)
    r["FCR40"]["hivel"] = 0.85 * 13.6
    assert objective(r, t) == pytest.approx(2.0)
    r["SUV30"]["wad_mm"] = 1684.0  # 100 mm short of 1784 and 8 mm below 1692: 1 + (8/50)^2
    assert objective(r, t) == pytest.approx(3.0 + (8.0 / 50.0) ** 2)
    r["MPV40"]["hivel"] = 0.9 * collision_speed_ms("MPV40")
    assert objective(r, t) == pytest.approx(4.0 + (8.0 / 50.0) ** 2)
    r["RDS30"]["hit_ms"] = None
    assert objective(r, t) == pytest.approx(4.0 + (8.0 / 50.0) ** 2 + MISSING)


def test_target_checks_count_the_band_and_trends():
    """All twelve at the reference: every check met; then 4 cases 5 % late: 8 within +/-3 % < 9 (not met),
    still inside table 7 where its maximum allows; WAD falling with speed breaks the SUV trend."""
    t = load_targets()
    r = at_targets(t, list(t.table7))
    for c in r:  # HIVel and WAD rising with speed for the trend checks
        r[c]["hivel"] = t.hivel_value.get(c, 1.2 * collision_speed_ms(c))
        r[c]["wad_mm"] = t.wad_value.get(c, 1700.0 + 4.0 * 3.6 * collision_speed_ms(c))
    r["SUV40"]["wad_mm"] = 1850.0
    checks = check_targets(r, t)
    assert all(c.met for c in checks), [c for c in checks if not c.met]
    for c in ("FCR30", "MPV30", "RDS30", "SUV30"):
        r[c]["hit_ms"] = 1.05 * t.table7[c]["hit_ref_ms"]
    r["SUV40"]["wad_mm"] = 1950.0
    bad = {(c.target, c.case) for c in check_targets(r, t) if not c.met}
    assert ("HIT within +/-3% of the reference", "12 cases") in bad
    assert ("WAD rises with speed", "SUV") in bad
    hit_out = {c for (name, c) in bad if name == "HIT in table 7"}
    want = {
        c
        for c in ("FCR30", "MPV30", "RDS30", "SUV30")
        if 1.05 * t.table7[c]["hit_ref_ms"] > t.table7[c]["hit_max_ms"]
    }
    assert hit_out == want


def test_quadratic_surface_recovers_a_parabola_exactly():
    """y = 2 + 3u - u^2 on u in [-1, 1] (x in [0, 2], linear scale): five runs determine it exactly."""
    x = np.linspace(0.0, 2.0, 5)[:, None]
    u = x[:, 0] - 1.0
    s = fit_surface(x, 2 + 3 * u - u**2, ["a"], [False], [0.0], [2.0])
    assert s.quadratic
    np.testing.assert_allclose(s.coef, [2.0, 3.0, -1.0], atol=1e-12)
    np.testing.assert_allclose(s(np.array([[1.5]])), [2 + 1.5 - 0.25], atol=1e-12)
    with pytest.raises(ValueError, match="1 runs for 1 factors; need at least 2"):
        fit_surface(x[:1], u[:1], ["a"], [False], [0.0], [2.0])


def test_proposal_finds_the_stiffness_that_puts_hit_on_the_reference():
    """Synthetic study: HIT of FCR40 = ref (1 + 0.05 ln(s / 2)) over a neck scale s in [0.25, 8] (log
    scale), HIVel and WAD at their targets: the proposal is s = 2 (objective 0), from runs that never
    sampled 2 itself."""
    t = load_targets()
    ref = t.table7["FCR40"]["hit_ref_ms"]
    levels = [0.25, 0.5, 1.0, 4.0, 8.0]
    rows = [
        {"run": i, "neck": s, "case": "FCR40", "hit_ms": ref * (1 + 0.05 * math.log(s / 2.0)),
         "hivel": 13.6, "wad_mm": 1800.0}
        for i, s in enumerate(levels)
    ]  # fmt: skip
    f = Factor("neck", "joint_stiffness", {"joint": "upper_neck"}, (), (0.25, 8.0))
    p = propose(rows, [f], t)
    assert p.x["neck"] == pytest.approx(2.0, rel=1e-4)
    assert p.predicted_objective == pytest.approx(0.0, abs=1e-8)
    assert p.best_run == 2 and p.best_objective == pytest.approx((0.05 * math.log(0.5) / 0.03) ** 2)


def test_sensitivity_rows_are_differences_to_the_baseline_run():
    """Two runs, one factor: dHIT = 141 - 137 = +4 ms, dHIVel = (7 - 8) / 8 = -12.5 %, dWAD = -10 mm."""
    rows = [
        {"run": 0, "neck": 1.0, "case": "FCR40", "hit_ms": 137.0, "hivel": 8.0, "wad_mm": 1790.0},
        {"run": 1, "neck": 10.0, "case": "FCR40", "hit_ms": 141.0, "hivel": 7.0, "wad_mm": 1780.0},
    ]
    (s,) = sensitivity(rows, ["neck"], {"neck": 1.0})
    assert (s.label, s.case, s.d_hit_ms, s.d_wad_mm) == ("neck 10", "FCR40", 4.0, -10.0)
    assert s.d_hivel_pct == pytest.approx(-12.5)
    md = sensitivity_markdown([s], {"FCR40": rows[0]})
    assert "| neck 10 | FCR40 | 141.0 | +4.0 | 7.00 | -12.5 | 1780 | -10 |" in md
    with pytest.raises(ValueError, match="no run at the baseline levels"):
        sensitivity(rows, ["neck"], {"neck": 2.0})
