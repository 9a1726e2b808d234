"""The CSV result template: one file per case, one column per channel, time in ms.

File ``<CASE>.csv`` (UTF-8). Leading ``#`` lines carry the case's scalars as ``# key: value``
(``case``, ``time_base`` = c | raw, ``c_ms``, ``h_ms``, ``hit_ms``, ``hivel`` (m/s),
``wad_mm``, ``model_mass_kg``, ``status``, ``message``). Then one header row and one row
per sample. Column names carry their unit so mistakes are visible:

    time_ms, <SENSOR>_x_mm, <SENSOR>_y_mm, <SENSOR>_z_mm (y optional, 0 when absent),
    force_<GROUP>_kN, head_acc_res_g, head_acc_z_g, head_vel_res_mps, head_vel_rel_res_mps,
    energy_<NAME>_J, added_mass_kg, hbm_added_mass_kg, added_mass_rel (a fraction), deleted_mass_kg,
    timestep_ms, vehicle_x_mm, vehicle_vx_mps

Forces: force_LEGS_BUMPER_kN (lower extremities against the bumper) is the channel that defines
C (thesis 2.4.2); STRUCK_LEG_BUMPER, STRUCK_LEG_GV and HBM_BUMPER are the rule set's fallbacks.

Empty cells are read as NaN (and reported by the checks). A folder of such files is a
result set; ``write_csv_set`` writes the template from any ResultSet.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from pedcert.results.case import CaseResult, ResultSet
from pedcert.results.channels import assemble, flatten

_SUFFIX = {"mm": "mm", "kN": "kN", "g": "g", "m/s": "mps", "J": "J", "kg": "kg", "ms": "ms"}
_SCALARS = ("c_ms", "h_ms", "hit_ms", "hivel", "wad_mm", "model_mass_kg")


def _column(path: str) -> str:
    p = path.split("/")
    if path in ("time_ms", "added_mass_kg", "timestep_ms", "added_mass_rel", "deleted_mass_kg"):
        return path
    if path == "hbm/added_mass_kg":
        return "hbm_added_mass_kg"
    if p[0] == "sensors":
        return f"{p[1]}_{p[2]}_mm"
    if p[0] == "forces":
        return f"force_{p[1]}_kN"
    if p[0] == "head":
        return f"head_{p[1]}_{'g' if p[1].startswith('acc') else 'mps'}"
    if p[0] == "energy":
        return f"energy_{p[1]}_J"
    return {"vehicle/x_mm": "vehicle_x_mm", "vehicle/vx": "vehicle_vx_mps"}[path]


_COLUMN_RE = [
    (re.compile(r"^([A-Za-z0-9]+)_([xyz])_mm$"), lambda m: f"sensors/{m[1]}/{m[2]}"),
    (re.compile(r"^force_([A-Z0-9_]+)_kN$"), lambda m: f"forces/{m[1]}"),
    (re.compile(r"^head_(acc_res|acc_z)_g$"), lambda m: f"head/{m[1]}"),
    (re.compile(r"^head_(vel_res|vel_rel_res)_mps$"), lambda m: f"head/{m[1]}"),
    (re.compile(r"^energy_([a-z_]+)_J$"), lambda m: f"energy/{m[1]}"),
]
_FIXED = {"time_ms": "time_ms", "added_mass_kg": "added_mass_kg", "timestep_ms": "timestep_ms",
          "hbm_added_mass_kg": "hbm/added_mass_kg", "added_mass_rel": "added_mass_rel",
          "deleted_mass_kg": "deleted_mass_kg",
          "vehicle_x_mm": "vehicle/x_mm", "vehicle_vx_mps": "vehicle/vx"}  # fmt: skip


def _path(column: str) -> str | None:
    if column in _FIXED:
        return _FIXED[column]
    for rx, f in _COLUMN_RE:
        m = rx.match(column)
        if m:
            return f(m)
    return None


def write_case_csv(cr: CaseResult, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ch = flatten(cr)
    cols = list(ch)
    lines = ["# pedcert result CSV template v1 (units in the column names; time t = 0 at C unless raw)"]
    lines.append(f"# case: {cr.case}")
    lines.append(f"# time_base: {cr.time_base}")
    for k in _SCALARS:
        v = getattr(cr, k)
        if v is not None:
            lines.append(f"# {k}: {float(v)!r}")
    lines.append(f"# status: {cr.status}")
    if cr.message:
        lines.append(f"# message: {cr.message.replace(chr(10), ' ')}")
    lines.append(",".join(_column(c) for c in cols))
    data = np.column_stack([ch[c] for c in cols])
    body = "\n".join(",".join(repr(float(x)) if np.isfinite(x) else "" for x in row) for row in data)
    path.write_text("\n".join(lines) + "\n" + body + "\n")
    return path


def write_csv_set(rs: ResultSet, folder: str | Path) -> Path:
    folder = Path(folder)
    for name, cr in rs.cases.items():
        write_case_csv(cr, folder / f"{name}.csv")
    return folder


def read_case_csv(path: str | Path) -> CaseResult:
    """Read one template file; ValueError naming file, line and column on bad content."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise ValueError(f"{path}: cannot read ({err})") from None
    lines = text.splitlines()
    scalars: dict[str, str] = {}
    i = 0
    while i < len(lines) and (lines[i].startswith("#") or not lines[i].strip()):
        m = re.match(r"^#\s*([A-Za-z_]+)\s*:\s*(.*)$", lines[i])
        if m:
            scalars[m[1]] = m[2].strip()
        i += 1
    if i >= len(lines):
        raise ValueError(f"{path}: no header row")
    header = [c.strip() for c in lines[i].split(",")]
    paths = []
    for col in header:
        p = _path(col)
        if p is None:
            raise ValueError(
                f"{path}, line {i + 1}: unknown column '{col}' (see the CSV template in csv_io.py)"
            )
        paths.append(p)
    if len(set(paths)) != len(paths):
        raise ValueError(f"{path}, line {i + 1}: a column appears twice")
    rows = []
    for j, ln in enumerate(lines[i + 1 :], start=i + 2):
        if not ln.strip():
            continue
        cells = ln.split(",")
        if len(cells) != len(header):
            raise ValueError(f"{path}, line {j}: {len(cells)} cells, header has {len(header)}")
        row = []
        for col, c in zip(header, cells, strict=True):
            c = c.strip()
            try:
                row.append(float(c) if c else np.nan)
            except ValueError:
                raise ValueError(f"{path}, line {j}, column {col}: '{c}' is not a number") from None
        rows.append(row)
    if not rows:
        raise ValueError(f"{path}: no data rows")
    data = np.array(rows, dtype=float)
    case = scalars.get("case", path.stem)
    cr = assemble(case, {p: data[:, k] for k, p in enumerate(paths)}, str(path))
    for k in _SCALARS:
        if k in scalars:
            try:
                setattr(cr, k, float(scalars[k]))
            except ValueError:
                raise ValueError(f"{path}: header '# {k}: {scalars[k]}' is not a number") from None
    cr.time_base = scalars.get("time_base", "c")
    if cr.time_base not in ("c", "raw"):
        raise ValueError(f"{path}: header time_base '{cr.time_base}', expected c or raw")
    cr.status = scalars.get("status", "ok")
    cr.message = scalars.get("message", "")
    cr.provenance = {"source": str(path)}
    return cr


def read_csv_set(folder: str | Path, case: str | None = None) -> ResultSet:
    folder = Path(folder)
    files = [folder] if folder.is_file() else sorted(folder.glob("*.csv"))
    if not files:
        raise ValueError(f"{folder}: no .csv files")
    rs = ResultSet(meta={"format": "csv", "source": str(folder)})
    for f in files:
        cr = read_case_csv(f)
        if case is not None and cr.case != case:
            continue
        if cr.case in rs.cases:
            raise ValueError(f"{f}: case {cr.case} already read from another file")
        rs.cases[cr.case] = cr
    if case is not None and case not in rs.cases:
        raise ValueError(f"{folder}: case '{case}' not found")
    return rs
