"""The force-deflection curves a reviewer compares with the thesis's figures, per impactor case (issue 21).

Per case, in the output folder of ``pedcert gv impactor`` (``<SHAPE>_case<k>_...``):

* ``_history.csv``: the run's history, one row per output sample: ``t_ms, deflection_mm, force_kN``
  (unfiltered, 17 significant digits so that a regeneration reads back the same numbers),
  ``force_cfc<C>_kN`` (the force through the CFC filter) and ``branch`` (``loading`` before the sample of
  maximum deflection, ``max`` at it, ``unloading`` after it).
* ``_fd.csv``: the discretised curves, one row per grid deflection: ``phase, deflection_mm, force_kN``;
  phases ``loading`` and ``unloading`` of the unfiltered force, ``loading_cfc<C>`` and
  ``unloading_cfc<C>`` of the filtered one (:func:`pedcert.vehicles.impactor.discretise`).
* ``_fd.png``: the raw curve (thin, light), the filtered loading and unloading branches, their points on
  the 2.5 mm grid, the case's maximum deflection and the thesis median as far as the text gives it (the
  median maximum deflection of the bonnet cases as a vertical line; the figures that hold the median
  curve named in the legend).

and ``<SHAPE>_impactor_fd.png``, the eight cases of one vehicle side by side. :func:`regenerate` rebuilds
the CSV files and figures from the history files alone (``pedcert gv curves DIR``), without the kernel.
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pedcert.vehicles.impactor import ForceDeflection, curves_from_history, write_force_deflection_csv

HISTORY_COLUMNS = ("t_ms", "deflection_mm", "force_kN")
_HISTORY_NAME = re.compile(r"^(FCR|MPV|RDS|SUV)_case([1-8])_history\.csv$")


def history_file(shape: str, case_id: int) -> str:
    return f"{shape}_case{case_id}_history.csv"


def curves_file(shape: str, case_id: int) -> str:
    return f"{shape}_case{case_id}_fd.csv"


def figure_file(shape: str, case_id: int) -> str:
    return f"{shape}_case{case_id}_fd.png"


def overview_file(shape: str) -> str:
    return f"{shape}_impactor_fd.png"


@dataclass(frozen=True)
class CaseCurves:
    """One case's curves and what its figure names: shape, table-5 id and region, the curves."""

    shape: str
    case_id: int
    region: str
    fd: ForceDeflection


def write_history_csv(fd: ForceDeflection, path: Path, header: str = "") -> None:
    """The history file of the module docstring; ``header`` lines are written after '# '."""
    branch = np.full(len(fd.t), "unloading", dtype=object)
    branch[: fd.i_max] = "loading"
    branch[fd.i_max] = "max"
    cols = [fd.t, fd.deflection, fd.force]
    names = list(HISTORY_COLUMNS)
    if fd.force_filtered is not None:
        cols.append(fd.force_filtered)
        names.append(f"force_cfc{fd.cfc:g}_kN")
    with open(path, "w", newline="") as fh:
        for line in header.splitlines():
            fh.write(f"# {line}\n")
        w = csv.writer(fh)
        w.writerow([*names, "branch"])
        for i in range(len(fd.t)):
            w.writerow([*(f"{c[i]:.17g}" for c in cols), branch[i]])


def read_history_csv(path: Path) -> tuple[list[str], np.ndarray, np.ndarray, np.ndarray]:
    """(header lines, t ms, deflection mm, force kN) of a history file; errors name file, line, column."""
    path = Path(path)
    header: list[str] = []
    rows: list[tuple[int, list[str]]] = []
    with open(path, newline="") as fh:
        for n, line in enumerate(fh, start=1):
            if line.startswith("#"):
                header.append(line[1:].strip())
            elif line.strip():
                rows.append((n, next(csv.reader([line]))))
    if not rows:
        raise ValueError(f"{path}: no column header; expected {', '.join(HISTORY_COLUMNS)}")
    n_head, names = rows[0]
    missing = [c for c in HISTORY_COLUMNS if c not in names]
    if missing:
        raise ValueError(f"{path}:{n_head}: column(s) {', '.join(missing)} missing; got {', '.join(names)}")
    idx = [names.index(c) for c in HISTORY_COLUMNS]
    data = np.empty((len(rows) - 1, 3))
    for r, (n, cells) in enumerate(rows[1:]):
        for j, (col, k) in enumerate(zip(HISTORY_COLUMNS, idx, strict=True)):
            cell = cells[k] if k < len(cells) else ""
            try:
                data[r, j] = float(cell)
            except ValueError:
                raise ValueError(f"{path}:{n}: column {col}: expected a number, got '{cell}'") from None
            if not np.isfinite(data[r, j]):
                raise ValueError(f"{path}:{n}: column {col}: expected a finite number, got '{cell}'")
    if len(data) < 3 or np.any(np.diff(data[:, 0]) <= 0):
        raise ValueError(f"{path}: t_ms: expected at least 3 rows in increasing time, got {len(data)} rows")
    return header, data[:, 0], data[:, 1], data[:, 2]


def notes(curves: CaseCurves, medians) -> list[str]:
    """Header lines of the curves file: how they were made and what the thesis gives for the case."""
    fd = curves.fd
    out = [
        f"discretised: force at each {fd.step:g} mm of deflection (thesis 3.1), linear interpolation between "
        "the two samples where the branch first reaches it; loading = samples up to the maximum deflection, "
        "unloading = from it on",
    ]
    if fd.cfc is not None:
        out.append(
            f"filtered: CFC {fd.cfc:g} (SAE J211-1, pedcert.cfc) on the force time history before the split, "
            f"phases loading_cfc{fd.cfc:g} / unloading_cfc{fd.cfc:g}; the deflection is not filtered"
        )
    med = medians.median_max_deflection(curves.shape, curves.case_id)
    figs = medians.figures[curves.case_id]
    if med is not None:
        out.append(f"thesis {med[1]}: median maximum deflection {med[0]:g} mm; median curve in {figs} only")
    else:
        out.append(f"thesis: the median curve is in {figs} only (no number in the text)")
    return out


def write_case_outputs(curves: CaseCurves, out_dir: Path, header: str, medians=None) -> None:
    """History, curves CSV and figure of one case into ``out_dir`` (names in the module docstring)."""
    from pedcert.vehicles.plot import case_curves_figure, save
    from pedcert.vehicles.tables import load_thesis_medians

    medians = medians or load_thesis_medians()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    s, k = curves.shape, curves.case_id
    write_history_csv(curves.fd, out_dir / history_file(s, k), header)
    write_force_deflection_csv(
        curves.fd, out_dir / curves_file(s, k), "\n".join([*header.splitlines(), *notes(curves, medians)])
    )
    save(case_curves_figure(curves, medians), out_dir / figure_file(s, k))


def write_overview(shape: str, cases: list[CaseCurves], out_dir: Path, medians=None) -> Path:
    """``<SHAPE>_impactor_fd.png``: every case of ``cases`` in its table-5 place."""
    from pedcert.vehicles.plot import save, vehicle_curves_figure
    from pedcert.vehicles.tables import load_thesis_medians

    path = Path(out_dir) / overview_file(shape)
    save(vehicle_curves_figure(shape, cases, medians or load_thesis_medians()), path)
    return path


def history_files(folder: Path) -> list[tuple[str, int, Path]]:
    """(shape, case, path) of every ``<SHAPE>_case<k>_history.csv`` in ``folder``, by shape and case."""
    found = []
    for p in Path(folder).iterdir():
        m = _HISTORY_NAME.match(p.name)
        if m:
            found.append((m.group(1), int(m.group(2)), p))
    return sorted(found, key=lambda r: (r[0], r[1]))


def regenerate(folder: Path, cfc: float | None = None, step: float | None = None) -> list[CaseCurves]:
    """Rebuild every case's curves CSV, history and figure, and each vehicle's overview, in ``folder``
    from its history files. ``cfc``/``step``: the filter class and grid step (default: the assumptions'
    force_filter_cfc and table 5's deflection_step_mm, what ``gv impactor`` uses)."""
    from pedcert.vehicles.tables import load_assumptions, load_table5, load_thesis_medians

    spec, specs = load_table5()
    region = {c.id: c.region for c in specs}
    if cfc is None:
        cfc = load_assumptions()["impactor"].get("force_filter_cfc")
        cfc = None if cfc is None else float(cfc)
    step = spec.deflection_step if step is None else step
    medians = load_thesis_medians()
    files = history_files(folder)
    if not files:
        raise ValueError(
            f"{folder}: no <SHAPE>_case<k>_history.csv (gv impactor writes one per finished case)"
        )
    done: list[CaseCurves] = []
    for shape, cid, path in files:
        header, t, d, f = read_history_csv(path)
        curves = CaseCurves(shape, cid, region[cid], curves_from_history(t, d, f, step, cfc))
        write_case_outputs(curves, folder, "\n".join(header), medians)
        done.append(curves)
    for shape in sorted({c.shape for c in done}):
        write_overview(shape, [c for c in done if c.shape == shape], folder, medians)
    return done
