"""Layered FE mesh of a generic vehicle (thesis appendix B, Fig. B-1 as described in its text).

Fig. B-1 is missing from the text; the layer stack pedcert builds from the description is

  outer surface = interface layer   quadrilateral shells on the outer surface, thickness TH per
                                    region (table B-6), elastic-plastic (plastic / steel bonnet)
  foam                              hexahedra between the interface layer and the compaction
                                    layer, depth OF per region (198 spoiler, 99 otherwise, RDS
                                    bonnet 64); one element through the depth by default
                                    (pedcert_assumptions.toml explains why), or ceil(OF / h)
  wrapping layers                   thin interface shells on the foam block's front (Ld side,
                                    FTH), rear (Tr side, RTH) and lateral (STH) faces, where B-6
                                    gives a thickness (pedcert reading of "wrapping front / rear /
                                    side interface layer": the block ends along the contour, as
                                    the curve ends are named Ld / Tr); optionally in ceil(OF / h)
                                    rows through the depth, so that they can buckle
  compaction layer                  rigid shells on the back face of the foam, the end stop (the
                                    kernel's contact with the interface layer makes it one)
  skeleton                          rigid bulkhead carrying the remaining mass (pedcert_assumptions)
  windshield, roof                  rigid shells (roof: flat extension, pedcert_assumptions)

Regions: spoiler (sp1, sp2), bumper (bp1-bp3), grill (grl), bonnet leading edge (bl1, bl2),
bonnet (bnt). Each region's foam is its own part. Neighbouring blocks share the nodes where their
layers coincide: equal depths share the whole boundary face, the spoiler's 198 mm shares the
bumper's 99 mm (layer counts matched, `foam_layers`); the RDS bonnet's 64 mm against the leading
edge's 99 mm meets only along the interface layer (unmatched layers, no shared nodes).

Foam direction: the columns of foam nodes run from the surface along the inward normal of the
contour section at that lateral position (the x-z section through the surface at constant top-view
parameter), Gaussian-smoothed over arc length (sigma = direction_smoothing_mm); it has no lateral
component, so the model stays symmetric and blocks meet cleanly at the edges. Unsmoothed normals
would cross within the 99-198 mm depth at the sharp spoiler nose and lower bumper corner
(radius ~15 mm) and invert elements.

The mesh is kernel-neutral data: numpy arrays (0-based), a part table, rigid-body groups.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pedcert.vehicles.geometry import VehicleGeometry, build_geometry
from pedcert.vehicles.tables import CURVES, REGIONS, load_assumptions, load_b6

FRONT_CURVES = CURVES[:-1]  # sp1 ... bnt, one closed chain


@dataclass(frozen=True)
class Part:
    """One part: a set of elements of one kind, region, layer and material."""

    pid: int
    name: str
    kind: str  # "shell" | "hexa"
    region: str  # spoiler, bumper, grill, bonnet_lead, bonnet, windshield, roof, skeleton
    layer: str  # interface, wrap_front, wrap_rear, wrap_side, foam, compaction, rigid
    material: str  # key into materials.vehicle_materials()
    thickness: float  # mm (shells), 0 for hexahedra
    rigid: bool


@dataclass(frozen=True)
class VehicleMesh:
    """Mesh arrays of one generic vehicle (mm; 0-based node rows).

    nodes       (n, 3) float64, mm
    shells      (ns, 4) int64 node rows, counter-clockwise seen from outside; a triangle repeats
                its 3rd node as 4th
    shell_part  (ns,) int64 index into `parts`
    hexes       (nh, 8) int64 node rows, LS-DYNA order (1-4 one face, 5-8 the opposite face),
                positive Jacobian
    hexa_part   (nh,) int64 index into `parts`
    parts       part table (index = position)
    rigid_bodies  name -> part indices merged into one rigid body (the vehicle)
    surfaces    name -> part indices: "outer" is what a pedestrian or impactor touches (interface
                layers, windshield, roof)
    contacts    (name, part indices A, part indices B): the end-stop contacts, interface layer of a
                region against its compaction layer (thesis appendix B)
    """

    shape: str
    element_size: float
    nodes: np.ndarray
    shells: np.ndarray
    shell_part: np.ndarray
    hexes: np.ndarray
    hexa_part: np.ndarray
    parts: list[Part]
    rigid_bodies: dict[str, list[int]] = field(default_factory=dict)
    surfaces: dict[str, list[int]] = field(default_factory=dict)
    contacts: list[tuple[str, list[int], list[int]]] = field(default_factory=list)

    def part_index(self, name: str) -> int:
        for i, p in enumerate(self.parts):
            if p.name == name:
                return i
        raise KeyError(f"no part '{name}'")


class _NodeTable:
    """Node store with keyed de-duplication (keys are exact construction indices, not positions)."""

    def __init__(self) -> None:
        self.xyz: list[np.ndarray] = []
        self.index: dict[tuple, int] = {}

    def add(self, key: tuple, xyz: np.ndarray) -> int:
        if key not in self.index:
            self.index[key] = len(self.xyz)
            self.xyz.append(np.asarray(xyz, float))
        return self.index[key]


#: Foam depth all regions but the spoiler share (table B-6 OF = 99 mm); layer thicknesses are
#: matched to it so that blocks of depth 99 and 198 (spoiler) share nodes where they touch.
BASE_DEPTH = 99.0


def foam_layers(depth: float, h: float) -> int:
    """Number of foam layers through `depth` (mm) for element size `h`.

    ceil(depth / h), except that a depth that is a whole multiple of BASE_DEPTH gets that
    multiple of BASE_DEPTH's count, so layer faces line up across region boundaries.
    """
    base = max(1, int(np.ceil(BASE_DEPTH / h - 1e-9)))
    ratio = depth / BASE_DEPTH
    if abs(ratio - round(ratio)) < 1e-9 and round(ratio) >= 1:
        return base * round(ratio)
    return max(1, int(np.ceil(depth / h - 1e-9)))


def _grid_params(geo: VehicleGeometry, h: float) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Arc-length parameters along each front curve and lateral parameters shared by all."""
    s_par = {}
    for name in FRONT_CURVES:
        mid = geo.curves[name].mid
        n = max(1, int(np.ceil(mid.length() / h - 1e-9)))
        s_par[name] = mid.arc_parameters(n)
    nv = 1
    for name in FRONT_CURVES:
        for top in (geo.curves[name].top_ld, geo.curves[name].top_tr):
            nv = max(nv, int(np.ceil(top.length() / h - 1e-9)))
    return s_par, np.linspace(0.0, 1.0, nv + 1)


def _smoothed_inward(xz: np.ndarray, sigma: float) -> np.ndarray:
    """Unit inward normals (n, 2) of the polyline xz (n, 2), Gaussian-smoothed over arc length."""
    seg = np.diff(xz, axis=0)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(seg, axis=1))])
    tang = np.gradient(xz, arc, axis=0, edge_order=1)
    tang /= np.linalg.norm(tang, axis=1)[:, None]
    inward = np.column_stack([-tang[:, 1], tang[:, 0]])  # outward (tz, -tx) points ahead / up
    w = np.exp(-0.5 * ((arc[:, None] - arc[None, :]) / sigma) ** 2)
    sm = w @ inward
    return sm / np.linalg.norm(sm, axis=1)[:, None]


def _hex_jacobians(nodes: np.ndarray, hexes: np.ndarray) -> np.ndarray:
    """Jacobian determinants (nh, 9) at the 8 corners and the centre of trilinear hexahedra."""
    x = nodes[hexes]  # (nh, 8, 3)
    xi = np.array(
        [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1], [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]],
        float,
    )
    pts = np.vstack([xi, [[0.0, 0.0, 0.0]]])
    out = np.empty((len(hexes), len(pts)))
    for k, (a, b, c) in enumerate(pts):
        dn = np.empty((8, 3))
        dn[:, 0] = xi[:, 0] * (1 + xi[:, 1] * b) * (1 + xi[:, 2] * c) / 8
        dn[:, 1] = xi[:, 1] * (1 + xi[:, 0] * a) * (1 + xi[:, 2] * c) / 8
        dn[:, 2] = xi[:, 2] * (1 + xi[:, 0] * a) * (1 + xi[:, 1] * b) / 8
        jac = np.einsum("eni,nj->eij", x, dn)
        out[:, k] = np.linalg.det(jac)
    return out


def hex_volumes(nodes: np.ndarray, hexes: np.ndarray) -> np.ndarray:
    """Volumes (nh,) mm^3 by 2x2x2 Gauss quadrature of the trilinear map."""
    x = nodes[hexes]
    xi = np.array(
        [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1], [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]],
        float,
    )
    g = 1.0 / np.sqrt(3.0)
    vol = np.zeros(len(hexes))
    for a in (-g, g):
        for b in (-g, g):
            for c in (-g, g):
                dn = np.empty((8, 3))
                dn[:, 0] = xi[:, 0] * (1 + xi[:, 1] * b) * (1 + xi[:, 2] * c) / 8
                dn[:, 1] = xi[:, 1] * (1 + xi[:, 0] * a) * (1 + xi[:, 2] * c) / 8
                dn[:, 2] = xi[:, 2] * (1 + xi[:, 0] * a) * (1 + xi[:, 1] * b) / 8
                vol += np.linalg.det(np.einsum("eni,nj->eij", x, dn))
    return vol


def shell_areas(nodes: np.ndarray, shells: np.ndarray) -> np.ndarray:
    """Areas (ns,) mm^2 of quadrilaterals (two triangles) or triangles (repeated 4th node)."""
    p = nodes[shells]
    a1 = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    a2 = 0.5 * np.linalg.norm(np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]), axis=1)
    return a1 + a2


def shell_normals(nodes: np.ndarray, shells: np.ndarray) -> np.ndarray:
    """Unit normals (ns, 3) from the diagonals (right-hand rule on the node order)."""
    p = nodes[shells]
    n = np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1])
    return n / np.linalg.norm(n, axis=1)[:, None]


def resolve_wall_rows(wall_rows: bool | None) -> bool:
    """``wall_rows`` as given, or (None) the assumptions' [mesh] wall_rows."""
    if wall_rows is None:
        return bool(load_assumptions()["mesh"].get("wall_rows", False))
    return bool(wall_rows)


def build_mesh(
    shape: str,
    element_size: float | None = None,
    geo: VehicleGeometry | None = None,
    through_depth: int | None = None,
    wall_rows: bool | None = None,
) -> VehicleMesh:
    """The layered mesh of `shape` with edge length about `element_size` mm (default: assumptions).

    through_depth: foam hexahedra through the depth OF; 0 = as many as the element size asks
    (`foam_layers`); None = pedcert_assumptions.toml [mesh] foam_through_depth.
    wall_rows: wrapping walls in ceil(OF / h) rows (a one-row wall cannot buckle); None = the
    assumptions' [mesh] wall_rows.
    """
    shape = shape.upper()
    geo = geo or build_geometry(shape)
    assume = load_assumptions()
    h = float(element_size or assume["mesh"]["element_size_mm"])
    if not 2.0 <= h <= 200.0:
        raise ValueError(f"element size {h} mm outside [2, 200] mm")
    if through_depth is None:
        through_depth = int(assume["mesh"].get("foam_through_depth", 0))
    wall_rows = resolve_wall_rows(wall_rows)
    if through_depth < 0:
        raise ValueError(f"foam elements through the depth must be >= 0, got {through_depth}")
    sigma = float(assume["mesh"]["direction_smoothing_mm"])
    b6 = load_b6()
    s_par, v = _grid_params(geo, h)
    nv = len(v) - 1

    # Contour rows of the front chain: (curve, s); joints appear once.
    rows: list[tuple[str, float]] = []
    row_region: list[str] = []
    for name in FRONT_CURVES:
        ss = s_par[name] if not rows else s_par[name][1:]
        for s in ss:
            rows.append((name, float(s)))
            row_region.append(geo.region_of(name))
    nr = len(rows)
    # Surface points (nr, nv + 1, 3) for y >= 0.
    surf = np.array([geo.curves[c].point(np.full(nv + 1, s), v) for c, s in rows])
    surf[:, 0, 1] = 0.0
    # Inward directions per row and lateral column: each lateral column v is its own section
    # contour (the edge sections are sheared against the midsection by the top-view offsets).
    inward = np.stack([_smoothed_inward(surf[:, k][:, [0, 2]], sigma) for k in range(nv + 1)], axis=1)
    cols = np.arange(-nv, nv + 1)  # column j: y = sign(j) * y(|j|)

    def pos(r: int, j: int, depth: float) -> np.ndarray:
        p = surf[r, abs(j)].copy()
        if j < 0:
            p[1] = -p[1]
        p[0] += depth * inward[r, abs(j), 0]
        p[2] += depth * inward[r, abs(j), 1]
        return p

    nodes = _NodeTable()
    parts: list[Part] = []
    shells: list[list[int]] = []
    shell_part: list[int] = []
    hexes: list[list[int]] = []
    hexa_part: list[int] = []

    def new_part(**kw) -> int:
        parts.append(Part(pid=len(parts) + 1, **kw))
        return len(parts) - 1

    def quad(a, b, c, d, pidx):
        shells.append([a, b, c, d])
        shell_part.append(pidx)

    mats = {"spoiler": None}
    del mats
    # Interface layer on the outer surface, one part per region.
    region_rows = {reg: [r for r in range(nr) if row_region[r] == reg] for reg in REGIONS}
    for reg in REGIONS:
        m = b6[reg]
        mid = m.MT if m.MT is not None else 9900004
        ip = new_part(
            name=f"{reg}_interface",
            kind="shell",
            region=reg,
            layer="interface",
            material=f"interface_{mid}",
            thickness=m.TH,
            rigid=False,
        )
        rr = region_rows[reg]
        r0, r1 = rr[0] - (1 if rr[0] > 0 else 0), rr[-1]
        for r in range(r0, r1):
            for j in cols[:-1]:
                a = nodes.add(("s", r, j), pos(r, j, 0.0))
                b = nodes.add(("s", r, j + 1), pos(r, j + 1, 0.0))
                c = nodes.add(("s", r + 1, j + 1), pos(r + 1, j + 1, 0.0))
                d = nodes.add(("s", r + 1, j), pos(r + 1, j, 0.0))
                quad(a, b, c, d, ip)  # outward: (+y) x (along the contour) points out
        # Foam block: rows r0..r1, layers 0..nl.
        depth = m.offset(shape)
        nl = foam_layers(depth, h) if through_depth == 0 else through_depth
        fp = new_part(
            name=f"{reg}_foam",
            kind="hexa",
            region=reg,
            layer="foam",
            material=f"foam_{reg}",
            thickness=0.0,
            rigid=False,
        )
        cp = new_part(
            name=f"{reg}_compaction",
            kind="shell",
            region=reg,
            layer="compaction",
            material="rigid",
            thickness=float(assume["rigid"]["shell_thickness_mm"]),
            rigid=True,
        )

        def fn(r, j, layer, depth=depth, nl=nl):
            if layer == 0:
                return nodes.add(("s", r, j), pos(r, j, 0.0))
            # keyed by the depth reached: blocks whose layers coincide share nodes
            dz = depth * layer / nl
            return nodes.add(("f", r, j, round(dz, 6)), pos(r, j, dz))

        for r in range(r0, r1):
            for j in cols[:-1]:
                for layer in range(nl):
                    lo = [fn(r, j, layer), fn(r + 1, j, layer), fn(r + 1, j + 1, layer), fn(r, j + 1, layer)]
                    hi = [
                        fn(r, j, layer + 1),
                        fn(r + 1, j, layer + 1),
                        fn(r + 1, j + 1, layer + 1),
                        fn(r, j + 1, layer + 1),
                    ]
                    hexes.append(lo + hi)
                    hexa_part.append(fp)
                quad(fn(r, j, nl), fn(r, j + 1, nl), fn(r + 1, j + 1, nl), fn(r + 1, j, nl), cp)
        # Wrapping layers on the block's faces where table B-6 gives a thickness, in the foam's
        # layers; with wall_rows in ceil(OF / h) rows whatever the foam's layer count (a wall one
        # element tall cannot buckle; pedcert_assumptions.toml). Rows between the faces are then the
        # wall's own nodes.
        for layer_name, th, faces in (
            ("wrap_front", m.FTH, "front"),
            ("wrap_rear", m.RTH, "rear"),
            ("wrap_side", m.STH, "side"),
        ):
            if th is None:
                continue
            wp = new_part(
                name=f"{reg}_{layer_name}",
                kind="shell",
                region=reg,
                layer=layer_name,
                material=f"interface_{mid}",
                thickness=th,
                rigid=False,
            )
            nw = foam_layers(depth, h) if wall_rows else nl
            for k in range(nw):
                if faces in ("front", "rear"):
                    r = r0 if faces == "front" else r1
                    for j in cols[:-1]:
                        quad(
                            fn(r, j, k, nl=nw),
                            fn(r, j + 1, k, nl=nw),
                            fn(r, j + 1, k + 1, nl=nw),
                            fn(r, j, k + 1, nl=nw),
                            wp,
                        )
                else:
                    for r in range(r0, r1):
                        for j in (cols[0], cols[-1]):
                            quad(
                                fn(r, j, k, nl=nw),
                                fn(r + 1, j, k, nl=nw),
                                fn(r + 1, j, k + 1, nl=nw),
                                fn(r, j, k + 1, nl=nw),
                                wp,
                            )

    # Windshield: its own grid (rigid).
    wsh = geo.curves["wsh"]
    ns_w = max(1, int(np.ceil(wsh.mid.length() / h)))
    nv_w = max(1, int(np.ceil(max(wsh.top_ld.length(), wsh.top_tr.length()) / h)))
    sw = wsh.mid.arc_parameters(ns_w)
    vw = np.linspace(0.0, 1.0, nv_w + 1)
    wgrid = np.array([wsh.point(np.full(nv_w + 1, s), vw) for s in sw])
    wgrid[:, 0, 1] = 0.0
    rigid_t = float(assume["rigid"]["shell_thickness_mm"])
    wp = new_part(
        name="windshield",
        kind="shell",
        region="windshield",
        layer="rigid",
        material="rigid",
        thickness=rigid_t,
        rigid=True,
    )
    roof_len = float(assume["roof"]["length_mm"])
    nroof = max(1, int(np.ceil(roof_len / h)))
    roof = np.array([wgrid[-1] - np.array([roof_len * k / nroof, 0.0, 0.0]) for k in range(nroof + 1)])
    rp = new_part(
        name="roof",
        kind="shell",
        region="roof",
        layer="rigid",
        material="rigid",
        thickness=rigid_t,
        rigid=True,
    )
    for tag, grid, pidx in (("w", wgrid, wp), ("roof", roof, rp)):
        wcols = np.arange(-(grid.shape[1] - 1), grid.shape[1])

        def wn(r, j, tag=tag, grid=grid):
            if tag == "roof" and r == 0:
                tag, grid, r = "w", wgrid, len(wgrid) - 1
            p = grid[r, abs(j)].copy()
            if j < 0:
                p[1] = -p[1]
            return nodes.add((tag, r, j), p)

        for r in range(len(grid) - 1):
            for j in wcols[:-1]:
                quad(wn(r, j), wn(r + 1, j), wn(r + 1, j + 1), wn(r, j + 1), pidx)

    # Skeleton bulkhead at the bonnet's rear end, spanning the compaction layer's height.
    xyz = np.array(nodes.xyz)
    comp_nodes = np.unique(
        np.array(
            [s for s, p in zip(shells, shell_part, strict=True) if parts[p].layer == "compaction"]
        ).ravel()
    )
    zlo, zhi = xyz[comp_nodes, 2].min(), xyz[comp_nodes, 2].max()
    xb = float(xyz[comp_nodes, 0].min()) - 0.5 * h  # just behind the rearmost compaction point
    half = float(surf[:, -1, 1].max())
    kp = new_part(
        name="skeleton",
        kind="shell",
        region="skeleton",
        layer="rigid",
        material="skeleton",
        thickness=rigid_t,
        rigid=True,
    )
    nz = max(1, int(np.ceil((zhi - zlo) / (4 * h))))
    ny = max(1, int(np.ceil(half / (4 * h))))
    for i in range(nz):
        for j in range(-ny, ny):

            def bn(i, j):
                return nodes.add(("k", i, j), np.array([xb, half * j / ny, zlo + (zhi - zlo) * i / nz]))

            quad(bn(i, j), bn(i, j + 1), bn(i + 1, j + 1), bn(i + 1, j), kp)

    xyz = np.array(nodes.xyz)
    hx = np.array(hexes, dtype=np.int64)
    jac = _hex_jacobians(xyz, hx)
    if np.all(jac < 0):
        hx = hx[:, [0, 3, 2, 1, 4, 7, 6, 5]]
        jac = -jac
    rigid_parts = [i for i, p in enumerate(parts) if p.rigid]
    index = {p.name: i for i, p in enumerate(parts)}
    outer = [index[f"{reg}_interface"] for reg in REGIONS] + [index["windshield"], index["roof"]]
    contacts = [
        (f"end_stop_{reg}", [index[f"{reg}_interface"]], [index[f"{reg}_compaction"]]) for reg in REGIONS
    ]
    return VehicleMesh(
        shape,
        h,
        xyz,
        np.array(shells, dtype=np.int64),
        np.array(shell_part, dtype=np.int64),
        hx,
        np.array(hexa_part, dtype=np.int64),
        parts,
        {"vehicle": rigid_parts},
        {"outer": outer},
        contacts,
    )


def mesh_quality(mesh: VehicleMesh) -> dict[str, float]:
    """Minimum hex Jacobian ratio (min corner det / centre det), min hex volume, min shell area."""
    jac = _hex_jacobians(mesh.nodes, mesh.hexes)
    return {
        "hex_min_jacobian": float(jac.min()),
        "hex_min_jacobian_ratio": float((jac.min(axis=1) / jac.max(axis=1)).min()),
        "hex_min_volume": float(hex_volumes(mesh.nodes, mesh.hexes).min()),
        "shell_min_area": float(shell_areas(mesh.nodes, mesh.shells).min()),
    }
