"""`pedcert gv export`: the keyword deck (run options: single-layer foam, sliver columns tied to the body)
read back by pedcert.deck reproduces mesh, materials and mass."""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.deck import read_deck
from pedcert.vehicles import export as ex
from pedcert.vehicles.export import run_mesh, write_deck
from pedcert.vehicles.mesh import hex_volumes, shell_areas
from pedcert.vehicles.mesh_ops import sliver_columns
from pedcert.vehicles.tables import load_b1, load_b6


@pytest.fixture(scope="module")
def rds_deck(tmp_path_factory):
    path = tmp_path_factory.mktemp("gv") / "rds.k"
    write_deck("RDS", path, 40.0)
    return read_deck(path), run_mesh("RDS", 40.0)


def test_mesh_round_trip(rds_deck, tmp_path):
    from pedcert.deck.writer import portable

    deck, mesh = rds_deck
    # the 16-wide *NODE fields: the coordinates rounded to what they hold (~14 digits), bit for bit
    np.testing.assert_array_equal(deck.node_xyz, portable(mesh.nodes, 16))
    np.testing.assert_allclose(deck.node_xyz, mesh.nodes, rtol=1e-13, atol=1e-12)
    np.testing.assert_array_equal(deck.node_rows(deck.shell_nodes.ravel()).reshape(-1, 4), mesh.shells)
    keep = ~sliver_columns(mesh, ex.RUN_DEFAULTS["sliver_ratio"])
    np.testing.assert_array_equal(deck.node_rows(deck.solid_nodes.ravel()).reshape(-1, 8), mesh.hexes[keep])
    assert sorted(deck.parts) == [ex.PART_ID0 + p.pid for p in mesh.parts]
    assert keep.all() and ex.NSET_SLIVER not in deck.nsets  # the arc-length grid has no sliver column
    ratio = 0.665  # asked for more (the narrowest RDS columns are 0.659-0.664 h): those are left out, tied
    write_deck("RDS", tmp_path / "rds_tied.k", 40.0, sliver_ratio=ratio)
    tied_deck = read_deck(tmp_path / "rds_tied.k")
    keep = ~sliver_columns(mesh, ratio)
    assert 0 < (~keep).sum() and len(tied_deck.solid_id) == keep.sum()
    tied = tied_deck.node_rows(tied_deck.nsets[ex.NSET_SLIVER].ids)
    np.testing.assert_array_equal(tied, np.unique(mesh.hexes[~keep]))


def test_free_slivers_are_left_out_but_not_tied(tmp_path):
    """sliver_tie=False: the same elements as the default deck, no tie set and no *CONSTRAINED_EXTRA_NODES,
    so the kernel compiles the sliver strip's interface nodes as free nodes (not in the vehicle body)."""
    from pedcert.solve import compile_deck

    path = tmp_path / "rds_free.k"
    write_deck("RDS", path, 40.0, sliver_tie=False, sliver_ratio=0.665)
    deck, mesh = read_deck(path), run_mesh("RDS", 40.0)
    sliver = sliver_columns(mesh, 0.665)
    assert len(deck.solid_id) == (~sliver).sum() and ex.NSET_SLIVER not in deck.nsets and not deck.extra_nodes
    deck.add("CONTROL_TERMINATION", endtim=1.0)
    model, _ = compile_deck(deck)
    (bodies,) = [s for s in model.stages if type(s).__name__ == "RigidBodies"]
    body_nodes = set(bodies.bodies[0].nodes)
    interface = [i for i, p in enumerate(mesh.parts) if p.layer == "interface"]
    strip = np.intersect1d(np.unique(mesh.hexes[sliver]), mesh.shells[np.isin(mesh.shell_part, interface)])
    rows = deck.node_rows(ex.NODE_ID0 + 1 + strip)
    assert len(strip) > 0 and not body_nodes & set(rows.tolist())


def test_materials_and_rigid_body(rds_deck):
    deck, mesh = rds_deck
    b6 = load_b6()
    kinds = {rec.title.split()[0]: rec.keyword for rec in deck.materials.values()}
    assert kinds["interface_9900004"].startswith("MAT_PIECEWISE_LINEAR_PLASTICITY")
    assert kinds["interface_9900002"].startswith("MAT_PIECEWISE_LINEAR_PLASTICITY")
    foam = [r for r in deck.materials.values() if r.keyword.startswith("MAT_LOW_DENSITY_FOAM")]
    assert len(foam) == 5
    bumper = next(r for r in foam if r.title.strip() == "foam_bumper")
    curve = deck.curves[bumper["lcid"]]
    assert curve.x[1] == b6["bumper"].E1 and curve.y[1] == pytest.approx(b6["bumper"].T1 * b6["bumper"].E1)
    # LS-DYNA's unloading factor 1 - (1 - HU)(1 - (W/Wmax)^SHAPE) with HU = 0, SHAPE = AB / (1 - AB):
    # a full unload dissipates (1 - HU) SHAPE / (SHAPE + 1) = AB (issue 21; before: HU = 1 - AB).
    assert bumper["hu"] == 0.0
    assert bumper["shape"] / (bumper["shape"] + 1.0) == pytest.approx(b6["bumper"].AB, rel=1e-12)
    skel = ex.skeleton_pid(mesh)
    merged = {r["pidc"] for r in deck.rigid_merges if r["pidl"] == skel}
    assert merged == {ex.part_id(mesh, i) for i in mesh.rigid_bodies["vehicle"]} - {skel}
    sk = deck.materials[deck.parts[skel].mid]
    assert (sk["cmo"], sk["con1"], sk["con2"]) == (1.0, 5, 7)  # x translation only
    assert not deck.extra_nodes  # no sliver column to tie on the arc-length grid
    assert len([r for r in deck.setup if r.keyword.startswith("CONTACT_AUTOMATIC_SURFACE_TO_SURFACE")]) == 5


def test_deck_mass_equals_table_b1(rds_deck):
    """Mass recomputed from the deck alone (element size x section thickness x material density)."""
    deck, _ = rds_deck
    rows_s = deck.node_rows(deck.shell_nodes.ravel()).reshape(-1, 4)
    rows_h = deck.node_rows(deck.solid_nodes.ravel()).reshape(-1, 8)
    area = shell_areas(deck.node_xyz, rows_s)
    vol = hex_volumes(deck.node_xyz, rows_h)
    total = 0.0
    for pid, part in deck.parts.items():
        rho = deck.materials[part.mid]["ro"]
        if deck.sections[part.secid].keyword.startswith("SECTION_SHELL"):
            total += rho * deck.sections[part.secid]["t1"] * area[deck.shell_pid == pid].sum()
        else:
            total += rho * vol[deck.solid_pid == pid].sum()
    # the skeleton's RO holds 6 digits (10-wide field); the grams it cannot hold are an *ELEMENT_MASS
    assert len(deck.mass_id) == 1 and 0.0 < deck.mass_mass[0] < 1e-5 * total
    total += deck.mass_mass.sum()
    assert total == pytest.approx(load_b1()["RDS"].m, rel=1e-9)
