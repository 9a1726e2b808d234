"""Run a study on an executor: local processes or Dask distributed, with a progress line.

Exit codes of ``pedcert study``: 0 every run finished (its cases may have no head impact: that is a
result in the table), 2 a bad study file or deck (before any run), 3 any run failed (a case
unstable or in error, decks not writable, a worker lost); the failed runs are rows of the table with
their status and message, and the other runs are unaffected.

Decks and results travel as files on the output folder, which every worker must see (a shared
file system on a cluster): a task is a few hundred bytes (the study's factors and one point), a
run's decks are tens of MB and its results a few MB, which the scheduler should not hold.
"""

from __future__ import annotations

import copy
import sys
import time
from collections.abc import Callable
from concurrent.futures import as_completed
from dataclasses import dataclass, field
from pathlib import Path

EXIT_OK, EXIT_BAD_INPUT, EXIT_RUN_FAILED = 0, 2, 3
EXECUTORS = ("local", "dask")


@dataclass(frozen=True)
class StudyOptions:
    out: Path
    executor: str = "local"
    scheduler: str | None = None  # dask: tcp://host:8786 of a running cluster; None: a LocalCluster
    workers: int | None = None  # local processes / LocalCluster workers (default: the cores)


@dataclass
class StudyResult:
    records: list[dict]
    rows: list[dict]
    files: dict[str, Path] = field(default_factory=dict)
    executed: int = 0
    skipped: int = 0
    failed: int = 0
    wall_s: float = 0.0

    @property
    def exit_code(self) -> int:
        return EXIT_RUN_FAILED if self.failed else EXIT_OK


def preflight(study) -> None:
    """Bad input before any run: the deck must load and every pedestrian factor must find its target.
    Raises StudyError naming the factor's key and line."""
    from pedcert.loadcase.pedestrian_input import load_pedestrian
    from pedcert.study.design import expand
    from pedcert.study.factors import RunInputs, apply

    try:
        ped = load_pedestrian(study.deck)
    except (ValueError, OSError) as err:
        raise study_error_at(study, "study.deck", str(err)) from None
    point = expand(study)[0]
    for f in study.factors:
        if f.kind not in ("joint_stiffness", "flesh_stiffness"):
            continue
        inputs = RunInputs([], {}, {})
        apply(f, point[f.name], inputs)
        deck = copy.deepcopy(ped.deck)
        for edit in inputs.pedestrian_edits:
            try:
                edit(deck)
            except ValueError as err:
                key = "joint" if f.kind == "joint_stiffness" else "surface"
                raise study_error_at(study, f"factors.{f.name}.{key}", str(err)) from None


def study_error_at(study, key: str, message: str):
    return study.error(key, message)


def make_executor(opts: StudyOptions):
    """(executor, n_workers, close) for the options."""
    import os

    n = opts.workers or max(1, os.cpu_count() or 1)
    if opts.executor == "local":
        from pedcert.loadcase.campaign import local_process_pool

        pool = local_process_pool(n)
        return pool, n, lambda: pool.shutdown(wait=True, cancel_futures=True)
    if opts.executor == "dask":
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise RuntimeError("--executor dask needs Dask: pip install 'pedcert[dask]'") from None
        if opts.scheduler:
            client = Client(opts.scheduler)
            n = max(1, len(client.scheduler_info().get("workers", {})))

            def close() -> None:
                client.close()
        else:
            # one single-threaded worker process per run at a time: the kernel is the work
            cluster = LocalCluster(
                n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
            )
            client = Client(cluster)

            def close() -> None:
                client.close()
                cluster.close()

        return client.get_executor(pure=False), n, close
    raise ValueError(f"unknown executor '{opts.executor}'; expected {', '.join(EXECUTORS)}")


def progress_line(total: int, done: int, failed: int, running: int, elapsed: float, executed: int) -> str:
    left = total - done
    eta = "-" if executed == 0 or left == 0 else f"{elapsed / max(done, 1) * left:.0f} s"
    return f"study: {done}/{total} finished, {failed} failed, {running} running, ETA {eta}"


def run_study(
    study,
    opts: StudyOptions,
    *,
    on_progress: Callable[[str], None] | None = None,
    executor=None,
) -> StudyResult:
    """Run every point of ``study``; finished runs (runs/<key>/result.json) are not run again."""
    from pedcert.loadcase.runner import DEFAULT_SETTINGS
    from pedcert.study.design import expand
    from pedcert.study.report import write_report
    from pedcert.study.runs import RunTask, execute_task
    from pedcert.study.table import tidy_rows, write_table

    out = Path(opts.out)
    out.mkdir(parents=True, exist_ok=True)
    settings = {**DEFAULT_SETTINGS, **study.settings, "progress": False}
    points = expand(study)
    tasks = [RunTask(i, p, study, out, settings) for i, p in enumerate(points)]
    close = None
    if executor is None:
        executor, n, close = make_executor(opts)
    else:
        n = opts.workers or 1
    t0 = time.perf_counter()
    say = on_progress or (lambda line: print(line, file=sys.stderr))
    records: list[dict] = []
    executed = skipped = failed = 0
    try:
        futures = {executor.submit(execute_task, t): t for t in tasks}
        say(progress_line(len(tasks), 0, 0, min(n, len(tasks)), 0.0, 0))
        for fut in as_completed(futures):
            t = futures[fut]
            try:
                rec = fut.result()
            except Exception as err:  # the worker itself died: no record on disk, a rerun runs it
                msg = f"worker lost: {type(err).__name__}: {err}"
                rec = {"index": t.index, "point": t.point, "key": None, "status": "failed"}
                rec.update(message=msg, rows=[], executed=True)
            records.append(rec)
            executed += bool(rec.get("executed"))
            skipped += not rec.get("executed")
            failed += rec["status"] != "done"
            done = len(records)
            say(
                progress_line(
                    len(tasks), done, failed, min(n, len(tasks) - done), time.perf_counter() - t0, executed
                )
            )
    finally:
        if close is not None:
            close()
    rows = tidy_rows(records, study.factors)
    res = StudyResult(records, rows, {}, executed, skipped, failed, time.perf_counter() - t0)
    res.files = write_table(rows, out)
    res.files.update(write_report(study, res, out, opts))
    staging = out / "staging"
    if staging.exists() and not any(staging.iterdir()):
        staging.rmdir()
    return res
