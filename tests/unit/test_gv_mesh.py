"""Generic-vehicle mesh: valid elements, symmetry, layer thicknesses, mass balance (table B-1)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from pedcert.vehicles.export import run_mesh
from pedcert.vehicles.materials import mass_budget, part_masses, vehicle_materials
from pedcert.vehicles.mesh import _hex_jacobians, build_mesh, foam_layers, shell_areas, shell_normals
from pedcert.vehicles.mesh_ops import sliver_columns
from pedcert.vehicles.tables import REGIONS, load_b1, load_b6

SHAPES = ("FCR", "MPV", "RDS", "SUV")


@pytest.fixture(scope="module")
def meshes():
    return {s: build_mesh(s, 40.0) for s in SHAPES}


@pytest.fixture(scope="module")
def fcr_default():
    return build_mesh("FCR")


@pytest.fixture(scope="module")
def layered():
    """Several foam layers through the depth (ceil(OF / h)), the alternative to the default one."""
    return {s: build_mesh(s, 30.0, through_depth=0) for s in SHAPES}


def _all_meshes(meshes, fcr_default, layered=None):
    return [*meshes.values(), fcr_default, *(layered or {}).values()]


def test_positive_jacobians_and_no_degenerate_shells(meshes, fcr_default, layered):
    for m in _all_meshes(meshes, fcr_default, layered):
        jac = _hex_jacobians(m.nodes, m.hexes)
        assert jac.min() > 0.0, m.shape
        # corner Jacobians within a factor 3 of each other in every hexahedron (no near-collapse)
        assert (jac.min(axis=1) / jac.max(axis=1)).min() > 0.3, m.shape
        assert shell_areas(m.nodes, m.shells).min() > 0.01 * m.element_size**2, m.shape


def test_arrays_and_indices(fcr_default):
    m = fcr_default
    assert m.nodes.shape[1] == 3 and m.shells.shape[1] == 4 and m.hexes.shape[1] == 8
    assert m.shells.dtype == np.int64 and m.hexes.dtype == np.int64
    assert m.shells.min() >= 0 and m.shells.max() < len(m.nodes) and m.hexes.max() < len(m.nodes)
    used = np.zeros(len(m.nodes), bool)
    used[m.shells.ravel()] = True
    used[m.hexes.ravel()] = True
    assert used.all()
    assert len(m.shell_part) == len(m.shells) and len(m.hexa_part) == len(m.hexes)
    assert {m.parts[i].kind for i in m.shell_part} == {"shell"} and {
        m.parts[i].kind for i in m.hexa_part
    } == {"hexa"}


@pytest.mark.parametrize("shape", SHAPES)
def test_symmetric_about_y0(meshes, shape):
    m = meshes[shape]
    mirror = m.nodes * np.array([1.0, -1.0, 1.0])
    dist, _ = cKDTree(m.nodes).query(mirror)
    assert dist.max() < 1e-9
    for elems in (m.shells, m.hexes):
        c = m.nodes[elems].mean(axis=1)
        dist, _ = cKDTree(c).query(c * np.array([1.0, -1.0, 1.0]))
        assert dist.max() < 1e-9


@pytest.mark.parametrize("shape", SHAPES)
def test_foam_depth_is_table_b6_offset(meshes, layered, shape):
    """Each foam column runs from the interface to the compaction layer over OF (B-6; RDS bonnet 64):
    one element through the depth by default, foam_layers(OF, h) >= ceil(OF / h) when layered."""
    b6 = load_b6()
    for m, layers in ((meshes[shape], None), (layered[shape], foam_layers)):
        for reg in REGIONS:
            depth = b6[reg].offset(shape)
            nl = 1 if layers is None else layers(depth, m.element_size)
            assert nl >= (1 if layers is None else np.ceil(depth / m.element_size - 1e-9))
            sel = m.hexa_part == m.part_index(f"{reg}_foam")
            x = m.nodes[m.hexes[sel]]
            np.testing.assert_allclose(np.linalg.norm(x[:, 4] - x[:, 0], axis=1), depth / nl, rtol=1e-12)
            assert m.parts[m.part_index(f"{reg}_interface")].thickness == b6[reg].TH


@pytest.mark.parametrize("shape", SHAPES)
def test_wrapping_walls_can_have_rows_through_the_depth(shape):
    """With wall_rows each wrapping wall spans OF in foam_layers(OF, h) rows whatever the foam's layer
    count (a wall one bilinear shell tall has no buckling mode and crushed edge-on as a strut: FCR cases
    1, 3, 8); its depth edges (node 1 -> 4) are OF / rows long and its inner rows are nodes of no
    hexahedron, also in the run mesh (the foam collapse keeps them). Without, one row."""
    m, b6 = run_mesh(shape, 40.0), load_b6()  # the default has the rows
    one = run_mesh(shape, 40.0, wall_rows=False)
    walls = [i for i, p in enumerate(one.parts) if p.layer.startswith("wrap_")]
    assert (np.isin(one.shell_part, walls)).sum() < (np.isin(m.shell_part, walls)).sum()
    in_foam = np.zeros(len(m.nodes), bool)
    in_foam[m.hexes.ravel()] = True
    n_walls = 0
    for i, part in enumerate(m.parts):
        if not part.layer.startswith("wrap_"):
            continue
        depth = b6[part.region].offset(shape)
        rows = foam_layers(depth, m.element_size)
        q = m.shells[m.shell_part == i]
        edge = np.linalg.norm(m.nodes[q[:, 3]] - m.nodes[q[:, 0]], axis=1)
        np.testing.assert_allclose(edge, depth / rows, rtol=1e-9, err_msg=part.name)
        assert rows == 1 or (~in_foam[q.ravel()]).any(), part.name
        n_walls += 1
    assert n_walls >= 4  # B-6: spoiler RTH/FTH, bonnet lead RTH, bonnet FTH/STH


def test_interface_normals_point_out_of_the_foam(fcr_default):
    m = fcr_default
    face_owner = {}
    for e, h in enumerate(m.hexes):
        face_owner[tuple(sorted(h[:4]))] = e
    hex_c = m.nodes[m.hexes].mean(axis=1)
    for i, p in enumerate(m.parts):
        if p.layer != "interface":
            continue
        sel = np.where(m.shell_part == i)[0]
        n = shell_normals(m.nodes, m.shells[sel])
        c = m.nodes[m.shells[sel]].mean(axis=1)
        owner = np.array([face_owner[tuple(sorted(s))] for s in m.shells[sel]])
        assert np.all(np.einsum("ij,ij->i", n, c - hex_c[owner]) > 0), p.name


def test_rigid_layers_form_the_vehicle_body(fcr_default):
    m = fcr_default
    names = {m.parts[i].name for i in m.rigid_bodies["vehicle"]}
    assert names == {f"{r}_compaction" for r in REGIONS} | {"windshield", "roof", "skeleton"}
    assert all(m.parts[i].rigid for i in m.rigid_bodies["vehicle"])


@pytest.mark.parametrize("shape", SHAPES)
def test_total_mass_equals_table_b1(meshes, shape):
    m = meshes[shape]
    mats = vehicle_materials(shape, m)
    masses = part_masses(m, mats)
    budget = mass_budget(m, mats)
    skel = (
        budget["skeleton_rho"]
        * m.parts[m.part_index("skeleton")].thickness
        * shell_areas(m.nodes, m.shells)[m.shell_part == m.part_index("skeleton")].sum()
    )
    assert masses.sum() + skel == pytest.approx(load_b1()[shape].m, rel=1e-12)
    assert 0.0 < budget["deformable"] < 0.05 * budget["total_b1"]


def test_foam_curves_match_the_design_reading():
    """DESIGN.md §6: bonnet-lead foam 80 kPa at 1 % then a plateau; bumper 19 kPa at 30 %, 62 kPa at 85 %."""
    mats = vehicle_materials("FCR")
    ble, bumper = mats["foam_bonnet_lead"], mats["foam_bumper"]
    assert ble.stress(0.01) == pytest.approx(8.0e-5, rel=1e-9)
    assert ble.stress(0.5) == pytest.approx(8.0e-5, rel=1e-6)
    assert bumper.stress(0.2999) == pytest.approx(6.337e-5 * 0.2999, rel=1e-9)
    assert bumper.stress(0.8497) == pytest.approx(6.337e-5 * 0.2999 + 7.743e-5 * 0.5498, rel=1e-9)
    assert float(bumper.stress(0.8497)) == pytest.approx(6.16e-5, rel=1e-3)


def test_surfaces_and_end_stop_contacts(fcr_default):
    m = fcr_default
    outer = {m.parts[i].name for i in m.surfaces["outer"]}
    assert outer == {f"{r}_interface" for r in REGIONS} | {"windshield", "roof"}
    assert [c[0] for c in m.contacts] == [f"end_stop_{r}" for r in REGIONS]
    for _, a, b in m.contacts:
        assert m.parts[a[0]].layer == "interface" and m.parts[b[0]].layer == "compaction"
        assert m.parts[a[0]].region == m.parts[b[0]].region


@pytest.mark.parametrize("shape", SHAPES)
def test_foam_blocks_do_not_interpenetrate(meshes, shape):
    """Element centres of one region's foam keep at least a quarter element from every other region's."""
    m = meshes[shape]
    c = m.nodes[m.hexes].mean(axis=1)
    reg = np.array([m.parts[p].region for p in m.hexa_part])
    for r in REGIONS:
        d, _ = cKDTree(c[reg != r]).query(c[reg == r])
        assert d.min() > 0.25 * m.element_size, r


def test_no_coincident_nodes(meshes, fcr_default, layered):
    """Blocks whose layers coincide share nodes (spoiler 198 mm over the bumper's 99 mm): no duplicates."""
    for m in _all_meshes(meshes, fcr_default, layered):
        pairs = cKDTree(m.nodes).query_pairs(1e-6)
        assert not pairs, (m.shape, len(pairs))


def test_spoiler_and_bumper_foam_are_connected(layered):
    m = layered["FCR"]
    sp = set(m.hexes[m.hexa_part == m.part_index("spoiler_foam")].ravel())
    bp = set(m.hexes[m.hexa_part == m.part_index("bumper_foam")].ravel())
    shared = np.array(sorted(sp & bp))
    # the shared face reaches 99 mm deep into the vehicle, not only the surface line
    assert len(shared) > 2 * len(np.unique(m.nodes[shared, 1]))


def test_mesh_is_deterministic():
    a, b = build_mesh("MPV", 50.0), build_mesh("MPV", 50.0)
    for name in ("nodes", "shells", "shell_part", "hexes", "hexa_part"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.parts == b.parts


def test_wall_rows_default_comes_from_the_assumptions():
    """None reads [mesh] wall_rows of pedcert_assumptions.toml (true: rows through the depth); an
    explicit value wins either way."""
    from pedcert.vehicles.mesh import resolve_wall_rows
    from pedcert.vehicles.tables import load_assumptions

    assert resolve_wall_rows(None) is bool(load_assumptions()["mesh"]["wall_rows"]) is True
    assert resolve_wall_rows(True) is True and resolve_wall_rows(False) is False


@pytest.mark.parametrize("shape", SHAPES)
def test_no_sliver_columns_and_no_thin_shells_on_the_arc_length_grid(shape):
    """Lateral grid by arc length along the top-view curves (geometry.CurveSurface.point): no foam column
    is narrower across the vehicle than 0.5 h, and no deformable shell's area / longest edge is below
    0.06 h at h 40 and 20. By Bezier parameter there were 110-328 sliver columns per shape at h 40 and
    RDS bonnet shells of 1.95 mm (0.049 h; 0.76 mm = 0.038 h at h 20) at the rear corners; now the least
    is the RDS bonnet's 4.2 mm (0.105 h) and 1.36 mm (0.068 h): skewed quads where the swept edge runs
    almost along the rows, which a structured grid cannot avoid."""
    for h in (40.0, 20.0):
        m = run_mesh(shape, h)
        assert not sliver_columns(m, 0.5).any(), h
        x = m.nodes[m.shells]
        longest = np.linalg.norm(np.roll(x, -1, axis=1) - x, axis=2).max(axis=1)
        deformable = ~np.array([m.parts[p].rigid for p in m.shell_part])
        length = (shell_areas(m.nodes, m.shells) / longest)[deformable]
        assert length.min() > 0.06 * h, (h, length.min())
