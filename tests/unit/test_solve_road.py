"""One road into the kernel (DESIGN §9): a deck written by the deck writer and solved gives,
bit for bit, the result of the same model built directly as an FEModel. `pedcert run
--write-decks` relies on this; so does the thread-count determinism of `pedcert solve`."""

from __future__ import annotations

import numpy as np

from pedcert.deck import read_deck, write_deck
from pedcert.fe.contact import ContactBlock, Interface, Surface
from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Elastic, MaterialTable, Part, Rigid
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigid import DOFS, RigidBodies, body_from_parts
from pedcert.fe.simulate import KernelHistory, run_model
from pedcert.solve import compile_deck
from tests.unit.solve_decks import STEEL, bar_on_plate


def _hand_built_bar_on_plate() -> FEModel:
    """tests.unit.solve_decks.bar_on_plate() written directly against pedcert.fe."""
    bn, be = brick_mesh(1, 1, 4, 10.0, 10.0, 40.0)
    bn = bn + np.array([0.0, 0.0, 0.5])
    pn, pe = brick_mesh(1, 1, 1, 30.0, 30.0, 30.0)
    pn = pn + np.array([-10.0, -10.0, -30.0])
    nb = len(bn)
    x = np.vstack([bn, pn])
    rho, e, nu = STEEL["ro"], STEEL["e"], STEEL["pr"]
    table = MaterialTable([Elastic(rho, e, nu), Rigid(rho)], [Part(0), Part(1)])
    hexa = HexaBlock(np.vstack([be, pe + nb]), np.array([0] * len(be) + [1] * len(pe)))
    bar = Surface.from_hexa_faces(be, x, part=0)
    top = Surface((pe[0, 4:] + nb)[None, :])
    iface = Interface("C7", bar, top, soft=2, sfs=0.1 * 1.0, penalty_scale=0.1 * 1.0)
    v = np.zeros_like(x)
    v[:nb, 2] = -10.0
    model = FEModel(
        nodes=x,
        control=Control(t_end=0.15, dt_out=0.005, tssfac=0.9),
        velocity=v,
        history_nodes=[nb - 1, 0],
        stages=[table, hexa],
    )
    body = body_from_parts(model, [1], fixed=DOFS, record=True)
    model.stages += [RigidBodies([body]), ContactBlock([iface])]
    return model


def _assert_bitwise(a: KernelHistory, b: KernelHistory) -> None:
    assert a.status == b.status == "finished"
    assert a.steps == b.steps
    assert sorted(a.channels) == sorted(b.channels)
    np.testing.assert_array_equal(a.time, b.time)
    for k in a.channels:
        np.testing.assert_array_equal(a.channels[k], b.channels[k], err_msg=k)
    for k in ("node_x", "node_v", "node_a", "final_node_x", "final_node_v"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k), err_msg=k)


def test_written_deck_solves_bitwise_like_the_hand_built_model(tmp_path):
    deck_path = write_deck(bar_on_plate(), tmp_path / "bar.k")
    model, _ = compile_deck(read_deck(deck_path))
    h_deck = run_model(model)
    h_hand = run_model(_hand_built_bar_on_plate())
    _assert_bitwise(h_deck, h_hand)
    assert np.max(np.abs(h_deck.channels["contact_C7_fz"])) > 10.0  # the contact did act


def test_solve_is_bitwise_independent_of_threads():
    m1, _ = compile_deck(bar_on_plate(), threads=1)
    m2, _ = compile_deck(bar_on_plate(), threads=2)
    _assert_bitwise(run_model(m1), run_model(m2))
