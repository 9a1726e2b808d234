"""`pedcert run [DECK]`: the twelve TB 024 load cases end to end, then the checks (issue 8)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

EXIT_OK, EXIT_BAD_INPUT, EXIT_CASE_FAILED = 0, 2, 3


def run(
    deck: Annotated[
        Path | None, typer.Argument(help="Pedestrian deck; default: the bundled reference pedestrian.")
    ] = None,
    cases: Annotated[
        str | None, typer.Option("--cases", help="Comma list, e.g. FCR40,SUV30 (default all).")
    ] = None,
    out: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path("pedcert-out"),
    workers: Annotated[int | None, typer.Option("--workers", help="Parallel cases (default: cores).")] = None,
    no_check: Annotated[bool, typer.Option("--no-check", help="Skip the verdict and dossier.")] = False,
    element_size: Annotated[
        float | None, typer.Option("--element-size", help="GV element size, mm (default 40).")
    ] = None,
    t_end: Annotated[
        float | None, typer.Option("--t-end", help="End time override, ms (tests).", hidden=True)
    ] = None,
    write_decks: Annotated[
        Path | None,
        typer.Option(
            "--write-decks",
            help="Folder for the case decks (default OUT/decks): one master deck per case plus the "
            "pedestrian and vehicle includes, plain LS-DYNA keyword format; `pedcert solve` of a master "
            "reproduces the run's case.",
        ),
    ] = None,
    threads: Annotated[
        int | None,
        typer.Option(
            "--threads",
            help="Kernel threads per case (default: cores / workers); results do not depend on it.",
        ),
    ] = None,
    decks_only: Annotated[
        bool, typer.Option("--decks-only", help="Write the case decks and stop (no simulation).")
    ] = False,
    corridors: Annotated[
        str | None,
        typer.Option(
            "--corridors",
            help="Corridor set for the check: name or file; 'none' for no set. Default: the bundled "
            "demonstration set when it is installed (never a certification), else none.",
        ),
    ] = None,
) -> None:
    """Simulate the load cases; exit 0 all ran, 3 any case failed, 2 bad input."""
    from pedcert.commands._options import (
        OptionError,
        exit_on_option_error,
        non_empty,
        threads_ok,
        writable_dir,
    )
    from pedcert.deck import DeckError
    from pedcert.loadcase.campaign import default_workers
    from pedcert.loadcase.cases import select_cases
    from pedcert.loadcase.pipeline import RunOptions, execute_run, prepare_run
    from pedcert.loadcase.report import summary_with_table7
    from pedcert.loadcase.runner import DEFAULT_SETTINGS
    from pedcert.rules.corridors import choose_corridors, corridor_label, load_corridor_set

    try:
        non_empty(cases, "--cases")
        threads_ok(threads)
        writable_dir(out)
        if write_decks is not None:
            writable_dir(write_decks, "--write-decks")
    except OptionError as err:
        exit_on_option_error("run", err)
    if deck is not None and not deck.is_file():
        typer.echo(f"pedcert run: deck {deck} does not exist", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        chosen = select_cases(cases)
    except ValueError as err:
        typer.echo(f"pedcert run: --cases: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    if workers is not None and workers < 1:
        typer.echo("pedcert run: --workers must be >= 1", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    if element_size is not None and not 2.0 <= element_size <= 200.0:
        typer.echo("pedcert run: --element-size must be within [2, 200] mm", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    # read before any simulation: a bad corridor set is bad input, not a check failure after the run
    try:
        corridor_choice = choose_corridors(corridors)
        cset = None if no_check or corridor_choice.spec is None else load_corridor_set(corridor_choice.spec)
    except (ValueError, OSError) as err:
        typer.echo(f"pedcert run: --corridors: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    corridor_line = "" if no_check else "corridor set: none"
    if cset is not None:
        label = corridor_label(cset.name, cset.official, cset.demonstration, corridor_choice.default)
        corridor_line = f"corridor set: {label}"
    settings = dict(DEFAULT_SETTINGS)
    if element_size is not None:
        settings["element_size"] = element_size
    if t_end is not None:
        settings["t_end"] = t_end
    out.mkdir(parents=True, exist_ok=True)
    opts = RunOptions(
        chosen,
        out,
        settings,
        deck=deck,
        deck_dir=write_decks,
        workers=workers,
        check=not no_check,
        corridors=corridor_choice.spec,
        corridors_default=corridor_choice.default,
    )
    try:
        prepared = prepare_run(opts)
    except (DeckError, ValueError, OSError) as err:
        typer.echo(f"pedcert run: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    if decks_only:
        for name, cd in prepared.decks.items():
            typer.echo(f"{name}: {cd.master} (gap {cd.placement.gap_mm:.3f} mm)")
        typer.echo(
            f"pedcert run: {len(prepared.decks)} case deck(s) in {opts.decks}; run one with `pedcert solve`"
        )
        raise typer.Exit(EXIT_OK)
    n_workers = workers or default_workers(len(chosen))
    typer.echo(f"pedcert run: {len(chosen)} case(s), {n_workers} worker(s), output {out}")
    if corridor_line:
        typer.echo(corridor_line)

    def on_done(o) -> None:
        hit = "-" if o.hit_ms is None else f"{o.hit_ms:.1f} ms"
        typer.echo(f"  {o.case:6s} {o.status:15s} HIT {hit:>9s}  wall {o.wall_s:7.1f} s  {o.message[:80]}")

    res = execute_run(opts, prepared, threads=threads, on_done=on_done)
    typer.echo("")
    for line in summary_with_table7(res.outcomes):
        typer.echo(line)
    typer.echo(f"total wall time {res.wall_s:.1f} s; results: {res.results_path}; report: {res.report_path}")
    if res.check_error:
        typer.echo(f"pedcert run: check failed: {res.check_error}", err=True)
    elif res.check_lines or res.check_files:
        typer.echo("")
        for line in res.check_lines:
            typer.echo(line)
        for kind, path in res.check_files.items():
            typer.echo(f"{kind}: {path}")
    raise typer.Exit(res.exit_code)
