"""Load-case assembly and outputs (issue 8): closed-form checks and one short coarse kernel run.

The short run: FCR40 with a 60 mm GV mesh for 1.5 ms. Before any contact the pedestrian stands still
and the vehicle moves at v = 40/3.6 m/s, so in the vehicle frame every sensor moves by -v t exactly;
C comes when the vehicle has travelled the initial gap g: C = g / v (5 mm / 11.11 m/s = 0.45 ms),
within one output interval (0.1 ms) plus the shell contact offset (t/2 / v < 0.2 ms).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pedcert.fe.materials import MaterialTable
from pedcert.loadcase.assemble import ZONES, assemble_case, hit_table7
from pedcert.loadcase.campaign import CaseJob
from pedcert.loadcase.cases import select_cases
from pedcert.loadcase.outputs import tape_path, wad_of_point
from pedcert.vehicles.kernel_blocks import vehicle_blocks
from pedcert.vehicles.mesh import build_mesh
from pedcert.vehicles.mesh_ops import sliver_columns
from pedcert.vehicles.tables import load_b1

COARSE = 60.0


def test_tape_over_a_box_front():
    """Contour: vertical front x = 0 from z = 200 to 800, then a horizontal top to x = -1000.
    The tape from (0, 0) goes straight up and along the top: WAD of (-500, 800) = 800 + 500 = 1300."""
    front = np.column_stack([np.zeros(7), np.linspace(200.0, 800.0, 7)])
    top = np.column_stack([-np.linspace(0.0, 1000.0, 11)[1:], np.full(10, 800.0)])
    xz = np.vstack([front, top])
    assert wad_of_point(xz, np.array([-500.0, 900.0])) == pytest.approx(1300.0)


def test_tape_bridges_a_dip():
    """A 100 mm deep dip between x = -200 and -400 on a flat top at z = 800: the taut tape bridges
    it, so WAD of (-600, 800) is still 800 + 600 = 1400, and the dip's bottom is not a tape vertex."""
    x = -np.linspace(0.0, 1000.0, 51)
    z = np.where((x < -200) & (x > -400), 700.0, 800.0)
    xz = np.vstack([np.column_stack([np.zeros(4), np.linspace(0.0, 800.0, 5)[:-1]]), np.column_stack([x, z])])
    tape = tape_path(xz)
    assert tape[:, 1].min() == 0.0 and not np.any(tape[1:, 1] == 700.0)
    assert wad_of_point(xz, np.array([-600.0, 810.0])) == pytest.approx(1400.0)


@pytest.mark.parametrize("shape", ["FCR", "SUV"])
def test_vehicle_blocks_carry_the_table_b1_mass(shape):
    """Rigid body (its elements plus the element mass at its nodes) + the free nodes' mass = table B-1
    mass (to 1e-6: the kernel's element quadrature and the body's exact moments differ on warped
    elements); the body moves in x only at the case speed, every free node starts with it."""
    mesh = build_mesh(shape, COARSE)
    table = MaterialTable()
    vb = vehicle_blocks(mesh, 11.0, table)
    assert vb.body.fixed == ("y", "z", "rx", "ry", "rz") and vb.body.velocity == (11.0, 0.0, 0.0)
    free = np.setdiff1d(np.arange(len(vb.nodes)), vb.body.nodes)
    assert np.all(vb.velocity[free] == [11.0, 0.0, 0.0])
    from pedcert.fe.model import Control, FEModel
    from pedcert.fe.rigid import RigidBodies
    from pedcert.fe.simulate import inspect_model

    m = FEModel(vb.nodes, Control(t_end=1.0), stages=[table, vb.shells, vb.hexas, RigidBodies([vb.body])])
    total = vb.body.mass + inspect_model(m)["node_mass_total"]
    assert total == pytest.approx(load_b1()[shape].m, rel=1e-6)
    assert set(vb.outer) >= {r for zone in ZONES.values() for r in zone} - {"grill"}


@pytest.fixture(scope="module")
def suv50(tmp_path_factory):
    from pedcert.loadcase.assemble import prepare_decks
    from pedcert.loadcase.runner import DEFAULT_SETTINGS

    case = select_cases("SUV50")[0]
    settings = {**DEFAULT_SETTINGS, "element_size": COARSE}
    cd = prepare_decks([case], tmp_path_factory.mktemp("suv50"), settings)["SUV50"]
    return cd, assemble_case(cd.master, case, settings)


def test_assembly_places_the_pedestrian_with_the_gap_and_no_penetration(suv50):
    cd, cm = suv50
    # the setup's initial_gap_mm, to the 1 um rounding of the placement (measured on the compiled nodes)
    assert cm.gap_mm == pytest.approx(5.0, abs=2e-3)
    assert cd.placement.gap_mm == pytest.approx(cm.gap_mm, abs=1e-9)
    assert cm.min_distance_mm > 0.0
    assert cm.landmarks["KR"][0] > 0.0  # the struck-side knee is ahead of the foremost point x = 0
    assert cm.landmarks["HC"][1] == pytest.approx(0.0, abs=1e-9)
    # End time: gap / v + table 7 maximum HIT + margin.
    t7 = hit_table7()["SUV50"]["hit_max_ms"]
    assert cm.model.control.t_end == pytest.approx(5.0 / (50 / 3.6) + t7 + 30.0)
    assert cm.stop_channel == cm.force_channels["HEAD_GV"]
    assert cm.model.control.stop_margin == 5.0
    # rigid parts (*PART_INERTIA): the de Leva segments (fractions of 77 kg) minus the flesh mass that the
    # kernel lumps on the skin nodes (issue 7, pedcert.pedestrian.flesh)
    from pedcert.pedestrian.builder import build_am50

    segs = build_am50().segments.values()
    rigid = sum(s.rigid_properties()[0] for s in segs)
    assert cm.pedestrian_body_mass == pytest.approx(rigid, rel=1e-6)
    assert rigid + sum(s.mass - s.rigid_properties()[0] for s in segs) == pytest.approx(77.0, rel=1e-9)


def test_case_deck_is_plain_keyword_text_with_the_protocol_setup(suv50):
    """The master names its includes and carries the thesis 4.1.4 settings on its cards."""
    from pedcert.deck import read_deck

    cd, _ = suv50
    text = cd.master.read_text()
    assert "*INCLUDE_TRANSFORM" in text and cd.pedestrian.name in text and cd.vehicle.name in text
    deck = read_deck(cd.master)
    pv = [r for r in deck.setup if r.keyword.startswith("CONTACT_AUTOMATIC")]
    pv = [r for r in pv if str(r.get("heading", "")).startswith("PV_")]
    assert {str(r["heading"]) for r in pv} == {"PV_BUMPER", "PV_GRILL", "PV_BONNET", "PV_WINDSHIELD"} - (
        set() if any("grill" in p.title for p in deck.parts.values()) else {"PV_GRILL"}
    )
    for r in pv:
        assert (r["fs"], r["fd"], r["vdc"], r["soft"], r["depth"]) == (0.3, 0.3, 20.0, 2, 13)
    wall = next(r for r in deck.setup if r.keyword.startswith("RIGIDWALL_PLANAR"))
    assert wall["fric"] == 0.3 and wall["zh"] - wall["zt"] > 0
    # The ground is a penalty wall on every node in LS-DYNA too (RWPNAL < 0), the rigid feet included:
    # LS-DYNA's default RWPNAL = 0 is a constraint wall that ignores rigid-body nodes (issue 21).
    (cc,) = [r for r in deck.setup if r.keyword == "CONTROL_CONTACT"]
    assert cc["rwpnal"] == -0.1 and cc["slsfac"] == 0.1
    assert "drops *CONTROL_SOLID PSFAIL" in text  # OpenRadioss's reader, noted beside the cards
    # portable: standard fixed columns, no long format, no comma line (issue 21)
    from tests.unit.fixed_columns import portability_problems

    for f in (cd.master, cd.vehicle, cd.pedestrian):
        assert portability_problems(f.read_text(encoding="latin-1")) == [], f.name
    ts = next(r for r in deck.setup if r.keyword == "CONTROL_TIMESTEP")
    assert -ts["dt2ms"] * ts["tssfac"] == pytest.approx(0.005)
    # One *CONTROL_SOLID for the model (pedestrian and vehicle decks carry none): PSFAIL on the union of
    # the pedestrian's FLESH set and the vehicle's foam parts.
    solid = [r for r in deck.setup if r.keyword == "CONTROL_SOLID"]
    assert len(solid) == 1
    assert (
        "*CONTROL_SOLID" not in cd.pedestrian.read_text() and "*CONTROL_SOLID" not in cd.vehicle.read_text()
    )
    erode = {int(p) for p in deck.psets[int(solid[0]["psfail"])].ids}
    by = deck.part_sets_by_title()
    flesh = {int(p) for p in by["FLESH"].ids}
    foam = {int(p) for p in by["GV_FOAM"].ids}
    assert flesh and foam and erode == flesh | foam
    assert all("foam" in deck.parts[p].title for p in foam)


@pytest.fixture(scope="module")
def short_runs(tmp_path_factory):
    pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")
    from pedcert.loadcase.runner import run_case
    from pedcert.results.hdf5 import read_results_h5

    out = []
    for k in range(2):
        d = tmp_path_factory.mktemp(f"run{k}")
        settings = {"t_end": 1.5, "element_size": COARSE, "progress": False}
        o = run_case(CaseJob("FCR40", Path(d), settings=settings))
        out.append((o, read_results_h5(o.result_file)["FCR40"]))
    return out


def test_short_case_detects_c_at_gap_over_speed(short_runs):
    o, cr = short_runs[0]
    # rigid segments + flesh = de Leva's 77 kg, plus 0.3 g of skin (the null contact shells)
    assert cr.model_mass_kg == pytest.approx(77.0, abs=1e-3)
    v = 40.0 / 3.6
    assert o.status == "no_head_impact"  # 1.5 ms: the head cannot have been reached
    assert 5.0 / v <= cr.c_ms <= 5.0 / v + 0.1 + 0.2
    assert cr.time_ms[0] == pytest.approx(-cr.c_ms)  # t = 0 is C
    assert cr.forces["STRUCK_LEG_GV"].max() > 0.0 and cr.forces["HEAD_GV"].max() == 0.0


def test_short_case_sensors_in_the_vehicle_frame(short_runs):
    """Before C the pedestrian is at rest: HC x (vehicle frame) = HC x0 - v t, z unchanged."""
    _, cr = short_runs[0]
    v = 40.0 / 3.6
    t = cr.time_ms + cr.c_ms
    pre = t < cr.c_ms
    hc = cr.sensors["HC"]
    np.testing.assert_allclose(hc[pre, 0], hc[0, 0] - v * t[pre], atol=1e-6)
    np.testing.assert_allclose(cr.vehicle_x_mm[pre], v * t[pre], atol=1e-5)  # time-shift rounding
    np.testing.assert_allclose(hc[pre, 2], hc[0, 2], atol=1e-3)


def test_short_case_is_bitwise_reproducible(short_runs):
    (_, a), (_, b) = short_runs
    for group in ("forces", "sensors", "energy", "head"):
        for k, arr in getattr(a, group).items():
            assert np.array_equal(arr, getattr(b, group)[k]), f"{group}/{k}"


def test_collapsed_foam_keeps_volume_surface_and_every_node_used():
    """One hexahedron per foam column: the foam volume is unchanged (the columns' stacked hexahedra
    are planar-faced prisms up to the smoothed direction field, so the sum agrees to 0.1 %), the outer
    surface nodes are the same, and every node of the collapsed mesh belongs to an element."""
    from pedcert.vehicles.kernel_blocks import collapse_foam_layers
    from pedcert.vehicles.mesh import hex_volumes

    mesh = build_mesh("FCR", COARSE)
    col = collapse_foam_layers(mesh)
    for p in np.unique(mesh.hexa_part):
        v0 = hex_volumes(mesh.nodes, mesh.hexes[mesh.hexa_part == p]).sum()
        v1 = hex_volumes(col.nodes, col.hexes[col.hexa_part == p]).sum()
        assert v1 == pytest.approx(v0, rel=1e-3), mesh.parts[p].name
    used = np.union1d(col.hexes.ravel(), col.shells.ravel())
    assert np.array_equal(used, np.arange(len(col.nodes)))
    iface = [i for i, p in enumerate(mesh.parts) if p.layer == "interface"]
    s0 = mesh.nodes[np.unique(mesh.shells[np.isin(mesh.shell_part, iface)])]
    s1 = col.nodes[np.unique(col.shells[np.isin(col.shell_part, iface)])]
    assert np.array_equal(np.sort(s0, axis=0), np.sort(s1, axis=0))


def test_sliver_columns_are_tied_to_the_vehicle_body():
    """sliver_ratio 0.62 (the default 0.5 finds none on the arc-length grid; the MPV's narrowest columns
    at h 60 are 0.61-0.62 h): foam columns whose outer face is narrower across the vehicle leave the
    foam and their nodes join the rigid body; without the option every column stays."""
    from pedcert.vehicles.kernel_blocks import collapse_foam_layers

    mesh = collapse_foam_layers(build_mesh("MPV", COARSE))
    plain = vehicle_blocks(mesh, 11.0, MaterialTable())
    tied = vehicle_blocks(mesh, 11.0, MaterialTable(), sliver_ratio=0.62)
    assert plain.n_hexa == len(mesh.hexes)
    assert 0 < len(mesh.hexes) - tied.n_hexa < 0.1 * len(mesh.hexes)
    assert len(tied.body.nodes) > len(plain.body.nodes)
    kept = {tuple(h) for h in np.asarray(tied.hexas.elem_node)}
    gone = np.array([tuple(h) not in kept for h in mesh.hexes])
    np.testing.assert_array_equal(gone, sliver_columns(mesh, 0.62))


def test_deleted_mass_is_split_into_pedestrian_and_vehicle_parts():
    """Kernel part rows 0, 1 pedestrian, 2 vehicle: 1 g + 2 g deleted in the pedestrian, 5 g in the
    vehicle; the HBM series (deleted_mass_kg) counts only the first two. No erosion: None."""
    from types import SimpleNamespace

    from pedcert.loadcase.outputs import _deleted_mass

    cm = SimpleNamespace(vehicle_part_rows=(2,))
    step = np.array([0.0, 0.0, 1.0])
    ch = {
        "hexa_eroded_mass": 8e-3 * step,
        "part_0_eroded_mass": 1e-3 * step,
        "part_1_eroded_mass": 2e-3 * step,
        "part_2_eroded_mass": 5e-3 * step,
        "part_1_internal": np.ones(3),
    }
    np.testing.assert_allclose(_deleted_mass(cm, ch, pedestrian=True), 3e-3 * step, rtol=1e-15)
    np.testing.assert_allclose(_deleted_mass(cm, ch, pedestrian=False), 5e-3 * step, rtol=1e-15)
    assert _deleted_mass(cm, {"part_1_internal": np.ones(3)}, pedestrian=True) is None
