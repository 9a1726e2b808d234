"""Option checks shared by the commands: every number bounded and finite, every output folder
writable, before any compute (issue 20). Each raises ``OptionError`` with the option named."""

from __future__ import annotations

import math
import os
from pathlib import Path

import typer

#: Kernel threads: results do not depend on the count, and past the cores it only costs; libgomp
#: aborts near 3000 and a team of 100 000 crashes it.
MAX_THREADS = max(64, os.cpu_count() or 1)


class OptionError(ValueError):
    """A command-line option out of range; the message names the option."""


def threads_ok(n: int | None, option: str = "--threads") -> int | None:
    if n is not None and not 1 <= n <= MAX_THREADS:
        raise OptionError(f"{option} {n}: expected an integer from 1 to {MAX_THREADS}")
    return n


def finite_in(value: float | None, option: str, lo: float, hi: float, unit: str = "") -> float | None:
    """``value`` within [lo, hi] and finite (NaN compares false with everything, so say it)."""
    if value is None:
        return None
    u = f" {unit}" if unit else ""
    if not math.isfinite(value) or not lo <= value <= hi:
        raise OptionError(f"{option} {value:g}{u}: expected a finite number from {lo:g} to {hi:g}{u}")
    return value


def non_empty(spec: str | None, option: str) -> str | None:
    """A list option given as '' (or only commas) is a mistake, not "all"."""
    if spec is not None and not spec.replace(",", "").strip():
        raise OptionError(f"{option} {spec!r}: empty list; name the cases (or leave the option out for all)")
    return spec


def writable_dir(folder: Path, option: str = "--out") -> Path:
    """Create ``folder`` if needed and prove a file can be written in it (before hours of compute)."""
    from pedcert.staging import ensure_writable

    try:
        return ensure_writable(folder)
    except OSError as err:
        raise OptionError(f"{option} {err}") from None


def exit_on_option_error(command: str, err: OptionError) -> None:
    typer.echo(f"pedcert {command}: {err}", err=True)
    raise typer.Exit(2)
