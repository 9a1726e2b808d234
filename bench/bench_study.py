"""Study throughput (runs per hour) with 1 and 2 workers on short runs, and the per-run overheads.

Runs: FCR40 on a 60 mm GV mesh for --t-end ms (default 0.8: C at 0.7 ms, no head contact), one
friction level per run, so every run has its own decks and key. Measured, per executor (local
'spawn' process pool, Dask LocalCluster) and worker count (1, 2):

* throughput = runs / study wall time x 3600;
* overhead per run = (workers x study wall - sum of the runs' own wall times) / runs: what the study
  adds around the runs (process start, task shipping, result records, table and report);
* cached rerun per run: the same study again, every run finished (decks written and hashed, no kernel);
* scheduler round trip: wall time per no-op task (submit -> result, 200 tasks in flight) through a
  local pool and through a LocalCluster's executor, 1 and 2 workers: the scheduler alone;
* per run on disk (decks, results) and the largest worker's resident memory (local pool workers,
  ru_maxrss of the reaped children), at the 60 mm bench mesh and at the run default (40 mm).

The host line gives the CPU model and the load average before and after: on a shared 2-vCPU host
the figures move with the other jobs' load.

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


def _du(path: Path) -> int:
    return sum(p.stat().st_size for p in Path(path).rglob("*") if p.is_file())


def _round_trip(ex, n: int) -> float:
    """Seconds per no-op task, n tasks in flight, after one warm-up task per worker."""
    for f in [ex.submit(_noop, -k) for k in range(4)]:
        f.result()
    t0 = time.perf_counter()
    futs = [ex.submit(_noop, k) for k in range(n)]
    for f in futs:
        f.result()
    return (time.perf_counter() - t0) / n


def local_round_trip(workers: int, n: int = 200) -> float:
    from pedcert.loadcase.campaign import local_process_pool

    with local_process_pool(workers) as pool:
        return _round_trip(pool, n)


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
    runs = [p for p in (out / "runs").iterdir() if p.is_dir()]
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
        "decks_mb_per_run": round(sum(_du(r / "decks") for r in runs) / len(runs) / 1e6, 2),
        "results_mb_per_run": round(sum(_du(r) - _du(r / "decks") for r in runs) / len(runs) / 1e6, 2),
    }


def dask_round_trip(workers: int, n: int = 200) -> float:
    from distributed import Client, LocalCluster

    with (
        LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None, silence_logs=40) as c,
        Client(c) as client,
    ):
        return _round_trip(client.get_executor(pure=False), n)


def default_mesh_run(d: Path, t_end: float) -> dict:
    """One run at the run default mesh (element_size 40 mm) in a one-process pool: its worker's peak
    resident memory and its files (a full FCR40 runs to the end time below; the results grow with it)."""
    import resource

    from pedcert.loadcase.assemble import case_end_time
    from pedcert.loadcase.cases import load_setup, select_cases

    p = d / "default.toml"
    p.write_text(
        f'[study]\nname = "default"\ncases = ["FCR40"]\ndesign = "grid"\n[settings]\nt_end = {t_end}\n'
        '[factors.mu]\nkind = "friction"\nlevels = [0.3]\n'
    )
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    res = run_study(load_study(p), StudyOptions(d / "default", "local", None, 1), on_progress=lambda _: None)
    rss_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    run = d / "default" / "runs" / res.records[0]["key"]
    return {
        "default_mesh_t_end_ms": t_end,
        "worker_max_rss_mb": round(max(rss_kb, before) / 1024, 1),
        "decks_mb": round(_du(run / "decks") / 1e6, 2),
        "results_mb": round((_du(run) - _du(run / "decks")) / 1e6, 2),
        "run_s": round(res.records[0]["wall_s"], 2),
        "fcr40_end_time_ms": round(case_end_time(select_cases("FCR40")[0], load_setup()), 1),
    }


def host_line() -> str:
    from pedcert.provenance import cpu_model

    la = " ".join(f"{v:.2f}" for v in os.getloadavg())
    return f"host {platform.node()} ({platform.machine()}, {cpu_model()}), {os.cpu_count()} vCPU, load {la}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=6)
    ap.add_argument("--t-end", type=float, default=0.8)
    ap.add_argument("--executor", choices=("local", "dask", "both"), default="both")
    ap.add_argument("--no-default-mesh", action="store_true", help="skip the 40 mm memory/disk run")
    a = ap.parse_args()
    print(host_line(), flush=True)
    execs = ("local", "dask") if a.executor == "both" else (a.executor,)
    for w in (1, 2):
        trip = {"workers": w, "local_noop_round_trip_ms": round(1e3 * local_round_trip(w), 3)}
        if "dask" in execs:
            trip["dask_noop_round_trip_ms"] = round(1e3 * dask_round_trip(w), 3)
        print(json.dumps(trip), flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        if not a.no_default_mesh:
            print(json.dumps(default_mesh_run(d, a.t_end)), flush=True)
        study = load_study(study_file(d, a.runs, a.t_end))
        for ex in execs:
            for w in (1, 2):
                print(json.dumps(one(study, d / f"{ex}{w}", ex, w)), flush=True)
    print(host_line(), flush=True)


if __name__ == "__main__":
    main()
