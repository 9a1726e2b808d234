"""The certification dossier: self-contained XHTML (inline SVG, no network) and a PDF.

One jinja2 Environment renders ``templates/dossier.xhtml.j2``; the PDF is written with
matplotlib's PdfPages from the same verdict (tables as text pages, the same case figures).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import jinja2
import numpy as np
from markupsafe import Markup
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure

from pedcert.data import templates_dir
from pedcert.report.figures import case_figure, hit_figure, svg_markup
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
        "posture_rows": _posture_once(posture_rows, list(verdict.cases)),
        "failed_rules": failed_rules,
        "hit_state": hit_state,
        "corridor_rows": corridor_rows,
        "findings": findings,
        "choices": [p for p in verdict.parameters if p["choice"]],
        "cset": cset,
    }


def _posture_once(rows: list[dict], cases: list[str]) -> list[dict]:
    """Posture rows that are the same in several cases (the same landmarks) once, naming the cases."""
    groups: dict[tuple, dict] = {}
    for r in rows:
        c = r["check"]
        key = (c.rule, c.state, c.value, tuple(c.limits or ()), c.unit, c.message)
        g = groups.setdefault(key, {"check": c, "cases": []})
        g["cases"].append(r["case"])
    for g in groups.values():
        g["case"] = (
            f"all {len(cases)} cases" if g["cases"] == cases and len(cases) > 1 else ", ".join(g["cases"])
        )
    return list(groups.values())


def render_html(verdict: Verdict, cset: CorridorSet | None, path: Path, width_in: float = 8.0) -> Path:
    """Write the XHTML dossier to ``path``."""
    sig = _signals(verdict)
    figures = {}
    for name, cv in verdict.cases.items():
        if cv.aligned is not None:
            figures[name] = Markup(svg_markup(case_figure(cv, cset, sig, width_in), f"pedcert-{name}"))
    hit_svg = Markup(svg_markup(hit_figure(verdict.cases, width_in), "pedcert-hit"))
    html = environment().get_template("dossier.xhtml.j2").render(**_context(verdict, cset, figures, hit_svg))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(html, encoding="utf-8")
    return path


def _text_page(pdf: PdfPages, title: str, lines: list[str]) -> None:
    per_page = 58
    for start in range(0, max(len(lines), 1), per_page):
        fig = Figure(figsize=(8.27, 11.69))
        fig.text(0.06, 0.96, title, fontsize=12, weight="bold", va="top")
        fig.text(
            0.06, 0.93, "\n".join(lines[start : start + per_page]), fontsize=6.5, family="monospace", va="top"
        )
        pdf.savefig(fig)


def render_pdf(verdict: Verdict, cset: CorridorSet | None, path: Path) -> Path:
    """The dossier's content as a PDF (summary, HIT table, figures, quality, posture, provenance)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    c = verdict.counts()
    summary = [
        f"verdict: {verdict.headline}",
        *[f"not evaluated ({why}): {len(w)} rule(s)" for why, w in verdict.not_evaluated().items()],
        f"rule set: {verdict.rule_set['name']} v{verdict.rule_set['version']}",
        f"corridor set: {verdict.corridor_set.get('name') or 'none (no corridor set)'}; "
        f"official: {'yes' if verdict.corridor_set.get('official') else 'no'}",
        f"checks: {c['passed']} passed, {c['failed']} failed, {c['not evaluated']} not evaluated",
        f"pedcert {verdict.pedcert_version}, {verdict.created}",
        "",
        f"{'case':7s} {'status':8s} {'HIT':>8s} {'ref':>7s} {'min':>7s} {'max':>7s} {'dev %':>7s} "
        f"{'HIVel':>6s}  failed rules",
    ]
    for name, cv in verdict.cases.items():
        dev = 100 * (cv.hit_ms - cv.hit_ref_ms) / cv.hit_ref_ms if cv.hit_ms and cv.hit_ref_ms else None
        summary.append(
            f"{name:7s} {cv.status:8s} {_num(cv.hit_ms):>8s} {_num(cv.hit_ref_ms, '.1f'):>7s} "
            f"{_num(cv.hit_min_ms, '.1f'):>7s} {_num(cv.hit_max_ms, '.1f'):>7s} {_num(dev):>7s} "
            f"{_num(cv.hivel):>6s}  {', '.join(c.rule for c in cv.checks if c.passed is False) or '-'}"
        )
    checks = [
        f"{name:7s} {ch.rule:24s} {ch.state:16s} {_num(ch.value, '.4g'):>10s} {_num(ch.margin, '.3g'):>9s} "
        f"{ch.message}"
        for name, cv in verdict.cases.items()
        for ch in cv.checks
    ]
    findings = [
        f"{f.case:7s} {f.severity:7s} {f.channel:22s} {f.message}"
        for f in [x for cv in verdict.cases.values() for x in cv.findings] + verdict.findings
    ]
    prov = [f"checker {k}: {v}" for k, v in verdict.checker.items()]
    prov += [f"producer {k[11:]}: {v}" for k, v in verdict.result_meta.items() if k.startswith("written_by.")]
    prov += [f"input {i['path']}  sha256 {i['sha256']}" for i in verdict.inputs]
    prov += [f"rule set {verdict.rule_set['path']}  sha256 {verdict.rule_set.get('sha256', '')}"]
    if verdict.corridor_set.get("path"):
        prov += [
            f"corridor set {verdict.corridor_set['path']}  sha256 {verdict.corridor_set.get('sha256', '')}"
        ]
    prov += ["", "parameters (* = pedcert choice):"]
    prov += [
        f"{'*' if p['choice'] else ' '} {p['key']} = {p['value']}  [{p['source']}]"
        for p in verdict.parameters
    ]
    sig = _signals(verdict)
    with PdfPages(
        path, metadata={"Title": f"pedcert dossier {verdict.rule_set['name']}", "Creator": "pedcert"}
    ) as pdf:
        _text_page(pdf, "pedcert certification dossier", summary)
        hf = hit_figure(verdict.cases)
        pdf.savefig(hf)
        for cv in verdict.cases.values():
            if cv.aligned is not None:
                pdf.savefig(case_figure(cv, cset, sig))
        _text_page(pdf, "Checks (quality, posture, corridors, HIT)", checks)
        _text_page(pdf, "Findings", findings or ["none"])
        _text_page(pdf, "Provenance and parameters", prov)
    return path


__all__ = ["Figure", "render_html", "render_pdf", "sha256_of"]
