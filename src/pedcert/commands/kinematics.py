"""`pedcert kinematics RESULTS`: spine curvature, head velocity and contacts per case, and figures."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def kinematics(
    results: Annotated[Path, typer.Argument(help="Result set (results.h5, CSV, ISO-MME or LS-DYNA).")],
    cases: Annotated[
        str | None, typer.Option("--case", help="Comma-separated cases, in this order (default: all).")
    ] = None,
    from_: Annotated[str, typer.Option("--from", help="Input format.")] = "auto",
    map_file: Annotated[
        Path | None, typer.Option("--map", help="Channel mapping file (LS-DYNA input).")
    ] = None,
    rule_set: Annotated[
        str, typer.Option("--rule-set", help="Supplies the C/H detection settings.")
    ] = "tb024-v1-am50",
    out: Annotated[
        Path | None,
        typer.Option("-o", "--out", help="Trajectory and contact-force figure (.png, .svg or .pdf)."),
    ] = None,
    spine: Annotated[
        Path | None,
        typer.Option("--spine", help="Spine figure after thesis Fig. 72 of one case (.png, .svg or .pdf)."),
    ] = None,
    spine_case: Annotated[
        str | None, typer.Option("--spine-case", help="The case of --spine (default: the first case).")
    ] = None,
    frame: Annotated[
        str, typer.Option("--frame", help="auto (pelvis from ACl/ACr when present), pelvis or translation.")
    ] = "auto",
    step: Annotated[float, typer.Option("--step", help="Interval of the spine snapshots (ms).")] = 10.0,
) -> None:
    """Spine bend (maximum, reversal), head velocity at H and contacts per case; figures with -o/--spine."""
    from pedcert.commands._options import OptionError, exit_on_option_error, finite_in, non_empty
    from pedcert.results.kinematics import FRAMES, Detection, case_kinematics, summary_text
    from pedcert.results.readers import read_results
    from pedcert.rules.ruleset import load_ruleset

    try:
        non_empty(cases, "--case")
        finite_in(step, "--step", 0.1, 1000.0, "ms")
        if frame not in FRAMES:
            raise OptionError(f"--frame {frame}: expected one of {', '.join(FRAMES)}")
    except OptionError as err:
        exit_on_option_error("kinematics", err)
    from pedcert.report.kinematics_plot import figure_format

    for opt, p in (("-o", out), ("--spine", spine)):
        if p is None:
            continue
        try:
            figure_format(p)
        except ValueError as err:
            typer.echo(f"pedcert kinematics: {opt} {err}", err=True)
            raise typer.Exit(2) from None
        if not p.parent.is_dir():
            typer.echo(f"pedcert kinematics: {opt} {p}: cannot write: {p.parent} is not a folder", err=True)
            raise typer.Exit(2)
    try:
        rs = load_ruleset(rule_set)
        det = Detection.from_ruleset(rs)
        data = read_results(results, from_, map_file)
        names = list(data.cases) if cases is None else [c.strip() for c in cases.split(",") if c.strip()]
        unknown = [c for c in names if c not in data.cases]
        if unknown:
            raise ValueError(
                f"{results}: case(s) {', '.join(unknown)} not in the result set "
                f"(cases: {', '.join(data.cases) or 'none'})"
            )
        if spine_case is not None and spine_case not in names:
            raise ValueError(f"--spine-case {spine_case}: not among the cases ({', '.join(names)})")
        kin = [case_kinematics(data.cases[c], det, frame=frame) for c in names]
    except (ValueError, OSError) as err:
        typer.echo(f"pedcert kinematics: {err}", err=True)
        raise typer.Exit(2) from None
    if not kin:
        typer.echo(f"pedcert kinematics: {results}: no cases in the result set", err=True)
        raise typer.Exit(2)
    typer.echo(summary_text(kin))
    from pedcert.commands._io import write_or_exit
    from pedcert.report.kinematics_plot import spine_figure, trajectory_figure

    if out is not None:
        write_or_exit(out, lambda: trajectory_figure(kin, out))
        typer.echo(f"wrote {out}")
    if spine is not None:
        k = kin[names.index(spine_case)] if spine_case is not None else kin[0]
        write_or_exit(spine, lambda: spine_figure(k, spine, step))
        typer.echo(f"wrote {spine} ({k.case})")
