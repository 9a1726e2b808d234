"""Plots of a corridor set (``pedcert corridors show --plot``)."""

from __future__ import annotations

from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure

from pedcert.rules.corridors import CorridorSet


def corridor_figure(cs: CorridorSet, case: str) -> Figure:
    signals = sorted(s for c, s in cs.corridors if c == case)
    rows = max(1, (len(signals) + 1) // 2)
    fig = Figure(figsize=(8.0, 1.9 * rows + 0.5), layout="constrained")
    FigureCanvasAgg(fig)
    fig.suptitle(f"{cs.name} {case} ({cs.marking})", fontsize=9)
    for k, s in enumerate(signals):
        cor = cs.corridors[(case, s)]
        ax = fig.add_subplot(rows, 2, k + 1)
        ax.fill_between(cor.time_ms, cor.lower, cor.upper, color="#9ecae1", lw=0)
        ax.plot(cor.time_ms, cor.median, color="#3182bd", lw=0.7, ls="--")
        ax.set_title(s, fontsize=8)
        ax.set_xlabel("t [ms]", fontsize=7)
        ax.set_ylabel(cor.unit, fontsize=7)
        ax.tick_params(labelsize=6)
    return fig


def plot_corridor_set(cs: CorridorSet, path: Path, case: str | None = None) -> Path:
    path = Path(path)
    cases = cs.cases
    if not cases:
        raise ValueError(f"corridor set {cs.name} holds no corridors")
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".pdf":
        with PdfPages(path) as pdf:
            for c in cases if case is None else [case]:
                pdf.savefig(corridor_figure(cs, c))
        return path
    if path.suffix.lower() not in (".png", ".svg"):
        raise ValueError(f"--plot {path}: expected .pdf, .png or .svg")
    c = case or cases[0]
    if c not in cases:
        raise ValueError(f"case {c} not in corridor set (cases: {', '.join(cases)})")
    corridor_figure(cs, c).savefig(path)
    return path
