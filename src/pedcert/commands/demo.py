"""`pedcert demo`: run the kernel's closed-form verification cases and print the figures."""

from __future__ import annotations

import typer


def demo(
    threads: int = typer.Option(1, "--threads", min=1, help="Kernel threads."),
) -> None:
    """Run the kernel verification cases and print measured against closed-form values."""
    from pedcert.verification.cases import run_all

    failed = 0
    typer.echo(f"{'case':38s} {'quantity':28s} {'kernel':>14s} {'closed form':>14s} {'error':>9s}")
    for r in run_all(threads=threads):
        mark = "ok" if r.passed else "MISS"
        typer.echo(
            f"{r.case:38s} {r.quantity:28s} {r.measured:14.6g} {r.expected:14.6g} "
            f"{100 * r.rel_error:8.3f}% {mark} (limit {100 * r.tolerance:g}%)"
        )
        failed += not r.passed
    if failed:
        typer.echo(f"{failed} verification figure(s) outside their tolerance", err=True)
        raise typer.Exit(1)
