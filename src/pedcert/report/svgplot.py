"""A small SVG plotter for the dossier: panels of curves, bands and markers as inline <svg>.

Why not matplotlib: a twelve-case dossier has 85 panels, and matplotlib spent about 4 s CPU
laying out their ticks and texts (cProfile of ``pedcert check``, AMD EPYC), and WeasyPrint
another 9 s turning its SVG (paths for every tick, nested groups) into PDF. Here a panel is
a frame, a few ``<path>`` elements and ``<text>`` the viewer lays out: the same figure in a
browser and in the PDF, in a few milliseconds.

Coordinates are SVG user units; the figures are drawn 720 units wide and scaled to the
width of the page (A4 less 12 mm margins: 186 mm, so 1 unit = 0.26 mm and a 10-unit font
prints at 7.3 pt).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from html import escape

import numpy as np

WIDTH = 720.0  # user units across every figure
FONT = 'font-family="DejaVu Sans, Verdana, Arial, sans-serif"'


def nice_ticks(lo: float, hi: float, target: int = 5) -> np.ndarray:
    """Round tick values inside [lo, hi]: the step of 1, 2, 2.5 or 5 x 10^k whose number of
    intervals over the range is nearest ``target``.

    nice_ticks(0, 137) -> 0, 25, ..., 125 (137/25 = 5.5 intervals); nice_ticks(-1, 1) -> -1, -0.5, ..., 1.
    """
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return np.array([lo]) if math.isfinite(lo) else np.array([])
    raw = (hi - lo) / target
    mag = 10.0 ** math.floor(math.log10(raw))
    step = min((m * mag for m in (0.5, 1.0, 2.0, 2.5, 5.0, 10.0)), key=lambda s: abs((hi - lo) / s - target))
    first = math.ceil(lo / step - 1e-9) * step
    ticks = np.arange(first, hi + step * 1e-9, step)
    # -0.0 prints as "-0"
    return np.where(np.abs(ticks) < step * 1e-9, 0.0, ticks)


def tick_label(v: float, ticks: np.ndarray) -> str:
    """A tick value with as many decimals as the tick step needs (2.5 -> one decimal)."""
    step = float(ticks[1] - ticks[0]) if ticks.size > 1 else 1.0
    dec = 0
    while dec < 6 and abs(round(step, dec) - step) > 1e-9 * max(1.0, abs(step)):
        dec += 1
    return f"{v:.{dec}f}".replace("-", "\u2212")


@dataclass
class Panel:
    """One axes: bands (x, lo, hi), lines (x, y, style), vertical lines, markers, texts.

    ``xlim`` fixes the x range (panels of one figure share it, so only the lowest panel of each
    column needs tick labels). Texts are kept short and few: WeasyPrint lays out every letter
    of an SVG text on its own; the axis label and the legend are HTML beside the figure.
    """

    title: str
    title_colour: str = "#1f2328"
    xlim: tuple[float, float] | None = None
    bands: list[tuple[np.ndarray, np.ndarray, np.ndarray, str]] = field(default_factory=list)
    lines: list[tuple[np.ndarray, np.ndarray, str]] = field(default_factory=list)
    vlines: list[tuple[float, str]] = field(default_factory=list)
    markers: list[tuple[float, float, str]] = field(default_factory=list)
    note: str = ""  # shown inside an empty panel ("no data")

    def limits(self) -> tuple[tuple[float, float], tuple[float, float]] | None:
        xs = [b[0] for b in self.bands] + [ln[0] for ln in self.lines]
        ys = [b[1] for b in self.bands] + [b[2] for b in self.bands] + [ln[1] for ln in self.lines]
        xs += [np.array([v[0]]) for v in self.vlines] + [np.array([m[0]]) for m in self.markers]
        ys += [np.array([m[1]]) for m in self.markers]
        x = np.concatenate([np.ravel(a) for a in xs]) if xs else np.array([])
        y = np.concatenate([np.ravel(a) for a in ys]) if ys else np.array([])
        x, y = x[np.isfinite(x)], y[np.isfinite(y)]
        if x.size == 0 or y.size == 0:
            return None
        return self.xlim or _padded(x.min(), x.max(), 0.0), _padded(y.min(), y.max(), 0.06)


def _padded(lo: float, hi: float, frac: float) -> tuple[float, float]:
    if hi - lo <= 1e-12 * max(1.0, abs(hi)):
        return lo - 1.0, hi + 1.0
    pad = (hi - lo) * frac
    return float(lo - pad), float(hi + pad)


#: Line styles: stroke, width, dash.
STYLES = {
    "submission": 'stroke="#000000" stroke-width="1.1" fill="none"',
    "median": 'stroke="#3182bd" stroke-width="0.9" stroke-dasharray="4 2.5" fill="none"',
    "window": 'stroke="#6e7781" stroke-width="1.0" stroke-dasharray="1.5 2" fill="none"',
    "reference": 'stroke="#3182bd" stroke-width="1.4" fill="none"',
}
#: The keys of a case figure, explained beside it (dossier template).
LEGEND = [
    ("band", "corridor"),
    ("median", "corridor median"),
    ("submission", "submission"),
    ("window", "window end: the earlier of H and the corridor end"),
    ("cross", "first exceedance"),
]


def simplify(px: np.ndarray, py: np.ndarray, tol: float = 0.3, stride: int = 10) -> np.ndarray:
    """Indices of the points to draw of a curve with increasing ``px`` (screen units).

    The curve is cut into runs of ``stride`` points; a run whose points all lie within ``tol``
    (vertically, which bounds the perpendicular distance) of the chord between its ends is
    drawn as that chord, any other run point by point. A smooth trajectory keeps about one
    point in ten; a noisy force keeps its detail. Every point the renderer draws costs
    WeasyPrint about 40 us, so this is most of the PDF's time. Non-finite samples are kept
    (they split the path).
    """
    n = px.shape[0]
    if n <= 2 * stride:
        return np.arange(n)
    idx = np.arange(n - 1)
    starts = np.arange(0, n - 1, stride)
    seg = idx // stride
    a, b = starts[seg], np.minimum(starts[seg] + stride, n - 1)
    dx = px[b] - px[a]
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.where(dx != 0, (px[idx] - px[a]) / dx, 0.0)
        dev = np.abs(py[idx] - (py[a] + frac * (py[b] - py[a])))
    fine = ~(np.maximum.reduceat(dev, starts) <= tol)  # NaN in a run: drawn point by point
    keep = np.zeros(n, dtype=bool)
    keep[starts] = True
    keep[-1] = True
    keep[idx[fine[seg]]] = True
    return np.flatnonzero(keep)


def _path(px: np.ndarray, py: np.ndarray) -> str:
    """'M x y L x y ...' with a new M after every gap of non-finite samples."""
    ok = np.isfinite(px) & np.isfinite(py)
    if not ok.any():
        return ""
    starts = ok & ~np.concatenate([[False], ok[:-1]])
    cmd = np.where(starts, "M", "L")[ok]
    xs = np.char.mod("%.1f", px[ok])
    ys = np.char.mod("%.1f", py[ok])
    return " ".join(np.char.add(np.char.add(np.char.add(cmd, xs), ","), ys).tolist())


def _cross(x: float, y: float, colour: str, r: float = 3.5) -> str:
    return (
        f'<path d="M{x - r:.1f},{y - r:.1f} L{x + r:.1f},{y + r:.1f} M{x - r:.1f},{y + r:.1f} '
        f'L{x + r:.1f},{y - r:.1f}" stroke="{colour}" stroke-width="1.6" fill="none"/>'
    )


def _text(x: float, y: float, s: str, size: float, anchor: str = "middle", extra: str = "") -> str:
    return (
        f'<text x="{x:.1f}" y="{y:.1f}" font-size="{size}" text-anchor="{anchor}" {extra}>{escape(s)}</text>'
    )


def panel_svg(p: Panel, x0: float, y0: float, w: float, h: float, xlabels: bool = True) -> str:
    """The panel in the box (x0, y0, w, h): title on top, y ticks left, x ticks below (their
    labels and the x label only when ``xlabels``)."""
    left, right, top, bottom = 40.0, 8.0, 17.0, 20.0
    ax, ay, aw, ah = x0 + left, y0 + top, w - left - right, h - top - bottom
    out = [
        _text(x0 + left + aw / 2, y0 + 11, p.title, 9.5, extra=f'fill="{p.title_colour}" font-weight="bold"'),
        f'<rect x="{ax:.1f}" y="{ay:.1f}" width="{aw:.1f}" height="{ah:.1f}" fill="none" '
        'stroke="#57606a" stroke-width="0.6"/>',
    ]
    lim = p.limits()
    if lim is None:
        out.append(_text(ax + aw / 2, ay + ah / 2, p.note or "no data", 9, extra='fill="#57606a"'))
        return "".join(out)
    (xl, xh), (yl, yh) = lim

    def sx(x):
        return ax + (np.asarray(x, dtype=float) - xl) / (xh - xl) * aw

    def sy(y):
        return ay + ah - (np.asarray(y, dtype=float) - yl) / (yh - yl) * ah

    xt, yt = nice_ticks(xl, xh), nice_ticks(yl, yh, 4)
    for v in xt:
        X = float(sx(v))
        out.append(f'<path d="M{X:.1f},{ay + ah:.1f} v3" stroke="#57606a" stroke-width="0.6"/>')
        if xlabels:
            out.append(_text(X, ay + ah + 12, tick_label(v, xt), 8.5))
    for v in yt:
        Y = float(sy(v))
        out.append(f'<path d="M{ax:.1f},{Y:.1f} h-3" stroke="#57606a" stroke-width="0.6"/>')
        out.append(_text(ax - 5, Y + 3, tick_label(v, yt), 8.5, "end"))
    for x, lo, hi, colour in p.bands:
        ok = np.isfinite(lo) & np.isfinite(hi)
        if ok.any():
            X, U, L = sx(x[ok]), sy(hi[ok]), sy(lo[ok])
            iu, il = simplify(X, U), simplify(X, L)[::-1]
            d = _path(np.concatenate([X[iu], X[il]]), np.concatenate([U[iu], L[il]]))
            out.append(f'<path d="{d} Z" fill="{colour}" stroke="none"/>')
    for x, y, style in p.lines:
        X, Y = sx(x), sy(y)
        keep = simplify(X, Y)
        d = _path(X[keep], Y[keep])
        if d:
            out.append(f'<path d="{d}" {STYLES[style]}/>')
    for x, style in p.vlines:
        X = float(sx(x))
        out.append(f'<path d="M{X:.1f},{ay:.1f} V{ay + ah:.1f}" {STYLES[style]}/>')
    for x, y, colour in p.markers:
        out.append(_cross(float(sx(x)), float(sy(y)), colour))
    return "".join(out)


def legend_swatch(kind: str, band_colour: str = "#9ecae1") -> str:
    """A 22 x 10 inline <svg> key of one line style (no text: the label is the HTML beside it)."""
    if kind == "band":
        body = f'<rect x="0" y="1" width="22" height="8" fill="{band_colour}"/>'
    elif kind == "cross":
        body = _cross(11, 5, "#cf222e")
    elif kind == "window":
        body = f'<path d="M11,0 V10" {STYLES[kind]}/>'
    else:
        body = f'<path d="M0,5 h22" {STYLES[kind]}/>'
    return (
        '<svg xmlns="http://www.w3.org/2000/svg" class="key" viewBox="0 0 22 10" width="22" '
        f'height="10">{body}</svg>'
    )


def grid_svg(panels: list[Panel], cols: int, row_h: float, label: str) -> str:
    """Panels in a grid ``cols`` wide."""
    n = len(panels)
    rows = max(1, math.ceil(n / cols))
    w = WIDTH / cols
    height = rows * row_h
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {WIDTH:.0f} {height:.0f}" '
        f'width="100%" preserveAspectRatio="xMidYMin meet" role="img" {FONT}>',
        f"<title>{escape(label)}</title>",
    ]
    for k, p in enumerate(panels):
        r, c = divmod(k, cols)
        nxt = panels[k + cols] if k + cols < len(panels) else None
        below = nxt is not None and p.xlim is not None and nxt.xlim == p.xlim and nxt.limits() is not None
        parts.append(panel_svg(p, c * w, r * row_h, w, row_h, xlabels=not below))
    parts.append("</svg>")
    return "".join(parts)
