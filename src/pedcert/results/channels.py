"""Flat channel view of a CaseResult, shared by the CSV and ISO-MME readers and writers.

A channel path is ``time_ms``, ``sensors/<NAME>/<x|y|z>``, ``forces/<GROUP>``,
``head/<SIGNAL>``, ``energy/<NAME>``, ``added_mass_kg``, ``hbm/added_mass_kg``,
``added_mass_rel`` (a fraction), ``deleted_mass_kg``, ``timestep_ms``, ``vehicle/x_mm``, ``vehicle/vx``.
Units are pedcert's (DESIGN.md §2); ``channel_unit`` names them.
"""

from __future__ import annotations

import numpy as np

from pedcert.results.case import ENERGY_NAMES, FORCE_GROUPS, HEAD_SIGNALS, CaseResult

_AX = ("x", "y", "z")
_HEAD_UNITS = {"acc_res": "g", "acc_z": "g", "vel_res": "m/s", "vel_rel_res": "m/s"}

#: Conversions to pedcert units at the edges: (unit, kind) -> factor. Length mm, force kN,
#: time ms, energy J, mass kg, velocity m/s, acceleration g.
TO_PEDCERT = {
    "mm": 1.0, "m": 1000.0, "cm": 10.0,
    "kN": 1.0, "N": 1e-3,
    "ms": 1.0, "s": 1000.0,
    "J": 1.0, "kJ": 1000.0, "mJ": 1e-3,
    "kg": 1.0, "t": 1000.0,
    "m/s": 1.0, "mm/ms": 1.0, "km/h": 1 / 3.6,
    "g": 1.0,
    "1": 1.0, "%": 0.01,
}  # fmt: skip
_KIND = {
    "mm": "length", "m": "length", "cm": "length", "kN": "force", "N": "force", "ms": "time", "s": "time",
    "J": "energy", "kJ": "energy", "mJ": "energy", "kg": "mass", "t": "mass", "m/s": "velocity",
    "mm/ms": "velocity", "km/h": "velocity", "g": "acceleration", "1": "ratio", "%": "ratio",
}  # fmt: skip


#: CaseResult attribute -> channel path of the (n,) series that are not in a dict.
_SCALAR_SERIES = (
    ("added_mass_kg", "added_mass_kg"), ("hbm_added_mass_kg", "hbm/added_mass_kg"),
    ("added_mass_rel", "added_mass_rel"), ("deleted_mass_kg", "deleted_mass_kg"),
    ("timestep_ms", "timestep_ms"),
    ("vehicle_x_mm", "vehicle/x_mm"), ("vehicle_vx", "vehicle/vx"),
)  # fmt: skip
_SERIES_ATTR = {p: a for a, p in _SCALAR_SERIES}


def unit_factor(unit: str, expected: str) -> float:
    """Factor that brings a value in ``unit`` to the pedcert unit ``expected``; ValueError otherwise."""
    u = unit.strip()
    if u == expected:
        return 1.0
    if u not in _KIND or _KIND[u] != _KIND.get(expected):
        raise ValueError(f"unit '{unit}' cannot be converted to '{expected}'")
    return TO_PEDCERT[u] / TO_PEDCERT[expected]


def channel_unit(path: str) -> str:
    if path == "time_ms" or path == "timestep_ms":
        return "ms"
    if path.startswith("sensors/") or path == "vehicle/x_mm":
        return "mm"
    if path.startswith("forces/"):
        return "kN"
    if path.startswith("energy/"):
        return "J"
    if path in ("added_mass_kg", "hbm/added_mass_kg", "deleted_mass_kg"):
        return "kg"
    if path == "added_mass_rel":
        return "1"
    if path == "vehicle/vx":
        return "m/s"
    if path.startswith("head/"):
        return _HEAD_UNITS[path[5:]]
    raise ValueError(f"unknown channel '{path}'")


def flatten(cr: CaseResult) -> dict[str, np.ndarray]:
    """Channel path -> (n,) array, time first."""
    out = {"time_ms": np.asarray(cr.time_ms, dtype=float)}
    for name, a in cr.sensors.items():
        a = np.asarray(a, dtype=float)
        for i, ax in enumerate(_AX):
            out[f"sensors/{name}/{ax}"] = a[:, i]
    for grp, d in (("forces", cr.forces), ("head", cr.head), ("energy", cr.energy)):
        for k, v in d.items():
            out[f"{grp}/{k}"] = np.asarray(v, dtype=float)
    for attr, p in _SCALAR_SERIES:
        if getattr(cr, attr) is not None:
            out[p] = np.asarray(getattr(cr, attr), dtype=float)
    return out


def assemble(case: str, channels: dict[str, np.ndarray], where: str) -> CaseResult:
    """Inverse of ``flatten``; a sensor needs x and z (y defaults to 0 when absent)."""
    if "time_ms" not in channels:
        raise ValueError(f"{where}: no time channel")
    cr = CaseResult(case=case, time_ms=channels["time_ms"])
    sensors: dict[str, dict[str, np.ndarray]] = {}
    for p, v in channels.items():
        parts = p.split("/")
        if p == "time_ms":
            continue
        if parts[0] == "sensors" and len(parts) == 3 and parts[2] in _AX:
            sensors.setdefault(parts[1], {})[parts[2]] = v
        elif parts[0] == "forces" and len(parts) == 2:
            cr.forces[parts[1]] = v
        elif parts[0] == "head" and len(parts) == 2 and parts[1] in HEAD_SIGNALS:
            cr.head[parts[1]] = v
        elif parts[0] == "energy" and len(parts) == 2:
            cr.energy[parts[1]] = v
        elif p in _SERIES_ATTR:
            setattr(cr, _SERIES_ATTR[p], v)
        else:
            raise ValueError(f"{where}: unknown channel '{p}'")
    for name, axes in sensors.items():
        if "x" not in axes or "z" not in axes:
            raise ValueError(f"{where}: sensor {name} needs x and z (has {', '.join(sorted(axes))})")
        y = axes.get("y", np.zeros_like(axes["x"]))
        cr.sensors[name] = np.column_stack([axes["x"], y, axes["z"]])
    return cr


KNOWN_GROUPS = set(FORCE_GROUPS)
KNOWN_ENERGIES = set(ENERGY_NAMES)
