"""The mapping file: which LS-DYNA entities are pedcert's sensors, force groups and vehicle.

A TOML file (``pedcert map template`` writes a commented example, ``TEMPLATE`` below).
Every error names the file, the key and what was expected.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from pedcert.results.case import FORCE_GROUPS, SENSOR_NAMES
from pedcert.results.errors import ResultsInputError
from pedcert.units import UNIT_SYSTEMS, UnitSystem

#: Needed by the checks (HIT needs C and H, corridors need HC/T12/AC and HBM_GV); the rest optional.
REQUIRED_SENSORS = ("HC", "T12", "AC")
REQUIRED_FORCES = ("HBM_GV", "HEAD_GV")
#: C is the first lower-extremity-bumper force (thesis 2.4.2): LEGS_BUMPER, or one of the rule
#: set's fallbacks (HBM_BUMPER only with ARMS_GV mapped and zero up to C).
C_FORCES = ("LEGS_BUMPER", "STRUCK_LEG_BUMPER", "STRUCK_LEG_GV", "HBM_BUMPER")
SIDES = ("slave", "master")
COMBINE = ("vector", "resultants")
_TOP_KEYS = {"units", "case", "source", "sensors", "forces", "vehicle", "energy", "added_mass", "cases"}


@dataclass(frozen=True)
class SensorMap:
    """A sensor as the weighted average of nodes (one node: weight 1)."""

    nodes: tuple[int, ...]
    weights: tuple[float, ...]


@dataclass(frozen=True)
class ForceTerm:
    interface: int
    side: str  # "slave" | "master"
    sign: float = 1.0


@dataclass(frozen=True)
class ForceGroup:
    """``vector``: resultant of the signed sum of force vectors; ``resultants``: sum of resultants."""

    terms: tuple[ForceTerm, ...]
    combine: str = "vector"


@dataclass
class Mapping:
    path: Path
    units: UnitSystem
    sensors: dict[str, SensorMap]
    forces: dict[str, ForceGroup]
    vehicle_node: int | None = None
    vehicle_part: int | None = None
    contact_energy: str = "glstat"  # "glstat" (sliding interface energy) or "sleout" (total)
    hbm_parts: tuple[int, ...] = ()
    added_mass: str = "glstat"  # "glstat", "matsum" (sum of +mass over hbm_parts) or "none"
    model_mass_kg: float | None = None
    cases: dict[str, str] = field(default_factory=dict)  # load case -> run directory
    case: str | None = None
    source: str = "auto"  # "auto", "ascii", "binout"


def case_names() -> tuple[str, ...]:
    from pedcert.loadcase.cases import all_cases

    return tuple(c.name for c in all_cases())


class _Err:
    def __init__(self, path: Path):
        self.path = path

    def __call__(self, key: str, expected: str, got=None) -> ResultsInputError:
        tail = f", got {got!r}" if got is not None else ""
        return ResultsInputError(self.path, f"{key}: expected {expected}{tail}")


def _int_id(err, key, v) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v <= 0:
        raise err(key, "a positive integer ID", v)
    return v


def _sensor(err, name, v) -> SensorMap:
    key = f"[sensors] {name}"
    if isinstance(v, int) and not isinstance(v, bool):
        return SensorMap((_int_id(err, key, v),), (1.0,))
    if isinstance(v, dict):
        extra = set(v) - {"nodes", "weights"}
        if extra:
            raise err(key, "only 'nodes' and 'weights'", sorted(extra)[0])
        nodes = v.get("nodes")
        if not isinstance(nodes, list) or not nodes:
            raise err(f"{key}.nodes", "a non-empty list of node IDs", nodes)
        ids = tuple(_int_id(err, f"{key}.nodes", n) for n in nodes)
        weights = v.get("weights", [1.0] * len(ids))
        if not isinstance(weights, list) or len(weights) != len(ids):
            raise err(f"{key}.weights", f"a list of {len(ids)} numbers (one per node)", weights)
        if (
            any(isinstance(w, bool) or not isinstance(w, int | float) or w < 0 for w in weights)
            or sum(weights) <= 0
        ):
            raise err(f"{key}.weights", "non-negative numbers with a positive sum", weights)
        return SensorMap(ids, tuple(float(w) for w in weights))
    raise err(key, "a node ID or {nodes = [...], weights = [...]}", v)


def _term(err, key, v) -> ForceTerm:
    if not isinstance(v, dict):
        raise err(key, '{id = N, side = "slave"|"master"[, sign = -1]}', v)
    extra = set(v) - {"id", "side", "sign"}
    if extra:
        raise err(key, "only 'id', 'side' and 'sign'", sorted(extra)[0])
    if "id" not in v:
        raise err(key, "an 'id' (contact interface ID)")
    side = v.get("side", "slave")
    if side not in SIDES:
        raise err(f"{key}.side", '"slave" or "master"', side)
    sign = v.get("sign", 1)
    if sign not in (1, -1) or isinstance(sign, bool):
        raise err(f"{key}.sign", "1 or -1", sign)
    return ForceTerm(_int_id(err, f"{key}.id", v["id"]), side, float(sign))


def _group(err, name, v) -> ForceGroup:
    key = f"[forces] {name}"
    combine = "vector"
    if isinstance(v, dict):
        extra = set(v) - {"terms", "combine"}
        if extra:
            raise err(key, "only 'terms' and 'combine'", sorted(extra)[0])
        combine = v.get("combine", "vector")
        if combine not in COMBINE:
            raise err(f"{key}.combine", '"vector" or "resultants"', combine)
        v = v.get("terms")
    if not isinstance(v, list) or not v:
        raise err(key, "a non-empty list of {id = N, side = ...} (or {terms = [...], combine = ...})", v)
    return ForceGroup(tuple(_term(err, f"{key}[{i}]", t) for i, t in enumerate(v)), combine)


def _table(err, doc, name) -> dict:
    t = doc.get(name, {})
    if not isinstance(t, dict):
        raise err(f"[{name}]", "a table", t)
    return t


def load_mapping(path: Path) -> Mapping:
    """Read and validate a mapping file."""
    path = Path(path)
    err = _Err(path)
    try:
        with open(path, "rb") as fh:
            doc = tomllib.load(fh)
    except OSError as exc:
        raise ResultsInputError(path, f"mapping file cannot be read: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ResultsInputError(path, f"not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ResultsInputError(
            path, f"not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at offset {exc.start})"
        ) from None
    unknown = set(doc) - _TOP_KEYS
    if unknown:
        raise err(sorted(unknown)[0], f"one of the keys {', '.join(sorted(_TOP_KEYS))}")

    units_name = doc.get("units", "mm-ms-kg")
    if units_name not in UNIT_SYSTEMS:
        raise err("units", " or ".join(f'"{u}"' for u in UNIT_SYSTEMS), units_name)

    sensors_doc = _table(err, doc, "sensors")
    bad = [k for k in sensors_doc if k not in SENSOR_NAMES]
    if bad:
        raise err(f"[sensors] {bad[0]}", f"a sensor name, one of {', '.join(SENSOR_NAMES)}")
    missing = [s for s in REQUIRED_SENSORS if s not in sensors_doc]
    if missing:
        raise err(f"[sensors] {missing[0]}", "a node ID (needed by the trajectory corridors)")
    sensors = {k: _sensor(err, k, v) for k, v in sensors_doc.items()}

    forces_doc = _table(err, doc, "forces")
    bad = [k for k in forces_doc if k not in FORCE_GROUPS]
    if bad:
        raise err(f"[forces] {bad[0]}", f"a force group, one of {', '.join(FORCE_GROUPS)}")
    missing = [g for g in REQUIRED_FORCES if g not in forces_doc]
    if missing:
        raise err(f"[forces] {missing[0]}", "contact interface terms (needed for H and the force corridor)")
    if not any(g in forces_doc for g in C_FORCES):
        raise err(
            "[forces] LEGS_BUMPER (or STRUCK_LEG_BUMPER, STRUCK_LEG_GV, HBM_BUMPER)",
            "contact interface terms (C: lower extremities against the bumper)",
        )
    forces = {k: _group(err, k, v) for k, v in forces_doc.items()}

    veh = _table(err, doc, "vehicle")
    if set(veh) - {"node", "part"} or len(veh) != 1:
        raise err(
            "[vehicle]",
            "exactly one of 'node' (a node of the vehicle in nodout) or 'part' (matsum)",
            veh or None,
        )
    vehicle_node = _int_id(err, "[vehicle] node", veh["node"]) if "node" in veh else None
    vehicle_part = _int_id(err, "[vehicle] part", veh["part"]) if "part" in veh else None

    energy = _table(err, doc, "energy")
    if set(energy) - {"contact", "hbm_parts"}:
        raise err(f"[energy] {sorted(set(energy) - {'contact', 'hbm_parts'})[0]}", "'contact' or 'hbm_parts'")
    contact = energy.get("contact", "glstat")
    if contact not in ("glstat", "sleout"):
        raise err("[energy] contact", '"glstat" or "sleout"', contact)
    parts = energy.get("hbm_parts", [])
    if not isinstance(parts, list):
        raise err("[energy] hbm_parts", "a list of part IDs", parts)
    hbm_parts = tuple(_int_id(err, "[energy] hbm_parts", p) for p in parts)

    am = _table(err, doc, "added_mass")
    if set(am) - {"source", "model_mass_kg"}:
        raise err(
            f"[added_mass] {sorted(set(am) - {'source', 'model_mass_kg'})[0]}", "'source' or 'model_mass_kg'"
        )
    am_source = am.get("source", "glstat")
    if am_source not in ("glstat", "matsum", "none"):
        raise err("[added_mass] source", '"glstat", "matsum" or "none"', am_source)
    if am_source == "matsum" and not hbm_parts:
        raise err("[energy] hbm_parts", 'the HBM part IDs (needed by [added_mass] source = "matsum")')
    mm = am.get("model_mass_kg")
    if mm is not None and (isinstance(mm, bool) or not isinstance(mm, int | float) or mm <= 0):
        raise err("[added_mass] model_mass_kg", "a positive mass in kg", mm)

    names = case_names()
    cases_doc = _table(err, doc, "cases")
    for k, v in cases_doc.items():
        if k not in names:
            raise err(f"[cases] {k}", f"a load case name, one of {', '.join(names)}")
        if not isinstance(v, str) or not v:
            raise err(f"[cases] {k}", "a run directory name (relative to the results folder)", v)
    case = doc.get("case")
    if case is not None and case not in names:
        raise err("case", f"a load case name, one of {', '.join(names)}", case)
    source = doc.get("source", "auto")
    if source not in ("auto", "ascii", "binout"):
        raise err("source", '"auto", "ascii" or "binout"', source)

    return Mapping(
        path=path,
        units=UNIT_SYSTEMS[units_name],
        sensors=sensors,
        forces=forces,
        vehicle_node=vehicle_node,
        vehicle_part=vehicle_part,
        contact_energy=contact,
        hbm_parts=hbm_parts,
        added_mass=am_source,
        model_mass_kg=float(mm) if mm is not None else None,
        cases=dict(cases_doc),
        case=case,
        source=source,
    )


def case_in_name(name: str) -> str | None:
    """The one load case a directory name refers to ('thums_FCR40_v2' -> 'FCR40'), else None."""
    found = set()
    for c in case_names():
        veh, speed = c[:3], c[3:]
        if re.search(rf"(?<![a-z]){veh.lower()}[-_ ]?{speed}(?!\d)", name.lower()):
            found.add(c)
    return found.pop() if len(found) == 1 else None


TEMPLATE = """\
# pedcert mapping file: which entities of an LS-DYNA model are the TB 024 harmonised outputs.
# Used by `pedcert check RESULTS --from lsdyna --map THIS.toml [--case FCR40]`.
# RESULTS is one run directory (nodout, rcforc, glstat, matsum, sleout, or binout*) or a
# folder with one run directory per load case (named like FCR40 or listed in [cases]).

# Unit system of the deck: "mm-ms-kg" (default, pedcert's own), "mm-s-t" or "m-s-kg".
units = "mm-ms-kg"

# Which files to read: "auto" (ASCII nodout + rcforc if present, else binout), "ascii", "binout".
source = "auto"

# Load case of a single run directory (else --case, or the directory name).
# case = "FCR40"

[sensors]
# Node IDs written to nodout (*DATABASE_HISTORY_NODE). HC, T12 and AC are required.
# Definitions: thesis appendix C-1. A sensor may be the weighted average of several nodes:
#   T8 = { nodes = [89000101, 89000102], weights = [0.5, 0.5] }
HC  = 89000001   # head centre of gravity
C7  = 89000002   # 7th cervical vertebra
T8  = 89000003   # 8th thoracic vertebra
T12 = 89000004   # 12th thoracic vertebra
AC  = 89000005   # acetabulum centre
KR  = 89000006   # right knee
KL  = 89000007   # left knee
MR  = 89000008   # right malleolus
ML  = 89000009   # left malleolus

[forces]
# Each group is a list of contact interfaces in rcforc (*CONTACT_..._ID, *DATABASE_RCFORC)
# with the side whose resultant is used. Default rule: the resultant of the vector sum of
# the terms; `sign = -1` flips a term (e.g. a master side). Write
#   NAME = { terms = [...], combine = "resultants" }
# to add the resultants instead. HBM_GV and HEAD_GV are required, and LEGS_BUMPER: C (t = 0)
# is the first non-zero force between the lower extremities (both legs) and the bumper
# (thesis 2.4.2). Without it C falls back to STRUCK_LEG_BUMPER, STRUCK_LEG_GV, then HBM_BUMPER;
# HBM_BUMPER includes the arms, so it defines C only with ARMS_GV mapped and zero until then.
HBM_GV        = [{ id = 1, side = "slave" }]
HEAD_GV       = [{ id = 2, side = "slave" }]
ARMS_GV       = [{ id = 3, side = "slave" }]
STRUCK_LEG_GV = [{ id = 4, side = "slave" }]   # struck-side (right) leg against the vehicle
HBM_BUMPER    = [{ id = 5, side = "slave" }]
HBM_BONNET    = [{ id = 6, side = "slave" }]
LEGS_BUMPER   = [{ id = 7, side = "slave" }]   # both legs against the bumper: defines C

[vehicle]
# Reference for the moving vehicle frame (sensor x minus vehicle x displacement):
# a node of the rigid vehicle in nodout, or a rigid vehicle part in matsum (x-rbv).
node = 90000001
# part = 9000

[energy]
# Global energies come from glstat. Contact energy: "glstat" (sliding interface energy)
# or "sleout" (total interface energy).
contact = "glstat"
# HBM part IDs in matsum (optional): per-part energies and the "matsum" added-mass source.
# hbm_parts = [1, 2, 3]

[added_mass]
# "glstat" (added mass of the whole model), "matsum" (sum of +mass over hbm_parts) or "none".
source = "glstat"
# Mass of the HBM, kg, for the added-mass share (quality criterion, thesis 2.2.5).
# model_mass_kg = 77.0

[cases]
# Run directory of each load case, relative to the results folder (optional when the
# directories are named after the cases).
# FCR30 = "run_fcr30"
# SUV50 = "run_suv50"
"""
