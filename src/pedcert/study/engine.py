"""Run a study on an executor: local processes or Dask distributed, with a progress line.

Exit codes of ``pedcert study``: 0 every run finished (its cases may have no head impact: that is a
result in the table), 2 a bad study file or deck (before any run), 3 any run failed (a case
unstable or in error, decks not writable, a worker lost); the failed runs are rows of the table with
their status and message, and the other runs are unaffected. 130 interrupted (SIGINT, Ctrl-C): the
workers are stopped at once, the finished runs stay in ``OUT/runs`` and the same command resumes.

A lost worker: Dask reschedules the task itself (up to its ``distributed.scheduler.allowed-failures``,
3). A local process pool breaks as a whole when one worker dies (CPython stops the others and fails
every pending future), so the study starts a new pool and resubmits every run not finished, up to
:data:`LOCAL_POOL_RESTARTS` times, the same budget; resubmitting is safe because runs are
content-addressed (a finished run is found by its key, never run twice).

Decks and results travel as files on the output folder, which every worker must see (a shared
file system on a cluster): a task is a few hundred bytes (the study's factors and one point), a
run's decks are tens of MB and its results a few MB, which the scheduler should not hold.
"""

from __future__ import annotations

import copy
import sys
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, BrokenExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path

EXIT_OK, EXIT_BAD_INPUT, EXIT_RUN_FAILED, EXIT_INTERRUPTED = 0, 2, 3, 130
EXECUTORS = ("local", "dask")
#: New local pools after a worker died (Dask's default allowed-failures per task is also 3).
LOCAL_POOL_RESTARTS = 3


@dataclass(frozen=True)
class StudyOptions:
    out: Path
    executor: str = "local"
    scheduler: str | None = None  # dask: tcp://host:8786 of a running cluster; None: a LocalCluster
    workers: int | None = None  # local processes / LocalCluster workers (default: the cores)


class StudyInterrupted(Exception):
    """SIGINT during a study: the workers are stopped; ``finished`` runs have their result on disk."""

    def __init__(self, finished: int, total: int, out: Path):
        self.finished, self.total, self.out = finished, total, out
        super().__init__(
            f"interrupted: {finished} of {total} run(s) finished and kept in {Path(out) / 'runs'}; "
            "the same command resumes (finished runs are not run again)"
        )


@dataclass
class StudyResult:
    records: list[dict]
    rows: list[dict]
    files: dict[str, Path] = field(default_factory=dict)
    executed: int = 0
    skipped: int = 0
    failed: int = 0
    wall_s: float = 0.0
    notes: list[str] = field(default_factory=list)  # said once in the log and the report
    resubmitted: int = 0  # runs sent again to a new local pool after a worker died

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
        if f.kind == "arm_posture":
            from pedcert.pedestrian.arm_postures import build_arm_posture

            for level in f.levels:  # each posture builds, without initial self-contact
                try:
                    build_arm_posture(str(f.params.get("hbm", "THUMS")), int(level))
                except ValueError as err:
                    raise study_error_at(study, f"factors.{f.name}.levels", str(err)) from None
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
    """(executor, n_workers, close) for the options; ``close(now)`` stops the workers, at once when
    ``now`` (an interrupted study: the runs in progress are lost, they have no record and rerun)."""
    import os

    n = opts.workers or max(1, os.cpu_count() or 1)
    if opts.executor == "local":
        from pedcert.loadcase.campaign import local_process_pool

        pool = local_process_pool(n, initializer=ignore_sigint)

        def close(now: bool = False) -> None:
            if now:
                stop_pool_now(pool)
            else:
                pool.shutdown(wait=True, cancel_futures=True)

        return pool, n, close
    if opts.executor == "dask":
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise RuntimeError("--executor dask needs Dask: pip install 'pedcert[dask]'") from None
        if opts.scheduler:
            client = Client(opts.scheduler)
            n = max(1, len(client.scheduler_info().get("workers", {})))

            def close(now: bool = False) -> None:
                client.close()  # the scheduler forgets this client's tasks
        else:
            # one single-threaded worker process per run at a time: the kernel is the work
            cluster = LocalCluster(
                n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
            )
            client = Client(cluster)

            def close(now: bool = False) -> None:
                client.close()
                cluster.close()  # stops the worker processes, running tasks with them

        return client.get_executor(pure=False), n, close
    raise ValueError(f"unknown executor '{opts.executor}'; expected {', '.join(EXECUTORS)}")


def ignore_sigint() -> None:
    """Worker initializer: Ctrl-C goes to the whole process group; only the study process handles it
    (it stops the workers), so no worker prints a KeyboardInterrupt traceback."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def stop_pool_now(pool) -> None:
    """Terminate a ProcessPoolExecutor's workers and join it (``terminate_workers`` from Python 3.14)."""
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        p.terminate()
    for p in procs:
        p.join(10)
    pool.shutdown(wait=True)


def lost_record(task, err: BaseException) -> dict:
    """The record of a run whose worker died: no result.json, so a rerun runs it."""
    msg = f"worker lost: {type(err).__name__}: {err}"
    return {"index": task.index, "point": task.point, "key": None, "status": "failed", "message": msg,
            "rows": [], "executed": True}  # fmt: skip


def progress_line(total: int, done: int, failed: int, running: int, elapsed: float, executed: int) -> str:
    left = total - done
    eta = "-" if executed == 0 or left == 0 else f"{elapsed / max(done, 1) * left:.0f} s"
    return f"study: {done}/{total} finished, {failed} failed, {running} running, ETA {eta}"


def _collect(fut, task, add, lost: list) -> None:
    """Record a finished future; a broken pool's goes to ``lost`` (task, error) to be resubmitted."""
    try:
        rec = fut.result()
    except BrokenExecutor as err:
        lost.append((task, err))
        return
    except Exception as err:  # the worker itself died (Dask: KilledWorker after its retries)
        rec = lost_record(task, err)
    add(rec)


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
    from pedcert.study.table import NO_PARQUET, tidy_rows, write_table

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
    counts = {"executed": 0, "skipped": 0, "failed": 0, "resubmitted": 0}

    def add(rec: dict) -> None:
        records.append(rec)
        counts["executed"] += bool(rec.get("executed"))
        counts["skipped"] += not rec.get("executed")
        counts["failed"] += rec["status"] != "done"
        done = len(records)
        running = min(n, len(tasks) - done)
        elapsed = time.perf_counter() - t0
        say(progress_line(len(tasks), done, counts["failed"], running, elapsed, counts["executed"]))

    restarts = LOCAL_POOL_RESTARTS if close is not None and opts.executor == "local" else 0
    try:
        pending = {executor.submit(execute_task, t): t for t in tasks}
        say(progress_line(len(tasks), 0, 0, min(n, len(tasks)), 0.0, 0))
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            lost: list = []
            for fut in finished:
                _collect(fut, pending.pop(fut), add, lost)
            if not lost:
                continue
            # a local worker died: the pool is broken and fails every pending future; collect them
            if close is not None:
                close()
                close = None
            wait(pending)
            for fut, t in pending.items():
                _collect(fut, t, add, lost)
            pending = {}
            cause = lost[0][1]
            if restarts == 0:
                for t, err in lost:
                    add(lost_record(t, err))
                continue
            restarts -= 1
            executor, n, close = make_executor(opts)
            pending = {executor.submit(execute_task, t): t for t, _ in lost}
            counts["resubmitted"] += len(lost)
            say(
                f"study: a worker died ({type(cause).__name__}); {len(lost)} unfinished run(s) resubmitted "
                f"to a new pool ({restarts} restart(s) left)"
            )
    except KeyboardInterrupt:
        if close is not None:
            close(now=True)
            close = None
        raise StudyInterrupted(len(records), len(tasks), out) from None
    finally:
        if close is not None:
            close()
    rows = tidy_rows(records, study.factors)
    res = StudyResult(
        records, rows, {}, counts["executed"], counts["skipped"], counts["failed"], time.perf_counter() - t0
    )
    res.resubmitted = counts["resubmitted"]
    res.files = write_table(rows, out)
    if "parquet" not in res.files:
        res.notes.append(NO_PARQUET)
    res.files.update(write_report(study, res, out, opts))
    staging = out / "staging"
    if staging.exists() and not any(staging.iterdir()):
        staging.rmdir()
    return res
