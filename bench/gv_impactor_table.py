"""Collect ``pedcert gv impactor`` summary CSVs into one markdown table (for the GV README and notes).

    python bench/gv_impactor_table.py DIR [DIR ...]

Each DIR holds ``<SHAPE>_impactor_summary.csv`` (written by ``gv impactor --out DIR``). Columns: shape, case,
status, max deflection, peak force, dissipated fraction, hourglass share, and the curve checks where the
summary has them (loading drop before the peak, unloading above loading, solids deleted by PSFAIL).
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path


def rows(folder: Path):
    for path in sorted(folder.glob("*_impactor_summary.csv")):
        shape = path.name.split("_", 1)[0]
        with path.open() as f:
            for r in csv.DictReader(line for line in f if not line.startswith("#")):
                yield shape, r


def _deleted(r: dict) -> str:
    n = int(r.get("deleted_solids") or 0)
    return f"{n} ({float(r['deleted_mass_g']):.1f} g)" if n else "0"


def main(folders: list[str]) -> int:
    print(
        "| shape | case | status | max defl. mm | peak F kN | dissipated | E_hg/E0 | drop kN | drop CFC kN "
        "| unl-ld kN | deleted |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for folder in folders:
        for shape, r in rows(Path(folder)):
            if r["status"] != "finished":
                print(f"| {shape} | {r['case']} | {r['status']} | | | | | | | | |")
                continue
            hg = float(r["hourglass_fraction"])
            cells = [
                f"{float(r['max_deflection_mm']):.1f}",
                f"{float(r['peak_force_kN']):.2f}",
                f"{float(r['dissipated_fraction']):.3f}",
                f"{hg:.3f}" + (" ✗" if hg >= 0.10 else ""),
                r.get("loading_drop_kN") or "",
                r.get("loading_drop_cfc_kN") or "",
                r.get("unloading_excess_kN") or "",
                _deleted(r),
            ]
            print(f"| {shape} | {r['case']} | finished | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
