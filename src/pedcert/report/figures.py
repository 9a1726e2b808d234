"""Dossier figures as inline SVG (``pedcert.report.svgplot``): one grid of panels per case, the HIT chart."""

from __future__ import annotations

from html import escape

import numpy as np

from pedcert.report.svgplot import WIDTH, Panel, grid_svg, nice_ticks, tick_label
from pedcert.rules.corridors import CorridorSet
from pedcert.rules.signals import signal_values
from pedcert.rules.verdict import CaseVerdict

_STATE_COLOUR = {"passed": "#1a7f37", "failed": "#cf222e"}
MAX_POINTS = 240  # per plotted curve; min/max decimation keeps every spike visible
COLS = 3  # three panels a row: two case figures fit one A4 page
ROW_H = 150.0  # user units (39 mm at the page width)


def decimate(t: np.ndarray, *ys: np.ndarray, max_points: int = MAX_POINTS) -> tuple[np.ndarray, ...]:
    """Keep, per bucket of samples, the samples holding each curve's min and max (plot only)."""
    n = t.shape[0]
    k = int(np.ceil(n / (max_points / 2))) if n > max_points else 1
    if k <= 1:
        return (t, *ys)
    nb = n // k
    base = np.arange(nb) * k
    keep = [np.array([0, n - 1]), np.arange(nb * k, n)]
    for y in ys:
        blocks = np.asarray(y[: nb * k]).reshape(nb, k)
        keep += [base + np.argmin(blocks, axis=1), base + np.argmax(blocks, axis=1)]
    idx = np.unique(np.concatenate(keep))
    return (t[idx], *(np.asarray(y)[idx] for y in ys))


def case_panels(cv: CaseVerdict, cset: CorridorSet | None, signals: list[str]) -> list[Panel]:
    """One panel per signal: corridor band, median, submission, window end, first exceedance."""
    checks = {c.rule: c for c in cv.checks}
    cr = cv.aligned
    panels = []
    for s in signals:
        chk = checks.get(s)
        state = chk.state if chk is not None else "n/a"
        unit = chk.unit if chk is not None else ""
        p = Panel(
            f"{s} [{unit}]: {state}" if unit else f"{s}: {state}",
            _STATE_COLOUR.get(state, "#57606a"),
            note="channel not submitted",
        )
        cor = cset.get(cv.case, s) if cset is not None else None
        if cor is not None:
            tc, lo, hi, med = decimate(cor.time_ms, cor.lower, cor.upper, cor.median)
            p.bands.append((tc, lo, hi, "#9ecae1"))
            p.lines.append((tc, med, "median"))
        y = signal_values(cr, s) if cr is not None else None
        if y is not None and y.shape[0] == cr.n:
            t = np.asarray(cr.time_ms, dtype=float)
            p.lines.append((*decimate(t, y), "submission"))
            if chk is not None and chk.first_exceedance_ms is not None:
                t0 = chk.first_exceedance_ms
                p.markers.append((t0, float(np.interp(t0, t, y)), "#cf222e"))
        if chk is not None and chk.window_ms is not None and p.lines:
            p.vlines.append((float(chk.window_ms[1]), "window"))
        panels.append(p)
    # one time axis for the whole figure
    spans = [lim[0] for p in panels if (lim := p.limits()) is not None]
    if spans:
        xlim = (min(a for a, _ in spans), max(b for _, b in spans))
        for p in panels:
            p.xlim = xlim
    return panels


def case_figure(cv: CaseVerdict, cset: CorridorSet | None, signals: list[str]) -> str:
    """The case's panels three a row (the legend and the time axis are HTML beside it)."""
    return grid_svg(case_panels(cv, cset, signals), COLS, ROW_H, f"{cv.case}: signals and corridors")


def hit_figure(cases: dict[str, CaseVerdict]) -> str:
    """HIT of each case (dot, green inside / red outside) against the table 7 band and reference."""
    names = list(cases)
    h, left, top, bottom, right = 180.0, 50.0, 6.0, 22.0, 10.0
    aw, ah = WIDTH - left - right, h - top - bottom
    vals = [v for cv in cases.values() for v in (cv.hit_min_ms, cv.hit_max_ms, cv.hit_ms) if v is not None]
    lo, hi = (min(vals), max(vals)) if vals else (0.0, 1.0)
    pad = max((hi - lo) * 0.08, 1.0)
    lo, hi = lo - pad, hi + pad
    ticks = nice_ticks(lo, hi, 5)
    slot = aw / max(len(names), 1)

    def sy(v: float) -> float:
        return top + ah - (v - lo) / (hi - lo) * ah

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {WIDTH:.0f} {h:.0f}" width="100%" '
        'preserveAspectRatio="xMidYMin meet" role="img" '
        'font-family="DejaVu Sans, Verdana, Arial, sans-serif"><title>HIT against table 7</title>',
        f'<rect x="{left}" y="{top}" width="{aw:.1f}" height="{ah:.1f}" fill="none" stroke="#57606a" '
        'stroke-width="0.6"/>',
        f'<text x="12" y="{top + ah / 2:.1f}" font-size="9.5" text-anchor="middle" '
        f'transform="rotate(-90 12 {top + ah / 2:.1f})">HIT [ms]</text>',
    ]
    for v in ticks:
        y = sy(float(v))
        out.append(f'<path d="M{left},{y:.1f} h-3" stroke="#57606a" stroke-width="0.6"/>')
        out.append(
            f'<text x="{left - 5}" y="{y + 3:.1f}" font-size="8.5" text-anchor="end">'
            f"{tick_label(v, ticks)}</text>"
        )
    for i, n in enumerate(names):
        cv = cases[n]
        x = left + slot * (i + 0.5)
        if cv.hit_min_ms is not None and cv.hit_max_ms is not None:
            y1, y2 = sy(cv.hit_max_ms), sy(cv.hit_min_ms)
            out.append(
                f'<rect x="{x - 7:.1f}" y="{y1:.1f}" width="14" height="{y2 - y1:.1f}" fill="#9ecae1"/>'
            )
        if cv.hit_ref_ms is not None:
            out.append(
                f'<path d="M{x - 14:.1f},{sy(cv.hit_ref_ms):.1f} h28" stroke="#3182bd" stroke-width="1.4"/>'
            )
        if cv.hit_ms is not None:
            ok = cv.hit_min_ms is not None and cv.hit_min_ms <= cv.hit_ms <= cv.hit_max_ms
            colour = _STATE_COLOUR["passed" if ok else "failed"]
            out.append(f'<circle cx="{x:.1f}" cy="{sy(cv.hit_ms):.1f}" r="3.6" fill="{colour}"/>')
        out.append(
            f'<text x="{x:.1f}" y="{top + ah + 14:.1f}" font-size="9" text-anchor="middle">{escape(n)}</text>'
        )
    out.append("</svg>")
    return "".join(out)
