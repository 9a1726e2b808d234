"""The README's twelve-case table from a `pedcert run` output folder.

    python bench/run_table.py OUT

Reads ``OUT/results.h5`` (or, while the run goes on, ``OUT/cases/*.h5``): status, HIT against thesis
table 7, HIVel, WAD, the HEAD_GV peak, the hourglass and total-energy quality figures (thesis 2.2.5, the
rule set's limits), the HBM's deleted mass and the kernel wall time of each case, as a markdown table.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from pedcert import criteria
from pedcert.loadcase.assemble import hit_table7
from pedcert.results.hdf5 import read_results_h5
from pedcert.rules.ruleset import load_ruleset


def main(out: str) -> int:
    folder = Path(out)
    if (folder / "results.h5").exists():
        cases = read_results_h5(folder / "results.h5").cases
    else:  # a run still going: its finished cases
        cases = {}
        for f in sorted((folder / "cases").glob("*.h5")):
            cases.update(read_results_h5(f).cases)
    t7 = hit_table7()
    rules = load_ruleset()
    limits = {
        k: float(rules.value(f"quality.{k}_{suffix}"))
        for k, suffix in (
            ("hourglass", "max_share"),
            ("total_energy", "max_deviation"),
            ("initial_contact", "max_share"),
            ("added_mass", "max_share"),
        )
    }
    window = float(rules.value("quality.initial_contact_window_ms"))
    print(
        "| case | status | HIT [ms] | table 7 ref (min-max) | dev | in T7 | HIVel [m/s] | WAD [mm] "
        "| HEAD_GV peak [kN] | hourglass | energy dev | deleted | kernel wall [s] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, cr in cases.items():
        ref = t7[name]
        hit = cr.hit_ms
        dev = "" if hit is None else f"{100 * (hit - ref['hit_ref_ms']) / ref['hit_ref_ms']:+.1f} %"
        inside = "" if hit is None else ("in" if ref["hit_min_ms"] <= hit <= ref["hit_max_ms"] else "out")
        figs = {f.name: f for f in criteria.quality_figures(cr, limits, window)}
        head = cr.forces.get("HEAD_GV")
        dm = cr.deleted_mass_kg
        deleted = "0" if dm is None or not np.nanmax(dm) > 0 else f"{1e3 * float(np.nanmax(dm)):.1f} g"
        cells = [
            name,
            cr.status,
            "" if hit is None else f"{hit:.1f}",
            f"{ref['hit_ref_ms']:.1f} ({ref['hit_min_ms']:.1f}-{ref['hit_max_ms']:.1f})",
            dev,
            inside,
            "" if cr.hivel is None else f"{cr.hivel:.2f}",
            "" if cr.wad_mm is None else f"{cr.wad_mm:.0f}",
            "" if head is None else f"{float(np.nanmax(head)):.1f}",
            f"{100 * figs['hourglass'].value:.2f} %",
            f"{100 * figs['total_energy'].value:.2f} %",
            deleted,
            f"{float(cr.provenance.get('wall_kernel_s', 'nan')):.0f}",
        ]
        print("| " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1]))
