"""The run report of ``pedcert run``: overridden deck settings, setup, gaps, the summary table."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from pedcert.loadcase.campaign import SUMMARY_HEADER, CaseOutcome, summary_rows


def format_table(header: list[str], rows: list[list[str]]) -> list[str]:
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(header)]
    line = "  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True))
    out = [line, "  ".join("-" * w for w in widths)]
    out += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    return out


def summary_with_table7(outcomes: list[CaseOutcome]) -> list[str]:
    """Summary table with the table 7 reference and limits beside each HIT."""
    from pedcert.loadcase.assemble import hit_table7

    t7 = hit_table7()
    header = [*SUMMARY_HEADER, "T7 ref", "T7 min", "T7 max", "dev [%]"]
    rows = []
    for o, row in zip(outcomes, summary_rows(outcomes), strict=True):
        ref = t7.get(o.case)
        if ref is None:
            rows.append([*row, "-", "-", "-", "-"])
            continue
        dev = "-" if o.hit_ms is None else f"{100.0 * (o.hit_ms / ref['hit_ref_ms'] - 1.0):+.1f}"
        rows.append(
            [*row, f"{ref['hit_ref_ms']:.1f}", f"{ref['hit_min_ms']:.1f}", f"{ref['hit_max_ms']:.1f}", dev]
        )
    return format_table(header, rows)


def quality_limits() -> tuple[dict[str, float], float]:
    """Rule set tb024-v1-am50's thesis 2.2.5 quality limits (shares) and the initial-contact window (ms)."""
    from pedcert.rules.ruleset import load_ruleset

    return load_ruleset("tb024-v1-am50").quality_limits()


def quality_lines(results) -> list[str]:
    """Per case: thesis 2.2.5 quality figures (hourglass share, energy balance, initial contact energy,
    added mass share), with the rule set's limits, plus the kernel's step and wall time."""
    from pedcert import criteria

    limits, window = quality_limits()
    header = [
        "case",
        "hourglass",
        "energy dev",
        "init contact",
        "HBM added mass",
        "model added [kg]",
        "dt [ms]",
        "steps",
        "kernel [s]",
    ]
    rows = []
    for name, cr in results.cases.items():
        figs = {f.name: f for f in criteria.quality_figures(cr, limits, window)}

        def pct(key, figs=figs):
            f = figs[key]
            return "-" if f.value is None else f"{100 * f.value:.2f} %"

        dt = "-" if cr.timestep_ms is None or not len(cr.timestep_ms) else f"{float(cr.timestep_ms[-1]):.4f}"
        # The rule's share is the HBM's; the mass scaling of the vehicle front end is shown beside it.
        am = cr.added_mass_kg
        model_added = "-" if am is None or not len(am) else f"{float(np.max(am)):.2f}"
        p = cr.provenance
        rows.append(
            [name, pct("hourglass"), pct("total_energy"), pct("initial_contact"), pct("added_mass"),
             model_added, dt, p.get("steps", "-"), p.get("wall_kernel_s", "-")]
        )  # fmt: skip
    return format_table(header, rows)


def write_run_report(
    path: Path,
    outcomes: list[CaseOutcome],
    settings: dict,
    meta: dict,
    case_info: dict[str, dict],
    results=None,
) -> Path:
    """Plain-text run report: deck overrides, setup and run settings, per-case gap, summary."""
    lines = ["pedcert run report", ""]
    lines.append(f"pedestrian deck: {meta.get('deck', 'bundled reference pedestrian AM50')}")
    lines.append(f"  sha256 {meta.get('deck_sha256', '-')}")
    over = json.loads(meta.get("deck_overridden", "[]"))
    if over:
        lines.append("deck settings overridden by the protocol setup (dropped; the case decks set them):")
        lines += [f"  *{k} at {f}:{ln}" for k, f, ln in over]
    else:
        lines.append("deck settings overridden by the protocol setup: none (the deck has no such keyword)")
    merged = json.loads(meta.get("deck_control_solid", "null"))
    if merged:
        f, ln, n = merged
        lines.append(
            f"*CONTROL_SOLID at {f}:{ln}: its PSFAIL parts ({n}) are joined with the vehicle foam in "
            "the case decks' one *CONTROL_SOLID (part set ERODE_ON_INVERSION)"
        )
    missing = json.loads(meta.get("deck_missing_sensors", "[]"))
    if missing:
        lines.append(f"sensors of the harmonised outputs missing in the deck: {', '.join(missing)}")
    lines.append(
        f"case decks (the models that ran; `pedcert solve` reruns any of them): {meta.get('decks', '-')}"
    )
    lines.append("")
    lines.append("run settings (pedcert choices; see loadcase/runner.py DEFAULT_SETTINGS):")
    for k in sorted(settings):
        lines.append(f"  {k} = {settings[k]}")
    lines.append("")
    lines.append("per case: x travel to first contact (initial gap), closest node distance, counts, kernel")
    for case, info in case_info.items():
        lines.append(f"  {case}: {json.dumps(info, sort_keys=True)}")
    lines.append("")
    lines += summary_with_table7(outcomes)
    if results is not None and results.cases:
        lines += ["", "quality figures (thesis 2.2.5; limits 10 %, 15 %, 1 %, 3 %):"]
        lines += quality_lines(results)
    for o in outcomes:
        if o.message:
            lines.append(f"{o.case}: {o.message}")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path
