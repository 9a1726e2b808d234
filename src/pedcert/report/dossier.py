"""The certification dossier: self-contained XHTML (inline SVG, no network) and its PDF.

One jinja2 Environment renders ``templates/dossier.xhtml.j2``; the PDF is that same XHTML laid
out by WeasyPrint (``pedcert.report.pdf``), so the two documents cannot diverge.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import jinja2
import numpy as np
from markupsafe import Markup

from pedcert.data import templates_dir
from pedcert.report.figures import case_figure, hit_figure
from pedcert.report.svgplot import LEGEND, legend_swatch
from pedcert.rules.corridors import CorridorSet
from pedcert.rules.verdict import Verdict


def sha256_of(path: Path) -> str:
    """SHA-256 of a file, or of a folder's files in sorted order (path-qualified)."""
    path = Path(path)
    h = hashlib.sha256()
    files = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
    for f in files:
        if path.is_dir():
            h.update(str(f.relative_to(path)).encode())
        with open(f, "rb") as fh:
            for chunk in iter(lambda fh=fh: fh.read(1 << 20), b""):
                h.update(chunk)
    return h.hexdigest()


def _num(x, fmt: str = ".2f") -> str:
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "–"
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, int | float | np.floating):
        return format(float(x), fmt)
    return str(x)


def environment() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates_dir())),
        autoescape=True,
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    env.filters["num"] = _num
    return env


def _signals(verdict: Verdict) -> list[str]:
    sig: list[str] = []
    for p in verdict.parameters:
        if p["key"] in ("trajectory.signals", "force.signals"):
            sig += list(p["value"])
    return sig


def _context(verdict: Verdict, cset: CorridorSet | None, figures: dict[str, str], hit_svg: str) -> dict:
    quality_rows, posture_rows, corridor_rows = [], [], []
    for name, cv in verdict.cases.items():
        for c in cv.checks:
            row = {"case": name, "check": c}
            if c.rule.startswith("quality."):
                quality_rows.append(row)
            elif c.rule.startswith("posture"):
                posture_rows.append(row)
            elif c.rule != "HIT":
                corridor_rows.append(row)
    findings = [f for cv in verdict.cases.values() for f in cv.findings] + list(verdict.findings)
    # A reviewer reads failures first: failed, then not evaluated, then passed (stable within each).
    rank = {"failed": 0, "passed": 2}
    corridor_rows.sort(key=lambda r: rank.get(r["check"].state, 1))
    failed_rules = {
        name: [c.rule for c in cv.checks if c.passed is False] for name, cv in verdict.cases.items()
    }
    hit_state = {
        name: next((c.state for c in cv.checks if c.rule == "HIT"), cv.status)
        for name, cv in verdict.cases.items()
    }
    return {
        "v": verdict,
        "counts": verdict.counts(),
        "cases": verdict.cases,
        "figures": figures,
        "hit_svg": hit_svg,
        "quality_rows": quality_rows,
        # notes beside the criteria (deleted solids, negative sliding energy, HBM-only hourglass share)
        "quality_notes": [f for f in findings if f.kind == "quality" and f.severity != "error"],
        "posture_rows": _group_identical(posture_rows, list(verdict.cases)),
        "failed_rules": failed_rules,
        "hit_state": hit_state,
        # rows that are the same in several cases ("not evaluated (no corridor set)") once
        "corridor_rows": _group_identical(corridor_rows, list(verdict.cases)),
        "findings": findings,
        "choices": [p for p in verdict.parameters if p["choice"]],
        "cset": cset,
        "legend": [(Markup(legend_swatch(kind)), label) for kind, label in LEGEND],
    }


def _group_identical(rows: list[dict], cases: list[str]) -> list[dict]:
    """Rows that are the same in several cases (the same landmarks; a rule not evaluated for the
    same reason) once, naming the cases; the order of first appearance is kept."""
    groups: dict[tuple, dict] = {}
    for r in rows:
        c = r["check"]
        key = (c.rule, c.state, c.value, tuple(c.limits or ()), c.unit, c.message, c.worst_time_ms, c.margin,
               c.first_exceedance_ms)  # fmt: skip
        g = groups.setdefault(key, {"check": c, "cases": []})
        g["cases"].append(r["case"])
    for g in groups.values():
        g["case"] = (
            f"all {len(cases)} cases" if g["cases"] == cases and len(cases) > 1 else ", ".join(g["cases"])
        )
    return list(groups.values())


def dossier_html(verdict: Verdict, cset: CorridorSet | None) -> str:
    """The dossier as one XHTML string (inline SVG figures, inline CSS for screen and print)."""
    sig = _signals(verdict)
    figures = {
        name: Markup(case_figure(cv, cset, sig))
        for name, cv in verdict.cases.items()
        if cv.aligned is not None
    }
    hit_svg = Markup(hit_figure(verdict.cases))
    return environment().get_template("dossier.xhtml.j2").render(**_context(verdict, cset, figures, hit_svg))


def render_html(verdict: Verdict, cset: CorridorSet | None, path: Path, html: str | None = None) -> Path:
    """Write the XHTML dossier to ``path`` (``html``: the already rendered string)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dossier_html(verdict, cset) if html is None else html, encoding="utf-8")
    return path


def render_pdf(verdict: Verdict, cset: CorridorSet | None, path: Path, html: str | None = None) -> Path:
    """The same XHTML as dossier.html, printed by WeasyPrint (PdfUnavailable without ``pedcert[pdf]``)."""
    from pedcert.report.pdf import write_pdf

    return write_pdf(dossier_html(verdict, cset) if html is None else html, path)


__all__ = ["dossier_html", "render_html", "render_pdf", "sha256_of"]
