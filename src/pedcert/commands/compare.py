"""`pedcert compare OLD NEW`: per case and signal, what changed between two result sets."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer


def compare(
    old: Annotated[Path, typer.Argument(help="Result set of the previous release.")],
    new: Annotated[Path, typer.Argument(help="Result set of the candidate.")],
    from_: Annotated[str, typer.Option("--from", help="Input format of both sets.")] = "auto",
    rule_set: Annotated[
        str, typer.Option("--rule-set", help="Supplies the C/H detection settings.")
    ] = "tb024-v1-am50",
    json_path: Annotated[
        Path | None, typer.Option("--json", help="Also write the comparison as JSON.")
    ] = None,
    max_hit_delta: Annotated[
        float | None, typer.Option("--max-hit-delta", help="Exit 1 if any |HIT delta| exceeds this (ms).")
    ] = None,
    max_distance: Annotated[
        float | None,
        typer.Option("--max-distance", help="Exit 1 if any trajectory distance exceeds this (mm)."),
    ] = None,
    max_force_delta: Annotated[
        float | None,
        typer.Option("--max-force-delta", help="Exit 1 if any |force peak delta| exceeds this (kN)."),
    ] = None,
) -> None:
    """HIT delta, maximum trajectory distance and force-peak delta per case (exit 1 past a --max-* gate)."""
    from pedcert.commands._options import OptionError, exit_on_option_error, finite_in
    from pedcert.results.readers import read_results
    from pedcert.rules.compare import compare_result_sets, comparison_text, gate_violations
    from pedcert.rules.ruleset import load_ruleset

    try:
        for opt, v, unit in (("--max-hit-delta", max_hit_delta, "ms"), ("--max-distance", max_distance, "mm"),
                             ("--max-force-delta", max_force_delta, "kN")):  # fmt: skip
            finite_in(v, opt, 0.0, 1e9, unit)
    except OptionError as err:
        exit_on_option_error("compare", err)
    if json_path is not None and json_path.parent.exists() and not json_path.parent.is_dir():
        typer.echo(
            f"pedcert compare: --json {json_path}: cannot write: {json_path.parent} is not a folder", err=True
        )
        raise typer.Exit(2)
    try:
        rs = load_ruleset(rule_set)
        c = compare_result_sets(read_results(old, from_), read_results(new, from_), rs)
    except (ValueError, OSError) as err:
        typer.echo(f"pedcert compare: {err}", err=True)
        raise typer.Exit(2) from None
    typer.echo(comparison_text(c))
    if json_path is not None:
        from pedcert.commands._io import write_or_exit

        def write():
            json_path.parent.mkdir(parents=True, exist_ok=True)
            json_path.write_text(json.dumps(c.to_json(), indent=2) + "\n")

        write_or_exit(json_path, write)
    violations = gate_violations(c, max_hit_delta, max_distance, max_force_delta)
    for v in violations:
        typer.echo(f"gate: {v}", err=True)
    if violations or c.only_old:
        if c.only_old:
            typer.echo(f"gate: cases missing from NEW: {', '.join(c.only_old)}", err=True)
        raise typer.Exit(1)
