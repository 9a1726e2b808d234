"""Corridor sets: the file format, its loader and writer (format documented in
``reference_data/corridors/README.md``).

One HDF5 file per corridor set::

    /                         attrs: format = "pedcert-corridors", format_version = 1,
                              name, source, method, date, licence, official (bool),
                              description, rule_set
    /cases/<CASE>             attrs (optional): hit_ref_ms, hit_min_ms, hit_max_ms
    /cases/<CASE>/<SIGNAL>/   attrs: unit ("mm" for HC_x ..., "kN" for HBM_GV)
        time_ms (n,)  strictly increasing, t = 0 at C
        lower (n,)  upper (n,)  median (n,)   lower <= median <= upper

The loader rejects anything else with a message naming the file, case and signal.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from pedcert.data import reference_data_dir
from pedcert.rules.signals import signal_unit

FORMAT = "pedcert-corridors"
FORMAT_VERSION = 1
META_KEYS = ("name", "source", "method", "date", "licence", "description", "rule_set")


@dataclass
class Corridor:
    case: str
    signal: str
    unit: str
    time_ms: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    median: np.ndarray

    @property
    def end_ms(self) -> float:
        return float(self.time_ms[-1])


@dataclass
class CorridorSet:
    meta: dict[str, str]
    official: bool
    corridors: dict[tuple[str, str], Corridor] = field(default_factory=dict)
    hit: dict[str, dict[str, float]] = field(default_factory=dict)
    path: Path | None = None

    @property
    def name(self) -> str:
        return self.meta.get("name", "")

    def get(self, case: str, signal: str) -> Corridor | None:
        return self.corridors.get((case, signal))

    @property
    def cases(self) -> list[str]:
        return sorted({c for c, _ in self.corridors})


def corridor_dir() -> Path:
    return reference_data_dir() / "corridors"


def resolve_corridor_set(name_or_file: str) -> Path:
    p = Path(name_or_file)
    if p.is_file():
        return p
    cand = corridor_dir() / f"{name_or_file}.h5"
    if cand.is_file():
        return cand
    bundled = sorted(q.stem for q in corridor_dir().glob("*.h5")) if corridor_dir().is_dir() else []
    raise ValueError(f"corridor set not found: '{name_or_file}' (bundled: {', '.join(bundled) or 'none'})")


def validate_corridor(c: Corridor, where: str) -> None:
    """Units, shapes, finite values, strictly increasing time, lower <= median <= upper."""
    try:
        expected = signal_unit(c.signal)
    except ValueError as err:
        raise ValueError(f"{where}: {err}") from None
    if c.unit != expected:
        raise ValueError(f"{where}: unit '{c.unit}', expected '{expected}'")
    n = c.time_ms.shape[0]
    for name in ("time_ms", "lower", "upper", "median"):
        a = getattr(c, name)
        if a.ndim != 1 or a.shape[0] != n:
            raise ValueError(f"{where}/{name}: shape {a.shape}, expected ({n},)")
        if not np.isfinite(a).all():
            raise ValueError(
                f"{where}/{name}: contains NaN or inf at index {int(np.flatnonzero(~np.isfinite(a))[0])}"
            )
    if n < 2:
        raise ValueError(f"{where}: needs at least two samples")
    bad = np.flatnonzero(np.diff(c.time_ms) <= 0)
    if bad.size:
        raise ValueError(f"{where}/time_ms: not strictly increasing at index {int(bad[0]) + 1}")
    bad = np.flatnonzero(c.lower > c.upper)
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{where}: lower > upper at t = {c.time_ms[i]:g} ms ({c.lower[i]:g} > {c.upper[i]:g})"
        )
    bad = np.flatnonzero((c.median < c.lower) | (c.median > c.upper))
    if bad.size:
        raise ValueError(f"{where}: median outside [lower, upper] at t = {c.time_ms[int(bad[0])]:g} ms")


def load_corridor_set(name_or_file: str | Path) -> CorridorSet:
    """Load and validate a corridor set; ValueError names the file, case and signal."""
    path = resolve_corridor_set(str(name_or_file))
    try:
        fh = h5py.File(path, "r")
    except OSError as err:
        raise ValueError(f"{path}: not an HDF5 corridor set ({err})") from None
    with fh:
        if fh.attrs.get("format") != FORMAT:
            raise ValueError(f"{path}: attribute format = '{FORMAT}' missing; not a pedcert corridor set")
        if int(fh.attrs.get("format_version", -1)) != FORMAT_VERSION:
            raise ValueError(f"{path}: format_version {fh.attrs.get('format_version')} unsupported")
        meta = {}
        for k in META_KEYS:
            if k not in fh.attrs:
                raise ValueError(f"{path}: root attribute '{k}' missing")
            meta[k] = str(fh.attrs[k])
        if "official" not in fh.attrs:
            raise ValueError(f"{path}: root attribute 'official' missing")
        official = fh.attrs["official"]
        # Only a real boolean: the string "no" (or 0) is truthy or ambiguous, and a self-built
        # set must never read as official.
        if not isinstance(official, bool | np.bool_):
            raise ValueError(
                f"{path}: root attribute 'official' must be a boolean (true/false), "
                f"got {type(official).__name__} {official!r}"
            )
        cs = CorridorSet(meta, bool(official), path=path)
        if "cases" not in fh:
            raise ValueError(f"{path}: group /cases missing")
        for case, g in fh["cases"].items():
            hit = {k: float(g.attrs[k]) for k in ("hit_ref_ms", "hit_min_ms", "hit_max_ms") if k in g.attrs}
            if hit:
                cs.hit[case] = hit
            for signal, sg in g.items():
                where = f"{path}:/cases/{case}/{signal}"
                for name in ("time_ms", "lower", "upper", "median"):
                    if name not in sg:
                        raise ValueError(f"{where}: dataset '{name}' missing")
                if "unit" not in sg.attrs:
                    raise ValueError(f"{where}: attribute 'unit' missing")
                c = Corridor(
                    case,
                    signal,
                    str(sg.attrs["unit"]),
                    *(np.asarray(sg[k][()], dtype=float) for k in ("time_ms", "lower", "upper", "median")),
                )
                validate_corridor(c, where)
                cs.corridors[(case, signal)] = c
    return cs


def write_corridor_set(cs: CorridorSet, path: Path) -> Path:
    """Write ``cs`` in the documented format (validating each corridor first)."""
    path = Path(path)
    for (case, signal), c in cs.corridors.items():
        validate_corridor(c, f"corridor {case}/{signal}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fh = h5py.File(path, "w")
    except OSError as err:
        why = "is not a folder" if path.parent.exists() and not path.parent.is_dir() else f"({err})"
        raise ValueError(f"cannot write the corridor set {path}: {path.parent} {why}") from None
    with fh:
        fh.attrs["format"] = FORMAT
        fh.attrs["format_version"] = FORMAT_VERSION
        for k in META_KEYS:
            fh.attrs[k] = str(cs.meta.get(k, ""))
        fh.attrs["official"] = bool(cs.official)
        cases = fh.create_group("cases")
        for case in sorted({c for c, _ in cs.corridors} | set(cs.hit)):
            g = cases.require_group(case)
            for k, v in cs.hit.get(case, {}).items():
                g.attrs[k] = float(v)
        for (case, signal), c in sorted(cs.corridors.items()):
            sg = cases[case].create_group(signal)
            sg.attrs["unit"] = c.unit
            for k in ("time_ms", "lower", "upper", "median"):
                sg.create_dataset(k, data=np.asarray(getattr(c, k), dtype=float))
    return path
