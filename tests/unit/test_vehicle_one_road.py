"""One road (DESIGN.md §9, issue 11) for the generic vehicle: the vehicle deck written by
``pedcert.vehicles.export.vehicle_deck`` with the run options, read back and compiled by
``pedcert.solve.compile_deck``, is the model ``pedcert.vehicles.kernel_blocks.vehicle_blocks`` gives a load
case (the same kernel fields, key by key: dtype, shape, bytes) and the same history of a short run of the
moving vehicle into a rigid wall, bit for bit. A table-5 impactor case written by ``gv impactor
--write-decks`` and solved by ``pedcert solve`` gives the command's result bit for bit.

Coarse mesh (80 mm, single-layer foam) and a few ms keep it fast. Besides the equality, the tests check what
the deck must mean (so they can fail on both roads at once): table B-1 mass, x-only body, sliver nodes in the
body, foam ELFORM and hourglass, end-stop thickness from the strain, the collision speed, and the id bands.
"""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from pedcert.deck import DeckError, read_deck
from pedcert.deck.writer import deck_text, portable, write_deck
from pedcert.fe.contact import DEFAULT_SCALE, ContactBlock
from pedcert.fe.materials import Foam, MaterialTable
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigid import RigidBodies
from pedcert.fe.rigidwall import RigidWall, RigidWallBlock
from pedcert.solve import compile_deck
from pedcert.vehicles import export as ex
from pedcert.vehicles.kernel_blocks import VEHICLE_FIXED, vehicle_blocks
from pedcert.vehicles.mesh_ops import sliver_columns
from pedcert.vehicles.tables import REGIONS, load_b1, load_b6
from tests.unit.fields_compare import assert_same_fields

H = 80.0  # mm
SPEED = 11.11  # mm/ms (40 km/h)
T_END = 2.0  # ms
DT_MAX = 0.01  # ms
# sliver ratio 0.75: the arc-length grid has no column below 0.5 h; its narrowest FCR columns at h 80
# (0.745-0.75 h) give the tie something to hold
OPTIONS = {"foam_form": 1, "sliver_ratio": 0.75, "end_stop_strain": 0.8, "end_stop_vdc": 20.0}
WALL_GAP = 1.0  # mm ahead of the foremost vehicle node
needs_kernel = pytest.mark.skipif(
    not importlib.util.find_spec("pedcert._core"), reason="the compiled kernel is not built"
)


@pytest.fixture(scope="module")
def mesh():
    return ex.run_mesh("FCR", H)


def _wall_rows(mesh) -> np.ndarray:
    outer = [i for i in mesh.surfaces["outer"] if not mesh.parts[i].rigid]
    return np.unique(mesh.shells[np.isin(mesh.shell_part, outer)])


def _master_text(mesh, vehicle_path) -> str:
    """Master deck: the vehicle as an include, a rigid wall ahead of it on its outer nodes, run control."""
    from pedcert.deck import Deck

    d = Deck(title="vehicle into a rigid wall")
    d.add_node_set(9001, ex.node_ids(len(mesh.nodes))[_wall_rows(mesh)], title="GV outer nodes")
    d.add_curve(9002, [0.0, 1000.0], [DT_MAX, DT_MAX], title="maximum time step")
    xw = portable(float(mesh.nodes[:, 0].max()) + WALL_GAP, 10)  # as the 10-wide XT field holds it
    d.add("RIGIDWALL_PLANAR", nsid=9001, xt=xw, yt=0.0, zt=0.0, xh=xw - 1.0, yh=0.0, zh=0.0, fric=0.0)
    d.add("CONTROL_CONTACT", rwpnal=-DEFAULT_SCALE)  # a penalty wall on every node, rigid ones too
    d.add("CONTROL_TERMINATION", endtim=T_END)
    d.add("CONTROL_TIMESTEP", lctm=9002)
    d.add("DATABASE_GLSTAT", dt=0.1)
    first, rest = deck_text(d).split("\n", 1)
    return "\n".join([first, "*INCLUDE", str(vehicle_path), rest])


def _direct(mesh) -> FEModel:
    """The same run from the vehicle's kernel blocks (the load-case road, no deck file)."""
    table = MaterialTable()
    vb = vehicle_blocks(mesh, SPEED, table, **OPTIONS)
    xw = portable(float(mesh.nodes[:, 0].max()) + WALL_GAP, 10)  # as the 10-wide XT field holds it
    wall = RigidWall("RW1", (xw, 0.0, 0.0), (-1.0, 0.0, 0.0), _wall_rows(mesh), sfs=DEFAULT_SCALE)
    return FEModel(
        nodes=vb.nodes,
        control=Control(t_end=T_END, dt_out=0.1, dt_max=DT_MAX),
        velocity=vb.velocity,
        stages=[
            table,
            vb.shells,
            vb.hexas,
            RigidBodies([vb.body]),
            ContactBlock(list(vb.end_stops)),
            RigidWallBlock([wall]),
        ],
    )


@pytest.fixture(scope="module")
def both(mesh, tmp_path_factory):
    folder = tmp_path_factory.mktemp("vehicle_road")
    vehicle = write_deck(ex.vehicle_deck(mesh, speed=SPEED, **OPTIONS), folder / "FCR_vehicle.k")
    run = folder / "wall.k"
    run.write_text(_master_text(mesh, vehicle.resolve()))
    deck_model, report = compile_deck(read_deck(run))
    return deck_model, _direct(mesh), report


def test_written_deck_and_vehicle_blocks_give_the_same_kernel_fields(both):
    deck_model, direct, _ = both
    assert_same_fields(deck_model.compile(), direct.compile())


def test_the_fields_hold_the_run_options(both, mesh):
    """What the deck must mean: x-only body with the sliver nodes, foam form 1 (2 in the sri_areas) with
    QM 0.1, MST from the strain (TH/2 + MST/2 = (1 - 0.8) OF), the collision speed on every deformable
    node and on the body."""
    deck_model, _, rep = both
    f = deck_model.compile()
    (body,) = next(s for s in deck_model.stages if isinstance(s, RigidBodies)).bodies
    assert body.fixed == VEHICLE_FIXED and body.velocity == (SPEED, 0.0, 0.0)
    sliver = sliver_columns(mesh, OPTIONS["sliver_ratio"])
    assert 0 < sliver.sum() < len(sliver) and f["hexa_elem_node"].shape[0] == (~sliver).sum()
    assert set(np.unique(mesh.hexes[sliver]).tolist()) <= set(body.nodes)
    table = next(s for s in deck_model.stages if isinstance(s, MaterialTable))
    foam_rows = [k for k, p in enumerate(table.parts) if isinstance(table.materials[p.material], Foam)]
    assert len(foam_rows) == 5
    # foam form 1, but the areas of [foam] sri_areas selective-reduced (spoiler and bonnet leading edge)
    region_of = {ex.part_id(mesh, i): p.region for i, p in enumerate(mesh.parts)}
    regions = [region_of[rep.part_ids[k]] for k in foam_rows]
    expected = [2 if r in ("spoiler", "bonnet_lead") else 1 for r in regions]
    assert f["part_hexa_form"][foam_rows].tolist() == expected
    assert sorted(set(regions)) == sorted(set(REGIONS))
    deformable = [k for k, pid in enumerate(rep.part_ids) if pid not in rep.body_parts[0]]
    assert (f["part_hourglass_coef"][deformable] == ex.HOURGLASS_QM).all()
    (contacts,) = [s for s in deck_model.stages if isinstance(s, ContactBlock)]
    b6 = load_b6()
    for it, (name, a, b) in zip(contacts.interfaces, mesh.contacts, strict=True):
        depth = b6[mesh.parts[b[0]].region].offset("FCR")
        th = mesh.parts[a[0]].thickness
        assert np.allclose(it.side_b.thickness, 2 * (0.2 * depth - 0.5 * th)), name
        assert np.all(it.side_a.thickness == th) and it.soft == 2 and it.vdc == 20.0
    free = np.setdiff1d(
        np.unique(np.r_[f["shell_elem_node"].ravel(), f["hexa_elem_node"].ravel()]), body.nodes
    )
    v = f["node_v0"]
    assert (v[free] == [SPEED, 0.0, 0.0]).all()


@needs_kernel
def test_kernel_mass_is_table_b1(both):
    """Body mass (rigid elements + the element mass at body nodes) + free nodal mass = table B-1, 1540 kg
    for FCR, to 1e-6 (the kernel's element areas and volumes and the body's exact moments are different
    quadratures of the same warped elements; measured 2.6e-7)."""
    from pedcert.fe.simulate import inspect_model

    deck_model, _, _ = both
    (bodies,) = [s for s in deck_model.stages if isinstance(s, RigidBodies)]
    info = inspect_model(deck_model)
    total = bodies.bodies[0].mass + info["node_mass_total"]
    assert total == pytest.approx(load_b1()["FCR"].m, rel=1e-6)


@needs_kernel
def test_vehicle_into_a_wall_is_bitwise_the_same(both):
    """2 ms into a rigid wall: identical steps, time, channels and node histories on both roads. The run did
    something: the wall pushes back (force > 1 kN), and the total energy stays within 1 % of the start."""
    from pedcert.fe.simulate import run_model

    deck_model, direct, _ = both
    ha, hb = run_model(deck_model), run_model(direct)
    assert ha.status == hb.status == "finished", ha.message
    assert ha.steps == hb.steps
    np.testing.assert_array_equal(ha.time, hb.time)
    assert sorted(ha.channels) == sorted(hb.channels)
    for k in ha.channels:
        assert np.asarray(ha.channels[k]).tobytes() == np.asarray(hb.channels[k]).tobytes(), k
    for k in ("final_node_x", "final_node_v"):
        assert np.asarray(getattr(ha, k)).tobytes() == np.asarray(getattr(hb, k)).tobytes(), k
    assert ha.channels["rigidwall_RW1_force"].max() > 1.0
    e = ha.channels["energy_total"]
    assert abs(e[-1] - e[0]) < 0.01 * e[0]


def test_id_bands_leave_the_pedestrian_and_the_load_case_free(mesh):
    """Every vehicle id lies in its band; none collides with the reference pedestrian's ids or with the
    load-case band (parts/sets/curves/contacts 9000-9999, nodes >= 9,000,000)."""
    from pedcert.data import reference_file

    v = read_deck_from(ex.vehicle_deck(mesh, speed=SPEED, **OPTIONS))
    p = read_deck(reference_file("reference_pedestrian_am50.k"))
    lo, hi = ex.ID_BAND
    small = {
        "parts": set(v.parts),
        "sections": set(v.sections),
        "materials": set(v.materials),
        "curves": set(v.curves),
        "hourglass": set(v.hourglass),
        "psets": set(v.psets),
        "nsets": set(v.nsets),
        "contacts": {int(r["cid"]) for r in v.setup if r.keyword.startswith("CONTACT_")},
    }
    for kind, ids in small.items():
        assert ids and all(lo <= i <= hi for i in ids), kind
        assert not ids & set(getattr(p, kind, {}) or {}), kind
    for ids in (v.node_id, v.shell_id, v.solid_id):
        assert ids.min() > ex.NODE_ID0 and ids.max() <= ex.NODE_ID_MAX
    assert not set(v.node_id.tolist()) & set(p.node_id.tolist())
    assert not set(np.r_[v.shell_id, v.solid_id].tolist()) & set(p.shell_id.tolist())
    assert ex.NODE_ID_MAX < 9_000_000 and hi < 9000


def read_deck_from(deck, tmp=None):
    """A deck written and read back (ids and values as a reader sees them)."""
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as d:
        return read_deck(write_deck(deck, Path(d) / "v.k"))


def test_run_defaults_are_the_load_case_runner_defaults():
    from pedcert.loadcase.runner import DEFAULT_SETTINGS

    for k in ("foam_single_layer", "foam_form", "sliver_ratio"):
        assert ex.RUN_DEFAULTS[k] == DEFAULT_SETTINGS[k], k
    assert DEFAULT_SETTINGS.get("end_stop_strain") == ex.RUN_DEFAULTS["end_stop_strain"]
    from pedcert.loadcase.cases import load_setup

    assert ex.RUN_DEFAULTS["end_stop_vdc"] == float(load_setup()["contact_pedestrian_vehicle"]["vdc_percent"])


def test_hourglass_other_than_ihq4_is_rejected_with_its_line(mesh, tmp_path):
    """The kernel has one hourglass control (LS-DYNA IHQ 4): IHQ 5 in the written deck is an error naming
    the *HOURGLASS card's line."""
    path = write_deck(ex.vehicle_deck(mesh, **OPTIONS), tmp_path / "v.k")
    text = path.read_text()
    lines = text.split("\n")
    at = next(i for i, ln in enumerate(lines) if ln.startswith("*HOURGLASS"))
    card = at + 2  # 0-based: keyword, title, then the card
    assert lines[card][:10].strip() == str(ex.HOURGLASS_ID) and lines[card][10:20].strip() == "4"
    lines[card] = lines[card][:10] + f"{5:10d}" + lines[card][20:]
    path.write_text("\n".join(lines) + "\n*CONTROL_TERMINATION\n1.0\n")
    with pytest.raises(DeckError, match="IHQ=5") as e:
        compile_deck(read_deck(path))
    assert e.value.line == at + 2  # 1-based line of the record's first line (its title)


@needs_kernel
def test_impactor_deck_solved_reproduces_gv_impactor_bit_for_bit(tmp_path):
    """``gv impactor FCR --cases 7 --write-decks`` (80 mm, 3 ms) then ``pedcert solve`` of the written case
    deck: the same channels bit for bit as the command's road (impactor_model + run_impactor, what the command
    runs), the same decks when written again, the command's summary row recomputed from solve.h5, and its
    curves rebuilt from its history file by ``gv curves``. The run
    did something: the impactor reaches the bonnet (deflection > 10 mm) and the energy stays within 2 %."""
    import csv

    import h5py
    from typer.testing import CliRunner

    from pedcert.cli import app
    from pedcert.vehicles.assembly import impactor_channels, impactor_model, run_impactor
    from pedcert.vehicles.impactor import force_deflection

    decks, out, sol = tmp_path / "decks", tmp_path / "out", tmp_path / "solve"
    args = ["gv", "impactor", "FCR", "--cases", "7", "--element-size", "80", "--t-end", "3"]
    r = CliRunner().invoke(app, [*args, "--write-decks", str(decks), "--out", str(out)])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(app, ["solve", str(decks / "FCR_case7.k"), "--out", str(sol)])
    assert r.exit_code == 0, r.output
    with h5py.File(sol / "solve.h5") as f:
        channels = {k: f["channels"][k][()] for k in f["channels"]}
        time = f["time"][()]
    im = impactor_model("FCR", 7, 80.0, t_end=3.0, deck_dir=tmp_path / "again")
    for name in ("FCR_vehicle.k", "FCR_case7.k"):
        assert (decks / name).read_text() == (tmp_path / "again" / name).read_text(), name
    hist, _, _, _ = run_impactor(im)
    assert hist.ok and time.tobytes() == np.asarray(hist.time).tobytes()
    assert sorted(channels) == sorted(hist.channels)
    for k in channels:
        assert channels[k].tobytes() == np.asarray(hist.channels[k]).tobytes(), k
    x, a = impactor_channels(channels, time, im.body, im.rotation)
    fd = force_deflection(time, x, a, im.case.direction, im.case.spec.mass)
    with open(out / "FCR_impactor_summary.csv") as fh:
        row = next(r for r in csv.DictReader(ln for ln in fh if not ln.startswith("#")) if r["case"] == "7")
    assert row["max_deflection_mm"] == f"{fd.max_deflection:.2f}"
    assert row["peak_force_kN"] == f"{fd.peak_force:.3f}"
    assert fd.max_deflection > 10.0
    # the run's history file rebuilds its curves without the kernel (gv curves), byte for byte
    first = (out / "FCR_case7_fd.csv").read_text()
    r = CliRunner().invoke(app, ["gv", "curves", str(out)])
    assert r.exit_code == 0, r.output
    assert (out / "FCR_case7_fd.csv").read_text() == first
    e = channels["energy_total"]
    assert abs(e[-1] - e[0]) < 0.02 * e[0]


def test_contact_thickness_other_than_a_shell_thickness_is_rejected(mesh):
    """MST/SST: a positive value is the side's shell contact thickness (above); a negative one (a scale in
    some LS-DYNA versions) and one on a side with solid faces have no kernel meaning and are refused."""
    deck = ex.vehicle_deck(mesh, **OPTIONS)
    deck.add("CONTROL_TERMINATION", endtim=1.0)
    stop = next(r for r in deck.setup if r.keyword.startswith("CONTACT_"))
    stop.values["mst"] = -1.0
    with pytest.raises(DeckError, match=r"MST=-1: give the contact thickness"):
        compile_deck(deck)
    foam = next(
        pid for pid, p in deck.parts.items() if deck.sections[p.secid].keyword.startswith("SECTION_SOLID")
    )
    stop.values.update(mst=0.0, sst=2.0, ssid=foam)
    with pytest.raises(DeckError, match=r"SST=2 on a side with solid faces"):
        compile_deck(deck)
