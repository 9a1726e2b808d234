"""Impactor cases of table 5 on the generic vehicles, and the force-deflection post-processing."""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.vehicles.geometry import build_geometry
from pedcert.vehicles.impactor import (
    first_contact,
    force_deflection,
    impactor_cases,
    loading_drop,
    travel_direction,
    unloading_excess,
    write_force_deflection_csv,
)


def test_travel_directions():
    np.testing.assert_allclose(travel_direction(90.0), [-1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(travel_direction(45.0), [-np.sqrt(0.5), 0.0, np.sqrt(0.5)], atol=1e-15)
    a = np.deg2rad(40.0)  # -50 deg line -> rearward, 40 deg below horizontal
    np.testing.assert_allclose(travel_direction(-50.0), [-np.cos(a), 0.0, -np.sin(a)], atol=1e-15)
    d = travel_direction(162.05)  # perpendicular to the FCR bonnet's mean tangent, downward
    assert (
        d[0] < 0 and d[2] < 0 and abs(d @ [np.cos(np.deg2rad(162.05)), 0, np.sin(np.deg2rad(162.05))]) < 1e-15
    )


def test_first_contact_on_a_flat_wall():
    """Wall x = 0, cylinder R = 60 travelling -x through (0, 0, 500): first contact lam = R at z = 500."""
    y, z = np.meshgrid(np.linspace(-300, 300, 61), np.linspace(300, 700, 401))
    wall = np.column_stack([np.zeros(y.size), y.ravel(), z.ravel()])
    lam, k = first_contact(wall, np.array([0.0, 0.0, 500.0]), np.array([-1.0, 0.0, 0.0]), 60.0, 400.0)
    assert lam == pytest.approx(60.0, abs=1e-12)
    assert wall[k, 2] == pytest.approx(500.0)


def test_fcr_cases_from_table5():
    geo = build_geometry("FCR")
    cases = {c.id: c for c in impactor_cases("FCR", geo)}
    assert len(cases) == 8
    # case 3: x = 0, y = 0, z = (bp2LdMz + bp2TrMz) / 2, horizontal into the bumper
    np.testing.assert_allclose(cases[3].table_point, [0.0, 0.0, (395.7 + 507.0) / 2])
    # case 7: x = -(bntLdMx + bntTrMx)/2 read as on the vehicle, angle = mean bonnet tangent
    np.testing.assert_allclose(cases[7].table_point, [-(147.6 + 1202.3) / 2, 0.0, (770.9 + 975.0) / 2])
    assert cases[7].angle_deg == pytest.approx((150.1 + 174.0) / 2)
    # case 8: y = bl2LdEy, x = -(bntLdEx + bntTrEx)/2 ("bntTeEx" in print)
    np.testing.assert_allclose(cases[8].table_point, [-(347.6 + 1388.1) / 2, 587.0, (770.9 + 975.0) / 2])
    for c in cases.values():
        # the path passes through the table point, the cylinder clears the surface by 1 mm
        w = c.table_point - c.cog0
        assert np.linalg.norm(np.cross(w, c.direction)) < 1e-9
        # after travelling the 1 mm gap the cylinder surface (R = 60) touches the contact point
        touch = c.cog0 + 1.0 * c.direction
        assert np.linalg.norm((c.contact_point - touch)[[0, 2]]) == pytest.approx(60.0, abs=1e-9)
        assert abs(c.contact_point[1] - c.cog0[1]) <= 200.0
        np.testing.assert_allclose(np.linalg.norm(c.velocity), 11.11)
    # case 3: the vertical bumper face at x(bp2 at z = 451.35) ~ -2.4 mm -> CoG R + gap ahead
    assert cases[3].cog0[0] == pytest.approx(cases[3].contact_point[0] + 61.0, abs=0.5)


def _spring_history(k1, k2, m, v0, n=20001):
    """Impactor on a bilinear spring: loading F = k1 d, unloading F = k2 (d - d0) from d_max.

    Loading: d = (v0/w1) sin(w1 t), w1 = sqrt(k1/m), up to d_max = v0/w1 at t1 = pi/(2 w1).
    Unloading: d = d0 + (d_max - d0) cos(w2 (t - t1)), w2 = sqrt(k2/m), d0 = d_max (1 - k1/k2),
    until d = d0 (force zero); then free flight. Returned energy / loading work = k1/k2.
    """
    w1, w2 = np.sqrt(k1 / m), np.sqrt(k2 / m)
    dmax = v0 / w1
    d0 = dmax * (1 - k1 / k2)
    t1, t2 = np.pi / (2 * w1), np.pi / (2 * w1) + np.pi / (2 * w2)
    t = np.linspace(0.0, t2 * 1.2, n)
    d = np.where(t <= t1, dmax * np.sin(w1 * t), d0 + (dmax - d0) * np.cos(w2 * (t - t1)))
    acc = np.where(t <= t1, -dmax * w1**2 * np.sin(w1 * t), -(dmax - d0) * w2**2 * np.cos(w2 * (t - t1)))
    vret = -(dmax - d0) * w2
    d = np.where(t > t2, d0 + vret * (t - t2), d)
    acc = np.where(t > t2, 0.0, acc)
    return t, d, acc, dmax


def test_force_deflection_of_a_linear_spring():
    """k = 0.05 kN/mm, m = 5.95 kg, v0 = 11.11 m/s: d_max = v0 sqrt(m/k) = 121.2 mm, F_max = k d_max,
    loading work = m v0^2 / 2 = 367.2 J, nothing dissipated."""
    m, v0, k = 5.95, 11.11, 0.05
    t, d, acc, dmax = _spring_history(k, k, m, v0)
    direction = np.array([-np.cos(0.3), 0.0, -np.sin(0.3)])
    x = 100.0 + d[:, None] * direction
    a = acc[:, None] * direction
    fd = force_deflection(t, x, a, direction, m)
    assert fd.max_deflection == pytest.approx(v0 * np.sqrt(m / k), rel=1e-6)
    assert fd.peak_force == pytest.approx(k * dmax, rel=1e-6)
    assert fd.work_loading == pytest.approx(0.5 * m * v0**2, rel=1e-6)
    assert fd.dissipated_fraction == pytest.approx(0.0, abs=1e-6)
    np.testing.assert_allclose(fd.loading[:, 1], k * fd.loading[:, 0], atol=1e-6)
    assert np.all(np.diff(fd.loading[:, 0]) == pytest.approx(2.5))


def test_force_deflection_split_and_dissipation(tmp_path):
    """Unloading spring 20x stiffer: 1 - k1/k2 = 0.95 of the loading work dissipated (table B-6 AB)."""
    m, v0, k1 = 5.95, 11.11, 0.05
    t, d, acc, _ = _spring_history(k1, 20 * k1, m, v0)
    direction = np.array([-1.0, 0.0, 0.0])
    fd = force_deflection(t, d[:, None] * direction, acc[:, None] * direction, direction, m)
    assert fd.dissipated_fraction == pytest.approx(0.95, abs=1e-4)
    assert fd.unloading[0, 0] == pytest.approx(fd.max_deflection, abs=2.5)
    assert np.all(np.diff(fd.unloading[:, 0]) < 0)
    # unloading force lies below the loading force at the same deflection
    f_load = np.interp(fd.unloading[:, 0], fd.loading[:, 0], fd.loading[:, 1])
    assert np.all(fd.unloading[1:, 1] <= f_load[1:] + 1e-9)
    out = tmp_path / "fd.csv"
    write_force_deflection_csv(fd, out, "FCR case 3")
    lines = out.read_text().splitlines()
    assert lines[0] == "# FCR case 3" and "phase,deflection_mm,force_kN" in lines


def test_curve_shape_checks():
    """A linear spring loads monotonically (drop 0) and an elastic unloading retraces it (excess 0); a
    stiffer unloading spring lies below (excess < 0); a loading curve 4, 8, 5, 9 kN falls 3 kN below its
    running maximum before its peak; and an unloading curve 1 kN above loading is caught."""
    m, v0, k = 5.95, 11.11, 0.05
    t, d, acc, _ = _spring_history(k, k, m, v0)
    e = np.array([-1.0, 0.0, 0.0])
    fd = force_deflection(t, d[:, None] * e, acc[:, None] * e, e, m)
    assert fd.loading_drop == pytest.approx(0.0, abs=1e-9)
    assert fd.unloading_excess == pytest.approx(0.0, abs=1e-3)
    t, d, acc, _ = _spring_history(k, 20 * k, m, v0)
    stiff = force_deflection(t, d[:, None] * e, acc[:, None] * e, e, m)
    assert stiff.loading_drop == pytest.approx(0.0, abs=1e-9) and stiff.unloading_excess <= 1e-9
    load = np.array([[0.0, 4.0], [2.5, 8.0], [5.0, 5.0], [7.5, 9.0], [10.0, 2.0]])
    assert loading_drop(load) == pytest.approx(3.0)
    assert unloading_excess(load, np.array([[7.5, 10.0], [2.5, 3.0]])) == pytest.approx(1.0)


def test_cfc_filtered_loading_drop_ignores_the_first_ringing():
    """The linear spring's loading (a half-period pi sqrt(m/k) = 34 ms) with a 2 kHz ringing of 3 kN
    that decays in 2 ms on top, as the interface shell's start gives: unfiltered, the loading curve
    (sampled every 2.5 mm, about twice per ringing period) falls by more than 1 kN before its peak;
    through CFC 180 (gain 1 / (1 + (2000 / 374)^4) = 1e-3 at 2 kHz,
    1 - 2e-6 at 15 Hz) it rises monotonically to within 0.05 kN and equals k d within 0.005 kN beyond
    25 mm (the filter smears the ringing's start over the first 25 mm: 0.28 kN at d = 0)."""
    m, v0, k = 5.95, 11.11, 0.05
    t, d, acc, _ = _spring_history(k, k, m, v0, n=4001)
    ring = 3.0 * np.sin(2 * np.pi * 2.0 * t) * np.exp(-t / 0.5)  # kN; t in ms, 2 kHz
    e = np.array([-1.0, 0.0, 0.0])
    a = (acc - ring / m)[:, None] * e
    dt = float(np.median(np.diff(t)))
    assert dt <= 0.1  # the filter sees the ringing resolved
    raw = force_deflection(t, d[:, None] * e, a, e, m)
    fd = force_deflection(t, d[:, None] * e, a, e, m, cfc=180.0)
    assert raw.loading_drop > 1.0 and np.isnan(raw.loading_drop_filtered)
    assert fd.loading_drop_filtered < 0.05
    d_f, f_f = fd.loading_filtered.T
    assert np.abs(f_f - k * d_f)[d_f > 25.0].max() < 0.005


def test_force_deflection_rejects_bad_history():
    with pytest.raises(ValueError, match="increasing time"):
        force_deflection([0, 1, 1], np.zeros((3, 3)), np.zeros((3, 3)), [1, 0, 0], 5.95)
    with pytest.raises(ValueError, match="expected t"):
        force_deflection([0, 1, 2], np.zeros((3, 2)), np.zeros((3, 2)), [1, 0, 0], 5.95)


def test_write_case_results(tmp_path):
    """Post-processing of a run history writes the CSV and the plot for that case."""
    from pedcert.vehicles.impactor import write_case_results

    case = impactor_cases("FCR", ids=[3])[0]
    t, d, acc, dmax = _spring_history(0.05, 1.0, case.spec.mass, case.spec.speed, n=2001)
    x = case.cog0 + d[:, None] * case.direction
    a = acc[:, None] * case.direction
    fd = write_case_results(case, t, x, a, tmp_path)
    assert fd.max_deflection == pytest.approx(dmax, rel=1e-6)
    assert (tmp_path / "FCR_case3_fd.csv").is_file() and (tmp_path / "FCR_case3_fd.png").stat().st_size > 5000


def test_negative_part_hourglass_energy_is_flagged():
    """A part whose hourglass energy falls below -1 % of E0 (here -5 J of 367 J) is named; -1 J is not."""
    from pedcert.commands.gv import _negative_hourglass

    channels = {
        "part_0_hourglass": np.array([0.0, 2.0, -1.0]),
        "part_1_hourglass": np.array([0.0, -5.0, -4.0]),
    }
    assert _negative_hourglass(channels, [7001, 7002], 367.2) == "7002: -5.0 J"
    assert _negative_hourglass({"part_0_hourglass": np.zeros(3)}, [7001], 367.2) == ""
