"""Generic-vehicle geometry: Bezier curves, midsection through the table points, key dimensions."""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.vehicles.bezier import Bezier, oriented_direction, tangent_lengths
from pedcert.vehicles.geometry import build_geometry, compare_with_b1, foremost_x, key_dimensions
from pedcert.vehicles.tables import CURVES, load_b1

SHAPES = ("FCR", "MPV", "RDS", "SUV")


@pytest.fixture(scope="module")
def geos():
    return {s: build_geometry(s) for s in SHAPES}


def test_bezier_straight_line_closed_form():
    """Tangents on the chord: B(s) = P0 + s (P3 - P0) exactly (uniform straight chord)."""
    p0, p3 = np.array([1.0, 2.0]), np.array([7.0, 10.0])
    d = (p3 - p0) / 10.0
    b = Bezier.from_tangents(p0, p3, d, d)
    s = np.linspace(0, 1, 11)
    np.testing.assert_allclose(b(s), p0 + s[:, None] * (p3 - p0), atol=1e-12)


def test_bezier_tangent_intersection_rule_is_the_quadratic():
    """Unclamped rule: the cubic equals the quadratic with control point I, B(1/2) = (P0 + 2I + P3)/4."""
    p0, p3 = np.array([0.0, 0.0]), np.array([10.0, 0.0])
    d0, d3 = np.array([1.0, 1.0]) / np.sqrt(2), np.array([1.0, -1.0]) / np.sqrt(2)
    ipt = np.array([5.0, 5.0])
    l0, l3 = tangent_lengths(p0, p3, d0, d3)
    assert l0 == pytest.approx(2 / 3 * np.sqrt(50)) and l3 == pytest.approx(l0)
    b = Bezier.from_tangents(p0, p3, d0, d3)
    np.testing.assert_allclose(b(0.5)[0], (p0 + 2 * ipt + p3) / 4, atol=1e-12)


def test_orientation_follows_the_chord():
    chord = np.array([-15.5, 39.7])  # bp3 of FCR: end tangent printed 0 deg, contour runs rearward
    np.testing.assert_allclose(oriented_direction(0.0, chord, [1, 0], [0, 1]), [-1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(
        oriented_direction(92.0, chord, [1, 0], [0, 1]),
        [np.cos(np.deg2rad(92)), np.sin(np.deg2rad(92))],
        atol=1e-12,
    )


@pytest.mark.parametrize("shape", SHAPES)
def test_midsection_passes_through_table_points_with_table_tangents(geos, shape):
    geo = geos[shape]
    for name in CURVES:
        p = geo.table.curves[name]
        c = geo.curves[name]
        np.testing.assert_allclose(c.mid(0.0)[0], [p["LdMx"], p["LdMz"]], atol=1e-12)
        np.testing.assert_allclose(c.mid(1.0)[0], [p["TrMx"], p["TrMz"]], atol=1e-12)
        for s, key in ((0.0, "LdMt"), (1.0, "TrMt")):
            d = c.mid.derivative(s)[0]
            a = np.deg2rad(p[key])
            # the tangent lies on the line at the table angle (cross product zero)
            assert abs(d[0] * np.sin(a) - d[1] * np.cos(a)) < 1e-9 * np.linalg.norm(d), (name, key)
        for top, end in ((c.top_ld, "Ld"), (c.top_tr, "Tr")):
            np.testing.assert_allclose(top(0.0)[0], [p[f"{end}Mx"], 0.0], atol=1e-12)
            np.testing.assert_allclose(top(1.0)[0], [p[f"{end}Ex"], p[f"{end}Ey"]], atol=1e-12)
            for s, key in ((0.0, f"{end}Mu"), (1.0, f"{end}Eu")):
                d = top.derivative(s)[0]  # (x, y); angle from +y towards +x
                a = np.deg2rad(p[key])
                assert abs(d[0] * np.cos(a) - d[1] * np.sin(a)) < 1e-9 * np.linalg.norm(d), (name, key)


@pytest.mark.parametrize("shape", SHAPES)
def test_surface_contains_midsection_and_top_view_curves(geos, shape):
    geo = geos[shape]
    s = np.linspace(0, 1, 7)
    for name in CURVES:
        c = geo.curves[name]
        p = geo.table.curves[name]
        mid = c.point(s, 0.0)
        np.testing.assert_allclose(mid[:, 1], 0.0, atol=1e-12)
        np.testing.assert_allclose(mid[:, [0, 2]], c.mid(s), atol=1e-12)
        # v is the arc-length fraction along the top-view curves (equal pieces: Bezier.arc_parameters)
        ld = c.point(0.0, s)
        np.testing.assert_allclose(ld[:, [0, 1]], c.top_ld(c.top_ld.arc_parameters(6)), atol=1e-9)
        tr = c.point(1.0, s)
        np.testing.assert_allclose(tr[:, [0, 1]], c.top_tr(c.top_tr.arc_parameters(6)), atol=1e-9)
        np.testing.assert_allclose(ld[:, 2], p["LdMz"], atol=1e-12)
        np.testing.assert_allclose(c.point(1.0, 1.0), [p["TrEx"], p["TrEy"], p["TrMz"]], atol=1e-12)


def test_fcr_key_dimensions_equal_table_b1(geos):
    """FCR: table B-1 and table B-2 coincide. UBRH (mid-height of bp3, 526.85) agrees to B-1's
    printed precision (526.9, one decimal: half a unit of the last digit, 0.05 mm)."""
    rows = {k: (m, r) for k, m, r, _ in compare_with_b1(geos["FCR"], load_b1()["FCR"])}
    for k, (m, r) in rows.items():
        assert abs(m - r) <= (0.05 + 1e-9 if k == "UBRH" else 1e-9), (k, m, r)


def test_other_shapes_report_their_b1_differences(geos):
    """B-1 holds category statistics; the median curves differ by up to ~22 mm, e.g. MPV LSRH
    281.1 (sp2 start, table B-3) against 259.4 (B-1). The measured values are the curve points."""
    b1 = load_b1()
    diffs = {s: {k: d for k, _, _, d in compare_with_b1(geos[s], b1[s])} for s in SHAPES}
    assert diffs["MPV"]["LSRH"] == pytest.approx(281.1 - 259.4, abs=1e-9)
    assert diffs["SUV"]["A4Bx"] == pytest.approx(1210.2 - 1198.1, abs=1e-9)
    assert diffs["RDS"]["bmplead"] == pytest.approx(54.0 - 50.0, abs=1e-9)
    assert diffs["MPV"]["UBRH"] == pytest.approx((553.2 + 587.0) / 2 - 553.2, abs=1e-9)
    assert max(abs(d) for s in SHAPES for d in diffs[s].values()) < 22.0
    assert key_dimensions(geos["SUV"])["width"] == pytest.approx(2 * 694.0, abs=1e-9)


@pytest.mark.parametrize("shape", SHAPES)
def test_vehicle_lies_behind_x0(geos, shape):
    """Axis convention: x = 0 at the foremost point. The median parameters put the contour at
    most 0.16 mm ahead of it (MPV sp1, whose end tangent is 93 deg at x = 0)."""
    assert foremost_x(geos[shape]) <= 0.2
