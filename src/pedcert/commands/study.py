"""`pedcert study STUDY.toml`: sweeps and ensembles of load-case runs (issue 19)."""

from __future__ import annotations

import signal
from pathlib import Path
from typing import Annotated

import typer


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


def study(
    study_file: Annotated[Path, typer.Argument(help="Study file (TOML; see pedcert.study.spec).")],
    out: Annotated[Path | None, typer.Option("--out", help="Output folder (default: STUDY name).")] = None,
    executor: Annotated[str, typer.Option("--executor", help="local (processes) or dask.")] = "local",
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Dask scheduler address, e.g. tcp://host:8786.")
    ] = None,
    workers: Annotated[
        int | None, typer.Option("--workers", help="Local processes / LocalCluster workers (default: cores).")
    ] = None,
    dry_run: Annotated[
        bool, typer.Option("--dry-run", help="Print the runs the design expands to and stop.")
    ] = False,
) -> None:
    """Run every point of a study; exit 0 all runs finished, 3 any run failed, 2 bad study file,
    130 interrupted by SIGINT or SIGTERM (the same command resumes)."""
    from pedcert.study.design import expand
    from pedcert.study.engine import (
        EXECUTORS,
        EXIT_BAD_INPUT,
        EXIT_INTERRUPTED,
        EXIT_OK,
        StudyInterrupted,
        StudyOptions,
        preflight,
        run_study,
    )
    from pedcert.study.spec import StudyError, load_study

    if executor not in EXECUTORS:
        typer.echo(f"pedcert study: --executor must be one of {', '.join(EXECUTORS)}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    if scheduler and executor != "dask":
        typer.echo("pedcert study: --scheduler needs --executor dask", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    if workers is not None and workers < 1:
        typer.echo("pedcert study: --workers must be >= 1", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        st = load_study(study_file)
        points = expand(st)
    except StudyError as err:
        typer.echo(f"pedcert study: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    if dry_run:
        typer.echo(
            f"pedcert study: {st.name}: {len(points)} run(s) x {len(st.cases)} case(s), design {st.design}"
        )
        for i, p in enumerate(points):
            typer.echo(f"  {i:4d}  " + "  ".join(f"{k}={v:g}" for k, v in p.items()))
        raise typer.Exit(EXIT_OK)
    try:
        preflight(st)
    except StudyError as err:
        typer.echo(f"pedcert study: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    opts = StudyOptions(out or Path(st.name), executor, scheduler, workers)
    typer.echo(f"pedcert study: {st.name}: {len(points)} run(s), executor {executor}, output {opts.out}")
    # SIGTERM (a batch system's walltime, `kill`, scancel) stops a study as Ctrl-C does: a shell that
    # starts a study in the background makes it ignore SIGINT, so SIGTERM is the signal that reaches it.
    previous = signal.signal(signal.SIGTERM, _interrupt)
    try:
        res = run_study(st, opts, on_progress=lambda line: typer.echo(line, err=True))
    except RuntimeError as err:
        typer.echo(f"pedcert study: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except StudyInterrupted as err:
        typer.echo(f"pedcert study: {err}", err=True)
        raise typer.Exit(EXIT_INTERRUPTED) from None
    except KeyboardInterrupt:  # before or after the runs (building the executor, writing the table)
        typer.echo("pedcert study: interrupted; finished runs are kept, the same command resumes", err=True)
        raise typer.Exit(EXIT_INTERRUPTED) from None
    finally:
        signal.signal(signal.SIGTERM, previous)
    typer.echo(
        f"pedcert study: {len(res.records)} run(s): {res.executed} executed, {res.skipped} finished before, "
        f"{res.failed} failed; wall {res.wall_s:.1f} s"
        + (f"; {res.resubmitted} resubmitted after a worker died" if res.resubmitted else "")
    )
    for note in res.notes:
        typer.echo(f"pedcert study: {note}", err=True)
    for rec in sorted(res.records, key=lambda r: r["index"]):
        if rec["status"] != "done":
            typer.echo(f"  run {rec['index']} ({rec.get('key')}): {rec['status']}: {rec['message'][:200]}")
    for kind, path in res.files.items():
        typer.echo(f"{kind}: {path}")
    raise typer.Exit(res.exit_code)
