"""Synthetic result sets with known answers, for tests of readers, checks and dossiers.

Nothing here is physics: the signals are smooth closed-form curves chosen so that C, H, HIT,
HIVel and the quality figures are known exactly (each function states them). Shared by the
check tests and the LS-DYNA reader tests.
"""

from __future__ import annotations

import numpy as np

from pedcert.results.case import ENERGY_NAMES, FORCE_GROUPS, SENSOR_NAMES, CaseResult, ResultSet
from pedcert.rules.corridors import Corridor, CorridorSet
from pedcert.rules.signals import signal_unit, signal_values

#: Reference HIT of thesis table 7 (ms), repeated here only as synthetic targets; the checks
#: read the table from reference_data/hit_table7.csv.
TABLE7_REF = {
    "FCR30": 172.3, "FCR40": 138.1, "FCR50": 114.3, "MPV30": 151.5, "MPV40": 120.4, "MPV50": 100.8,
    "RDS30": 176.9, "RDS40": 142.1, "RDS50": 119.3, "SUV30": 136.5, "SUV40": 109.0, "SUV50": 92.9,
}  # fmt: skip
DT = 0.1  # ms, the harmonised output interval (thesis 4.1.5)
PRE_MS = 2.0  # record before C
TAIL_MS = 5.0  # record after H
MODEL_MASS_KG = 77.0
E_TOTAL_J = 80000.0
HG_SHARE = 0.01  # hourglass / total (constant)
ADDED_MASS_KG = 0.5  # constant; share 0.5/77 = 0.65 %
#: Initial heights, mm (table C-3 for HC and AC; T12 an illustrative value).
Z0 = {"HC": 1692.0, "C7": 1450.0, "T8": 1300.0, "T12": 1150.0, "AC": 949.0, "KR": 500.0, "KL": 500.0,
      "MR": 70.0, "ML": 70.0}  # fmt: skip
HIVEL_TARGET = None  # computed by synthetic_case


def _sensor(name: str, t: np.ndarray, gain: float) -> np.ndarray:
    """x = -gain * k * t_+ ^2 / 2 ... a smooth wrap: x(t) = -k gain tp^2/200, z(t) = z0 - c gain tp^2/400."""
    tp = np.clip(t, 0.0, None)
    k = {"HC": 1.0, "C7": 0.9, "T8": 0.8, "T12": 0.7, "AC": 0.5}.get(name, 0.3)
    x = -k * gain * tp**2 / 200.0
    z = Z0[name] - k * gain * tp**2 / 400.0
    y = np.zeros_like(t)
    return np.column_stack([x, y, z])


def synthetic_case(
    case: str = "FCR40",
    hit_ms: float | None = None,
    *,
    gain: float = 1.0,
    time_base: str = "c",
    c_raw_ms: float = 3.0,
    declare: bool = True,
) -> CaseResult:
    """One case with C exactly at t = 0 (sample index of PRE_MS) and H exactly at t = hit_ms.

    hit_ms is rounded to the 0.1 ms grid. Known answers: HIT = hit_ms; the HC velocity relative
    to the vehicle is |d/dt (x, z)| with x = -gain tp^2/200, z = z0 - gain tp^2/400, i.e.
    gain * tp * sqrt(1/100^2 + 1/200^2) m/s; hourglass share 1 %; energy constant; added mass
    0.5 kg of 77 kg. With time_base "raw", the time is shifted by +c_raw_ms (solver time).
    """
    hit = round((TABLE7_REF[case] if hit_ms is None else hit_ms) / DT) * DT
    n_pre = round(PRE_MS / DT)
    n = n_pre + round((hit + TAIL_MS) / DT) + 1
    idx = np.arange(n)
    t = (idx - n_pre) * DT
    i_h = n_pre + round(hit / DT)
    after_c = idx >= n_pre
    after_h = idx >= i_h
    sensors = {s: _sensor(s, t, gain) for s in SENSOR_NAMES}
    bump = lambda mu, sig, a: a * np.exp(-(((t - mu) / sig) ** 2))  # noqa: E731
    forces = {g: np.zeros(n) for g in FORCE_GROUPS}
    forces["LEGS_BUMPER"] = np.where(after_c, 0.2 + bump(10.0, 5.0, 3.0), 0.0)
    forces["STRUCK_LEG_GV"] = forces["LEGS_BUMPER"].copy()
    forces["HBM_BUMPER"] = forces["LEGS_BUMPER"] + forces["TORSO_BUMPER"]
    forces["HEAD_GV"] = np.where(after_h, 0.1 + bump(hit + 2.0, 1.0, 4.0), 0.0)
    forces["HBM_BONNET"] = np.where(t > hit * 0.5, 0.5 + bump(hit * 0.7, 8.0, 1.5), 0.0)
    forces["HBM_GV"] = forces["HBM_BUMPER"] + forces["HBM_BONNET"] + forces["HEAD_GV"]
    tp = np.clip(t, 0.0, None)
    vrel = gain * tp * np.hypot(1 / 100.0, 1 / 200.0)
    head = {
        "acc_res": np.where(after_h, bump(hit + 2.0, 1.0, 120.0), 2.0),
        "acc_z": np.where(after_h, -bump(hit + 2.0, 1.0, 100.0), 0.0),
        "vel_res": np.hypot(vrel, 11.1),
        "vel_rel_res": vrel,
    }
    energy = {e: np.zeros(n) for e in ENERGY_NAMES}
    energy["total"] = np.full(n, E_TOTAL_J)
    energy["hourglass"] = np.full(n, HG_SHARE * E_TOTAL_J)
    energy["internal"] = np.where(after_c, 0.02 * E_TOTAL_J * (tp / (hit + TAIL_MS)), 0.0)
    energy["contact"] = np.where(after_c, 0.001 * E_TOTAL_J * (tp / (hit + TAIL_MS)), 0.0)
    energy["kinetic"] = energy["total"] - energy["hourglass"] - energy["internal"] - energy["contact"]
    cr = CaseResult(
        case=case,
        time_ms=t + (c_raw_ms if time_base == "raw" else 0.0),
        sensors=sensors,
        forces=forces,
        head=head,
        energy=energy,
        added_mass_kg=np.full(n, ADDED_MASS_KG),
        timestep_ms=np.full(n, 1e-3),
        vehicle_x_mm=11.1 * (t + PRE_MS),
        vehicle_vx=np.full(n, 11.1),
        model_mass_kg=MODEL_MASS_KG,
        c_ms=c_raw_ms if time_base == "raw" else PRE_MS,
        h_ms=hit if declare else None,
        hit_ms=hit if declare else None,
        hivel=float(gain * (hit - 0.1) * np.hypot(1 / 100.0, 1 / 200.0)) if declare else None,
        wad_mm=1800.0,
        time_base=time_base,
        provenance={"producer": "pedcert.testing.synthetic_case"},
    )
    return cr


def synthetic_result_set(
    cases: list[str] | None = None, *, gain: float = 1.0, hits: dict | None = None
) -> ResultSet:
    """All twelve (or the named) cases at the table 7 reference HIT (or ``hits[case]``)."""
    cases = list(TABLE7_REF) if cases is None else cases
    hits = hits or {}
    rs = ResultSet(meta={"producer": "pedcert.testing", "pedcert_version": "test"})
    for c in cases:
        rs.cases[c] = synthetic_case(c, hits.get(c), gain=gain)
    return rs


def corridor_set_around(
    rs: ResultSet, signals: list[str], *, band_mm: float = 20.0, band_kn: float = 0.5, official: bool = False
) -> CorridorSet:
    """A corridor set centred on ``rs`` (t >= 0, up to each case's H), +/- a fixed band."""
    cs = CorridorSet(
        {
            "name": "synthetic-test",
            "source": "pedcert.testing.corridor_set_around",
            "method": f"submission +/- {band_mm} mm / {band_kn} kN",
            "date": "2026-01-01",
            "licence": "Apache-2.0",
            "description": "test corridors",
            "rule_set": "tb024-v1-am50",
        },
        official,
    )
    for name, cr in rs.cases.items():
        t = np.asarray(cr.time_ms)
        sel = t >= -1e-9
        for s in signals:
            y = signal_values(cr, s)[sel]
            band = band_kn if signal_unit(s) == "kN" else band_mm
            cs.corridors[(name, s)] = Corridor(name, s, signal_unit(s), t[sel], y - band, y + band, y.copy())
    return cs


def reference_landmarks() -> dict[str, np.ndarray]:
    """Initial-posture landmarks of the open reference pedestrian placed at the vehicle (vehicle
    frame, mm): a posture that meets table C-3, for tests that need a complete verdict."""
    from pedcert.pedestrian.builder import build_am50, place_in_vehicle
    from pedcert.pedestrian.landmarks import model_landmarks

    return model_landmarks(place_in_vehicle(build_am50()))


#: bending_spine_case geometry (mm): T12 and HC above AC along the pelvis's up axis (the reference
#: pedestrian's initial 1230 - 949 and 1692 - 949, Z0 above), half the acetabulum distance.
SPINE_T12_UP, SPINE_HC_UP, HALF_HIP = 281.0, 743.0, 92.5


def bending_spine_case(
    case: str = "FCR40",
    *,
    hit_ms: float = 80.0,
    amp_mm: float = 60.0,
    period_ms: float = 100.0,
    roll_rad_per_ms: float = 0.005,
    pelvis_vx: float = -5.0,
    yaw_rad: float = 0.0,
    time_shift_ms: float = 0.0,
) -> CaseResult:
    """A spine with a known bend in a rolling, translating pelvis; t = 0 at C, H at ``hit_ms``.

    Pelvis frame (origin AC, axes lateral e_l, anterior e_a, up e_u): AC = (150 + pelvis_vx t, 0, 949)
    (vehicle frame, mm, t in ms); roll theta = roll_rad_per_ms * t about the vehicle's -y
    (e_l = (cos theta, 0, sin theta), e_u = (-sin theta, 0, cos theta)), then the whole body turned
    by ``yaw_rad`` about the vertical through AC. ACl/ACr = AC +/- HALF_HIP e_l. In that frame
    T12 = (-a(t), 0, SPINE_T12_UP), HC = (0, 0, SPINE_HC_UP), a(t) = amp_mm sin(2 pi t / period_ms)
    for t >= 0 (0 before). Known answers: spine bend = atan(a / 281) + atan(a / (743 - 281)) degrees,
    maximum 2 atan-sum at a = amp_mm, t = period_ms / 4, reversal at period_ms / 2 (if before H);
    with yaw 0, HC velocity (m/s) = (pelvis_vx - 743 w cos theta, 0, -743 w sin theta), w the roll
    rate. Forces: LEGS_BUMPER 1 kN from t = 0 (C), ARMS_GV a 3 kN triangle on [20, 40] ms (peak 30),
    HBM_BONNET a 5 kN triangle on [25, 55] ms (peak 40), HEAD_GV 2 kN from H. ``time_shift_ms``
    adds to the time (a solver time base, ``time_base = "raw"``).
    """
    t = np.round(np.arange(-2.0, hit_ms + TAIL_MS + DT / 2, DT), 10)
    tp = np.clip(t, 0.0, None)
    th = roll_rad_per_ms * tp
    c, s = np.cos(th), np.sin(th)
    zero = np.zeros_like(t)
    el = np.column_stack([c, zero, s])
    eu = np.column_stack([-s, zero, c])
    ea = np.column_stack([zero, -np.ones_like(t), zero])
    cy, sy = np.cos(yaw_rad), np.sin(yaw_rad)
    yaw = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    el, eu, ea = el @ yaw.T, eu @ yaw.T, ea @ yaw.T
    ac = np.column_stack([150.0 + pelvis_vx * tp, zero, np.full_like(t, 949.0)])
    a = np.where(t >= 0.0, amp_mm * np.sin(2 * np.pi * tp / period_ms), 0.0)

    def at(lat, ant, up):
        return ac + lat[:, None] * el + ant[:, None] * ea + up[:, None] * eu

    sensors = {
        "AC": ac,
        "ACl": at(np.full_like(t, HALF_HIP), zero, zero),
        "ACr": at(np.full_like(t, -HALF_HIP), zero, zero),
        "T12": at(-a, zero, np.full_like(t, SPINE_T12_UP)),
        "HC": at(zero, zero, np.full_like(t, SPINE_HC_UP)),
    }

    def tri(t0, tp_, t1, peak):
        return np.clip(np.minimum((t - t0) / (tp_ - t0), (t1 - t) / (t1 - tp_)), 0.0, None) * peak

    forces = {
        "LEGS_BUMPER": np.where(t >= 0.0, 1.0, 0.0),
        "ARMS_GV": tri(20.0, 30.0, 40.0, 3.0),
        "HBM_BONNET": tri(25.0, 40.0, 55.0, 5.0),
        "HEAD_GV": np.where(t >= hit_ms - 1e-9, 2.0, 0.0),
    }
    return CaseResult(
        case=case,
        time_ms=t + time_shift_ms,
        sensors=sensors,
        forces=forces,
        time_base="raw" if time_shift_ms else "c",
        provenance={"producer": "pedcert.testing.bending_spine_case"},
    )
