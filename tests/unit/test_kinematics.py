"""Spine kinematics (pedcert.results.kinematics) against closed-form motions.

The synthetic body of ``pedcert.testing.bending_spine_case``: in a pelvis frame that rolls at w rad/ms
and translates, T12 = (-a, 0, 281), HC = (0, 0, 743) (lateral, anterior, up), a = A sin(2 pi t / T).
Then bend = atan(a / 281) + atan(a / 462), maximal at t = T/4 and reversing at T/2; the pelvis-frame
coordinates are those constants whatever the roll; HC moves at (vx - 743 w cos wt, 0, -743 w sin wt).
"""

import dataclasses

import numpy as np
import pytest

from pedcert.results.kinematics import (
    Detection,
    KinematicsError,
    case_kinematics,
    contact_summary,
    curvature_events,
    pelvis_frame,
    spine_bend,
)
from pedcert.testing import SPINE_HC_UP, SPINE_T12_UP, bending_spine_case


def _bend_closed(a):
    return np.degrees(np.arctan(a / SPINE_T12_UP) + np.arctan(a / (SPINE_HC_UP - SPINE_T12_UP)))


def test_rigid_rotation_has_zero_bend_and_fixed_pelvis_coordinates():
    """A straight spine (A = 0) rolling 0.005 rad/ms and translating: bend 0 at every sample; in the
    pelvis frame T12 stays at (0, 0, 281) and HC at (0, 0, 743); relative to AC by translation
    only, HC turns with the roll: (-743 sin wt, 0, 743 cos wt) in (x, -y, z)."""
    cr = bending_spine_case(amp_mm=0.0)
    k = case_kinematics(cr)
    assert k.frame.kind == "pelvis"
    np.testing.assert_allclose(k.spine.bend_deg, 0.0, atol=1e-9)
    np.testing.assert_allclose(k.local["T12"], np.tile([0.0, 0.0, SPINE_T12_UP], (cr.n, 1)), atol=1e-9)
    np.testing.assert_allclose(k.local["HC"], np.tile([0.0, 0.0, SPINE_HC_UP], (cr.n, 1)), atol=1e-9)
    assert k.spine.t_reversal_ms is None
    tr = case_kinematics(cr, frame="translation")
    th = 0.005 * np.clip(tr.time_ms, 0.0, None)
    expect = np.column_stack([-SPINE_HC_UP * np.sin(th), np.zeros(cr.n), SPINE_HC_UP * np.cos(th)])
    np.testing.assert_allclose(tr.local["HC"], expect, atol=1e-9)
    np.testing.assert_allclose(tr.spine.bend_deg, 0.0, atol=1e-9)  # an in-plane rotation keeps it 0


def test_known_bend_angle_and_offset():
    """AC = (0, 0), T12 = (-a, h), HC = (0, 2h) in (lateral, up): bend = 2 atan(a/h), offset = a;
    the mirror image (+a) gives the opposite sign."""
    n, a, h = 3, 40.0, 300.0
    cr = bending_spine_case(amp_mm=0.0, roll_rad_per_ms=0.0)
    fr = pelvis_frame(dataclasses.replace(cr, sensors={k: v[:n] for k, v in cr.sensors.items()}))
    ac = fr.origin
    for sign in (1.0, -1.0):
        t12 = ac + np.array([-sign * a, 0.0, h])
        hc = ac + np.array([0.0, 0.0, 2 * h])
        bend, off = spine_bend(ac, t12, hc, fr)
        np.testing.assert_allclose(bend, sign * np.degrees(2 * np.arctan(a / h)), rtol=1e-12)
        np.testing.assert_allclose(off, sign * a, rtol=1e-12)


def test_sign_reversal_at_half_period():
    """A = 60 mm, T = 100 ms, H = 80 ms, rolling 0.005 rad/ms: maximum +(atan(60/281) + atan(60/462))
    = 12.05 + 7.40 = 19.45 deg at 25 ms, reversal at 50 ms, bend at H = closed form at a = 60 sin(1.6 pi)."""
    k = case_kinematics(bending_spine_case())
    np.testing.assert_allclose(k.spine.bend_deg, _bend_closed(np.where(k.time_ms >= 0, 60 * np.sin(
        2 * np.pi * np.clip(k.time_ms, 0, None) / 100.0), 0.0)), atol=1e-9)  # fmt: skip
    assert k.spine.max_deg == pytest.approx(_bend_closed(60.0), abs=1e-9)
    assert k.spine.max_deg == pytest.approx(19.45, abs=0.01)
    assert k.spine.t_max_ms == pytest.approx(25.0, abs=1e-9)
    assert k.spine.t_reversal_ms == pytest.approx(50.0, abs=1e-6)
    assert k.spine.t12_side_change_ms == pytest.approx(50.0, abs=1e-6)  # T12 lateral = -a(t)
    assert k.spine.bend_at_end_deg == pytest.approx(_bend_closed(60 * np.sin(1.6 * np.pi)), abs=1e-9)
    assert k.h_ms == pytest.approx(80.0) and k.hit_ms == pytest.approx(80.0)
    # the roll is in the lateral-up plane, so the translation-only view gives the same planar angle
    tr = case_kinematics(bending_spine_case(), frame="translation")
    np.testing.assert_allclose(tr.spine.bend_deg, k.spine.bend_deg, atol=1e-9)


def test_reversal_after_h_is_not_reported():
    """T = 200 ms, H = 80 ms: the bend is still positive at H, so no reversal."""
    k = case_kinematics(bending_spine_case(period_ms=200.0))
    assert k.spine.t_reversal_ms is None
    assert k.spine.t_max_ms == pytest.approx(50.0, abs=1e-9)


def test_curvature_events_negative_first():
    """bend = -10 sin(2 pi t / 40) on [0, 30]: maximum -10 at 10 ms, reversal at 20 ms."""
    t = np.arange(-1.0, 30.05, 0.1)
    b = -10 * np.sin(2 * np.pi * np.clip(t, 0, None) / 40.0)
    peak, t_max, t_rev, at_end = curvature_events(t, b, 30.0)
    assert peak == pytest.approx(-10.0) and t_max == pytest.approx(10.0)
    assert t_rev == pytest.approx(20.0, abs=1e-6)
    assert at_end == pytest.approx(-10 * np.sin(1.5 * np.pi))


def test_phase_one_maximum_and_dead_band():
    """Jitter of +/-0.5 deg (inside the 1 deg dead band) for t < 5 ms, then b = 10 sin(2 pi (t - 5) / 40)
    for 5 <= t < 25 and 30 sin(...) after, on [0, 40]: phase 1's maximum 10 at 15 ms (not the larger
    phase-2 magnitude), reversal at 25 ms (not in the jitter), bend at the end 30 sin(1.75 pi)."""
    t = np.round(np.arange(-1.0, 40.05, 0.1), 10)
    s = np.sin(2 * np.pi * (t - 5.0) / 40.0)
    b = np.where(t < 5.0, 0.5 * (-1.0) ** np.arange(t.size), np.where(t < 25.0, 10 * s, 30 * s))
    peak, t_max, t_rev, at_end = curvature_events(t, b, 40.0)
    assert peak == pytest.approx(10.0) and t_max == pytest.approx(15.0)
    assert t_rev == pytest.approx(25.0, abs=1e-6)
    assert at_end == pytest.approx(30 * np.sin(1.75 * np.pi))


def test_yaw_changes_nothing_in_the_pelvis_frame():
    """The whole body turned 30 degrees about the vertical: the pelvis-frame bend is the same; the
    translation-only view projects a lateral offset a to a cos 30 on the vehicle's x-z plane."""
    k0 = case_kinematics(bending_spine_case(roll_rad_per_ms=0.0))
    k1 = case_kinematics(bending_spine_case(roll_rad_per_ms=0.0, yaw_rad=np.radians(30.0)))
    np.testing.assert_allclose(k1.spine.bend_deg, k0.spine.bend_deg, atol=1e-9)
    kt = case_kinematics(
        bending_spine_case(roll_rad_per_ms=0.0, yaw_rad=np.radians(30.0)), frame="translation"
    )
    np.testing.assert_allclose(kt.spine.offset_mm, k0.spine.offset_mm * np.cos(np.radians(30.0)), atol=1e-9)


def test_head_velocity_components_at_h():
    """HC velocity at H - 0.1 ms = 79.9 ms: (vx - 743 w cos(w 79.9), 0, -743 w sin(w 79.9)) m/s with
    vx = -5, w = 0.005; HIVel (criteria.hivel, no head/vel_rel_res) is its norm."""
    k = case_kinematics(bending_spine_case())
    w, tq = 0.005, 79.9
    v = np.array([-5.0 - SPINE_HC_UP * w * np.cos(w * tq), 0.0, -SPINE_HC_UP * w * np.sin(w * tq)])
    np.testing.assert_allclose(k.head_velocity, v, atol=1e-5)
    assert k.hivel == pytest.approx(np.linalg.norm(v), abs=1e-5)
    assert k.hivel_how == "derivative of sensors/HC (vehicle frame)"


def test_contacts_first_time_and_peak_before_h():
    """ARMS_GV triangle on [20, 40] peak 3 at 30: first sample above 0 kN at 20.1 ms; HBM_BONNET on
    [25, 55] peak 5 at 40: first 25.1; HEAD_GV first at H = 80, zero before H, so peak 0."""
    cr = bending_spine_case()
    got = {c.group: c for c in contact_summary(cr, 0.0, 80.0)}
    assert list(got) == ["HEAD_GV", "ARMS_GV", "HBM_BONNET", "LEGS_BUMPER"]
    assert got["ARMS_GV"].first_ms == pytest.approx(20.1) and got["ARMS_GV"].peak_kn == pytest.approx(3.0)
    assert got["ARMS_GV"].t_peak_ms == pytest.approx(30.0)
    assert got["HBM_BONNET"].first_ms == pytest.approx(25.1) and got["HBM_BONNET"].t_peak_ms == pytest.approx(
        40.0
    )
    assert (
        got["HEAD_GV"].first_ms == pytest.approx(80.0)
        and got["HEAD_GV"].peak_kn == 0.0
        and got["HEAD_GV"].t_peak_ms is None
    )
    assert got["LEGS_BUMPER"].first_ms == pytest.approx(0.0)


def test_raw_time_base_is_aligned_to_c():
    """A solver time base shifted by +3 ms: C is found at 3 ms and every time comes out as before."""
    k0 = case_kinematics(bending_spine_case())
    k = case_kinematics(bending_spine_case(time_shift_ms=3.0))
    assert k.c_ms == pytest.approx(3.0)
    assert k.spine.t_reversal_ms == pytest.approx(k0.spine.t_reversal_ms, abs=1e-9)
    assert {c.group: c.first_ms for c in k.contacts} == pytest.approx(
        {c.group: c.first_ms for c in k0.contacts}
    )


def test_missing_sensor_is_named():
    cr = bending_spine_case()
    del cr.sensors["T12"]
    with pytest.raises(KinematicsError) as e:
        case_kinematics(cr)
    assert str(e.value) == (
        "case FCR40: sensors/T12 not in the result (sensors: AC, ACl, ACr, HC); "
        "the spine kinematics need AC, T12, HC"
    )


def test_pelvis_frame_requested_without_acetabula():
    cr = bending_spine_case()
    del cr.sensors["ACl"]
    with pytest.raises(KinematicsError) as e:
        case_kinematics(cr, frame="pelvis")
    assert str(e.value) == (
        "case FCR40: the pelvis frame needs sensors/ACl and sensors/ACr; sensors/ACl not in the result "
        "(use the translation frame)"
    )
    k = case_kinematics(cr)  # auto: translation, and it says so
    assert k.frame.kind == "translation"
    assert "positions relative to AC by translation only (no pelvis rotation)" in k.notes


def test_vertical_pelvis_axis_is_an_error():
    """Roll pi/2 / 50 rad/ms: at t = 50 ms ACr->ACl is vertical."""
    cr = bending_spine_case(roll_rad_per_ms=np.pi / 2 / 50.0)
    with pytest.raises(KinematicsError, match=r"the pelvis axis ACr->ACl is vertical at t = 50 ms"):
        case_kinematics(cr)


def test_detection_from_ruleset():
    from pedcert.rules.ruleset import load_ruleset

    d = Detection.from_ruleset(load_ruleset("tb024-v1-am50"))
    assert d.c_groups[0] == "LEGS_BUMPER" and d.h_group == "HEAD_GV"
    assert d.hivel_offset_ms == 0.1 and d.guards == {"HBM_BUMPER": ["ARMS_GV"]}


def test_record_before_c_is_an_error():
    """No C found (LEGS_BUMPER zero) and the record at t < 0 only: nothing to measure."""
    cr = bending_spine_case()
    keep = cr.time_ms < 0.0
    cr = dataclasses.replace(
        cr,
        time_ms=cr.time_ms[keep],
        sensors={k: v[keep] for k, v in cr.sensors.items()},
        forces={k: v[keep] for k, v in cr.forces.items()},
    )
    with pytest.raises(KinematicsError) as e:
        case_kinematics(cr)
    assert str(e.value) == "case FCR40: the record ends at t = -0.1 ms, before C (t = 0)"
