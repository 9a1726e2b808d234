"""Study throughput (runs per hour) with 1 and 2 workers on short runs, and the per-run overheads.

Runs: FCR40 on a 60 mm GV mesh for --t-end ms (default 0.8: C at 0.7 ms, no head contact), one
friction level per run, so every run has its own decks and key. Measured, per executor and worker count:

* throughput = runs / study wall time x 3600;
* overhead per run = (workers x study wall - sum of the runs' own wall times) / runs: what the study
  adds around the runs (process start, task shipping, result records, table and report);
* dask round trip: wall time per no-op task through a LocalCluster's executor (the scheduler alone);
* cached rerun per run: the same study again, every run finished (decks written and hashed, no kernel).

    python bench/bench_study.py [--runs 6] [--t-end 0.8] [--executor local|dask|both]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

from pedcert.study.engine import StudyOptions, run_study
from pedcert.study.spec import load_study


def _noop(x: int) -> int:
    return x


def study_file(d: Path, runs: int, t_end: float) -> Path:
    levels = ", ".join(f"{0.2 + 0.05 * k:.2f}" for k in range(runs))
    p = d / "bench.toml"
    p.write_text(
        f'[study]\nname = "bench"\ncases = ["FCR40"]\ndesign = "grid"\n'
        f"[settings]\nt_end = {t_end}\nelement_size = 60.0\n"
        f'[factors.mu]\nkind = "friction"\nlevels = [{levels}]\n'
    )
    return p


def one(study, out: Path, executor: str, workers: int) -> dict:
    t0 = time.perf_counter()
    res = run_study(study, StudyOptions(out, executor, None, workers), on_progress=lambda _: None)
    wall = time.perf_counter() - t0
    own = sum(r["wall_s"] for r in res.records)
    n = len(res.records)
    t1 = time.perf_counter()
    again = run_study(study, StudyOptions(out, executor, None, workers), on_progress=lambda _: None)
    cached = time.perf_counter() - t1
    assert again.executed == 0, "a finished run ran again"
    return {
        "executor": executor,
        "workers": workers,
        "runs": n,
        "failed": res.failed,
        "wall_s": round(wall, 2),
        "runs_per_hour": round(n / wall * 3600, 1),
        "mean_run_s": round(own / n, 2),
        "overhead_per_run_s": round((workers * wall - own) / n, 2),
        "cached_rerun_per_run_s": round(cached / n, 2),
    }


def dask_round_trip(n: int = 200) -> float:
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, dashboard_address=None, silence_logs=40) as c:
        with Client(c) as client:
            ex = client.get_executor(pure=False)
            ex.submit(_noop, -1).result()
            t0 = time.perf_counter()
            futs = [ex.submit(_noop, k) for k in range(n)]
            for f in futs:
                f.result()
            return (time.perf_counter() - t0) / n


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=6)
    ap.add_argument("--t-end", type=float, default=0.8)
    ap.add_argument("--executor", choices=("local", "dask", "both"), default="both")
    a = ap.parse_args()
    print(f"host {platform.node()} ({platform.machine()}), {os.cpu_count()} cores")
    execs = ("local", "dask") if a.executor == "both" else (a.executor,)
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        study = load_study(study_file(d, a.runs, a.t_end))
        for ex in execs:
            for w in (1, 2):
                print(json.dumps(one(study, d / f"{ex}{w}", ex, w)))
    if "dask" in execs:
        print(json.dumps({"dask_noop_round_trip_ms": round(1e3 * dask_round_trip(), 2)}))


if __name__ == "__main__":
    main()
