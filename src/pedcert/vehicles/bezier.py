"""Cubic Bezier curves from start and end points and tangent angles (thesis 2.5.1).

The tables give, per curve, the two end points and the angle of the tangent at each. Two things
are left open and decided here:

* Orientation. A tangent angle fixes a line, not a direction (the tables hold angles such as
  0 deg at the end of bp3, where the contour runs horizontally *rearward* into the grill, and
  157 deg at the bonnet's rear edge in the top view, where the edge sweeps rearward). pedcert
  orients each tangent along the line so that it points forward along the curve: its dot
  product with the chord (start -> end) is non-negative. `oriented_direction` implements this.
* Tangent length ("tangent-intersection rule"). Where the two tangent lines meet at a point I
  ahead of the start and behind the end (distances t, r > 0 along them), the control points are
  placed 2/3 of the way to I: L0 = 2/3 min(t, c), L3 = 2/3 min(r, c), with c the chord length.
  Unclamped, this is exactly the quadratic Bezier with control point I (degree elevation), so
  the curve is convex and stays inside the triangle P0-I-P3: it never bulges beyond its tangent
  lines (a plain chord/3 rule makes the top-view curves bulge up to 17 mm ahead of x = 0 at the
  bumper, because Eu = -60 deg turns sharply at the corner). Where the lines do not meet that way
  (S-shaped or parallel tangents), both lengths are c / 3; with tangents on the chord this is the
  straight chord traversed uniformly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Tangent length as a fraction of the chord where the tangent lines do not meet ahead.
TANGENT_FRACTION = 1.0 / 3.0
#: Fraction of the distance to the tangent intersection (2/3: the quadratic-equivalent cubic).
INTERSECTION_FRACTION = 2.0 / 3.0


def tangent_lengths(p0, p3, d0, d3) -> tuple[float, float]:
    """Tangent lengths (L0, L3) by the tangent-intersection rule of the module docstring."""
    p0, p3, d0, d3 = (np.asarray(a, float) for a in (p0, p3, d0, d3))
    chord = float(np.linalg.norm(p3 - p0))
    # p0 + t d0 = p3 - r d3  ->  [d0, d3] (t, r) = p3 - p0
    mat = np.column_stack([d0, d3])
    if abs(np.linalg.det(mat)) > 1e-9:
        t, r = np.linalg.solve(mat, p3 - p0)
        if t > 1e-9 * chord and r > 1e-9 * chord:
            return INTERSECTION_FRACTION * min(t, chord), INTERSECTION_FRACTION * min(r, chord)
    return TANGENT_FRACTION * chord, TANGENT_FRACTION * chord


def oriented_direction(
    angle_deg: float, chord: np.ndarray, zero_axis: np.ndarray, ninety_axis: np.ndarray
) -> np.ndarray:
    """Unit 2D tangent for a line at `angle_deg`, oriented along `chord`.

    The line direction is cos(a) * zero_axis + sin(a) * ninety_axis (the axes as 2-vectors of the
    curve's plane); it is flipped when it points against the chord.
    """
    a = np.deg2rad(angle_deg)
    d = np.cos(a) * np.asarray(zero_axis, float) + np.sin(a) * np.asarray(ninety_axis, float)
    if float(np.dot(d, chord)) < 0.0:
        d = -d
    return d / np.linalg.norm(d)


@dataclass(frozen=True)
class Bezier:
    """A cubic Bezier curve in a plane; `ctrl` (4, 2) control points."""

    ctrl: np.ndarray

    @classmethod
    def from_tangents(cls, p0, p3, d0, d3) -> Bezier:
        """Curve from p0 to p3 leaving along unit d0 and arriving along unit d3."""
        p0, p3 = np.asarray(p0, float), np.asarray(p3, float)
        l0, l3 = tangent_lengths(p0, p3, d0, d3)
        ctrl = np.array([p0, p0 + l0 * np.asarray(d0), p3 - l3 * np.asarray(d3), p3])
        return cls(ctrl)

    def __call__(self, s) -> np.ndarray:
        """Points (n, 2) at parameters s (n,) in [0, 1]."""
        s = np.atleast_1d(np.asarray(s, float))[:, None]
        c = self.ctrl
        return ((1 - s) ** 3) * c[0] + 3 * s * (1 - s) ** 2 * c[1] + 3 * s**2 * (1 - s) * c[2] + s**3 * c[3]

    def derivative(self, s) -> np.ndarray:
        """d(point)/ds (n, 2)."""
        s = np.atleast_1d(np.asarray(s, float))[:, None]
        c = self.ctrl
        return 3 * ((1 - s) ** 2 * (c[1] - c[0]) + 2 * s * (1 - s) * (c[2] - c[1]) + s**2 * (c[3] - c[2]))

    def length(self, n: int = 400) -> float:
        """Arc length (mm), by a fine polyline."""
        p = self(np.linspace(0.0, 1.0, n + 1))
        return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))

    def arc_table(self, fine: int = 2000) -> tuple[np.ndarray, np.ndarray]:
        """(cumulative arc length mm, Bezier parameter) at fine + 1 points of a fine polyline."""
        s = np.linspace(0.0, 1.0, fine + 1)
        return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(self(s), axis=0), axis=1))]), s

    def arc_parameters(self, n: int, fine: int = 2000) -> np.ndarray:
        """n + 1 parameters splitting the curve into n pieces of equal arc length."""
        cum, s = self.arc_table(fine)
        return np.interp(np.linspace(0.0, cum[-1], n + 1), cum, s)

    def parameter_at_arc_fraction(self, u, fine: int = 2000) -> np.ndarray:
        """Bezier parameters at the fractions ``u`` in [0, 1] of the arc length (a point curve: u)."""
        cum, s = self.arc_table(fine)
        return np.interp(u, cum / cum[-1] if cum[-1] > 0 else s, s)
