"""The soft flesh layer of the reference pedestrian (issue 7): geometry, mass bookkeeping, and the layer's
force against a closed form in the kernel."""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.pedestrian.anthropometry import load_soft_tissue
from pedcert.pedestrian.builder import build_am50
from pedcert.pedestrian.flesh import check_layer, point_mass_properties, skin_masses


@pytest.fixture(scope="module")
def model():
    return build_am50()


def test_every_layer_is_proper_and_as_thick_as_its_table_row(model):
    """Bone shell = skin inset by the row's thickness, node for node (|skin_i - bone_i| = thickness); every
    hexahedron has positive det J at all 8 corners (caps included); the skin is the unchanged contact shell;
    the feet (thickness 0) stay rigid shells."""
    tissue = load_soft_tissue()
    for s in model.segments.values():
        t = tissue[s.surface].thickness
        if t == 0.0:
            assert not s.has_flesh
            continue
        q = check_layer(s.bone_nodes, s.nodes, s.quads, s.name)
        assert q["thickness_min"] == pytest.approx(t, abs=1e-9) and q["thickness_max"] == pytest.approx(t)
        assert q["min_corner_ratio"] > 0.3, s.name  # measured 0.41 (upper arm) .. 0.76 (head)
        assert np.allclose(s.shape.level(s.nodes), 1.0)
    assert {s.name for s in model.segments.values() if not s.has_flesh} == {"foot_r", "foot_l"}


def test_box_layer_is_proper_at_the_corners(model):
    """The shoe box (flesh off in the table) inset by 25 mm, the sole-equivalent layer: every hexahedron is
    proper (also the corner ones); a face node moves by 25 mm, a corner node by 25 sqrt(3) mm (the box shrinks
    by 25 mm on every side, so the layer is 25 mm thick normal to every face)."""
    foot = model.segments["foot_r"]
    bone, quads = foot.shape.mesh(inset=25.0)
    assert np.array_equal(quads, foot.quads)
    q = check_layer(bone, foot.nodes, foot.quads, "foot box")
    assert q["min_corner_ratio"] > 0.0
    assert q["thickness_max"] == pytest.approx(25.0 * np.sqrt(3.0))
    with pytest.raises(ValueError, match=r"inset 50\.0 mm must lie in"):
        foot.shape.mesh(inset=50.0)


def test_rigid_part_plus_skin_masses_is_the_de_leva_segment(model):
    """Mass, CoG and inertia: rigid part + the skin-node point masses of the flesh (the kernel's lumping)
    recombine to the segment's de Leva values; the flesh layer holds mass_share of the segment (half of it
    on the skin nodes)."""
    tissue = load_soft_tissue()
    for s in model.segments.values():
        if not s.has_flesh:
            continue
        ms = skin_masses(s.bone_nodes, s.nodes, s.quads, s.flesh_density)
        assert 2.0 * ms.sum() == pytest.approx(tissue[s.surface].mass_share * s.mass, rel=1e-6)
        mp, cp, ip = point_mass_properties(s.nodes, ms)
        m = s.rigid_mass + mp
        c = (s.rigid_mass * s.rigid_cog + mp * cp) / m
        inertia = np.zeros((3, 3))
        for mass, cog, i in ((s.rigid_mass, s.rigid_cog, s.rigid_inertia), (mp, cp, ip)):
            d = cog - c
            inertia += i + mass * ((d @ d) * np.eye(3) - np.outer(d, d))
        assert m == pytest.approx(s.mass, rel=1e-12)
        assert c == pytest.approx(s.cog, abs=1e-9)
        assert inertia == pytest.approx(s.inertia, rel=1e-9, abs=1e-9 * np.abs(s.inertia).max())


def _patch_run(surface: str, thick: float, mass: float, speed: float, t_end: float, side: float = 60.0):
    """A side x side patch of the ``surface`` layer (2 x 2 hexahedra, kernel foam as the deck compiles it) on
    a frictionless rigid wall; its bone side a rigid plate of ``mass`` kg moving in at ``speed`` mm/ms; no
    bulk viscosity."""
    from pedcert.fe.hexas import HexaBlock, brick_mesh
    from pedcert.fe.materials import MaterialTable, Part
    from pedcert.fe.model import Control, FEModel
    from pedcert.fe.rigid import RigidBodies, RigidBody
    from pedcert.fe.rigidwall import RigidWall, RigidWallBlock
    from pedcert.fe.simulate import run_model
    from pedcert.pedestrian.deck_export import FLESH_ELFORM, deck_foam
    from pedcert.pedestrian.model import Segment

    law = load_soft_tissue()[surface]
    nodes, elems = brick_mesh(2, 2, 1, side, side, thick)  # z = 0: skin on the wall, z = thick: bone plate
    seg = Segment("patch", 1, 1.0, np.zeros(3), np.eye(3), nodes, np.zeros((0, 4), int), surface, "test")
    seg.flesh_density = 1.0e-6
    table = MaterialTable()
    table.materials.append(deck_foam(seg, law))
    table.parts.append(Part(material=0, hexa_form=FLESH_ELFORM))
    top = tuple(int(i) for i in np.nonzero(nodes[:, 2] == thick)[0])
    skin = np.nonzero(nodes[:, 2] == 0.0)[0]
    bodies = RigidBodies()
    bodies.add(
        RigidBody(
            nodes=top,
            mass=mass,
            cog=(side / 2, side / 2, thick),
            inertia=np.eye(3) * mass * 1e3,
            velocity=(0.0, 0.0, -speed),
            fixed=("x", "y", "rx", "ry", "rz"),
            record=True,
        )
    )
    wall = RigidWall("w", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), skin, fs=0.0, fd=0.0)
    fe = FEModel(
        nodes=nodes,
        # bulk viscosity off (on by default, as LS-DYNA's): the closed forms are of the law alone
        control=Control(t_end=t_end, dt_out=min(1.0, t_end / 200), bulk_q1=0.0, bulk_q2=0.0),
        history_nodes=[int(i) for i in skin],
        stages=[table, HexaBlock(elems, np.zeros(len(elems), np.int64)), bodies, RigidWallBlock([wall])],
    )
    h = run_model(fe)
    # layer strain: plate to skin (the skin nodes sink a little into the penalty wall)
    e = (thick - (np.asarray(h.channels["rigid_0_z"]) - h.node_x[:, :, 2].mean(axis=1))) / thick
    return h, law, e


@pytest.mark.skipif(
    not __import__("importlib").util.find_spec("pedcert._core"), reason="the compiled kernel is not built"
)
def test_flat_patch_force_is_area_times_the_law():
    """A 60 x 60 mm patch of the thigh layer (20 mm) pressed by a rigid plate (1e7 kg: its speed stays
    constant) at 0.2 m/s (quasi-static: 1.5 % of the initial wave speed). The foam has no Poisson coupling,
    so the layer is in uniaxial strain with nominal stress N(e) on the undeformed area: wall force
    F = A0 N(e), e = plate travel / thickness. Checked for e in 0.05 .. 0.6, across all three slopes and past
    the last point (last slope continues)."""
    thick, v, side = 20.0, 0.2, 60.0
    h, law, e = _patch_run("thigh", thick, 1.0e7, v, 0.62 * thick / v, side)
    assert h.status == "finished", h.message
    f = np.asarray(h.channels["rigidwall_w_force"])
    assert np.all(np.diff(e) > 0)  # loading throughout
    sel = (e > 0.05) & (e < 0.6)
    assert sel.sum() > 30
    expected = side * side * law.stress_at(e[sel]) * 1.0e-3  # mm^2 * MPa -> N; kN = mm^2 * GPa
    np.testing.assert_allclose(f[sel], expected, rtol=0.03, atol=2e-3)


@pytest.mark.skipif(
    not __import__("importlib").util.find_spec("pedcert._core"), reason="the compiled kernel is not built"
)
def test_heavy_impact_stops_in_the_steep_branch_without_inverting():
    """The head's scalp layer (6 mm, 60 x 60 mm) struck by a 4.54 kg plate (the head mass) at 10 m/s
    (kinetic energy 0.5 m v^2 = 227 J). No element inverts; at the largest compression the plate has
    stopped and the kernel's internal energy is the law's A0 t W(e), W(e) = int_0^e N de, at the layer strain
    it measures (plate to skin) within 0.5 % (measured: 179.84 against 179.83 J at e = 0.765: the steep
    branch beyond 0.6); internal energy + what the penalty wall stores = 227 J within 1 % (measured 47.1 J in
    the wall: its stiffness 0.5 sfs m / dt^2 on the light skin nodes). Without the wall's share the layer
    would stop at e = 0.797 (closed form: 2.278 + 10.51 d + 317.3 d^2 / 2 = 10.51 MPa, d = e - 0.6)."""
    thick, side, m, v = 6.0, 60.0, 4.54, 10.0
    h, law, e = _patch_run("head", thick, m, v, 2.0, side)
    assert h.status == "finished", h.message
    k = int(np.argmax(e))
    assert 0.6 < e[k] < 0.797
    assert abs(h.channels["rigid_0_vz"][k]) < 0.02 * v
    grid = np.linspace(0.0, 0.99, 9901)
    n = law.stress_at(grid)
    w = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(grid) * (n[1:] + n[:-1]))])  # MPa
    layer = side * side * thick * float(np.interp(e[k], grid, w)) * 1e-3  # mm^3 MPa = mJ -> J
    internal = float(h.channels["energy_internal"][k])
    assert internal == pytest.approx(layer, rel=5e-3)
    wall = -float(h.channels["rigidwall_w_work"][k])
    assert internal + wall == pytest.approx(0.5 * m * v**2, rel=0.01)
