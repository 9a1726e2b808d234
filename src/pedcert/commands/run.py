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
) -> None:
    """Simulate the load cases; exit 0 all ran, 3 any case failed, 2 bad input."""
    import datetime
    import json
    import platform
    import time

    from pedcert import __version__
    from pedcert.campaign import CaseJob, default_workers, exit_code, run_cases
    from pedcert.commands._options import (
        OptionError,
        exit_on_option_error,
        non_empty,
        threads_ok,
        writable_dir,
    )
    from pedcert.deck import DeckError
    from pedcert.loadcase.assemble import prepare_decks
    from pedcert.loadcase.pedestrian_input import load_pedestrian
    from pedcert.loadcase.report import summary_with_table7, write_run_report
    from pedcert.loadcase.runner import DEFAULT_SETTINGS, run_case
    from pedcert.loadcases import select_cases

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
    settings = dict(DEFAULT_SETTINGS)
    if element_size is not None:
        settings["element_size"] = element_size
    if t_end is not None:
        settings["t_end"] = t_end
    out.mkdir(parents=True, exist_ok=True)
    deck_dir = write_decks or out / "decks"
    try:
        ped = load_pedestrian(deck)
        prepared = prepare_decks(chosen, deck_dir, settings, pedestrian=ped)
        _check_compiles(prepared[chosen[0].name].master)
    except (DeckError, ValueError, OSError) as err:
        typer.echo(f"pedcert run: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    if decks_only:
        for name, cd in prepared.items():
            typer.echo(f"{name}: {cd.master} (gap {cd.placement.gap_mm:.3f} mm)")
        typer.echo(f"pedcert run: {len(prepared)} case deck(s) in {deck_dir}; run one with `pedcert solve`")
        raise typer.Exit(EXIT_OK)
    n_workers = workers or default_workers(len(chosen))
    settings["threads"] = threads or 1
    jobs = [CaseJob(c.name, out, deck, settings, master=prepared[c.name].master) for c in chosen]
    started = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    typer.echo(f"pedcert run: {len(jobs)} case(s), {n_workers} worker(s), output {out}")
    t0 = time.perf_counter()

    def on_done(o) -> None:
        hit = "-" if o.hit_ms is None else f"{o.hit_ms:.1f} ms"
        typer.echo(f"  {o.case:6s} {o.status:15s} HIT {hit:>9s}  wall {o.wall_s:7.1f} s  {o.message[:80]}")

    outcomes = run_cases(jobs, run_case, workers=n_workers, on_done=on_done)
    wall = time.perf_counter() - t0

    # Merge the per-case files into OUT/results.h5 and export ISO-MME.
    from pedcert.results.case import ResultSet
    from pedcert.results.hdf5 import read_results_h5, write_results
    from pedcert.results.isomme import write_isomme_set
    from pedcert.simulate import kernel_build_info

    rs = ResultSet()
    info: dict[str, dict] = {}
    for o in outcomes:
        if o.result_file is not None and Path(o.result_file).exists():
            cr = read_results_h5(o.result_file)[o.case]
            rs.cases[o.case] = cr
            p = cr.provenance
            info[o.case] = {
                k: p.get(k)
                for k in ("initial_gap_mm", "min_node_distance_mm", "steps", "wall_kernel_s", "counts")
            }
    build = kernel_build_info()
    rs.meta = {
        "pedcert_version": __version__,
        "kernel_build": json.dumps(build, sort_keys=True),
        "deck": ped.source,
        "deck_sha256": ped.sha256,
        "deck_overridden": json.dumps(ped.overridden),
        "deck_control_solid": json.dumps(
            None
            if ped.control_solid is None
            else [ped.control_solid.file, ped.control_solid.line, len(ped.psfail_parts)]
        ),
        "deck_missing_sensors": json.dumps(ped.missing_sensors),
        "decks": str(deck_dir),
        "rule_set": "tb024-v1-am50",
        "settings": json.dumps(settings, sort_keys=True),
        "start_time": started,
        "end_time": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "host": f"{platform.node()} ({platform.machine()}), {n_workers} worker(s)",
        "wall_total_s": f"{wall:.1f}",
    }
    results_path = write_results(rs, out / "results.h5")
    if rs.cases:
        write_isomme_set(rs, out / "isomme")
    write_run_report(out / "run_report.txt", outcomes, settings, rs.meta, info, rs)
    typer.echo("")
    for line in summary_with_table7(outcomes):
        typer.echo(line)
    typer.echo(f"total wall time {wall:.1f} s; results: {results_path}; report: {out / 'run_report.txt'}")
    if not no_check and rs.cases:
        from pedcert.rules.pipeline import check_and_report, summary_lines

        try:
            checked = check_and_report(rs, input_paths=[results_path], out=out, pdf=False)
        except (ValueError, OSError) as err:
            typer.echo(f"pedcert run: check failed: {err}", err=True)
        else:
            typer.echo("")
            for line in summary_lines(checked.verdict):
                typer.echo(line)
            for kind, path in checked.files.items():
                typer.echo(f"{kind}: {path}")
    raise typer.Exit(exit_code(outcomes))


def _check_compiles(master: Path) -> None:
    """Compile one case deck up front, so that a deck the kernel cannot take is bad input (exit 2)
    named with its file and line, not twelve failed cases."""
    from pedcert.deck import read_deck
    from pedcert.solve import compile_deck

    compile_deck(read_deck(master))
