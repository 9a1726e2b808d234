"""Loaders of the generic-vehicle tables in reference_data/gv/ (thesis appendix B, table 5).

Every loader validates what it reads (all curves and parameters present, finite numbers, units,
plausible ranges) and raises ValueError naming the file, line and field on bad input.
"""

from __future__ import annotations

import ast
import csv
import itertools
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from pedcert.data import reference_file
from pedcert.vehicles import SHAPES

GV_DIR = "gv"
#: The ten midsection curves in contour order from the ground up (thesis Fig. 11).
CURVES = ("sp1", "sp2", "bp1", "bp2", "bp3", "grl", "bl1", "bl2", "bnt", "wsh")
#: The fourteen parameters of each curve (thesis 2.5.1): start Ld / end Tr, midsection M x, z,
#: tangent t (x-z plane), top-view tangent u at M, edge point E x, y and its top-view tangent u.
CURVE_PARAMS = tuple(f"{end}{p}" for end in ("Ld", "Tr") for p in ("Mx", "Mz", "Mt", "Mu", "Ex", "Ey", "Eu"))
#: Deformable regions (table B-6 columns) and the curves that form them (Fig. 11 / B-1).
REGIONS = ("spoiler", "bumper", "grill", "bonnet_lead", "bonnet")
REGION_CURVES = {
    "spoiler": ("sp1", "sp2"),
    "bumper": ("bp1", "bp2", "bp3"),
    "grill": ("grl",),
    "bonnet_lead": ("bl1", "bl2"),
    "bonnet": ("bnt",),
}
BEZIER_FILES = {
    "FCR": ("table_b2_bezier_fcr.csv", "Table B-2"),
    "MPV": ("table_b3_bezier_mpv.csv", "Table B-3"),
    "RDS": ("table_b4_bezier_rds.csv", "Table B-4"),
    "SUV": ("table_b5_bezier_suv.csv", "Table B-5"),
}
B1_ROWS = {
    "LBRH": "mm",
    "UBRH": "mm",
    "bleh": "mm",
    "LSRH": "mm",
    "bmplead": "mm",
    "A4Bx": "mm",
    "width": "mm",
    "m": "kg",
}
B6_ROWS = {
    "RO": "kg/mm3",
    "TH": "mm",
    "RTH": "mm",
    "FTH": "mm",
    "STH": "mm",
    "MT": "-",
    "T1": "GPa",
    "T2": "GPa",
    "T3": "GPa",
    "E1": "-",
    "E2": "-",
    "AB": "-",
    "OF": "mm",
    "OF_RDS": "mm",
}
#: B-6 rows that may hold empty cells ("-" in the thesis: layer absent / not printed).
B6_OPTIONAL = ("RTH", "FTH", "STH", "MT")


def _read_csv(path: Path) -> list[tuple[int, dict[str, str]]]:
    """Rows of a '#'-commented CSV as (line number, {column: text})."""
    rows: list[tuple[int, dict[str, str]]] = []
    header: list[str] | None = None
    with open(path, newline="") as fh:
        for lineno, line in enumerate(fh, start=1):
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            cells = next(csv.reader([line]))
            if header is None:
                header = [c.strip() for c in cells]
                continue
            if len(cells) != len(header):
                raise ValueError(f"{path}:{lineno}: {len(cells)} cells, header has {len(header)}")
            rows.append((lineno, dict(zip(header, (c.strip() for c in cells), strict=True))))
    if header is None:
        raise ValueError(f"{path}: no header line")
    return rows


def _number(path: Path, lineno: int, field: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"{path}:{lineno}: field {field}: expected a number, got '{text}'") from None
    if not math.isfinite(value):
        raise ValueError(f"{path}:{lineno}: field {field}: not finite ({text})")
    return value


# ------------------------------------------------------------------------------------- B-2..B-5
@dataclass(frozen=True)
class CurveParams:
    """The fourteen table parameters of one midsection curve (mm, degrees)."""

    name: str
    values: dict[str, float]

    def __getitem__(self, key: str) -> float:
        return self.values[key]


@dataclass(frozen=True)
class BezierTable:
    """Table B-2..B-5 of one shape: curve name -> parameters."""

    shape: str
    source: str
    curves: dict[str, CurveParams]

    def param(self, name: str) -> float:
        """A parameter by its full thesis name, e.g. 'bp2LdMz' or 'bntTrMt'."""
        curve, key = name[:3], name[3:]
        if curve not in self.curves or key not in CURVE_PARAMS:
            raise KeyError(f"unknown Bezier parameter '{name}' (curves {', '.join(CURVES)})")
        return self.curves[curve][key]


def load_bezier(shape: str, path: Path | None = None) -> BezierTable:
    """Table B-2..B-5 for `shape`; validates every curve and parameter and the contour chain."""
    shape = shape.upper()
    if shape not in BEZIER_FILES:
        raise ValueError(f"unknown vehicle shape '{shape}'; expected one of {', '.join(SHAPES)}")
    fname, source = BEZIER_FILES[shape]
    path = path or reference_file(GV_DIR, fname)
    rows = _read_csv(path)
    values: dict[str, dict[str, float]] = {c: {} for c in CURVES}
    seen: set[str] = set()
    for lineno, row in rows:
        pname = row.get("parameter", "")
        if pname not in CURVE_PARAMS:
            raise ValueError(f"{path}:{lineno}: unknown parameter '{pname}'")
        if pname in seen:
            raise ValueError(f"{path}:{lineno}: parameter '{pname}' given twice")
        seen.add(pname)
        for curve in CURVES:
            if curve not in row:
                raise ValueError(f"{path}: column for curve '{curve}' is missing")
            values[curve][pname] = _number(path, lineno, f"{pname}/{curve}", row[curve])
    missing = [p for p in CURVE_PARAMS if p not in seen]
    if missing:
        raise ValueError(f"{path}: parameters missing: {', '.join(missing)}")
    curves = {c: CurveParams(c, values[c]) for c in CURVES}
    _check_bezier(path, curves)
    return BezierTable(shape, source, curves)


def _check_bezier(path: Path, curves: dict[str, CurveParams]) -> None:
    for c, p in curves.items():
        for end in ("Ld", "Tr"):
            if not -2500.0 <= p[f"{end}Mx"] <= 0.0 or not -2500.0 <= p[f"{end}Ex"] <= 0.0:
                raise ValueError(f"{path}: {c}{end}Mx/Ex must lie in [-2500, 0] mm (x = 0 foremost)")
            if not 0.0 < p[f"{end}Mz"] < 2500.0:
                raise ValueError(f"{path}: {c}{end}Mz must lie in (0, 2500) mm above ground")
            if not 0.0 < p[f"{end}Ey"] < 1500.0:
                raise ValueError(f"{path}: {c}{end}Ey must lie in (0, 1500) mm (half width)")
            for a in ("Mt", "Mu", "Eu"):
                if not -180.0 <= p[f"{end}{a}"] <= 180.0:
                    raise ValueError(f"{path}: {c}{end}{a} must be an angle in [-180, 180] degrees")
    # The front contour sp1 ... bnt is one chain: each curve starts where the previous ends,
    # in the midsection and at the edge (the windshield starts separately, under the bonnet).
    chain = CURVES[:-1]
    for a, b in itertools.pairwise(chain):
        for key in ("Mx", "Mz", "Ex", "Ey"):
            if abs(curves[a][f"Tr{key}"] - curves[b][f"Ld{key}"]) > 0.05:
                raise ValueError(
                    f"{path}: {a}Tr{key} = {curves[a][f'Tr{key}']} but {b}Ld{key} = "
                    f"{curves[b][f'Ld{key}']}; the contour must be continuous"
                )


# ------------------------------------------------------------------------------------------ B-1
@dataclass(frozen=True)
class MainDimensions:
    """Table B-1 for one shape (mm, kg)."""

    shape: str
    LBRH: float
    UBRH: float
    bleh: float
    LSRH: float
    bmplead: float
    A4Bx: float
    width: float
    m: float

    def as_dict(self) -> dict[str, float]:
        return {k: getattr(self, k) for k in B1_ROWS}


def load_b1(path: Path | None = None) -> dict[str, MainDimensions]:
    """Table B-1: shape -> main dimensions and mass."""
    path = path or reference_file(GV_DIR, "table_b1_main_dimensions.csv")
    rows = _read_csv(path)
    got: dict[str, dict[str, float]] = {s: {} for s in SHAPES}
    for lineno, row in rows:
        name = row.get("parameter", "")
        if name not in B1_ROWS:
            raise ValueError(f"{path}:{lineno}: unknown parameter '{name}'")
        if row.get("unit") != B1_ROWS[name]:
            raise ValueError(f"{path}:{lineno}: {name}: unit '{row.get('unit')}', expected {B1_ROWS[name]}")
        for s in SHAPES:
            if s not in row:
                raise ValueError(f"{path}: column '{s}' is missing")
            v = _number(path, lineno, f"{name}/{s}", row[s])
            lo, hi = (500.0, 5000.0) if name == "m" else (0.0, 3000.0)
            if not lo < v < hi:
                raise ValueError(f"{path}:{lineno}: {name}/{s} = {v} outside ({lo}, {hi}) {B1_ROWS[name]}")
            got[s][name] = v
    for s in SHAPES:
        missing = [k for k in B1_ROWS if k not in got[s]]
        if missing:
            raise ValueError(f"{path}: rows missing: {', '.join(missing)}")
    return {s: MainDimensions(s, **got[s]) for s in SHAPES}


# ------------------------------------------------------------------------------------------ B-6
@dataclass(frozen=True)
class RegionMaterial:
    """Table B-6, one region. Stiffnesses GPa, density kg/mm^3, lengths mm; None = absent."""

    region: str
    RO: float
    TH: float
    RTH: float | None
    FTH: float | None
    STH: float | None
    MT: int | None
    T1: float
    T2: float
    T3: float
    E1: float
    E2: float
    AB: float
    OF: float
    OF_RDS: float

    def offset(self, shape: str) -> float:
        """Foam depth OF (mm) for `shape` (the bonnet of RDS has 64 mm)."""
        return self.OF_RDS if shape.upper() == "RDS" else self.OF


def load_b6(path: Path | None = None) -> dict[str, RegionMaterial]:
    """Table B-6: region -> material parameters."""
    path = path or reference_file(GV_DIR, "table_b6_materials.csv")
    rows = _read_csv(path)
    got: dict[str, dict[str, float | None]] = {r: {} for r in REGIONS}
    for lineno, row in rows:
        name = row.get("parameter", "")
        if name not in B6_ROWS:
            raise ValueError(f"{path}:{lineno}: unknown parameter '{name}'")
        if row.get("unit") != B6_ROWS[name]:
            raise ValueError(f"{path}:{lineno}: {name}: unit '{row.get('unit')}', expected {B6_ROWS[name]}")
        for r in REGIONS:
            if r not in row:
                raise ValueError(f"{path}: column '{r}' is missing")
            text = row[r]
            if text == "":
                if name not in B6_OPTIONAL:
                    raise ValueError(f"{path}:{lineno}: {name}/{r} is empty; a value is required")
                got[r][name] = None
                continue
            v = _number(path, lineno, f"{name}/{r}", text)
            if v < 0.0 or (name in ("TH", "OF", "OF_RDS", "RO", "T1") and v <= 0.0):
                raise ValueError(f"{path}:{lineno}: {name}/{r} = {v} must be positive")
            if name in ("E1", "E2", "AB") and not v < 1.0:
                raise ValueError(f"{path}:{lineno}: {name}/{r} = {v} must be a fraction below 1")
            if name == "RO" and v > 1e-5:
                raise ValueError(f"{path}:{lineno}: RO/{r} = {v} kg/mm^3 is denser than steel")
            got[r][name] = v
    out = {}
    for r in REGIONS:
        missing = [k for k in B6_ROWS if k not in got[r]]
        if missing:
            raise ValueError(f"{path}: rows missing: {', '.join(missing)}")
        d = got[r]
        if not d["E1"] < d["E2"]:
            raise ValueError(f"{path}: {r}: E1 = {d['E1']} must be below E2 = {d['E2']}")
        d["MT"] = None if d["MT"] is None else int(d["MT"])
        out[r] = RegionMaterial(r, **d)
    return out


# ------------------------------------------------------------------------ interface / assumptions
@dataclass(frozen=True)
class InterfaceMaterial:
    """Elastic-plastic interface material (GPa, kg/mm^3); values are pedcert assumptions."""

    mid: int
    name: str
    E: float
    nu: float
    rho: float
    yield_stress: float
    etan: float
    assumption: bool


def _load_toml(path: Path) -> dict:
    with open(path, "rb") as fh:
        try:
            return tomllib.load(fh)
        except tomllib.TOMLDecodeError as err:
            raise ValueError(f"{path}: not valid TOML: {err}") from None


def load_interface_materials(path: Path | None = None) -> dict[int, InterfaceMaterial]:
    """interface_materials.toml: material ID (table B-6 MT) -> properties."""
    path = path or reference_file(GV_DIR, "interface_materials.toml")
    data = _load_toml(path).get("material", {})
    out = {}
    for key, m in data.items():
        try:
            mid = int(key)
            mat = InterfaceMaterial(
                mid,
                str(m["name"]),
                float(m["E"]),
                float(m["nu"]),
                float(m["rho"]),
                float(m["yield"]),
                float(m["etan"]),
                bool(m["assumption"]),
            )
        except (KeyError, ValueError, TypeError) as err:
            raise ValueError(f"{path}: [material.{key}]: missing or bad field ({err})") from None
        if not (
            0 < mat.E < 1000
            and 0 <= mat.nu < 0.5
            and 1e-7 < mat.rho < 2e-5
            and 0 < mat.yield_stress < mat.E
            and 0 <= mat.etan < mat.E
        ):
            raise ValueError(f"{path}: [material.{key}]: values outside physical ranges (GPa, kg/mm^3)")
        out[mid] = mat
    for mid in (9900004, 9900002):
        if mid not in out:
            raise ValueError(f"{path}: material {mid} (table B-6 MT) is missing")
    return out


def load_assumptions(path: Path | None = None) -> dict:
    """pedcert_assumptions.toml (choices where the thesis gives no number)."""
    path = path or reference_file(GV_DIR, "pedcert_assumptions.toml")
    data = _load_toml(path)
    need = {
        "rigid": ("shell_thickness_mm", "E", "nu", "rho"),
        "roof": ("length_mm",),
        "mesh": ("element_size_mm", "direction_smoothing_mm"),
        "impactor": ("initial_gap_mm",),
    }
    for section, keys in need.items():
        for k in keys:
            if k not in data.get(section, {}):
                raise ValueError(f"{path}: [{section}] {k} is missing")
            if not float(data[section][k]) > 0.0:
                raise ValueError(f"{path}: [{section}] {k} must be positive")
    areas = data.get("foam", {}).get("sri_areas")
    if not isinstance(areas, list) or not all(isinstance(a, str) for a in areas):
        raise ValueError(f"{path}: [foam] sri_areas must be a list of area names")
    unknown = sorted(set(areas) - set(REGIONS))
    if unknown:
        raise ValueError(
            f"{path}: [foam] sri_areas: unknown area(s) {', '.join(unknown)}; expected {', '.join(REGIONS)}"
        )
    return data


# ---------------------------------------------------------------------------------------- table 5
@dataclass(frozen=True)
class ImpactorCaseSpec:
    """One row of table 5 as printed: coordinate expressions of Bezier parameter names."""

    id: int
    region: str
    x: str
    y: str
    z: str
    angle_deg: str


@dataclass(frozen=True)
class ImpactorSpec:
    """The rigid cylinder of section 2.5.2 (kg, mm, m/s = mm/ms)."""

    mass: float
    diameter: float
    length: float
    speed: float
    friction: float
    deflection_step: float


def _check_expr(path: Path, where: str, expr: str) -> None:
    """Allow only numbers, parameter names, + - * / and parentheses."""
    try:
        tree = ast.parse(expr, mode="eval")
    except SyntaxError:
        raise ValueError(f"{path}: {where}: '{expr}' is not an expression") from None
    for node in ast.walk(tree):
        ok = isinstance(
            node,
            ast.Expression
            | ast.BinOp
            | ast.UnaryOp
            | ast.Constant
            | ast.Name
            | ast.Add
            | ast.Sub
            | ast.Mult
            | ast.Div
            | ast.USub
            | ast.UAdd
            | ast.Load,
        )
        if not ok or (isinstance(node, ast.Constant) and not isinstance(node.value, int | float)):
            raise ValueError(f"{path}: {where}: '{expr}' uses a construct other than + - * / ( )")
        if isinstance(node, ast.Name) and (node.id[:3] not in CURVES or node.id[3:] not in CURVE_PARAMS):
            raise ValueError(f"{path}: {where}: '{node.id}' is not a Bezier parameter name")


def evaluate(expr: str, table: BezierTable) -> float:
    """Value of a table-5 expression for one shape (the expression was checked on load)."""

    def ev(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant):
            return float(node.value)
        if isinstance(node, ast.Name):
            return table.param(node.id)
        if isinstance(node, ast.UnaryOp):
            v = ev(node.operand)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.BinOp):
            a, b = ev(node.left), ev(node.right)
            ops = {ast.Add: a + b, ast.Sub: a - b, ast.Mult: a * b}
            if isinstance(node.op, ast.Div):
                return a / b
            return ops[type(node.op)]
        raise ValueError(f"unsupported expression '{expr}'")

    return ev(ast.parse(expr, mode="eval"))


def load_table5(path: Path | None = None) -> tuple[ImpactorSpec, list[ImpactorCaseSpec]]:
    """Table 5: the impactor and the eight load cases."""
    path = path or reference_file(GV_DIR, "table5_impactor_cases.toml")
    data = _load_toml(path)
    try:
        imp = data["impactor"]
        spec = ImpactorSpec(
            float(imp["mass_kg"]),
            float(imp["diameter_mm"]),
            float(imp["length_mm"]),
            float(imp["speed_m_per_s"]),
            float(imp["friction"]),
            float(imp["deflection_step_mm"]),
        )
    except (KeyError, ValueError, TypeError) as err:
        raise ValueError(f"{path}: [impactor]: missing or bad field ({err})") from None
    if min(spec.mass, spec.diameter, spec.length, spec.speed, spec.deflection_step) <= 0:
        raise ValueError(f"{path}: [impactor]: mass, size, speed and step must be positive")
    cases = []
    for i, c in enumerate(data.get("case", []), start=1):
        try:
            case = ImpactorCaseSpec(
                int(c["id"]), str(c["region"]), str(c["x"]), str(c["y"]), str(c["z"]), str(c["angle_deg"])
            )
        except KeyError as err:
            raise ValueError(f"{path}: [[case]] number {i}: field {err} is missing") from None
        if case.region not in REGIONS:
            raise ValueError(
                f"{path}: case {case.id}: region '{case.region}' not one of {', '.join(REGIONS)}"
            )
        for f in ("x", "y", "z", "angle_deg"):
            _check_expr(path, f"case {case.id} {f}", getattr(case, f))
        cases.append(case)
    if [c.id for c in cases] != list(range(1, 9)):
        raise ValueError(f"{path}: expected cases 1..8 in order, got {[c.id for c in cases]}")
    return spec, cases


# ------------------------------------------------------------------------- thesis impactor medians
@dataclass(frozen=True)
class ThesisMedians:
    """What the thesis text gives of the impactor cases' median curves (thesis_impactor_medians.toml).

    ``max_deflection``: (shape, case) -> (median maximum deflection mm, thesis section); ``figures``:
    case -> the thesis figures that hold its median curve and corridor (missing from the text)."""

    max_deflection: dict[tuple[str, int], tuple[float, str]]
    figures: dict[int, str]
    source: str

    def median_max_deflection(self, shape: str, case_id: int) -> tuple[float, str] | None:
        return self.max_deflection.get((shape, case_id))


def load_thesis_medians(path: Path | None = None) -> ThesisMedians:
    """thesis_impactor_medians.toml, checked: known shapes, cases 1-8, positive values, figures for 1-8."""
    path = path or reference_file(GV_DIR, "thesis_impactor_medians.toml")
    data = _load_toml(path)
    out: dict[tuple[str, int], tuple[float, str]] = {}
    for i, row in enumerate(data.get("median_max_deflection", []), start=1):
        where = f"{path}: [[median_max_deflection]] number {i}"
        try:
            cases, shapes = [int(c) for c in row["cases"]], [str(s) for s in row["shapes"]]
            value, section = float(row["value_mm"]), str(row["where"])
        except (KeyError, TypeError, ValueError) as err:
            raise ValueError(
                f"{where}: missing or bad field ({err}); expected cases, shapes, value_mm, where"
            ) from None
        bad = [s for s in shapes if s not in SHAPES] + [str(c) for c in cases if not 1 <= c <= 8]
        if bad or not math.isfinite(value) or value <= 0:
            raise ValueError(
                f"{where}: expected shapes of {', '.join(SHAPES)}, cases 1-8 and a positive value_mm; "
                f"got {', '.join(bad) or value}"
            )
        for shape, case in itertools.product(shapes, cases):
            if (shape, case) in out:
                raise ValueError(f"{where}: {shape} case {case} is given twice")
            out[shape, case] = (value, section)
    figures = {int(k): str(v) for k, v in data.get("figures", {}).items()}
    if sorted(figures) != list(range(1, 9)):
        raise ValueError(f"{path}: [figures]: expected keys 1 to 8, got {sorted(figures)}")
    return ThesisMedians(out, figures, str(data.get("source", "")))
