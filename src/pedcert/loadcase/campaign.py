"""Run a set of load cases in parallel worker processes, keeping every case's outcome.

A case that fails (instability, no head impact, an exception) never stops the others: its
outcome records the status and message, and whatever partial history it wrote stays on
disk. The per-case work is a plain function (``CaseRunner``) so that the same campaign
runs pedcert's kernel, a test double, or a remote executor (e.g. Dask's
``Client.get_executor()``): anything implementing ``concurrent.futures.Executor``.
"""

from __future__ import annotations

import os
import time
import traceback
from collections.abc import Callable, Iterable
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

#: Case statuses (issue 8): ok, no_head_impact, unstable, error.
STATUSES = ("ok", "no_head_impact", "unstable", "error")


def local_process_pool(workers: int, initializer=None) -> ProcessPoolExecutor:
    """Worker processes started with 'spawn', not 'fork': a process that has already run the kernel with
    OpenMP threads (a test session, a library caller) holds libgomp's thread pool, and a forked child
    that runs the kernel again can hang in it (seen: a study's workers asleep in the kernel after a
    two-thread run in the same pytest process). ``initializer`` runs once in each worker (a study
    makes its workers ignore SIGINT)."""
    import multiprocessing

    return ProcessPoolExecutor(
        max_workers=workers, mp_context=multiprocessing.get_context("spawn"), initializer=initializer
    )


@dataclass(frozen=True)
class CaseJob:
    """Everything a worker needs for one case; plain data so it pickles."""

    case: str  # e.g. "FCR40"
    out_dir: Path  # the campaign's output folder
    deck: Path | None = None  # pedestrian deck; None = bundled reference pedestrian
    settings: dict = field(default_factory=dict)
    master: Path | None = None  # the case's written master deck (None: the worker writes it)


@dataclass(frozen=True)
class CaseOutcome:
    """What one case produced. Times in ms, HIVel in m/s, WAD in mm."""

    case: str
    status: str
    message: str = ""
    result_file: Path | None = None  # per-case HDF5 (complete or partial)
    c_ms: float | None = None
    h_ms: float | None = None
    hit_ms: float | None = None
    hivel: float | None = None
    wad_mm: float | None = None
    wall_s: float = 0.0

    @property
    def failed(self) -> bool:
        return self.status != "ok"


CaseRunner = Callable[[CaseJob], CaseOutcome]


def _guarded(runner: CaseRunner, job: CaseJob) -> CaseOutcome:
    """Run one case; any exception becomes an 'error' outcome with its last frames."""
    start = time.perf_counter()
    try:
        outcome = runner(job)
    except Exception as err:  # a failing case must not take the campaign down
        tail = "".join(traceback.format_exception(err)[-3:]).strip()
        outcome = CaseOutcome(job.case, "error", f"{type(err).__name__}: {err}\n{tail}")
    if outcome.status not in STATUSES:
        outcome = CaseOutcome(job.case, "error", f"runner returned unknown status '{outcome.status}'")
    wall = time.perf_counter() - start
    return CaseOutcome(**{**outcome.__dict__, "wall_s": wall})


def default_workers(n_cases: int) -> int:
    return max(1, min(n_cases, os.cpu_count() or 1))


def run_cases(
    jobs: Iterable[CaseJob],
    runner: CaseRunner,
    *,
    workers: int | None = None,
    executor: Executor | None = None,
    on_done: Callable[[CaseOutcome], None] | None = None,
) -> list[CaseOutcome]:
    """Run every job and return the outcomes in job order.

    ``workers=1`` without an executor runs in this process (no pickling; easiest to
    debug). Otherwise a local ProcessPoolExecutor is used unless one is given.
    """
    jobs = list(jobs)
    if not jobs:
        return []
    workers = workers or default_workers(len(jobs))
    if executor is None and workers == 1:
        outcomes = []
        for job in jobs:
            outcomes.append(_guarded(runner, job))
            if on_done:
                on_done(outcomes[-1])
        return outcomes
    own = executor is None
    pool = executor or local_process_pool(workers)
    try:
        futures: list[Future] = [pool.submit(_guarded, runner, job) for job in jobs]
        results: dict[int, CaseOutcome] = {}
        for i, fut in enumerate(futures):
            try:
                results[i] = fut.result()
            except Exception as err:  # the worker process itself died
                results[i] = CaseOutcome(jobs[i].case, "error", f"worker failed: {type(err).__name__}: {err}")
            if on_done:
                on_done(results[i])
        return [results[i] for i in range(len(jobs))]
    finally:
        if own:
            pool.shutdown(wait=True, cancel_futures=True)


def exit_code(outcomes: list[CaseOutcome]) -> int:
    """Issue 8: 0 when every case ran, 3 when any case failed."""
    return 3 if any(o.failed for o in outcomes) else 0


def summary_rows(outcomes: list[CaseOutcome]) -> list[list[str]]:
    """Rows of the end-of-run table: case, status, C, H, HIT, HIVel, WAD, wall time."""

    def f(value: float | None, fmt: str) -> str:
        return "-" if value is None else format(value, fmt)

    return [
        [
            o.case,
            o.status,
            f(o.c_ms, ".1f"),
            f(o.h_ms, ".1f"),
            f(o.hit_ms, ".1f"),
            f(o.hivel, ".2f"),
            f(o.wad_mm, ".0f"),
            f"{o.wall_s:.1f}",
        ]
        for o in outcomes
    ]


SUMMARY_HEADER = ["case", "status", "C [ms]", "H [ms]", "HIT [ms]", "HIVel [m/s]", "WAD [mm]", "wall [s]"]
