"""Figures of ``pedcert kinematics`` (matplotlib object API on the Agg canvas; no pyplot state).

``trajectory_figure``: x-z paths of HC, T12 and AC in the vehicle frame, several cases overlaid
over their generic vehicle's undeformed midsection, the spine bend over time, and the contact
forces per group. ``spine_figure``: thesis Fig. 72 redrawn from a run's own output, the spine
polyline AC-T12-T8-C7-HC every ``step_ms`` up to H in the vehicle frame and in the pelvis frame
(T12 in red, as in Fig. 72), and the bend over time with its maximum and reversal marked.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pedcert.results.kinematics import CaseKinematics

#: Output formats by suffix (matplotlib writes each natively).
FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}
TRAJ_POINTS = (("HC", "-"), ("T12", "--"), ("AC", ":"))
FORCE_PANELS = ("ARMS_GV", "HBM_BONNET", "HEAD_GV", "LEGS_BUMPER", "STRUCK_LEG_GV", "HBM_GV")
GV_SHAPES = ("FCR", "MPV", "RDS", "SUV")


def figure_format(path: Path) -> str:
    """'png', 'svg' or 'pdf' from the suffix; ValueError naming the file otherwise."""
    fmt = FORMATS.get(Path(path).suffix.lower())
    if fmt is None:
        raise ValueError(f"{path}: unknown figure format '{Path(path).suffix}'; expected .png, .svg or .pdf")
    return fmt


def _figure(size):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save(fig, path: Path) -> Path:
    path = Path(path)
    # a fixed date keeps the PDF/SVG bytes reproducible
    meta = {"pdf": {"CreationDate": None}, "svg": {"Date": None}}.get(figure_format(path))
    fig.savefig(path, format=figure_format(path), dpi=150, metadata=meta)
    return path


def _contour(case: str) -> np.ndarray | None:
    """The generic vehicle's undeformed midsection (m, 2) x, z for a case named after a GV shape."""
    if case[:3] not in GV_SHAPES:
        return None
    from pedcert.loadcase.outputs import contour_polyline
    from pedcert.vehicles.geometry import build_geometry

    return contour_polyline(build_geometry(case[:3]))


def _upto_h(k: CaseKinematics) -> np.ndarray:
    """Sample mask C <= t <= H (the whole record after C without H)."""
    t = k.time_ms
    return (t >= 0.0) & (t <= (t[-1] if k.h_ms is None else k.h_ms) + 1e-9)


def trajectory_figure(results: list[CaseKinematics], path: Path) -> Path:
    """Write the trajectory figure of ``results`` (cases overlaid) to ``path`` (.png/.svg/.pdf)."""
    fig = _figure((13.0, 10.5))
    grid = fig.add_gridspec(3, 3, height_ratios=[1.6, 1.0, 1.0])
    ax = fig.add_subplot(grid[0, :2])
    axb = fig.add_subplot(grid[0, 2])
    colours = [f"C{i}" for i in range(10)]
    drawn_gv: set[str] = set()
    for n, k in enumerate(results):
        col = colours[n % 10]
        sel = _upto_h(k)
        gv = _contour(k.case)
        if gv is not None and k.case[:3] not in drawn_gv:
            drawn_gv.add(k.case[:3])
            ax.plot(gv[:, 0], gv[:, 1], color=col, lw=0.8, alpha=0.5)
        for p, ls in TRAJ_POINTS:
            xz = k.points[p][sel][:, [0, 2]]
            ax.plot(xz[:, 0], xz[:, 1], ls, color=col, lw=1.3, label=f"{k.case} {p}" if p == "HC" else None)
            ax.plot(xz[-1, 0], xz[-1, 1], "o", color=col, ms=3.5)
        # positions every 20 ms, to read the timing along the paths
        t = k.time_ms
        marks = [int(np.argmin(np.abs(t - tm))) for tm in np.arange(0.0, t[sel][-1] + 1e-9, 20.0)]
        for p, _ in TRAJ_POINTS:
            ax.plot(k.points[p][marks, 0], k.points[p][marks, 2], "|", color=col, ms=6)
        axb.plot(t[sel], k.spine.bend_deg[sel], color=col, lw=1.2, label=k.case)
        if k.spine.t_max_ms is not None:
            axb.plot(k.spine.t_max_ms, k.spine.max_deg, "^", color=col, ms=5)
        if k.spine.t_reversal_ms is not None:
            axb.plot(k.spine.t_reversal_ms, 0.0, "o", color=col, mfc="none", ms=6)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm] (vehicle frame; vehicle front at x = 0)")
    ax.set_ylabel("z [mm]")
    ax.set_title("HC (solid), T12 (dashed), AC (dotted) from C to H (dot); ticks every 20 ms; GV undeformed")
    ax.legend(fontsize=8, loc="lower left")
    ax.grid(alpha=0.3)
    axb.axhline(0.0, color="k", lw=0.6)
    axb.set_xlabel("t [ms] after C")
    axb.set_ylabel("spine bend [deg]")
    axb.set_title("bend (max ^, reversal o), + T12 struck side", fontsize=9)
    axb.grid(alpha=0.3)
    for i, g in enumerate(FORCE_PANELS):
        axf = fig.add_subplot(grid[1 + i // 3, i % 3])
        for n, k in enumerate(results):
            if g not in k.forces:
                continue
            sel = k.time_ms <= (k.time_ms[-1] if k.h_ms is None else k.h_ms + 5.0)
            axf.plot(k.time_ms[sel], k.forces[g][sel], color=colours[n % 10], lw=1.0, label=k.case)
            if k.h_ms is not None:
                axf.axvline(k.h_ms, color=colours[n % 10], lw=0.6, ls=":")
        axf.set_title(f"{g} [kN] (H dotted)", fontsize=9)
        axf.set_xlabel("t [ms] after C")
        axf.grid(alpha=0.3)
    fig.suptitle(f"pedcert kinematics: {', '.join(k.case for k in results)}")
    return _save(fig, path)


def spine_figure(k: CaseKinematics, path: Path, step_ms: float = 10.0) -> Path:
    """Write the Fig. 72-style spine figure of one case to ``path`` (.png/.svg/.pdf)."""
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    t = k.time_ms
    t_end = float(t[-1] if k.h_ms is None else k.h_ms)
    times = np.arange(0.0, t_end + 1e-9, step_ms)
    if times[-1] < t_end - 1e-6:
        times = np.append(times, t_end)
    idx = [int(np.argmin(np.abs(t - tm))) for tm in times]
    chain = [p for p in ("AC", "T12", "T8", "C7", "HC") if p in k.points]
    norm = Normalize(0.0, max(t_end, 1e-9))
    cmap = colormaps["viridis"]
    fig = _figure((13.0, 8.5))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.5, 1.0], width_ratios=[1.5, 1.0])
    ax_g, ax_p, ax_b = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, :])
    frame_name = "pelvis frame" if k.frame.kind == "pelvis" else "relative to AC (translation only)"
    for i, tm in zip(idx, times, strict=True):
        col = cmap(norm(tm))
        g = np.array([k.points[p][i] for p in chain])
        ax_g.plot(g[:, 0], g[:, 2], "-o", color=col, ms=2.5, lw=1.2)
        loc = np.array([k.local[p][i] for p in chain])
        ax_p.plot(loc[:, 0], loc[:, 2], "-o", color=col, ms=2.5, lw=1.2)
        j = chain.index("T12")
        ax_g.plot(g[j, 0], g[j, 2], "o", color="red", ms=4)
        ax_p.plot(loc[j, 0], loc[j, 2], "o", color="red", ms=4)
    ax_g.set_title(f"{k.case}: spine AC-{'-'.join(chain[1:])} every {step_ms:g} ms to H (vehicle frame)")
    ax_g.set_xlabel("x [mm]")
    ax_g.set_ylabel("z [mm]")
    ax_p.set_title(f"the same, {frame_name}; T12 red")
    ax_p.set_xlabel("lateral [mm] (+ pedestrian's left, away from the vehicle at t = 0)")
    ax_p.set_ylabel("up [mm]")
    ax_p.axvline(0.0, color="k", lw=0.6)
    for a in (ax_g, ax_p):
        a.set_aspect("equal")
        a.grid(alpha=0.3)
    fig.colorbar(ScalarMappable(norm, cmap), ax=[ax_g, ax_p], label="t [ms] after C", shrink=0.8)
    sel = _upto_h(k)
    s = k.spine
    ax_b.plot(t[sel], s.bend_deg[sel], color="k", lw=1.3, label="bend AC->T12 to T12->HC")
    ax_b.axhline(0.0, color="k", lw=0.6)
    if s.t_max_ms is not None:
        ax_b.plot(
            s.t_max_ms,
            s.max_deg,
            "^",
            color="tab:red",
            ms=8,
            label=f"max {s.max_deg:.1f} deg at {s.t_max_ms:.1f} ms",
        )
    if s.t_reversal_ms is not None:
        ax_b.plot(
            s.t_reversal_ms,
            0.0,
            "o",
            color="tab:blue",
            ms=8,
            mfc="none",
            label=f"reversal at {s.t_reversal_ms:.1f} ms",
        )
    if k.h_ms is not None:
        ax_b.axvline(k.h_ms, color="tab:gray", ls="--", lw=1.0, label=f"H = {k.h_ms:.1f} ms")
    ax_b.set_xlabel("t [ms] after C")
    ax_b.set_ylabel("spine bend [deg]")
    ax_b.set_title(
        "+ : T12 on the struck (right) side of the line AC-HC, pelvis frame's frontal plane", fontsize=9
    )
    ax_b.legend(fontsize=8)
    ax_b.grid(alpha=0.3)
    fig.suptitle(f"{k.case}: spine kinematics (cf. thesis 4.3.4, Fig. 72)")
    return _save(fig, path)
