"""Generic-vehicle outer geometry from tables B-2..B-5: midsection, 3D surface, key dimensions.

Conventions (thesis 2.5.1, Fig. 11; the figure itself is missing from the text, so these are the
readings pedcert takes, drawn by `pedcert gv show --plot`):

* Axes: x driving direction (the vehicle lies at x <= 0), y lateral (+y to the left), z up from
  the ground; the midsection is the plane y = 0 ("M"), the edge points "E" lie at y = Ey.
* Midsection curve k: cubic Bezier in the x-z plane from (LdMx, LdMz) to (TrMx, TrMz). The
  angles LdMt, TrMt are tangent angles in the x-z plane measured from +x towards +z (so 90 deg
  is vertical; bp2 at 91-92 deg leans slightly rearward as it rises), oriented along the curve
  (bezier.oriented_direction). Checked against the tables: with this reading the chain is
  smooth where it should be (e.g. bl1 -> bl2 -> bnt at 140 / 150-155 deg) and stays behind x = 0.
* Top view: at each end point of a midsection curve, a horizontal curve (at the height of that
  midsection point, z = LdMz or TrMz; table 5 also pairs Ex, Ey with Mz) runs from the midsection
  point (Mx, 0) to the edge point (Ex, Ey). Mu and Eu are its tangent angles at the two ends,
  measured in the x-y plane from the +y axis towards +x (negative: sweeping rearward as y grows).
  So Mu = -2 deg leaves the centreline almost square to it and Eu = -60 deg meets the vehicle
  corner swept 60 deg rearward; 157 deg (a line, oriented along the curve) is the same as -23 deg.
* Surface of curve k: S(s, v) = C(s) + (1 - s) D_Ld(v) + s D_Tr(v), where C is the midsection
  curve (s its Bezier parameter) and D_Ld, D_Tr are the lateral top-view offsets from the
  midsection point at the start and end, v the fraction of each top-view curve's arc length (0 at
  y = 0, 1 at the edge). Each horizontal section s = const lies at the height of C(s); the surface
  passes exactly through the midsection curve (v = 0) and both top-view curves (s = 0, 1).
  Neighbouring curves share their top-view curves, so the surface is closed from sp1 to bnt. The
  model is mirrored to y < 0.
  Pairing the two top-view curves by arc-length fraction, not by Bezier parameter, is a pedcert
  choice (the thesis does not say how the surface fills in between): the Bezier parameter runs
  slowly where control points crowd (the swept corners), so equal parameter steps left 6-16 mm wide
  sliver columns at the lateral ends at h 40 (110-328 per shape) and RDS bonnet shells 1.95 mm
  across at the rear corners; by arc length the mesh has none below 0.5 h and those shells are
  4.2 mm (issue 5).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pedcert.vehicles.bezier import Bezier, oriented_direction
from pedcert.vehicles.tables import CURVES, REGION_CURVES, BezierTable, MainDimensions, load_bezier

_X = np.array([1.0, 0.0])
_Y = np.array([0.0, 1.0])


@dataclass(frozen=True)
class CurveSurface:
    """One midsection curve with its two top-view curves and the surface between them."""

    name: str
    mid: Bezier  # in (x, z)
    top_ld: Bezier  # in (x, y), from (LdMx, 0) to (LdEx, LdEy), at z = LdMz
    top_tr: Bezier  # in (x, y), from (TrMx, 0) to (TrEx, TrEy), at z = TrMz

    def point(self, s, v) -> np.ndarray:
        """Surface points (..., 3) for broadcastable arrays s (midsection Bezier parameter) and v
        (arc-length fraction of the top-view curves), both in [0, 1]."""
        s, v = np.broadcast_arrays(np.asarray(s, float), np.asarray(v, float))
        shape = s.shape
        s, v = s.ravel(), v.ravel()
        c = self.mid(s)
        d_ld = self.top_ld(self.top_ld.parameter_at_arc_fraction(v)) - self.top_ld.ctrl[0]
        d_tr = self.top_tr(self.top_tr.parameter_at_arc_fraction(v)) - self.top_tr.ctrl[0]
        w = s[:, None]
        lateral = (1.0 - w) * d_ld + w * d_tr
        out = np.column_stack([c[:, 0] + lateral[:, 0], lateral[:, 1], c[:, 1]])
        return out.reshape((*shape, 3))


def _midsection_curve(p: dict[str, float]) -> Bezier:
    p0 = np.array([p["LdMx"], p["LdMz"]])
    p3 = np.array([p["TrMx"], p["TrMz"]])
    chord = p3 - p0
    # angle from +x towards +z: direction cos(t) x + sin(t) z
    d0 = oriented_direction(p["LdMt"], chord, _X, _Y)
    d3 = oriented_direction(p["TrMt"], chord, _X, _Y)
    return Bezier.from_tangents(p0, p3, d0, d3)


def _top_curve(mx: float, ex: float, ey: float, mu: float, eu: float) -> Bezier:
    p0 = np.array([mx, 0.0])
    p3 = np.array([ex, ey])
    chord = p3 - p0
    # angle from +y towards +x: direction sin(u) x + cos(u) y, i.e. zero axis = +y, 90 deg = +x
    d0 = oriented_direction(mu, chord, _Y, _X)
    d3 = oriented_direction(eu, chord, _Y, _X)
    return Bezier.from_tangents(p0, p3, d0, d3)


@dataclass(frozen=True)
class VehicleGeometry:
    """The outer geometry of one shape."""

    shape: str
    table: BezierTable
    curves: dict[str, CurveSurface]

    def region_of(self, curve: str) -> str:
        for region, names in REGION_CURVES.items():
            if curve in names:
                return region
        return "windshield"

    def midsection(self, n: int = 60) -> dict[str, np.ndarray]:
        """Midsection polylines (n + 1, 2) in (x, z) per curve."""
        s = np.linspace(0.0, 1.0, n + 1)
        return {k: c.mid(s) for k, c in self.curves.items()}

    def surface_samples(self, curves=None, ns: int = 40, nv: int = 40, mirror: bool = True) -> np.ndarray:
        """Dense surface points (m, 3) of the given curves (default: all), both sides if `mirror`."""
        pts = []
        s, v = np.meshgrid(np.linspace(0, 1, ns + 1), np.linspace(0, 1, nv + 1), indexing="ij")
        for name in curves or CURVES:
            p = self.curves[name].point(s, v).reshape(-1, 3)
            pts.append(p)
            if mirror:
                pts.append(p * np.array([1.0, -1.0, 1.0]))
        return np.concatenate(pts)


def build_geometry(shape: str, table: BezierTable | None = None) -> VehicleGeometry:
    """Geometry of `shape` (FCR, MPV, RDS, SUV) from its table B-2..B-5."""
    table = table or load_bezier(shape)
    curves = {}
    for name in CURVES:
        p = table.curves[name].values
        curves[name] = CurveSurface(
            name,
            _midsection_curve(p),
            _top_curve(p["LdMx"], p["LdEx"], p["LdEy"], p["LdMu"], p["LdEu"]),
            _top_curve(p["TrMx"], p["TrEx"], p["TrEy"], p["TrMu"], p["TrEu"]),
        )
    return VehicleGeometry(table.shape, table, curves)


# ------------------------------------------------------------------------------ key dimensions
#: What each key dimension is on the built geometry (the thesis gives names, not definitions;
#: pedcert reads them where the table B-1 values of FCR coincide with table B-2 points).
KEY_DEFINITIONS = {
    "LBRH": "z of the bumper front face's lower end (start of bp2)",
    "UBRH": "z of the bumper's upper corner: midpoint in z of bp3 (bp3 runs from the bumper face to "
    "its horizontal top)",
    "bleh": "z of the bonnet leading edge (start of bl2; table 5: bl2LdMz = bleh)",
    "LSRH": "z of the spoiler front face's lower end (start of sp2)",
    "bmplead": "x distance from the foremost point (x = 0 by the axis convention) back to the bonnet "
    "leading edge (start of bl2)",
    "A4Bx": "bonnet length: x distance from x = 0 to the bonnet's rear end (end of bnt)",
    "width": "2 x the largest |y| of the bumper surface (bp1-bp3), 'limited to bumper corners'",
}


def key_dimensions(geo: VehicleGeometry) -> dict[str, float]:
    """Key dimensions (mm) measured on the built geometry (definitions: KEY_DEFINITIONS)."""
    c = geo.curves

    def mid_at(name: str, s: float) -> np.ndarray:
        return c[name].mid(s)[0]

    bp3_lo, bp3_hi = mid_at("bp3", 0.0)[1], mid_at("bp3", 1.0)[1]
    bumper = geo.surface_samples(("bp1", "bp2", "bp3"), ns=20, nv=20, mirror=False)
    return {
        "LBRH": float(mid_at("bp2", 0.0)[1]),
        "UBRH": float(0.5 * (bp3_lo + bp3_hi)),
        "bleh": float(mid_at("bl2", 0.0)[1]),
        "LSRH": float(mid_at("sp2", 0.0)[1]),
        "bmplead": float(0.0 - mid_at("bl2", 0.0)[0]),
        "A4Bx": float(0.0 - mid_at("bnt", 1.0)[0]),
        "width": float(2.0 * np.max(np.abs(bumper[:, 1]))),
    }


def foremost_x(geo: VehicleGeometry) -> float:
    """Largest x of the front contour sp1..bnt (the axis convention puts it at 0)."""
    pts = geo.surface_samples(CURVES[:-1], ns=100, nv=4, mirror=False)
    return float(pts[:, 0].max())


def compare_with_b1(geo: VehicleGeometry, b1: MainDimensions) -> list[tuple[str, float, float, float]]:
    """(name, measured, table B-1, measured - table) for the seven key dimensions."""
    meas = key_dimensions(geo)
    ref = b1.as_dict()
    return [(k, meas[k], ref[k], meas[k] - ref[k]) for k in KEY_DEFINITIONS]
