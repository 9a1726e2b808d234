"""The eight rigid-cylinder impactor load cases of thesis table 5 and their post-processing.

Readings pedcert takes where table 5 leaves room (also stated in table5_impactor_cases.toml):

* x coordinates. Cases 4, 7 and 8 print "-(a + b)/2" of x parameters that are negative in
  tables B-2..B-5 (a sign convention with x positive rearward); case 1 prints sp1LdMx with no
  sign. The vehicle lies at x <= 0, so pedcert takes every x as -|value|.
* Impact direction "(around y-axis)". The angles are 45 deg (spoiler), 90 deg (bumper), -50 deg
  (bonnet leading edge) and the bonnet's mean tangent angle (bntLdMt + bntTrMt) / 2 (about
  162 deg for FCR). pedcert reads each as the orientation, in the Mt convention (from +x
  towards +z), of the surface line that the impactor strikes at right angles; the impactor
  travels along the normal of that line that points rearward (into the vehicle). This is the
  one reading that makes all four sensible at once: 90 deg -> horizontal rearward into the
  bumper face; the bonnet's tangent angle -> normal to the bonnet, downward-rearward; -50 deg
  (a line at 130 deg, close to bl2's 132-140 deg) -> rearward-downward at 40 deg below
  horizontal onto the leading edge; 45 deg (close to sp1's 24-31 deg start tangent) ->
  rearward-upward at 45 deg under the spoiler lip.
* Impactor position. The cylinder (axis along y, centred at the table point's y) is moved back
  from the table point against its direction of travel until it clears the vehicle's outer
  surface by `initial_gap_mm` (thesis 2.5.2: "an appropriate offset in the impact direction ...
  as close as possible to the outer surface"). Its path passes through the table point.

Post-processing (thesis 2.5.2 / 3.1): deflection = displacement of the impactor CoG along the
direction of travel; force = -mass * (CoG acceleration . direction); split at the sample of maximum
deflection into loading (samples 0..i_max) and unloading (i_max..end), each discretised on the 2.5 mm
grid (:func:`discretise`). A CFC-filtered copy of the force (the class of pedcert_assumptions.toml
[impactor] force_filter_cfc) is filtered as a time history over the whole run, then split and
discretised the same way; the deflection is not filtered.
"""

from __future__ import annotations

import csv
import importlib.util
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pedcert.vehicles.geometry import VehicleGeometry, build_geometry
from pedcert.vehicles.tables import CURVES, ImpactorSpec, evaluate, load_assumptions, load_table5


@dataclass(frozen=True)
class ImpactorCase:
    """One table-5 case on one shape (mm, unit vectors, m/s)."""

    shape: str
    id: int
    region: str
    table_point: np.ndarray  # (3,) the location of table 5 (x read as -|x|)
    angle_deg: float  # table 5 "impact direction (around y-axis)"
    direction: np.ndarray  # (3,) unit direction of travel
    contact_point: np.ndarray  # (3,) first point of the outer surface the cylinder touches
    cog0: np.ndarray  # (3,) initial CoG of the impactor
    velocity: np.ndarray  # (3,) initial velocity, mm/ms
    spec: ImpactorSpec


def travel_direction(angle_deg: float) -> np.ndarray:
    """Unit direction of travel (3,) for a table-5 angle (see module docstring)."""
    a = np.deg2rad(angle_deg)
    normal = np.array([np.sin(a), 0.0, -np.cos(a)])  # perpendicular to (cos a, 0, sin a)
    if normal[0] > 0.0 or (normal[0] == 0.0 and normal[2] > 0.0):
        normal = -normal
    return normal


def first_contact(
    points: np.ndarray, target: np.ndarray, direction: np.ndarray, radius: float, length: float
) -> tuple[float, int]:
    """How far back (lam, mm) from `target` a cylinder travelling along `direction` first touches.

    The cylinder's axis is y, centre c(lam) = target - lam * direction. A point q is touched when
    its x-z distance from the axis equals `radius` and |q_y - c_y| <= length / 2:
    |w - lam d|^2 = R^2 with w = target - q  ->  lam = w.d + sqrt(R^2 - |w - (w.d) d|^2).
    Returns the largest such lam over `points` (m, 3) and the index of that point.
    """
    d = np.asarray(direction, float)
    w = np.asarray(target, float) - points
    near = np.abs(w[:, 1]) <= 0.5 * length
    w2 = w[:, [0, 2]]
    d2 = d[[0, 2]]
    wd = w2 @ d2
    perp2 = np.sum(w2**2, axis=1) - wd**2
    hit = near & (perp2 <= radius**2)
    if not np.any(hit):
        raise ValueError("the impactor path misses the vehicle surface")
    lam = np.full(len(points), -np.inf)
    lam[hit] = wd[hit] + np.sqrt(radius**2 - perp2[hit])
    k = int(np.argmax(lam))
    return float(lam[k]), k


def impactor_cases(shape: str, geo: VehicleGeometry | None = None, ids=None) -> list[ImpactorCase]:
    """The table-5 cases (all eight, or `ids`) positioned on the geometry of `shape`."""
    geo = geo or build_geometry(shape)
    spec, specs = load_table5()
    gap = float(load_assumptions()["impactor"]["initial_gap_mm"])
    surface = geo.surface_samples(CURVES, ns=120, nv=120)
    out = []
    for cs in specs:
        if ids is not None and cs.id not in ids:
            continue
        x = -abs(evaluate(cs.x, geo.table))
        y = evaluate(cs.y, geo.table)
        z = evaluate(cs.z, geo.table)
        angle = evaluate(cs.angle_deg, geo.table)
        p = np.array([x, y, z])
        d = travel_direction(angle)
        lam, k = first_contact(surface, p, d, 0.5 * spec.diameter, spec.length)
        cog0 = p - (lam + gap) * d
        out.append(
            ImpactorCase(geo.shape, cs.id, cs.region, p, angle, d, surface[k], cog0, spec.speed * d, spec)
        )
    return out


# --------------------------------------------------------------------------- force-deflection
@dataclass(frozen=True)
class ForceDeflection:
    """Force-deflection of one impactor run (mm, kN, J)."""

    t: np.ndarray
    deflection: np.ndarray
    force: np.ndarray
    i_max: int  # sample of maximum deflection (end of loading)
    loading: np.ndarray  # (k, 2) deflection, force, resampled at `step`
    unloading: np.ndarray  # (k, 2) deflection (decreasing), force
    step: float
    work_loading: float  # J, integral of F d(deflection) up to maximum deflection
    work_unloading: float  # J, energy returned from maximum deflection to the end
    cfc: float | None = None  # Hz, class of the filtered force (None: not filtered)
    force_filtered: np.ndarray | None = None  # (n,) kN, the force through the CFC filter
    loading_filtered: np.ndarray | None = None  # (k, 2) as loading, of the filtered force
    unloading_filtered: np.ndarray | None = None  # (k, 2) as unloading, of the filtered force

    @property
    def max_deflection(self) -> float:
        return float(self.deflection[self.i_max])

    @property
    def peak_force(self) -> float:
        return float(self.force[: self.i_max + 1].max())

    @property
    def dissipated_fraction(self) -> float:
        return 1.0 - self.work_unloading / self.work_loading if self.work_loading > 0 else float("nan")

    @property
    def loading_drop(self) -> float:
        """Largest fall (kN) of the resampled loading force below its running maximum before the peak:
        0 when the loading curve rises monotonically to its peak (the thesis 2.5.2 shape)."""
        return loading_drop(self.loading)

    @property
    def loading_drop_filtered(self) -> float:
        """The loading drop of the CFC-filtered force (nan without a filter): the monotonic-loading check
        without the interface shell's first ringing, which the unfiltered curve carries."""
        return float("nan") if self.loading_filtered is None else loading_drop(self.loading_filtered)

    @property
    def unloading_excess(self) -> float:
        """Largest amount (kN) by which the unloading curve lies above the loading curve at the same
        deflection: <= 0 when unloading returns below loading everywhere."""
        return unloading_excess(self.loading, self.unloading)


def loading_drop(loading: np.ndarray) -> float:
    """See :attr:`ForceDeflection.loading_drop`; ``loading`` (k, 2) deflection mm, force kN."""
    f = np.asarray(loading, float)[:, 1]
    if len(f) == 0:
        return float("nan")
    k = int(np.argmax(f))
    return float((np.maximum.accumulate(f[: k + 1]) - f[: k + 1]).max())


def unloading_excess(loading: np.ndarray, unloading: np.ndarray) -> float:
    """See :attr:`ForceDeflection.unloading_excess`; both (k, 2) deflection mm, force kN."""
    load, unload = np.asarray(loading, float), np.asarray(unloading, float)
    if len(load) < 2 or len(unload) == 0:
        return float("nan")
    return float((unload[:, 1] - np.interp(unload[:, 0], load[:, 0], load[:, 1])).max())


def discretise(deflection, force, step: float, falling: bool = False) -> np.ndarray:
    """One branch on the deflection grid: (k, 2) deflection (multiples of ``step``, mm), force (kN).

    Thesis 3.1: "Displacements were discretised (2.5-mm steps)". The force at a grid deflection g is
    the linear interpolation between the two samples where the branch first reaches g (loading: the
    running maximum of the deflection reaches g; unloading, ``falling``: the running minimum falls to
    g). A branch whose deflection moves monotonically gives plain linear interpolation, so F = k d is
    returned exactly on the grid; a branch that steps back and forth is read at its first crossing
    (sorting its samples by deflection would mix forces of different times). The grid runs from the
    branch's first deflection to its furthest one, in the order the branch travels, and not below zero
    (the impactor's start: the thesis ran "until the impactor returned to the initial position"); its
    ends are not added (the maximum deflection is reported on its own)."""
    d = np.asarray(deflection, float)
    f = np.asarray(force, float)
    if d.ndim != 1 or d.shape != f.shape or len(d) == 0:
        raise ValueError(f"expected deflection and force of the same shape (n,), got {d.shape}, {f.shape}")
    if not step > 0:
        raise ValueError(f"the deflection step must be positive, got {step}")
    s = -d if falling else d  # travel coordinate: rises along the branch
    reach = np.maximum.accumulate(s)
    if falling:
        grid = step * np.arange(np.floor(d[0] / step), np.ceil(-reach[-1] / step) - 1.0, -1.0)
    else:
        grid = step * np.arange(np.ceil(d[0] / step), np.floor(reach[-1] / step) + 1.0)
    sg = -grid if falling else grid
    keep = (sg <= reach[-1]) & (grid >= 0.0)  # step * floor(r / step) may round past r
    grid, sg = grid[keep], sg[keep]
    k = np.searchsorted(reach, sg, side="left")  # first sample at or past g
    prev = np.maximum(k - 1, 0)
    # reach[k - 1] < sg <= reach[k] = s[k], and s[k - 1] <= reach[k - 1]: a proper bracket
    span = np.where(k > 0, s[k] - s[prev], 1.0)
    w = np.where(k > 0, (sg - s[prev]) / span, 1.0)
    return np.column_stack([grid, f[prev] + w * (f[k] - f[prev])])


def force_deflection(
    t, x_cog, a_cog, direction, mass: float, step: float = 2.5, cfc: float | None = None
) -> ForceDeflection:
    """Force-deflection from a CoG history: t (n,) ms, x_cog (n, 3) mm, a_cog (n, 3) mm/ms^2.

    deflection = (x - x0) . d, force = -mass * a . d (kN), then :func:`curves_from_history`.
    """
    t = np.asarray(t, float)
    x = np.asarray(x_cog, float)
    a = np.asarray(a_cog, float)
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    if x.ndim != 2 or x.shape[1] != 3 or a.shape != x.shape or t.shape != (len(x),):
        raise ValueError(f"expected t (n,), x_cog and a_cog (n, 3); got {t.shape}, {x.shape}, {a.shape}")
    return curves_from_history(t, (x - x[0]) @ d, -mass * (a @ d), step, cfc)


def curves_from_history(t, deflection, force, step: float = 2.5, cfc: float | None = None) -> ForceDeflection:
    """Loading and unloading curves of a deflection (n,) mm and force (n,) kN history at t (n,) ms.

    Split at the maximum deflection, each branch discretised on the ``step`` grid (:func:`discretise`).
    ``cfc``: also the force through a CFC filter of that class (:mod:`pedcert.cfc`), filtered over the
    whole history before the split, and its discretised branches; the unfiltered curves stay the
    result's loading/unloading (thesis 2.5.2 names no filter)."""
    t = np.asarray(t, float)
    defl = np.asarray(deflection, float)
    force = np.asarray(force, float)
    if defl.shape != t.shape or force.shape != t.shape or t.ndim != 1:
        raise ValueError(
            f"expected t, deflection and force of one shape (n,); got {t.shape}, {defl.shape}, {force.shape}"
        )
    if len(t) < 3 or np.any(np.diff(t) <= 0):
        raise ValueError("the time history needs at least 3 samples in increasing time")
    i_max = int(np.argmax(defl))
    w_load = float(np.trapezoid(force[: i_max + 1], defl[: i_max + 1]))
    w_unload = float(-np.trapezoid(force[i_max:], defl[i_max:]))
    filtered = None if cfc is None else _filtered(t, force, cfc)

    def branches(f):
        up = discretise(defl[: i_max + 1], f[: i_max + 1], step)
        return up, discretise(defl[i_max:], f[i_max:], step, falling=True)

    load, unload = branches(force)
    load_f, unload_f = (None, None) if filtered is None else branches(filtered)
    return ForceDeflection(
        t, defl, force, i_max, load, unload, step, w_load, w_unload, cfc, filtered, load_f, unload_f
    )


def _filtered(t: np.ndarray, force: np.ndarray, cfc: float) -> np.ndarray:
    """``force`` through the CFC filter, on a uniform grid of the median interval (a run's last sample
    can fall between outputs) and interpolated back to ``t``."""
    from pedcert.cfc import cfc_filter

    dt = float(np.median(np.diff(t)))
    grid = t[0] + dt * np.arange(int(np.floor((t[-1] - t[0]) / dt + 1e-9)) + 1)
    return np.interp(t, grid, cfc_filter(np.interp(grid, t, force), dt, cfc))


def write_force_deflection_csv(fd: ForceDeflection, path: Path, header: str = "") -> None:
    """CSV: phase, deflection (mm), force (kN) at the resampled steps, after '#' header lines."""
    with open(path, "w", newline="") as fh:
        for line in header.splitlines():
            fh.write(f"# {line}\n")
        fh.write(
            f"# max deflection {fd.max_deflection:.3f} mm, peak force {fd.peak_force:.4f} kN, "
            f"loading work {fd.work_loading:.3f} J, dissipated fraction {fd.dissipated_fraction:.4f}\n"
        )
        w = csv.writer(fh)
        w.writerow(["phase", "deflection_mm", "force_kN"])
        phases = [("loading", fd.loading), ("unloading", fd.unloading)]
        if fd.loading_filtered is not None:
            phases.append((f"loading_cfc{fd.cfc:g}", fd.loading_filtered))
            phases.append((f"unloading_cfc{fd.cfc:g}", fd.unloading_filtered))
        for phase, arr in phases:
            for dd, ff in arr:
                w.writerow([phase, f"{dd:.4f}", f"{ff:.6f}"])


# ------------------------------------------------------------------------------- kernel check
#: Python stage blocks an impactor run needs (pedcert.fe.<module>), and what each provides.
REQUIRED_STAGES = {
    "shells": "shell elements (interface layer)",
    "hexas": "hexahedral elements (foam)",
    "materials": "foam and plasticity materials",
    "rigid": "rigid bodies (impactor, compaction layer, skeleton)",
    "contact": "surface-to-surface penalty contact with friction",
}


def missing_kernel_capabilities() -> list[str]:
    """What an impactor run needs that the installed pedcert does not have yet."""
    return [
        f"{what} (pedcert.fe.{mod})"
        for mod, what in REQUIRED_STAGES.items()
        if importlib.util.find_spec(f"pedcert.fe.{mod}") is None
    ]


def write_case_results(case: ImpactorCase, t, x_cog, a_cog, out_dir: Path) -> ForceDeflection:
    """Post-process one run into `out_dir`: `<shape>_case<id>_history.csv`, `_fd.csv` and `_fd.png`
    (:mod:`pedcert.vehicles.fd_review`); returns the curves."""
    from pedcert.vehicles.fd_review import CaseCurves, write_case_outputs
    from pedcert.vehicles.tables import load_assumptions

    cfc = load_assumptions()["impactor"].get("force_filter_cfc")
    fd = force_deflection(
        t, x_cog, a_cog, case.direction, case.spec.mass, case.spec.deflection_step, cfc=cfc and float(cfc)
    )
    header = (
        f"{case.shape} impactor case {case.id} ({case.region}), thesis table 5\n"
        f"direction of travel ({case.direction[0]:+.4f}, {case.direction[1]:+.4f}, {case.direction[2]:+.4f})"
        f", impactor {case.spec.mass} kg at {case.spec.speed} m/s"
    )
    write_case_outputs(CaseCurves(case.shape, case.id, case.region, fd), out_dir, header)
    return fd
