"""Figures of the generic vehicles (matplotlib object API on the Agg canvas; no pyplot state)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pedcert.vehicles.geometry import VehicleGeometry
from pedcert.vehicles.tables import CURVES

_COLOURS = {
    "spoiler": "tab:blue",
    "bumper": "tab:orange",
    "grill": "tab:green",
    "bonnet_lead": "tab:red",
    "bonnet": "tab:purple",
    "windshield": "tab:gray",
}


def _tangent_marks(ax, geo: VehicleGeometry, scale: float = 25.0) -> None:
    """Short arrows of the oriented table tangents at every curve end (the angle reading)."""
    for name in CURVES:
        mid = geo.curves[name].mid
        for s in (0.0, 1.0):
            p = mid(s)[0]
            d = mid.derivative(s)[0]
            d = d / np.linalg.norm(d)
            ax.annotate(
                "", xy=p + scale * d, xytext=p, arrowprops={"arrowstyle": "->", "lw": 0.6, "color": "k"}
            )


def _impactors(ax, cases, radius: float) -> None:
    """Centreline impactor cases: the cylinder at its start and its direction of travel."""
    from matplotlib.patches import Circle

    for c in cases:
        if abs(c.cog0[1]) > 1e-9:
            continue
        ax.add_patch(Circle((c.cog0[0], c.cog0[2]), radius, fill=False, color="k", lw=0.8, ls="--"))
        tip = c.cog0 + 1.5 * radius * c.direction
        ax.annotate(
            "",
            xy=(tip[0], tip[2]),
            xytext=(c.cog0[0], c.cog0[2]),
            arrowprops={"arrowstyle": "->", "lw": 1.0, "color": "k"},
        )
        ax.annotate(
            f"case {c.id}", (c.cog0[0], c.cog0[2]), xytext=(4, 4), textcoords="offset points", fontsize=8
        )


def _top_tangents(ax, geo: VehicleGeometry, scale: float = 60.0) -> None:
    """Arrows of the oriented Mu / Eu tangents at both ends of every top-view curve (y >= 0)."""
    for name in CURVES:
        c = geo.curves[name]
        for top in (c.top_ld, c.top_tr):
            for s in (0.0, 1.0):
                p = top(s)[0]
                d = top.derivative(s)[0]
                d = scale * d / np.linalg.norm(d)
                ax.annotate(
                    "",
                    xy=(p[1] + d[1], p[0] + d[0]),
                    xytext=(p[1], p[0]),
                    arrowprops={"arrowstyle": "->", "lw": 0.5, "color": "k"},
                )


def geometry_figure(geo: VehicleGeometry, key_rows=None, mesh=None, cases=None) -> Figure:
    """Midsection (ten curves labelled, tangent arrows), top view, 3D view, key dimensions.

    `cases` (impactor cases of table 5) are drawn at their start positions on the midsection.
    """
    fig = Figure(figsize=(20, 11))
    FigureCanvasAgg(fig)
    ax_m = fig.add_subplot(2, 3, 1)
    ax_z = fig.add_subplot(2, 3, 2)
    ax_t = fig.add_subplot(2, 3, 3)
    ax_3 = fig.add_subplot(2, 3, 4, projection="3d")
    ax_s = fig.add_subplot(2, 3, 5)
    ax_k = fig.add_subplot(2, 3, 6)
    mids = geo.midsection(80)
    for ax, zoom in ((ax_m, False), (ax_z, True)):
        for name in CURVES:
            reg = geo.region_of(name)
            pts = mids[name]
            ax.plot(pts[:, 0], pts[:, 1], color=_COLOURS[reg], lw=1.6)
            ax.plot(pts[[0, -1], 0], pts[[0, -1], 1], "k.", ms=4)
            k = len(pts) // 2
            if not zoom or pts[k, 0] > -330:
                ax.annotate(name, pts[k], xytext=(6, -4), textcoords="offset points", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm, driving direction)")
        ax.set_ylabel("z (mm)")
        ax.grid(alpha=0.3)
    _tangent_marks(ax_z, geo, scale=18.0)
    ax_z.set_xlim(-330, 140)
    front_z = np.concatenate([mids[n][:, 1] for n in CURVES[:-2]])
    ax_z.set_ylim(front_z.min() - 30, front_z.max() + 60)
    ax_z.set_title("front: tangents Mt (arrows), impactor cases 1, 3, 5")
    ax_m.set_title(f"{geo.shape} midsection y = 0 (ten Bezier curves)")
    if cases:
        radius = 0.5 * cases[0].spec.diameter
        _impactors(ax_z, [c for c in cases if c.id in (1, 3, 5)], radius)
        _impactors(ax_m, [c for c in cases if c.id == 7], radius)
    # Top view: the top-view curves at every curve end (M to E), both sides.
    for name in CURVES:
        c = geo.curves[name]
        reg = geo.region_of(name)
        for top in (c.top_ld, c.top_tr):
            p = top(np.linspace(0, 1, 60))
            for sgn in (1, -1):
                ax_t.plot(p[:, 1] * sgn, p[:, 0], color=_COLOURS[reg], lw=0.8)
            ax_t.plot([p[-1, 1]], [p[-1, 0]], "k.", ms=3)
    ax_t.set_aspect("equal")
    ax_t.set_xlabel("y (mm, +y = vehicle left)")
    ax_t.set_ylabel("x (mm)")
    _top_tangents(ax_t, geo)
    ax_t.set_title("top view M -> E; arrows: Mu, Eu (from +y to +x)")
    ax_t.grid(alpha=0.3)
    # 3D view of the outer surface.
    s, v = np.meshgrid(np.linspace(0, 1, 12), np.linspace(0, 1, 16), indexing="ij")
    for name in CURVES:
        p = geo.curves[name].point(s, v)
        for sgn in (1, -1):
            ax_3.plot_surface(
                p[..., 0],
                sgn * p[..., 1],
                p[..., 2],
                color=_COLOURS[geo.region_of(name)],
                alpha=0.6,
                linewidth=0,
            )
    ax_3.set_xlabel("x")
    ax_3.set_ylabel("y")
    ax_3.set_zlabel("z")
    ax_3.set_box_aspect((2.0, 1.6, 1.0))
    ax_3.view_init(elev=20, azim=-130)
    ax_3.set_title("outer surface")
    ax_s.set_title("mesh section y = 0: interface, foam, compaction")
    if mesh is not None:
        _mesh_section(ax_s, mesh)
    ax_s.set_aspect("equal")
    ax_s.set_xlim(-1300, 80)
    ax_s.grid(alpha=0.3)
    ax_k.axis("off")
    if key_rows:
        lines = [f"{'':8s} {'measured':>9s} {'table B-1':>9s} {'diff':>8s}"]
        lines += [f"{k:8s} {m:9.2f} {r:9.2f} {d:+8.2f}" for k, m, r, d in key_rows]
        if mesh is not None:
            lines += [
                "",
                f"mesh h = {mesh.element_size:g} mm: {len(mesh.nodes)} nodes, "
                f"{len(mesh.shells)} shells, {len(mesh.hexes)} hexahedra",
            ]
        ax_k.text(
            0.02, 0.95, "\n".join(lines), family="monospace", va="top", fontsize=10, transform=ax_k.transAxes
        )
        ax_k.set_title("key dimensions (mm) against table B-1")
    fig.tight_layout()
    return fig


def _mesh_section(ax, mesh) -> None:
    """Edges of the hexahedra and shells whose nodes all lie on y = 0 (the midsection)."""
    on = np.abs(mesh.nodes[:, 1]) < 1e-9
    for elems, parts in ((mesh.hexes, mesh.hexa_part), (mesh.shells, mesh.shell_part)):
        for e, p in zip(elems, parts, strict=True):
            sel = [n for n in dict.fromkeys(e.tolist()) if on[n]]
            if len(sel) < 2:
                continue
            reg = mesh.parts[p].region
            xz = mesh.nodes[sel][:, [0, 2]]
            if len(sel) == 2:
                ax.plot(xz[:, 0], xz[:, 1], color=_COLOURS.get(reg, "k"), lw=0.4)
            else:
                order = np.argsort(np.arctan2(xz[:, 1] - xz[:, 1].mean(), xz[:, 0] - xz[:, 0].mean()))
                loop = xz[np.append(order, order[0])]
                ax.plot(loop[:, 0], loop[:, 1], color=_COLOURS.get(reg, "k"), lw=0.4)


def save(fig: Figure, path: Path) -> None:
    fig.savefig(path, dpi=110)


def _case_curves(ax, curves, medians, compact: bool = False) -> None:
    """One case on ``ax`` (fd_review module docstring): raw, filtered branches, grid points, the thesis
    median as far as the text gives it. Without a filter the unfiltered branches take the filtered' place."""
    fd = curves.fd
    filt = fd.force_filtered is not None
    force = fd.force_filtered if filt else fd.force
    load, unload = (fd.loading_filtered, fd.unloading_filtered) if filt else (fd.loading, fd.unloading)
    tag = f"CFC {fd.cfc:g}" if filt else "unfiltered"
    i = fd.i_max
    # The raw force's first spike (the interface shell set in motion) can dwarf the curve: the scale
    # follows the filtered force and the legend says when the raw peak lies off it.
    top = 1.25 * max(float(force.max()), 1e-3)
    bottom = min(0.0, float(force.min())) - 0.05 * top
    raw_off = fd.force.max() > top or fd.force.min() < bottom
    raw_label = "raw (unfiltered)" + (f", peak {fd.force.max():.1f} kN off scale" if raw_off else "")
    if filt:
        ax.plot(fd.deflection, fd.force, color="0.7", lw=0.5, label=raw_label)
    ax.plot(fd.deflection[: i + 1], force[: i + 1], color="tab:blue", lw=1.4, label=f"loading, {tag}")
    ax.plot(fd.deflection[i:], force[i:], color="tab:red", lw=1.4, label=f"unloading, {tag}")
    ms = 2.0 if compact else 3.0
    ax.plot(
        load[:, 0],
        load[:, 1],
        "o",
        ms=ms,
        mfc="none",
        color="tab:blue",
        label=f"loading, {fd.step:g} mm grid",
    )
    ax.plot(
        unload[:, 0],
        unload[:, 1],
        "s",
        ms=ms,
        mfc="none",
        color="tab:red",
        label=f"unloading, {fd.step:g} mm grid",
    )
    ax.axvline(
        fd.max_deflection, color="k", ls=":", lw=0.8, label=f"max. deflection {fd.max_deflection:.1f} mm"
    )
    med = medians.median_max_deflection(curves.shape, curves.case_id)
    if med is not None:
        ax.axvline(
            med[0],
            color="tab:green",
            ls="--",
            lw=1.4,
            label=f"thesis {med[1]} median max. deflection {med[0]:g} mm (text)",
        )
    figs = medians.figures[curves.case_id]
    ax.plot([], [], " ", label=f"thesis median curve: {figs} only, not in the text")
    ax.set_ylim(bottom, top)
    ax.set_xlabel("deflection (mm)")
    ax.set_ylabel("force (kN)")
    ax.grid(alpha=0.3)
    if compact:
        ax.legend(fontsize=5.5, loc="upper left")
    else:  # beside the axes, off the curves
        ax.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def case_curves_figure(curves, medians) -> Figure:
    """The reviewer's figure of one impactor case (pedcert.vehicles.fd_review)."""
    fig = Figure(figsize=(11.5, 5.5))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    _case_curves(ax, curves, medians)
    ax.set_title(f"{curves.shape} impactor case {curves.case_id} ({curves.region}), thesis table 5")
    fig.tight_layout()
    return fig


def vehicle_curves_figure(shape: str, cases, medians) -> Figure:
    """The eight table-5 cases of one vehicle as thesis Fig. 25 groups them: one column per impact
    location (spoiler 1/2, bumper 3/4, bonnet leading edge 5/6, bonnet 7/8), the centreline case above
    the offset case; a case that is not in ``cases`` says so."""
    fig = Figure(figsize=(22, 10))
    FigureCanvasAgg(fig)
    by_id = {c.case_id: c for c in cases}
    for k in range(1, 9):
        ax = fig.add_subplot(2, 4, (k + 1) // 2 if k % 2 else 4 + k // 2)
        if k in by_id:
            _case_curves(ax, by_id[k], medians, compact=True)
            where = "centreline" if k % 2 else "y-offset"
            ax.set_title(f"case {k} ({by_id[k].region}, {where})", fontsize=10)
        else:
            ax.text(0.5, 0.5, f"case {k}: not run", ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
    fig.suptitle(f"{shape} impactor cases (thesis table 5): force-deflection, loading and unloading")
    fig.tight_layout()
    return fig
