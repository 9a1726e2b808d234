"""Segment inertia parameters (de Leva 1996) and the builder's parameter tables, loaded and validated.

Source of the numbers: reference_data/anthropometry/de_leva_1996_male.csv (de Leva P. 1996, J Biomech
29(9):1223-1230, table 4, male), reference_data/pedestrian/*.{toml,csv} (each value names its source).
"""

from __future__ import annotations

import itertools
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from pedcert.data import reference_file
from pedcert.pedestrian.tables import TableError, read_table

DE_LEVA_MALE = ("anthropometry", "de_leva_1996_male.csv")
BUILDER_AM50 = ("pedestrian", "am50_builder.toml")
JOINTS_AM50 = ("pedestrian", "joints_am50.csv")
SOFT_TISSUE_AM50 = ("pedestrian", "soft_tissue_am50.csv")

#: de Leva segments the builder needs; the whole trunk row is only a cross-check of the three subsegments.
SEGMENTS = (
    "head",
    "trunk",
    "upper_trunk",
    "middle_trunk",
    "lower_trunk",
    "upper_arm",
    "forearm",
    "hand",
    "thigh",
    "shank",
    "foot",
)
#: Segments that make up the whole body once (paired ones count twice).
_BODY = {
    "head": 1,
    "upper_trunk": 1,
    "middle_trunk": 1,
    "lower_trunk": 1,
    "upper_arm": 2,
    "forearm": 2,
    "hand": 2,
    "thigh": 2,
    "shank": 2,
    "foot": 2,
}


@dataclass(frozen=True)
class SegmentParameters:
    """One row of de Leva's table: fractions of body mass and of segment length."""

    segment: str
    endpoints: str
    mass: float  # fraction of body mass
    com: float  # CoM from the proximal endpoint, fraction of length
    r_sag: float  # radius of gyration about the antero-posterior axis, fraction of length
    r_trans: float  # about the medio-lateral axis
    r_long: float  # about the longitudinal axis
    length_mm: float  # de Leva's mean male (stature 1741 mm)


#: de Leva's mean male stature, mm (de Leva 1996 table 4).
DE_LEVA_STATURE = 1741.0


def load_de_leva(path: Path | None = None) -> dict[str, SegmentParameters]:
    """Load and validate the de Leva table: fractions in (0, 1), whole body sums to 1 +/- 0.001."""
    path = path or reference_file(*DE_LEVA_MALE)
    cols = ("mass", "com", "r_sag", "r_trans", "r_long", "length_mm")
    rows = read_table(path, ("segment", "endpoints", *cols), cols)
    out: dict[str, SegmentParameters] = {}
    for r in rows:
        name = str(r["segment"])
        for c in cols[:-1]:
            if not 0.0 < float(r[c]) < 1.0:  # type: ignore[arg-type]
                raise TableError(f"{path}:{r['_line']}: {c} of '{name}' must lie in (0, 1), got {r[c]}")
        out[name] = SegmentParameters(name, str(r["endpoints"]), *(float(r[c]) for c in cols))  # type: ignore[arg-type]
    missing = [s for s in SEGMENTS if s not in out]
    if missing:
        raise TableError(f"{path}: segment row(s) missing: {', '.join(missing)}")
    total = sum(n * out[s].mass for s, n in _BODY.items())
    if abs(total - 1.0) > 1e-3:
        raise TableError(f"{path}: whole-body mass fractions sum to {total:.4f}, expected 1")
    sub = out["upper_trunk"].mass + out["middle_trunk"].mass + out["lower_trunk"].mass
    if abs(sub - out["trunk"].mass) > 1e-3:
        raise TableError(f"{path}: trunk subsegments sum to {sub:.4f}, trunk row says {out['trunk'].mass}")
    return out


def load_builder_parameters(path: Path | None = None) -> dict:
    """The AM50 builder's TOML parameters (checked for the sections the builder reads)."""
    path = path or reference_file(*BUILDER_AM50)
    try:
        params = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise TableError(f"{path}: {exc}") from None
    for section in ("body", "posture", "legs", "trunk", "joints", "arms", "surface"):
        if section not in params:
            raise TableError(f"{path}: section [{section}] missing")
    for section in ("body", "posture", "legs", "trunk", "joints", "arms"):
        for key, value in params[section].items():
            if key != "anthropometry" and not (isinstance(value, int | float) and math.isfinite(value)):
                raise TableError(f"{path}: [{section}] {key} must be a finite number, got {value!r}")
    return params


@dataclass(frozen=True)
class JointParameters:
    name: str
    parent: str
    child: str
    at: str  # landmark/point name where the joint sits
    stiffness: tuple[float, float, float]  # N*m/rad about x, y, z
    damping: float  # N*m*s/rad
    friction: float  # N*m
    rom: tuple[tuple[float, float], tuple[float, float], tuple[float, float]]  # deg
    source: str


def load_joints(path: Path | None = None) -> list[JointParameters]:
    path = path or reference_file(*JOINTS_AM50)
    num = (
        "kx",
        "ky",
        "kz",
        "damping",
        "friction",
        "rx_min",
        "rx_max",
        "ry_min",
        "ry_max",
        "rz_min",
        "rz_max",
    )
    rows = read_table(path, ("joint", "parent", "child", "at", *num, "source"), num)
    out = []
    for r in rows:
        f = {c: float(r[c]) for c in num}  # type: ignore[arg-type]
        rom = ((f["rx_min"], f["rx_max"]), (f["ry_min"], f["ry_max"]), (f["rz_min"], f["rz_max"]))
        for lo, hi in rom:
            if not lo <= 0.0 <= hi:
                raise TableError(f"{path}:{r['_line']}: range of motion [{lo}, {hi}] must contain 0")
        if min(f["kx"], f["ky"], f["kz"], f["damping"], f["friction"]) < 0:
            raise TableError(f"{path}:{r['_line']}: stiffness, damping and friction must be >= 0")
        out.append(
            JointParameters(
                str(r["joint"]),
                str(r["parent"]),
                str(r["child"]),
                str(r["at"]),
                (f["kx"], f["ky"], f["kz"]),
                f["damping"],
                f["friction"],
                rom,
                str(r["source"]),
            )
        )
    return out


#: Tissue density bound (kg/mm^3) for the derived flesh density: GHBMC scalp 1100 kg/m^3, the densest soft
#: tissue of the head models in table 1 of "Assessment of brain injury characterization and influence of
#: modeling approaches", Sci Rep 2022, doi:10.1038/s41598-022-16713-2.
TISSUE_DENSITY_MAX = 1.1e-6


@dataclass(frozen=True)
class SoftTissue:
    """Soft flesh layer of a body surface: thickness, mass share and the foam loading curve.

    strain / stress: the 4 points (nominal compressive strain, nominal stress MPa) of the 3-slope loading
    curve, from (0, 0); beyond the last point the last slope continues. hu: *MAT_LOW_DENSITY_FOAM HU.
    """

    surface: str
    thickness: float  # mm, 0 = no flesh
    mass_share: float  # flesh layer mass / segment mass
    strain: tuple[float, ...]
    stress: tuple[float, ...]  # MPa
    hu: float
    law: str
    source: str

    def stress_at(self, strain):
        """Loading-curve nominal stress (MPa) at nominal compressive strain: linear between the points, the
        last slope beyond, 0 for strain <= 0."""
        import numpy as np

        e = np.asarray(strain, dtype=float)
        s = np.interp(e, self.strain, self.stress)
        slope = (self.stress[-1] - self.stress[-2]) / (self.strain[-1] - self.strain[-2])
        s = np.where(e > self.strain[-1], self.stress[-1] + slope * (e - self.strain[-1]), s)
        return np.where(e > 0.0, s, 0.0)


def load_soft_tissue(path: Path | None = None) -> dict[str, SoftTissue]:
    """The soft-tissue table: 4 curve points from (0, 0), strain increasing in (0, 1), stress increasing,
    convex (slopes not decreasing: the layer stiffens towards lock-up), thickness >= 0, share in [0, 1),
    HU in [0, 1]."""
    path = path or reference_file(*SOFT_TISSUE_AM50)
    cols = ("surface", "thickness", "mass_share", "strain", "stress", "hu", "law", "source")
    rows = read_table(path, cols, ("thickness", "mass_share", "hu"))
    out = {}
    for r in rows:
        where = f"{path}:{r['_line']}"
        try:
            e = tuple(float(v) for v in str(r["strain"]).split(";"))
            s = tuple(float(v) for v in str(r["stress"]).split(";"))
        except ValueError:
            raise TableError(f"{where}: strain and stress must be ';'-separated numbers") from None
        if len(e) != 4 or len(s) != 4:
            raise TableError(f"{where}: strain and stress need 4 points each (the kernel foam's 3 slopes)")
        if e[0] != 0.0 or s[0] != 0.0:
            raise TableError(f"{where}: the curve must start at (0, 0)")
        if any(b <= a for a, b in itertools.pairwise(e)) or e[-1] >= 1.0:
            raise TableError(f"{where}: strain must increase and stay below 1")
        slopes = [(s[k + 1] - s[k]) / (e[k + 1] - e[k]) for k in range(3)]
        if slopes[0] <= 0.0 or any(b < a for a, b in itertools.pairwise(slopes)):
            raise TableError(f"{where}: stress must increase with slopes that do not decrease (lock-up)")
        t, share, hu = float(r["thickness"]), float(r["mass_share"]), float(r["hu"])  # type: ignore[arg-type]
        if t < 0.0 or not 0.0 <= share < 1.0 or not 0.0 <= hu <= 1.0:
            raise TableError(f"{where}: need thickness >= 0, 0 <= mass_share < 1, 0 <= hu <= 1")
        if t > 0.0 and share <= 0.0:
            raise TableError(f"{where}: a flesh layer (thickness > 0) needs a mass_share > 0")
        out[str(r["surface"])] = SoftTissue(
            str(r["surface"]), t, share, e, s, hu, str(r["law"]), str(r["source"])
        )
    return out
