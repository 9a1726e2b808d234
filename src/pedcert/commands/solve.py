"""`pedcert solve DECK`: run a keyword deck with its own setup, write LS-DYNA-style outputs."""

from __future__ import annotations

from pathlib import Path

import typer


def solve(
    deck: Path = typer.Argument(..., help="Master keyword file (.k/.key/.dyn)."),  # noqa: B008
    out: Path = typer.Option(None, "--out", help="Output folder (default: the deck's folder)."),  # noqa: B008
    threads: int = typer.Option(1, "--threads", help="Kernel threads (results do not depend on it)."),
    ignore: list[str] = typer.Option(  # noqa: B008
        [], "--ignore", help="Skip this keyword (and its _options); listed in the report. Repeatable."
    ),
) -> None:
    """Solve DECK as its *CONTROL_, *CONTACT_, *INITIAL_, *BOUNDARY_, *LOAD_BODY_ and *DATABASE_ keywords
    define it; writes nodout, rcforc, glstat, matsum (as requested) and solve.h5.
    Exit 0 finished, 2 bad input, 3 unstable or kernel error, 130 interrupted (Ctrl-C); a run that
    did not finish writes its history so far, marked PARTIAL."""
    from pedcert.commands._options import OptionError, exit_on_option_error, threads_ok
    from pedcert.deck import DeckError
    from pedcert.solve import KernelInputError, solve_deck

    try:
        threads_ok(threads)
    except OptionError as err:
        exit_on_option_error("solve", err)
    try:
        rep = solve_deck(deck, out, threads=threads, ignore=ignore)
    except KeyboardInterrupt:  # before the kernel ran, or while writing: nothing half-written is left
        typer.echo("interrupted: no outputs written (earlier ones, if any, renamed *.stale)", err=True)
        raise typer.Exit(130) from None
    except (DeckError, KernelInputError) as e:
        typer.echo(f"error: {str(e).splitlines()[0]}", err=True)
        raise typer.Exit(2) from None
    except OSError as e:  # unreadable deck, unwritable output folder
        typer.echo(f"error: {e}", err=True)
        raise typer.Exit(2) from None
    for note in rep.notes:
        typer.echo(f"note: {note}")
    for kw, f, line in rep.ignored:
        typer.echo(f"ignored: *{kw} at {f}:{line}")
    typer.echo(
        f"{rep.status}: t = {rep.end_time:.6g} ms after {rep.steps} steps ({rep.wall_time:.2f} s, "
        f"{rep.n_nodes} nodes)" + (f" - {rep.message}" if rep.message else "")
    )
    for p in rep.files:
        typer.echo(f"wrote {p}" + ("" if rep.ok else " (partial)"))
    if rep.status == "interrupted":
        typer.echo(f"interrupted at t = {rep.end_time:.6g} ms: partial outputs written", err=True)
        raise typer.Exit(130)
    if not rep.ok:
        raise typer.Exit(3)
