"""Mesh convergence of one generic-vehicle impactor case (issue 5: the default element size).

Runs ``pedcert gv impactor SHAPE --cases CASE --element-size h`` for each h (one process each, so the
wall time of each run is its own), collects the force-deflection CSVs and writes

    OUT/convergence_<SHAPE>_case<CASE>.csv   h, max deflection, peak force, loading work, dissipated
                                              fraction, hourglass share, wall time
    OUT/convergence_<SHAPE>_case<CASE>.png   loading/unloading curves per h, and max deflection and
                                              the loading force at fixed deflections against h

    python bench/gv_mesh_convergence.py [SHAPE] [CASE] [h ...] [--out DIR]

Defaults: FCR, case 7 (bonnet centreline, the case with a thesis number: ~99 mm median maximum
deflection, section 3.2.3), h = 60 40 30 20 15 mm, OUT = gv_convergence.
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

PROBE_MM = (20.0, 40.0, 60.0)  # deflections at which the loading force is compared across h


def read_curve(path: Path) -> dict[str, np.ndarray]:
    """{'loading': (n, 2), 'unloading': (m, 2), ...} deflection mm, force kN from a *_fd.csv (also the
    CFC-filtered branches, phases 'loading_cfc<class>' and 'unloading_cfc<class>', when the run wrote
    them)."""
    rows: dict[str, list[tuple[float, float]]] = {"loading": [], "unloading": []}
    with path.open() as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            rows.setdefault(row["phase"], []).append((float(row["deflection_mm"]), float(row["force_kN"])))
    return {k: np.array(v) for k, v in rows.items()}


def read_summary(path: Path, case: int) -> dict[str, str]:
    with path.open() as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            if int(row["case"]) == case:
                return row
    raise ValueError(f"{path}: no row for case {case}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("shape", nargs="?", default="FCR")
    ap.add_argument("case", nargs="?", type=int, default=7)
    ap.add_argument("sizes", nargs="*", type=float, default=[60.0, 40.0, 30.0, 20.0, 15.0])
    ap.add_argument("--out", type=Path, default=Path("gv_convergence"))
    ap.add_argument("--t-end", type=float, default=40.0)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    runs = []
    for h in args.sizes:
        folder = args.out / f"h{h:g}"
        cmd = ["pedcert", "gv", "impactor", args.shape, "--cases", str(args.case), "--element-size", f"{h:g}"]
        cmd += ["--t-end", f"{args.t_end:g}", "--out", str(folder)]
        t0 = time.time()
        done = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.time() - t0
        print(done.stdout.strip().splitlines()[-1] if done.stdout.strip() else done.stderr.strip())
        summary = read_summary(folder / f"{args.shape}_impactor_summary.csv", args.case)
        if summary["status"] != "finished":
            print(f"h {h:g}: {summary['status']}", file=sys.stderr)
            continue
        curve = read_curve(folder / f"{args.shape}_case{args.case}_fd.csv")
        runs.append((h, summary, curve, wall))
    if not runs:
        print("no run finished", file=sys.stderr)
        return 1
    table = args.out / f"convergence_{args.shape}_case{args.case}.csv"
    with table.open("w") as f:
        f.write(f"# {args.shape} impactor case {args.case}, pedcert gv impactor, one run per element size\n")
        cols = ["max_deflection_mm", "peak_force_kN", "loading_work_J", "dissipated_fraction"]
        f.write("h_mm," + ",".join(cols) + ",hourglass_fraction,")
        f.write(",".join(f"F_at_{p:g}mm_kN" for p in PROBE_MM) + ",wall_s\n")
        for h, s, c, wall in runs:
            load = c["loading"]
            probes = [np.interp(p, load[:, 0], load[:, 1], right=np.nan) for p in PROBE_MM]
            f.write(f"{h:g}," + ",".join(s[k] for k in cols) + f",{s['hourglass_fraction']},")
            f.write(",".join(f"{v:.3f}" for v in probes) + f",{wall:.0f}\n")
    print(table.read_text())
    _plot(runs, args, args.out / f"convergence_{args.shape}_case{args.case}.png")
    return 0


def _plot(runs, args, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for h, _, c, _ in runs:
        (line,) = ax.plot(c["loading"][:, 0], c["loading"][:, 1], label=f"h {h:g} mm")
        if len(c["unloading"]):
            ax.plot(c["unloading"][:, 0], c["unloading"][:, 1], "--", color=line.get_color(), lw=0.8)
    title = f"{args.shape} case {args.case}: loading, unloading --"
    ax.set(xlabel="deflection (mm)", ylabel="force (kN)", title=title)
    ax.legend()
    hs = np.array([r[0] for r in runs])
    bx.plot(hs, [float(r[1]["max_deflection_mm"]) for r in runs], "o-", label="max deflection (mm)")
    for p in PROBE_MM:
        f = [np.interp(p, r[2]["loading"][:, 0], r[2]["loading"][:, 1], right=np.nan) for r in runs]
        bx.plot(hs, np.array(f) * 10.0, "s--", label=f"loading force at {p:g} mm (kN x 10)")
    bx.set(xlabel="element size h (mm)", title="against element size")
    bx.invert_xaxis()
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    raise SystemExit(main())
