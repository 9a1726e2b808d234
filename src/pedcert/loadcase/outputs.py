"""Kernel history of a load case -> harmonised CaseResult (DESIGN.md §4, issue 8 "Outputs").

* sensors: the pedestrian's sensor points in the moving vehicle frame (x minus the vehicle's x
  displacement), mm;
* forces: the force transducers of :mod:`pedcert.loadcase.decks` (resultant, kN);
* head: HC is the head CoG (reference pedestrian assumption 5): resultant and z acceleration in g
  (a / g with g = 9.81e-3 mm/ms^2), resultant velocity and vehicle-relative velocity (vehicle x
  velocity subtracted), m/s;
* energies J (kN mm), added mass kg, time step ms, vehicle x displacement mm and velocity m/s;
* C from LEGS_BUMPER (thesis 2.4.2), H from HEAD_GV, first sample above the threshold; HIT, HIVel
  through :mod:`pedcert.criteria`; time shifted so that t = 0 is C;
* WAD: the head contact point is taken as the point of the vehicle midsection contour nearest to
  HC (x, z in the vehicle frame) at H; WAD is the length of a taut tape from the ground below the
  foremost point over the contour to that point (the upper convex hull of the contour, which is
  what a tape stretched over the front touches).
"""

from __future__ import annotations

import numpy as np

from pedcert import criteria
from pedcert.fe.simulate import KernelHistory
from pedcert.loadcase.assemble import C_GROUP, H_GROUP, CaseModel
from pedcert.results.case import FORCE_GROUPS, CaseResult
from pedcert.units import G_PROTOCOL

#: Marker of the note a case with deleted solids carries (the run prints it on the case line).
DELETED_SOLIDS_NOTE = "solid(s) deleted (*CONTROL_SOLID PSFAIL)"

EXTRA_FORCES = (C_GROUP,)
ENERGY_CHANNELS = {
    "kinetic": "energy_kinetic",
    "internal": "energy_internal",
    "hourglass": "energy_hourglass",
    "contact": "energy_contact",
    "external_work": "energy_external_work",
    "total": "energy_total",
}


def contour_polyline(geometry, roof_mm: float = 400.0, n: int = 200) -> np.ndarray:
    """Midsection contour (m, 2) in (x, z) from the lowest spoiler point over the front to the roof."""
    from pedcert.vehicles.tables import CURVES

    pts = [geometry.curves[c].mid(np.linspace(0.0, 1.0, n + 1)) for c in CURVES]
    xz = np.vstack(pts)
    end = xz[-1]
    return np.vstack([xz, end + np.array([-roof_mm, 0.0])])


def tape_path(xz: np.ndarray) -> np.ndarray:
    """Taut tape from the ground below the foremost point over the contour: the upper-front convex
    hull of the ground point and the contour, ordered from the ground up and rearward (m, 2)."""
    i_front = int(np.argmax(xz[:, 0]))
    ground = np.array([xz[i_front, 0], 0.0])
    pts = np.vstack([ground, xz[i_front:]])
    # Walking up the front and back over the top, the body lies to the left (x forward, z up), so a
    # taut tape turns left only; a right turn marks a dip that the tape bridges.
    hull: list[np.ndarray] = []
    for p in pts:
        while len(hull) >= 2:
            a, b = hull[-2], hull[-1]
            cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
            if cross < 0.0:  # right turn at b: b lies below the taut tape
                hull.pop()
            else:
                break
        hull.append(p)
    return np.array(hull)


def wad_of_point(xz_contour: np.ndarray, point_xz: np.ndarray) -> float:
    """WAD (mm) of the contour point nearest to ``point_xz``, measured along the taut tape."""
    d = np.linalg.norm(xz_contour - point_xz, axis=1)
    q = xz_contour[int(np.argmin(d))]
    tape = tape_path(xz_contour)
    seg = np.diff(tape, axis=0)
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(seg, axis=1))])
    # Project q onto the tape polyline.
    best, s_best = np.inf, 0.0
    for k in range(len(seg)):
        L2 = float(seg[k] @ seg[k])
        t = 0.0 if L2 == 0 else float(np.clip((q - tape[k]) @ seg[k] / L2, 0.0, 1.0))
        p = tape[k] + t * seg[k]
        dist = float(np.linalg.norm(q - p))
        if dist < best:
            best, s_best = dist, cum[k] + t * np.sqrt(L2)
    return float(s_best)


def _deleted_mass(cm: CaseModel, ch: dict, pedestrian: bool) -> np.ndarray | None:
    """(n,) kg of solids deleted so far in the pedestrian's (or the vehicle's) parts; None without
    erosion (kernel channels part_<row>_eroded_mass)."""
    if "hexa_eroded_mass" not in ch:
        return None
    veh = set(cm.vehicle_part_rows)
    total = np.zeros(len(ch["hexa_eroded_mass"]))
    for name, v in ch.items():
        if name.startswith("part_") and name.endswith("_eroded_mass"):
            row = int(name[5 : -len("_eroded_mass")])
            if (row not in veh) == pedestrian:
                total += np.asarray(v, float)
    return total


def case_result(cm: CaseModel, h: KernelHistory, threshold: float | None = None, hivel_offset: float = 0.1):
    """The CaseResult of one run (complete or partial) and a list of notes."""
    threshold = cm.settings["force_nonzero_threshold_kn"] if threshold is None else threshold
    ch = h.channels
    t = np.asarray(h.time, float)
    vb = f"rigid_{cm.vehicle_body}_"
    vx_disp = ch[vb + "x"] - ch[vb + "x"][0] if len(t) else np.zeros(0)
    vvx = ch[vb + "vx"] if len(t) else np.zeros(0)
    sensors = {}
    for name, k in cm.sensor_index.items():
        xs = np.array(h.node_x[:, k, :], float)
        xs[:, 0] -= vx_disp
        sensors[name] = xs
    # Every group the load case records; a group the model cannot form (TORSO_BUMPER without a
    # torso part set) is absent, and the checks report it as missing where a rule needs it.
    forces = {
        g: np.asarray(ch[cm.force_channels[g]], float)
        for g in (*FORCE_GROUPS, *EXTRA_FORCES)
        if g in cm.force_channels
    }
    deleted_ped, deleted_veh = (_deleted_mass(cm, ch, pedestrian=p) for p in (True, False))
    k_hc = cm.sensor_index["HC"]
    a = h.node_a[:, k_hc, :]
    v = h.node_v[:, k_hc, :]
    vrel = v.copy()
    vrel[:, 0] -= vvx
    head = {
        "acc_res": np.linalg.norm(a, axis=1) / G_PROTOCOL,
        "acc_z": a[:, 2] / G_PROTOCOL,
        "vel_res": np.linalg.norm(v, axis=1),
        "vel_rel_res": np.linalg.norm(vrel, axis=1),
    }
    energy = {k: np.asarray(ch[c], float) for k, c in ENERGY_CHANNELS.items()}
    raw = CaseResult(
        case=cm.case.name,
        time_ms=t,
        sensors=sensors,
        forces=forces,
        head=head,
        energy=energy,
        added_mass_kg=np.asarray(ch["added_mass"], float),
        deleted_mass_kg=deleted_ped,
        timestep_ms=np.asarray(ch["timestep"], float),
        vehicle_x_mm=vx_disp,
        vehicle_vx=np.asarray(vvx, float),
        # The rule set's added-mass share is of the HBM (quality.added_mass_reference): its mass and
        # the mass scaling put on its own nodes (final = largest: scaling only adds). The vehicle's
        # added mass stays in added_mass_kg and the run report.
        model_mass_kg=cm.pedestrian_mass(h.node_mass, h.node_mass_added),
        hbm_added_mass_kg=np.full(len(t), float(np.sum(h.node_mass_added[cm.pedestrian_rows]))),
        landmarks={k: v for k, v in cm.landmarks.items()},
        time_base="raw",
    )
    notes: list[str] = []
    if "hexa_eroded" in ch and float(ch["hexa_eroded"][-1]) > 0:
        # *CONTROL_SOLID PSFAIL: inverted solids were deleted instead of stopping the run
        k = int(np.argmax(np.asarray(ch["hexa_eroded"]) > 0))
        ped, veh = float(deleted_ped[-1]), float(deleted_veh[-1])
        notes.append(
            f"{int(ch['hexa_eroded'][-1])} {DELETED_SOLIDS_NOTE}, "
            f"{1e3 * float(ch['hexa_eroded_mass'][-1]):.1f} g (pedestrian {1e3 * ped:.1f} g, vehicle "
            f"{1e3 * veh:.1f} g), the first by t = {t[k]:.1f} ms"
        )
    c_ms = criteria.first_nonzero(t, forces[C_GROUP], threshold)
    h_ms = criteria.first_nonzero(t, forces[H_GROUP], threshold)
    if h.status == "unstable":
        status, message = "unstable", h.message
    elif h.status != "finished":
        status, message = "error", h.message
    elif c_ms is None:
        status, message = "error", f"no lower-extremity-bumper contact ({C_GROUP} never above {threshold} kN)"
    elif h_ms is None:
        status, message = "no_head_impact", f"no head-vehicle contact until t = {t[-1]:.1f} ms"
    else:
        status, message = "ok", ""
    wad = None
    if h_ms is not None:
        i = int(np.searchsorted(t, h_ms))
        hc = sensors["HC"][min(i, len(t) - 1)]
        wad = wad_of_point(contour_polyline(cm.geometry), np.array([hc[0], hc[2]]))
    raw.status, raw.message, raw.wad_mm = status, message, wad
    if c_ms is None:
        return raw, notes
    res = criteria.align_to_c(raw, c_ms)
    res.c_ms = c_ms
    if h_ms is not None:
        res.h_ms = h_ms - c_ms
        res.hit_ms = h_ms - c_ms
        res.hivel, _how = criteria.hivel(res, res.h_ms, hivel_offset)
        warn = criteria.head_acc_warning(res, res.h_ms)
        if warn:
            notes.append(warn)
    return res, notes
