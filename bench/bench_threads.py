"""One load case with 1 and 2 kernel threads: wall time, speed-up, and whether the histories are identical.

    python bench/bench_threads.py [--case FCR40] [--t-end 10]

Run it on idle cores (the load average is printed before and after): OpenMP threads that wait for a
busy core run slower than one thread. The histories must be bit-identical (element buffers, node-ordered
gathers, serial sums in a fixed order).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def main() -> None:
    from pedcert.fe.simulate import run_model
    from pedcert.loadcase.assemble import assemble_case, prepare_decks
    from pedcert.loadcase.cases import select_cases
    from pedcert.loadcase.runner import DEFAULT_SETTINGS

    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default="FCR40")
    ap.add_argument("--t-end", type=float, default=10.0)
    args = ap.parse_args()
    s = {**DEFAULT_SETTINGS, "t_end": args.t_end}
    case = select_cases(args.case)[0]
    print(f"load average {os.getloadavg()[0]:.2f}", file=sys.stderr)
    runs = {}
    with tempfile.TemporaryDirectory() as tmp:
        master = prepare_decks([case], Path(tmp), s)[args.case].master
        for threads in (1, 2):
            cm = assemble_case(master, case, s, threads=threads)
            t0 = time.perf_counter()
            h = run_model(cm.model)
            runs[threads] = (time.perf_counter() - t0, h)
    (w1, h1), (w2, h2) = runs[1], runs[2]
    same = np.array_equal(h1.final_node_x, h2.final_node_x) and all(
        np.array_equal(h1.channels[k], h2.channels[k]) for k in h1.channels
    )
    print(
        f"{args.case} to {args.t_end:g} ms, {h1.steps} steps: "
        f"1 thread {w1:.1f} s ({w1 / h1.steps * 1e3:.2f} ms/step), "
        f"2 threads {w2:.1f} s ({w2 / h2.steps * 1e3:.2f} ms/step), speed-up {w1 / w2:.2f}x, "
        f"histories {'bit-identical' if same else 'DIFFERENT'}; load average {os.getloadavg()[0]:.2f}"
    )


if __name__ == "__main__":
    main()
