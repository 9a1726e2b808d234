"""Kinematic targets of the reference pedestrian, their check, an objective, and a response-surface
proposal from a study's table (issue 18).

The targets are thesis numbers (``reference_data/pedestrian/kinematic_targets.toml``, table 7): HIT
inside table 7 and within a band of the reference, HIVel above the collision speed and FCR40 near
13.6 m/s, WAD above the initial head height and SUV30/SUV50 near 1784/1904 mm, and the chapter-5
trends with collision speed. A calibration is a study (a Latin hypercube of physically meaningful
pedestrian factors): :func:`propose` fits one quadratic response surface per case response (HIT,
HIVel, WAD) over the factors (log scale for scale factors) and minimises the objective of the
predicted responses within the factors' ranges (scipy.optimize); the proposal is then run as a study
point of its own to verify it (``bench/calibrate_pedestrian.py``).

Objective (dimensionless, 0 when every target is met at its centre):

    sum_cases ((HIT - ref) / (band ref))^2                           HIT towards the table 7 reference
  + sum_values ((HIVel - v) / (tol v))^2 + ((WAD - w) / tol_w)^2     the thesis values
  + sum_cases (max(0, v_c - HIVel) / (0.1 v_c))^2                    HIVel below the collision speed
  + sum_cases (max(0, h0 - WAD) / 50 mm)^2                           WAD below the initial head height
  + MISSING per case without head impact

The one-sided scales (10 % of the collision speed, 50 mm) are pedcert's weights, stated here.
"""

from __future__ import annotations

import itertools
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pedcert.data import reference_file

#: Objective added for a case without a head impact (HIT, HIVel or WAD missing).
MISSING = 100.0
HIVEL_SHORT_SCALE = 0.1  # fraction of the collision speed
WAD_SHORT_SCALE_MM = 50.0
#: Factor kinds whose levels are scale factors: fitted on a log scale.
SCALE_KINDS = ("joint_stiffness", "flesh_stiffness", "vehicle_stiffness", "contact_penalty_scale")


@dataclass(frozen=True)
class Targets:
    table7: dict[str, dict[str, float]]  # case -> hit_ref_ms, hit_min_ms, hit_max_ms
    hit_band: float  # fraction
    hit_min_in_band: int
    hivel_above: tuple[str, ...]  # vehicle prefixes whose HIVel must exceed the collision speed
    hivel_value: dict[str, float]  # case -> m/s
    hivel_tol: dict[str, float]  # case -> fraction
    wad_above_mm: float
    wad_value: dict[str, float]  # case -> mm
    wad_tol_mm: dict[str, float]
    path: Path | None = None


def _get(d: dict, key: str, path: Path, kind: type | tuple[type, ...]):
    node = d
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            raise ValueError(f"{path}: key '{key}' missing")
        node = node[part]
    if not isinstance(node, kind) or isinstance(node, bool):
        raise ValueError(f"{path}: key '{key}' has {node!r}; expected {getattr(kind, '__name__', kind)}")
    return node


def _case_table(d: dict, key: str, path: Path, cases) -> dict[str, float]:
    tab = _get(d, key, path, dict)
    out = {}
    for case, v in tab.items():
        if case not in cases:
            raise ValueError(f"{path}: key '{key}.{case}': not a table 7 load case")
        if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v) or v <= 0:
            raise ValueError(f"{path}: key '{key}.{case}' has {v!r}; expected a positive number")
        out[case] = float(v)
    return out


def load_targets(path: Path | str | None = None) -> Targets:
    """The targets file, validated; ValueError names the file and key."""
    from pedcert.loadcase.assemble import hit_table7

    path = Path(path) if path is not None else reference_file("pedestrian", "kinematic_targets.toml")
    try:
        d = tomllib.loads(path.read_text())
    except OSError as err:
        raise ValueError(f"{path}: cannot read ({err.strerror or err})") from None
    except tomllib.TOMLDecodeError as err:
        raise ValueError(f"{path}: not valid TOML ({err})") from None
    t7 = hit_table7()
    band = float(_get(d, "hit.band", path, (int, float)))
    if not 0 < band < 1:
        raise ValueError(f"{path}: key 'hit.band' = {band}; expected a fraction in (0, 1)")
    n_band = _get(d, "hit.min_cases_in_band", path, int)
    above = _get(d, "hivel.above_collision_speed", path, list)
    prefixes = {re.sub(r"\d+$", "", c) for c in t7}
    for p in above:
        if p not in prefixes:
            raise ValueError(f"{path}: key 'hivel.above_collision_speed': '{p}' is not a vehicle of table 7")
    hv, ht = (_case_table(d, k, path, t7) for k in ("hivel.value", "hivel.tolerance"))
    wv, wt = (_case_table(d, k, path, t7) for k in ("wad.value", "wad.tolerance_mm"))
    for a, b, name in ((hv, ht, "hivel"), (wv, wt, "wad")):
        if set(a) != set(b):
            raise ValueError(f"{path}: {name}: values and tolerances name different cases")
    return Targets(
        t7, band, n_band, tuple(above), hv, ht,
        float(_get(d, "wad.above_mm", path, (int, float))), wv, wt, path,
    )  # fmt: skip


def collision_speed_ms(case: str) -> float:
    """Collision speed of a TB 024 case name (FCR40 -> 40 km/h), in m/s."""
    m = re.fullmatch(r"[A-Z]+(\d+)", case)
    if m is None:
        raise ValueError(f"{case}: not a load case name like FCR40")
    return float(m.group(1)) / 3.6


# ---------------------------------------------------------------------------------------- checks


@dataclass
class TargetCheck:
    target: str
    case: str
    value: float | None
    wanted: str
    met: bool


Responses = dict[str, dict[str, float | None]]  # case -> {"hit_ms", "hivel", "wad_mm"}


def _num(r: dict, k: str) -> float | None:
    v = r.get(k)
    return None if v is None or not math.isfinite(float(v)) else float(v)


def check_targets(resp: Responses, t: Targets) -> list[TargetCheck]:
    """Every target the responses allow to evaluate (cases absent from ``resp`` are skipped)."""
    out: list[TargetCheck] = []
    in_band = 0
    for case, r in resp.items():
        hit, hv, wad = _num(r, "hit_ms"), _num(r, "hivel"), _num(r, "wad_mm")
        if case in t.table7:
            ref, lo, hi = (t.table7[case][k] for k in ("hit_ref_ms", "hit_min_ms", "hit_max_ms"))
            out.append(TargetCheck("HIT in table 7", case, hit, f"[{lo:g}, {hi:g}] ms",
                                   hit is not None and lo <= hit <= hi))  # fmt: skip
            in_band += hit is not None and abs(hit - ref) <= t.hit_band * ref
        vc = collision_speed_ms(case)
        if re.sub(r"\d+$", "", case) in t.hivel_above:
            out.append(TargetCheck("HIVel above collision speed", case, hv, f"> {vc:.2f} m/s",
                                   hv is not None and hv > vc))  # fmt: skip
        if case in t.hivel_value:
            v, tol = t.hivel_value[case], t.hivel_tol[case]
            out.append(TargetCheck("HIVel value", case, hv, f"{v:g} m/s +/- {tol:.0%}",
                                   hv is not None and abs(hv - v) <= tol * v))  # fmt: skip
        out.append(TargetCheck("WAD above head height", case, wad, f"> {t.wad_above_mm:g} mm",
                               wad is not None and wad > t.wad_above_mm))  # fmt: skip
        if case in t.wad_value:
            v, tol = t.wad_value[case], t.wad_tol_mm[case]
            out.append(TargetCheck("WAD value", case, wad, f"{v:g} +/- {tol:g} mm",
                                   wad is not None and abs(wad - v) <= tol))  # fmt: skip
    n7 = sum(1 for c in resp if c in t.table7)
    if n7:
        out.append(TargetCheck(f"HIT within +/-{t.hit_band:.0%} of the reference", f"{n7} cases",
                               float(in_band), f">= {min(t.hit_min_in_band, n7)} cases",
                               in_band >= min(t.hit_min_in_band, n7)))  # fmt: skip
    out += trend_checks(resp)
    return out


def trend_checks(resp: Responses) -> list[TargetCheck]:
    """Chapter 5 trends per vehicle with all three speeds: HIT falls, HIVel and WAD rise with speed."""
    out = []
    by_vehicle: dict[str, list[tuple[float, dict]]] = {}
    for case, r in resp.items():
        by_vehicle.setdefault(re.sub(r"\d+$", "", case), []).append((collision_speed_ms(case), r))
    for veh, rows in sorted(by_vehicle.items()):
        if len(rows) < 3:
            continue
        rows.sort(key=lambda x: x[0])
        for key, name, sign in (
            ("hit_ms", "HIT falls", -1),
            ("hivel", "HIVel rises", 1),
            ("wad_mm", "WAD rises", 1),
        ):
            v = [_num(r, key) for _, r in rows]
            ok = all(x is not None for x in v) and all(sign * (b - a) > 0 for a, b in itertools.pairwise(v))
            out.append(TargetCheck(f"{name} with speed", veh, None, "monotonic over 30/40/50 km/h", ok))
    return out


def objective(resp: Responses, t: Targets) -> float:
    """The module docstring's objective of one run's responses."""
    total = 0.0
    for case, r in resp.items():
        hit, hv, wad = _num(r, "hit_ms"), _num(r, "hivel"), _num(r, "wad_mm")
        if hit is None or hv is None or wad is None:
            total += MISSING
            continue
        if case in t.table7:
            ref = t.table7[case]["hit_ref_ms"]
            total += ((hit - ref) / (t.hit_band * ref)) ** 2
        if case in t.hivel_value:
            v = t.hivel_value[case]
            total += ((hv - v) / (t.hivel_tol[case] * v)) ** 2
        if case in t.wad_value:
            total += ((wad - t.wad_value[case]) / t.wad_tol_mm[case]) ** 2
        vc = collision_speed_ms(case)
        if re.sub(r"\d+$", "", case) in t.hivel_above:
            total += (max(0.0, vc - hv) / (HIVEL_SHORT_SCALE * vc)) ** 2
        total += (max(0.0, t.wad_above_mm - wad) / WAD_SHORT_SCALE_MM) ** 2
    return total


# ----------------------------------------------------------------------------- study tables


def responses_by_run(rows: list[dict]) -> dict[int, Responses]:
    """Tidy study rows -> {run: {case: {hit_ms, hivel, wad_mm}}} (rows without a case are skipped)."""
    out: dict[int, Responses] = {}
    for r in rows:
        if r.get("case") is None or (isinstance(r.get("case"), float) and math.isnan(r["case"])):
            continue
        out.setdefault(int(r["run"]), {})[str(r["case"])] = {
            k: r.get(k) for k in ("hit_ms", "hivel", "wad_mm")
        }
    return out


def levels_by_run(rows: list[dict], names: list[str]) -> dict[int, dict[str, float]]:
    return {int(r["run"]): {n: float(r[n]) for n in names} for r in rows}


@dataclass
class SensitivityRow:
    label: str  # the factors that differ from the baseline and their levels
    case: str
    d_hit_ms: float | None
    d_hivel_pct: float | None
    d_wad_mm: float | None
    hit_ms: float | None
    hivel: float | None
    wad_mm: float | None


def _diff(a, b):
    return None if a is None or b is None else b - a


def sensitivity(rows: list[dict], names: list[str], baseline: dict[str, float]) -> list[SensitivityRow]:
    """Change of HIT, HIVel (%) and WAD of every run against the run at ``baseline`` levels, per case
    (one-factor-at-a-time or points designs, as the thesis's stiffness and posture studies report)."""
    resp, lev = responses_by_run(rows), levels_by_run(rows, names)
    base_runs = [k for k, v in lev.items() if all(v[n] == baseline[n] for n in names)]
    if not base_runs:
        raise ValueError("sensitivity: no run at the baseline levels")
    base = resp.get(base_runs[0], {})
    out = []
    for run in sorted(resp):
        if run == base_runs[0]:
            continue
        changed = [f"{n} {lev[run][n]:g}" for n in names if lev[run][n] != baseline[n]]
        for case, r in sorted(resp[run].items()):
            b = base.get(case, {})
            hit, hv, wad = _num(r, "hit_ms"), _num(r, "hivel"), _num(r, "wad_mm")
            bh, bv, bw = (_num(b, k) if b else None for k in ("hit_ms", "hivel", "wad_mm"))
            dv = None if hv is None or bv is None else 100.0 * (hv - bv) / bv
            out.append(SensitivityRow(", ".join(changed) or "baseline (repeat)", case,
                                      _diff(bh, hit), dv, _diff(bw, wad), hit, hv, wad))  # fmt: skip
    return out


def sensitivity_markdown(srows: list[SensitivityRow], base: Responses) -> str:
    def f(v, fmt):
        return "-" if v is None else format(v, fmt)

    lines = [
        "| variant | case | HIT ms | dHIT ms | HIVel m/s | dHIVel % | WAD mm | dWAD mm |",
        "|---" * 8 + "|",
    ]
    for case, b in sorted(base.items()):
        hit, hv, wad = (_num(b, k) for k in ("hit_ms", "hivel", "wad_mm"))
        lines.append(f"| baseline | {case} | {f(hit, '.1f')} | | {f(hv, '.2f')} | | {f(wad, '.0f')} | |")
    for s in srows:
        lines.append(
            f"| {s.label} | {s.case} | {f(s.hit_ms, '.1f')} | {f(s.d_hit_ms, '+.1f')} | "
            f"{f(s.hivel, '.2f')} | {f(s.d_hivel_pct, '+.1f')} | "
            f"{f(s.wad_mm, '.0f')} | {f(s.d_wad_mm, '+.0f')} |"
        )
    return "\n".join(lines)


# ------------------------------------------------------------------------- response surface


def to_z(x: np.ndarray, log: list[bool]) -> np.ndarray:
    """Levels -> fit coordinates: the natural log of the scale factors (last axis), others as they are."""
    z = np.array(x, float)
    mask = np.asarray(log, bool)
    z[..., mask] = np.log(z[..., mask])
    return z


def from_z(z: np.ndarray, log: list[bool]) -> np.ndarray:
    x = np.array(z, float)
    mask = np.asarray(log, bool)
    x[..., mask] = np.exp(x[..., mask])
    return x


@dataclass
class Surface:
    """y(x) = c0 + sum_i a_i u_i + sum_i b_i u_i^2 with u = (z - mid) / half-width, z = log x for
    scale factors; linear when the runs are too few for the squares (n < 1 + 2 d)."""

    names: list[str]
    log: list[bool]
    lo: np.ndarray
    hi: np.ndarray
    coef: np.ndarray
    quadratic: bool

    def _u(self, x: np.ndarray) -> np.ndarray:
        z, zlo, zhi = (to_z(v, self.log) for v in (x, self.lo, self.hi))
        return (z - 0.5 * (zlo + zhi)) / (0.5 * (zhi - zlo))

    def features(self, x: np.ndarray) -> np.ndarray:
        u = self._u(np.atleast_2d(np.asarray(x, float)))
        cols = [np.ones((u.shape[0], 1)), u] + ([u**2] if self.quadratic else [])
        return np.hstack(cols)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return self.features(x) @ self.coef


def fit_surface(x: np.ndarray, y: np.ndarray, names, log, lo, hi) -> Surface:
    """Least-squares fit of :class:`Surface` to runs ``x`` (n, d) with responses ``y`` (n,)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    n, d = x.shape
    if n < d + 1:
        raise ValueError(f"response surface: {n} runs for {d} factors; need at least {d + 1}")
    s = Surface(
        list(names), list(log), np.asarray(lo, float), np.asarray(hi, float), np.zeros(0), n >= 1 + 2 * d
    )
    s.coef = np.linalg.lstsq(s.features(x), y, rcond=None)[0]
    return s


@dataclass
class Proposal:
    names: list[str]
    x: dict[str, float]  # proposed levels
    predicted: Responses
    predicted_objective: float
    best_run: int
    best_objective: float
    surfaces: dict[tuple[str, str], Surface] = field(default_factory=dict)
    rms: dict[tuple[str, str], float] = field(default_factory=dict)  # fit residual per response


def propose(rows: list[dict], factors: list, targets: Targets) -> Proposal:
    """Fit a surface per (case, response) over the finished runs and minimise the predicted objective
    within the factors' ranges (L-BFGS-B from the best run and the centre of the box)."""
    from scipy.optimize import minimize

    names = [f.name for f in factors]
    lo = np.array([min(f.range or f.levels) for f in factors], float)
    hi = np.array([max(f.range or f.levels) for f in factors], float)
    log = [f.kind in SCALE_KINDS and lo[i] > 0 for i, f in enumerate(factors)]
    resp, lev = responses_by_run(rows), levels_by_run(rows, names)
    runs = sorted(r for r in resp if all(_num(v, k) is not None for v in resp[r].values()
                                          for k in ("hit_ms", "hivel", "wad_mm")))  # fmt: skip
    if not runs:
        raise ValueError("calibration: no run with a head impact in every case")
    cases = sorted(resp[runs[0]])
    x = np.array([[lev[r][n] for n in names] for r in runs])
    surfaces, rms = {}, {}
    for case in cases:
        for key in ("hit_ms", "hivel", "wad_mm"):
            y = np.array([float(resp[r][case][key]) for r in runs])
            s = fit_surface(x, y, names, log, lo, hi)
            surfaces[(case, key)] = s
            rms[(case, key)] = float(np.sqrt(np.mean((s(x) - y) ** 2)))

    def predict(xv: np.ndarray) -> Responses:
        return {c: {k: float(surfaces[(c, k)](xv)[0]) for k in ("hit_ms", "hivel", "wad_mm")} for c in cases}

    scores = {r: objective(resp[r], targets) for r in runs}
    best = min(scores, key=lambda r: (scores[r], r))
    zlo, zhi = to_z(lo, log), to_z(hi, log)

    def f(z):
        return objective(predict(from_z(z, log)), targets)

    starts = [to_z(x[runs.index(best)], log), 0.5 * (zlo + zhi)]
    sols = [minimize(f, z0, method="L-BFGS-B", bounds=list(zip(zlo, zhi, strict=True))) for z0 in starts]
    sol = min(sols, key=lambda s: (s.fun, tuple(s.x)))
    xs = from_z(sol.x, log)
    return Proposal(names, dict(zip(names, map(float, xs), strict=True)), predict(xs), float(sol.fun),
                    best, scores[best], surfaces, rms)  # fmt: skip
