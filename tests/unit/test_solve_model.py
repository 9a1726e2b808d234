"""Deck -> FEModel: how each model and setup keyword reaches the kernel, checked against the
numbers the deck states (and one closed-form run: a rigid pendulum on a revolute joint)."""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.deck import Deck, DeckError, read_deck, write_deck
from pedcert.fe.hexas import brick_mesh
from pedcert.fe.materials import Foam, Plastic
from pedcert.fe.simulate import run_model
from pedcert.solve import compile_deck
from tests.unit.solve_decks import STEEL, pendulum


def _stage(model, name):
    return next(s for s in model.stages if type(s).__name__ == name)


def _base_deck() -> Deck:
    d = Deck(title="mapping")
    n, e = brick_mesh(2, 1, 1, 20.0, 10.0, 10.0)
    d.add_nodes(np.arange(1, len(n) + 1), n)
    d.add_solids([1, 2], 1, e + 1)
    d.add("SECTION_SOLID", secid=1, elform=2)
    d.add("CONTROL_TERMINATION", endtim=0.01)
    return d


def test_rigid_pendulum_period_closed_form():
    """Compound pendulum: I_O = I_G + m d^2 = 1 + 0.1 * 10^2 = 11 kg mm^2, m g d = 0.1 * 1 * 10,
    T = 2 pi sqrt(I_O / (m g d)) (1 + theta0^2 / 16) = 20.8520 ms for theta0 = 0.1 rad. The base
    is a light rigid cube held in all DOFs (so the joint is joined to the ground, see compile)."""
    model, _ = compile_deck(pendulum())
    h = run_model(model)
    assert h.ok
    th = np.arctan2(h.channels["rigid_1_y"], -h.channels["rigid_1_z"])
    k = np.flatnonzero(np.diff(np.sign(th)) != 0)
    t0 = h.time[k] - th[k] * (h.time[k + 1] - h.time[k]) / (th[k + 1] - th[k])
    expected = 2 * np.pi * np.sqrt(11.0 / 1.0) * (1 + 0.1**2 / 16)
    assert 2 * (t0[1] - t0[0]) == pytest.approx(expected, rel=1e-4)
    assert np.abs(h.channels["joint_0_gap"]).max() < 1e-3  # mm


def test_materials_map_to_the_kernel_laws(tmp_path):
    d = _base_deck()
    d.add("MAT_PIECEWISE_LINEAR_PLASTICITY", mid=1, ro=7.85e-6, e=210.0, pr=0.3, sigy=0.25, etan=1.5)
    d.add_part(1, "p", secid=1, mid=1)
    mat = _stage(compile_deck(d)[0], "MaterialTable").materials[0]
    # LS-DYNA: ETAN is the tangent modulus, so the yield stress grows at E ETAN / (E - ETAN) = 1.5108 GPa
    assert mat == Plastic(7.85e-6, 210.0, 0.3, ((0.0, 0.25), (1.0, 0.25 + 210.0 * 1.5 / (210.0 - 1.5))))
    d.materials[1].values.update(lcss=4)
    d.add_curve(4, [0.0, 0.1, 0.3], [0.25, 0.3, 0.32])
    mat = _stage(compile_deck(d)[0], "MaterialTable").materials[0]
    assert mat.curve == ((0.0, 0.25), (0.1, 0.3), (0.3, 0.32))
    d.materials[1].values.update(c=40.0, p=5.0)
    with pytest.raises(DeckError, match=r"C=40\.0 is not supported"):
        compile_deck(d)


def test_control_solid_psfail_marks_the_parts_of_its_set_for_erosion():
    """*CONTROL_SOLID PSFAIL = part set: those parts' solids are deleted when inverted (Part.erode); no
    PSFAIL, no erosion; an undefined set is refused with its line."""
    d = _base_deck()
    d.add("MAT_ELASTIC", mid=1, ro=1e-6, e=1.0, pr=0.3)
    d.add_part(1, "p", secid=1, mid=1)
    assert not _stage(compile_deck(d)[0], "MaterialTable").parts[0].erode
    d.add_part_set(7, [1])
    d.add("CONTROL_SOLID", psfail=7)
    table = _stage(compile_deck(d)[0], "MaterialTable")
    assert table.parts[0].erode and table.fields(None)["part_erode"].tolist() == [1]
    d.setup[-1].values.update(psfail=8)
    with pytest.raises(DeckError, match=r"PSFAIL: part set 8 is not defined") as e:
        compile_deck(d)
    assert "CONTROL_SOLID" in str(e.value)
    d.setup[-1].values.update(psfail=7)
    d.add("CONTROL_SOLID", psfail=7)  # a second one: LS-DYNA would keep one, silently
    with pytest.raises(DeckError, match=r"a second \*CONTROL_SOLID \(the first is at "):
        compile_deck(d)


def test_gv_deck_foam_and_rigid_skeleton_compile_to_table_b6():
    """The GV export (MAT_057 with the B-6 loading curve, HU = 1 - AB) comes back as the
    kernel's foam with the same loading curve and AB; the rigid parts merge into one body."""
    from pedcert.vehicles.export import PART_ID0, vehicle_deck
    from pedcert.vehicles.materials import FoamMaterial, vehicle_materials
    from pedcert.vehicles.mesh import build_mesh

    mesh = build_mesh("FCR", 50.0)
    deck = vehicle_deck(mesh)
    deck.add("CONTROL_TERMINATION", endtim=0.1)
    model, rep = compile_deck(deck)
    table = _stage(model, "MaterialTable")
    foams = {k: m for k, m in vehicle_materials("FCR", mesh).items() if isinstance(m, FoamMaterial)}
    seen = 0
    for row, pid in enumerate(rep.part_ids):
        m = table.materials[row]
        if isinstance(m, Foam):
            key = next(p.material for p in mesh.parts if p.pid == pid - PART_ID0)
            ref = foams[key]
            np.testing.assert_allclose(m.stress(ref.curve[:, 0]), ref.curve[:, 1], rtol=1e-12)
            assert m.dissipated_fraction == pytest.approx(ref.energy_absorption, abs=1e-12)
            assert m.rho == ref.rho
            seen += 1
    assert seen >= 5
    # *CONTROL_SOLID PSFAIL = GV_FOAM: every foam part, and only those, deletes its inverted solids
    erode = {pid for row, pid in enumerate(rep.part_ids) if table.parts[row].erode}
    assert erode == {pid for row, pid in enumerate(rep.part_ids) if isinstance(table.materials[row], Foam)}
    assert len(rep.body_parts) == 1 and len(rep.body_parts[0]) > 1
    assert len(rep.contact_ids) == len(mesh.contacts)


def test_reference_pedestrian_deck_compiles():
    """The reference pedestrian deck: one rigid body per segment with its *PART_INERTIA mass,
    14 spherical joints with their generalized stiffness, sensors as history nodes."""
    from pedcert.pedestrian.deck_export import reference_deck_text

    d = read_deck_text(reference_deck_text())
    d.add("CONTROL_TERMINATION", endtim=0.1)
    model, rep = compile_deck(d)
    bodies = _stage(model, "RigidBodies").bodies
    tm = sum(p.inertia["tm"] for p in d.parts.values() if p.inertia is not None)
    assert sum(b.mass for b in bodies) == pytest.approx(tm, rel=1e-12)
    joints = _stage(model, "Joints").joints
    assert len(joints) == len(d.joints) == 14
    assert all(j.curves[0] is not None and j.damping[0] > 0 for j in joints)
    heads = {r.values["heading"].strip() for r in d.history_nodes}
    assert {"HC", "T8"} <= heads and len(rep.history_ids) == len(d.history_nodes)


def read_deck_text(text: str):
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "d.k"
        p.write_text(text)
        return read_deck(p)


def test_rigid_merge_extra_mass_and_velocity_generation(tmp_path):
    """Two *MAT_RIGID parts merged by *CONSTRAINED_RIGID_BODIES are one body whose mass is the
    elements' plus the *ELEMENT_MASS on its nodes (2 x 1000 mm^3 x rho + 0.5 kg); its CoG and the
    rigid velocity field of *INITIAL_VELOCITY_GENERATION (v + omega n x (x - xc)) follow."""
    d = _base_deck()
    d.solid_pid[1] = 2
    d.add("MAT_RIGID", mid=1, **STEEL)
    d.add_part(1, "a", secid=1, mid=1)
    d.add_part(2, "b", secid=1, mid=1)
    d.add("CONSTRAINED_RIGID_BODIES", pidl=1, pidc=2)
    d.add_masses([1], 12, 0.5)  # node 12 = (20, 10, 10)
    d.add("INITIAL_VELOCITY_GENERATION", id=1, styp=2, omega=0.2, vx=1.0, nx=0.0, ny=0.0, nz=1.0)
    model, rep = compile_deck(read_deck(write_deck(d, tmp_path / "m.k")))
    (body,) = _stage(model, "RigidBodies").bodies
    m_el = 2 * 1000.0 * STEEL["ro"]
    assert body.mass == pytest.approx(m_el + 0.5, rel=1e-12)
    cog = (m_el * np.array([10.0, 5.0, 5.0]) + 0.5 * np.array([20.0, 10.0, 10.0])) / (m_el + 0.5)
    np.testing.assert_allclose(body.cog, cog, rtol=1e-12)
    assert model.point_mass is None or not model.point_mass.any()  # folded into the body
    np.testing.assert_allclose(body.velocity, [1.0 - 0.2 * cog[1], 0.2 * cog[0], 0.0], rtol=1e-12)
    np.testing.assert_allclose(body.angular_velocity, [0.0, 0.0, 0.2])
    assert rep.body_parts == [[1, 2]]


def test_spc_set_rotations_reach_the_kernel():
    d = Deck(title="shell")
    d.add_nodes([1, 2, 3, 4], [[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0]])
    d.add_shells([1], 1, [[1, 2, 3, 4]])
    d.add("SECTION_SHELL", secid=1, t1=1.0, t2=1.0, t3=1.0, t4=1.0, nip=3)
    d.add("MAT_ELASTIC", mid=1, **STEEL)
    d.add_part(1, "plate", secid=1, mid=1)
    d.add_node_set(1, [1, 4])
    d.add("BOUNDARY_SPC_SET", nsid=1, dofx=1, dofy=1, dofz=1, dofrx=1, dofry=1, dofrz=1)
    d.add("CONTROL_TERMINATION", endtim=0.01)
    model, _ = compile_deck(d)
    f = model.compile()
    np.testing.assert_array_equal(f["node_fixed"], [[1, 1, 1], [0, 0, 0], [0, 0, 0], [1, 1, 1]])
    np.testing.assert_array_equal(f["node_fixed_rot"], f["node_fixed"])
    assert f["part_shell_nip"].tolist() == [3] and f["shell_elem_thickness"].tolist() == [1.0]


def test_interpolation_node_is_a_weighted_sensor(tmp_path):
    d = _base_deck()
    d.add("MAT_ELASTIC", mid=1, **STEEL)
    d.add_part(1, "p", secid=1, mid=1)
    d.add_node(99, 5.0, 5.0, 5.0)
    d.add(
        "CONSTRAINED_INTERPOLATION",
        icid=1,
        dnid=99,
        rows=[
            {"inid": 1, "idof": 123, "twghtx": 3.0, "twghty": 3.0, "twghtz": 3.0},
            {"inid": 2, "idof": 123, "twghtx": 1.0, "twghty": 1.0, "twghtz": 1.0},
        ],
    )
    d.add_history_node(99, "HC")
    d.add_history_node(3, "")
    d.add_history_node(99, "")  # listed twice: output once
    model, rep = compile_deck(read_deck(write_deck(d, tmp_path / "i.k")))
    assert [s.name for s in model.sensors] == ["HC"] and rep.sensor_ids == [99]
    assert model.sensors[0].nodes == (0, 1) and model.sensors[0].weights == (3.0, 1.0)
    assert rep.history_ids == [3] and model.history_nodes == [2]  # node 99 once, as the sensor


def test_single_surface_is_rejected_with_its_line():
    """The kernel has no self-contact search: *CONTACT_AUTOMATIC_SINGLE_SURFACE is an error naming
    the keyword's file and line, never a silently different contact."""
    from pedcert.deck.errors import DeckError
    from tests.unit.solve_decks import two_cubes

    with pytest.raises(DeckError, match="self-contact is not supported"):
        compile_deck(two_cubes(True))


def test_control_contact_scales_and_friction_defaults():
    """SOFT=2 f_s = SLSFAC * SFS; FS = 0 on the contact takes SFRIC/DFRIC/EDC of *CONTROL_CONTACT;
    the rigid wall's f_s = RWPNAL * RWKSF when RWPNAL > 0."""
    from tests.unit.solve_decks import bar_on_plate

    d = bar_on_plate()
    d.add("CONTROL_CONTACT", slsfac=0.2, rwpnal=0.3, sfric=0.4, dfric=0.25, edc=0.1)
    c = next(r for r in d.setup if r.keyword.startswith("CONTACT"))
    c.values.update(sfs=1.5, sfm=1.5)
    d.add("RIGIDWALL_PLANAR", nsid=0, zh=1.0, zt=-50.0, xt=0.0, rwksf=2.0, fric=0.2)
    model, rep = compile_deck(d)
    (iface,) = _stage(model, "ContactBlock").interfaces
    assert iface.sfs == pytest.approx(0.3) and iface.penalty_scale == pytest.approx(0.3)
    assert (iface.fs, iface.fd, iface.dc) == (0.4, 0.25, 0.1)
    (wall,) = _stage(model, "RigidWallBlock").walls
    assert wall.sfs == pytest.approx(0.6) and wall.fs == wall.fd == 0.2
    assert wall.point == (0.0, 0.0, -50.0) and wall.normal == (0.0, 0.0, 51.0)
    assert rep.wall_names == ["RW1"] and rep.contact_ids == [7]


def test_initial_velocity_with_excluded_set():
    d = _base_deck()
    d.add("MAT_ELASTIC", mid=1, **STEEL)
    d.add_part(1, "p", secid=1, mid=1)
    d.add_node_set(2, [1, 2])
    d.add("INITIAL_VELOCITY", nsid=0, nsidex=2, vx=1.0, vze=-3.0)
    model, _ = compile_deck(d)
    v = model.velocity
    np.testing.assert_array_equal(v[:2], [[0.0, 0.0, -3.0]] * 2)
    np.testing.assert_array_equal(v[2:], [[1.0, 0.0, 0.0]] * (len(v) - 2))


def test_rigid_wall_reads_rwpnal_as_ls_dyna_defines_it():
    """*CONTROL_CONTACT RWPNAL: < 0 every node by penalty (the kernel's wall, f_s = |RWPNAL| RWKSF);
    = 0 LS-DYNA's constraint wall, which ignores rigid-body nodes: refused when the set holds some,
    naming the fix; > 0 runs with a note that LS-DYNA holds the deformable nodes by constraint."""
    from pedcert.deck import DeckError
    from tests.unit.solve_decks import bar_on_plate, cube_on_wall

    d = cube_on_wall()
    (wall,) = _stage(compile_deck(d)[0], "RigidWallBlock").walls
    assert wall.sfs == pytest.approx(0.1)
    d.setup = [r for r in d.setup if r.keyword != "CONTROL_CONTACT"]
    with pytest.raises(
        DeckError, match=r"rigid bodies, which LS-DYNA's default constraint wall .*RWPNAL < 0"
    ):
        compile_deck(d)
    d = bar_on_plate()  # the wall on every node: the deformable bar and the rigid plate
    d.add("RIGIDWALL_PLANAR", nsid=0, zh=1.0, zt=-50.0, xt=0.0)
    d.add("CONTROL_CONTACT", rwpnal=0.5)
    _, rep = compile_deck(d)
    assert any("deformable nodes by its constraint method" in n for n in rep.notes)
