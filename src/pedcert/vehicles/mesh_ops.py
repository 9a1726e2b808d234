"""Mesh operations a run applies to a generic vehicle mesh before it becomes a deck (DESIGN.md §6, §9).

Both roads into the kernel (the vehicle deck of :mod:`pedcert.vehicles.export` and the kernel blocks of
:mod:`pedcert.vehicles.kernel_blocks`, which compile that deck) start from the mesh these functions return,
so the single-layer foam and the sliver columns are the same model on every road.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from pedcert.vehicles.mesh import VehicleMesh


def collapse_foam_layers(mesh: VehicleMesh, merge_walls: bool = True) -> VehicleMesh:
    """The mesh with every foam column (the stacked hexahedra from the interface layer to the
    compaction layer) merged into ONE hexahedron, the wrapping shells likewise (``merge_walls``; False
    keeps their rows: mesh.py wall_rows), unused nodes dropped.

    Why: the kernel's foam (table B-6 reading) has no lock-up at full densification, so with
    several layers through the depth the layer next to a rigid leg crushes to zero volume
    (measured: an inverted bumper/spoiler foam hexahedron at 5-6 ms in FCR40, 40 mm mesh, both
    one-point and selective-reduced) long before the end-stop contact between interface and
    compaction layer can act. With one element through the depth the foam is a column in
    uniaxial strain (no lateral expansion, the table B-6 reading), and the end stop engages
    before the column reaches zero volume. Where a 198 mm spoiler column meets a 99 mm bumper
    column the merged faces no longer share their mid-depth node (a hanging rigid node).
    """
    hexes = [list(map(int, h)) for h in mesh.hexes]
    hpart = [int(p) for p in mesh.hexa_part]
    by_bottom = {}
    for e, h in enumerate(hexes):
        by_bottom[(hpart[e], tuple(sorted(h[:4])))] = e
    tops = {(hpart[e], tuple(sorted(h[4:]))) for e, h in enumerate(hexes)}
    new_hex, new_hpart = [], []
    for e, h in enumerate(hexes):
        if (hpart[e], tuple(sorted(h[:4]))) in tops:
            continue  # not the bottom of a column
        cur = h
        while (hpart[e], tuple(sorted(cur[4:]))) in by_bottom:
            nxt = hexes[by_bottom[(hpart[e], tuple(sorted(cur[4:])))]]
            if nxt[:4] != cur[4:]:
                raise ValueError(f"{mesh.shape}: foam column of part {hpart[e]} changes its node order")
            cur = nxt
        new_hex.append(h[:4] + cur[4:])
        new_hpart.append(hpart[e])
    # Wrapping shells (a, b, c, d): a-b at one layer, d-c at the next; chain d-c to the next a-b.
    shells = [list(map(int, q)) for q in mesh.shells]
    spart = [int(p) for p in mesh.shell_part]
    wrap = {i for i, p in enumerate(mesh.parts) if p.layer.startswith("wrap_")} if merge_walls else set()
    w_bottom = {(spart[k], q[0], q[1]): k for k, q in enumerate(shells) if spart[k] in wrap}
    w_top = {(spart[k], q[3], q[2]) for k, q in enumerate(shells) if spart[k] in wrap}
    new_sh, new_spart = [], []
    for k, q in enumerate(shells):
        if spart[k] not in wrap:
            new_sh.append(q)
            new_spart.append(spart[k])
            continue
        if (spart[k], q[0], q[1]) in w_top:
            continue
        cur = q
        while (spart[k], cur[3], cur[2]) in w_bottom:
            cur = shells[w_bottom[(spart[k], cur[3], cur[2])]]
        new_sh.append([q[0], q[1], cur[2], cur[3]])
        new_spart.append(spart[k])
    sh = np.array(new_sh, dtype=np.int64)
    hx = np.array(new_hex, dtype=np.int64)
    used = np.unique(np.concatenate([hx.ravel(), sh.ravel()]))
    remap = -np.ones(len(mesh.nodes), dtype=np.int64)
    remap[used] = np.arange(len(used))
    return replace(
        mesh,
        nodes=np.asarray(mesh.nodes)[used],
        shells=remap[sh],
        shell_part=np.array(new_spart, dtype=np.int64),
        hexes=remap[hx],
        hexa_part=np.array(new_hpart, dtype=np.int64),
    )


def sliver_columns(mesh: VehicleMesh, ratio: float) -> np.ndarray:
    """Boolean mask (nh,) of the foam hexahedra whose outer face is narrower across the vehicle than
    ``ratio`` x the element size.

    Why: with the lateral grid in equal steps of the top-view Bezier parameter, the blocks' lateral
    ends narrowed to 6-16 mm at h 40, and these sliver columns inverted when the interface membrane
    pulled their edge inward (all twelve load cases, 10-22 ms). A run leaves such columns out of the
    foam and ties their nodes to the vehicle body. The grid is now in equal arc-length steps
    (:meth:`pedcert.vehicles.geometry.CurveSurface.point`), which leaves no column below 0.5 h at h 20-60:
    at the default ratio this is a guard that finds nothing.
    """
    if not ratio > 0:
        raise ValueError(f"sliver_ratio must be > 0, got {ratio}")
    nodes = np.asarray(mesh.nodes, float)
    if len(mesh.hexes) == 0:
        return np.zeros(0, bool)
    face = nodes[mesh.hexes[:, :4]]
    vec = np.roll(face, -1, axis=1) - face  # (nh, 4, 3) edges of the outer face
    length = np.linalg.norm(vec, axis=2)
    lateral = np.abs(vec[:, :, 1]) > 0.7 * length  # edges running across the vehicle (y)
    width = np.where(lateral, length, np.inf).min(axis=1)
    return width < ratio * mesh.element_size
