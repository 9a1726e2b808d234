"""Rule sets: every parameter of a certification, with its source (DESIGN.md §5).

A rule set is a TOML file (``reference_data/rulesets/<name>.toml``). Parameters are written
``key = { value = ..., source = "...", choice = true }``; ``choice`` marks a value the thesis
leaves open and pedcert chose. The loader checks every required parameter and its type and
raises ValueError naming the file and the key.
"""

from __future__ import annotations

import csv
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from pedcert.data import reference_data_dir


@dataclass(frozen=True)
class Param:
    """One named rule-set parameter."""

    key: str  # dotted, e.g. "quality.hourglass_max_share"
    value: object
    source: str
    choice: bool = False
    definition: str = ""


@dataclass(frozen=True)
class HitLimit:
    case: str
    ref_ms: float
    min_ms: float
    max_ms: float


@dataclass
class RuleSet:
    name: str
    version: str
    title: str
    source: str
    path: Path
    hit_limits: dict[str, HitLimit]
    params: dict[str, Param] = field(default_factory=dict)

    def value(self, key: str):
        return self.params[key].value

    def quality_limits(self) -> tuple[dict[str, float], float]:
        """The thesis 2.2.5 quality limits (shares, by criteria.quality_figures name) and the
        initial-contact window (ms): the one reading of them (checks, run report, study table)."""
        limits = {
            "hourglass": float(self.value("quality.hourglass_max_share")),
            "total_energy": float(self.value("quality.total_energy_max_deviation")),
            "initial_contact": float(self.value("quality.initial_contact_max_share")),
            "added_mass": float(self.value("quality.added_mass_max_share")),
        }
        return limits, float(self.value("quality.initial_contact_window_ms"))

    @property
    def cases(self) -> list[str]:
        return list(self.hit_limits)

    @property
    def choices(self) -> list[Param]:
        return [p for p in self.params.values() if p.choice]


# key -> expected python type(s); every one is required.
_REQUIRED: dict[str, type | tuple[type, ...]] = {
    "hit.tolerance_upper_pct": (int, float),
    "hit.tolerance_lower_pct": (int, float),
    "hit.declared_hit_tolerance_ms": (int, float),
    "detection.c_force_groups": list,
    "detection.c_fallback_guards": dict,
    "detection.h_force_group": str,
    "detection.force_nonzero_threshold_kn": (int, float),
    "detection.hivel_offset_ms": (int, float),
    "detection.head_acc_crosscheck": bool,
    "output.max_sample_interval_ms": (int, float),
    "output.sample_interval_tolerance": (int, float),
    "output.strict_interval_sources": list,
    "window.start_ms": (int, float),
    "window.end": str,
    "window.exceedance_allowance_samples": int,
    "trajectory.signals": list,
    "force.signals": list,
    "quality.hourglass_max_share": (int, float),
    "quality.total_energy_max_deviation": (int, float),
    "quality.initial_contact_max_share": (int, float),
    "quality.initial_contact_window_ms": (int, float),
    "quality.added_mass_max_share": (int, float),
    "quality.added_mass_reference": str,
    "quality.hbm_mass_kg_min": (int, float),
    "quality.hbm_mass_kg_max": (int, float),
    "posture.table": str,
    "units.sensor_mm_min_extent": (int, float),
    "units.force_kn_max": (int, float),
    "units.duration_ms_min": (int, float),
}
_WINDOW_ENDS = ("earlier_of_h_and_corridor_end", "corridor_end")


def ruleset_dir() -> Path:
    return reference_data_dir() / "rulesets"


def available_rulesets() -> list[str]:
    d = ruleset_dir()
    return sorted(p.stem for p in d.glob("*.toml")) if d.is_dir() else []


def resolve_ruleset(name_or_file: str) -> Path:
    """A bundled rule-set name (e.g. "tb024-v1-am50") or a path to a TOML file."""
    p = Path(name_or_file)
    if p.suffix == ".toml" or p.exists():
        if not p.is_file():
            raise ValueError(f"rule set file not found: {p}")
        return p
    cand = ruleset_dir() / f"{name_or_file}.toml"
    if not cand.is_file():
        raise ValueError(
            f"unknown rule set '{name_or_file}'; bundled: {', '.join(available_rulesets()) or 'none'}"
        )
    return cand


def load_hit_table(path: Path) -> dict[str, HitLimit]:
    """Read a table-7-style CSV (``#`` header lines, then case, ..., hit_ref_ms, hit_max_ms, hit_min_ms)."""
    if not path.is_file():
        raise ValueError(f"HIT table not found: {path}")
    with open(path, newline="") as fh:
        lines = [(i + 1, ln) for i, ln in enumerate(fh) if ln.strip() and not ln.startswith("#")]
    if not lines:
        raise ValueError(f"{path}: no data rows")
    rows = list(csv.reader([ln for _, ln in lines]))
    header = rows[0]
    need = ("case", "hit_ref_ms", "hit_max_ms", "hit_min_ms")
    for col in need:
        if col not in header:
            raise ValueError(f"{path}: column '{col}' missing from header {header}")
    idx = {c: header.index(c) for c in need}
    out: dict[str, HitLimit] = {}
    for (lineno, _), row in zip(lines[1:], rows[1:], strict=True):
        try:
            ref, mx, mn = (float(row[idx[c]]) for c in ("hit_ref_ms", "hit_max_ms", "hit_min_ms"))
        except (ValueError, IndexError):
            raise ValueError(
                f"{path}, line {lineno}: expected numbers in hit_ref_ms, hit_max_ms, hit_min_ms"
            ) from None
        case = row[idx["case"]].strip()
        if not mn < ref < mx:
            raise ValueError(f"{path}, line {lineno}: case {case}: need hit_min_ms < hit_ref_ms < hit_max_ms")
        if case in out:
            raise ValueError(f"{path}, line {lineno}: case {case} appears twice")
        out[case] = HitLimit(case, ref, mn, mx)
    return out


def printed_bounds(ref_ms: float, upper_pct: float, lower_pct: float) -> tuple[float, float]:
    """(min, max) as thesis table 7 prints them: ref * (1 + lower) rounded down and
    ref * (1 + upper) rounded up to 0.1 ms (decimal arithmetic, so 172.3 * 1.035 = 178.3305
    gives 178.4 and never a float artefact)."""
    from decimal import ROUND_CEILING, ROUND_FLOOR, Decimal

    ref = Decimal(repr(ref_ms))
    step = Decimal("0.1")
    hi = (ref * (1 + Decimal(repr(upper_pct)) / 100)).quantize(step, ROUND_CEILING)
    lo = (ref * (1 + Decimal(repr(lower_pct)) / 100)).quantize(step, ROUND_FLOOR)
    return float(lo), float(hi)


def _check_hit_tolerances(hit: dict[str, HitLimit], upper_pct: float, lower_pct: float, path: Path) -> None:
    """Every printed limit must be the reference with the rule set's tolerances, rounded outward
    to 0.1 ms (thesis 4.2.5 and table 7): a typo in either file is an error naming the case."""
    for lim in hit.values():
        lo, hi = printed_bounds(lim.ref_ms, upper_pct, lower_pct)
        if (lim.min_ms, lim.max_ms) != (lo, hi):
            raise ValueError(
                f"{path}: case {lim.case}: limits [{lim.min_ms:g}, {lim.max_ms:g}] ms are not the reference "
                f"{lim.ref_ms:g} ms with the tolerances {lower_pct:+g} % / {upper_pct:+g} % rounded outward "
                f"to 0.1 ms ([{lo:g}, {hi:g}])"
            )


def load_ruleset(name_or_file: str = "tb024-v1-am50") -> RuleSet:
    """Load and validate a rule set; ValueError names the file and the key on any problem."""
    path = resolve_ruleset(name_or_file)
    try:
        with open(path, "rb") as fh:
            doc = tomllib.load(fh)
    except tomllib.TOMLDecodeError as err:
        raise ValueError(f"{path}: not valid TOML: {err}") from None
    except UnicodeDecodeError as err:
        raise ValueError(
            f"{path}: not UTF-8 text (byte 0x{err.object[err.start]:02x} at offset {err.start})"
        ) from None
    for key in ("name", "version", "title", "source"):
        if not isinstance(doc.get(key), str):
            raise ValueError(f"{path}: top-level string '{key}' is missing")
    params: dict[str, Param] = {}
    for section, body in doc.items():
        if not isinstance(body, dict):
            continue
        for key, entry in body.items():
            dotted = f"{section}.{key}"
            if isinstance(entry, dict):
                if "value" not in entry or not isinstance(entry.get("source"), str):
                    raise ValueError(f'{path}: [{section}] {key}: expected {{ value = ..., source = "..." }}')
                params[dotted] = Param(
                    dotted,
                    entry["value"],
                    entry["source"],
                    bool(entry.get("choice", False)),
                    str(entry.get("definition", "")),
                )
            elif key != "source":
                params[dotted] = Param(dotted, entry, str(body.get("source", doc["source"])))
    for key, typ in _REQUIRED.items():
        if key not in params:
            raise ValueError(f"{path}: required parameter '{key}' is missing")
        v = params[key].value
        if isinstance(v, bool) and typ is not bool:
            raise ValueError(f"{path}: '{key}' must be a number, got a boolean")
        if not isinstance(v, typ):
            raise ValueError(f"{path}: '{key}' has the wrong type {type(v).__name__}")
    if params["window.end"].value not in _WINDOW_ENDS:
        raise ValueError(f"{path}: 'window.end' must be one of {_WINDOW_ENDS}")
    if params["window.exceedance_allowance_samples"].value < 0:
        raise ValueError(f"{path}: 'window.exceedance_allowance_samples' must be >= 0")
    table = params.get("hit.table")
    if table is None:
        raise ValueError(f"{path}: required parameter 'hit.table' is missing")
    table_path = Path(str(table.value))
    if not table_path.is_absolute():
        local = path.parent / table_path
        table_path = local if local.is_file() else reference_data_dir() / table_path
    hit = load_hit_table(table_path)
    _check_hit_tolerances(
        hit,
        float(params["hit.tolerance_upper_pct"].value),
        float(params["hit.tolerance_lower_pct"].value),
        table_path,
    )
    return RuleSet(doc["name"], doc["version"], doc["title"], doc["source"], path, hit, params)
