"""One road (DESIGN.md §9, issue 11): the shipped reference pedestrian deck, read and compiled by
``pedcert.solve.compile_deck``, is the model ``pedcert.pedestrian.kernel_blocks`` builds directly from the
builder — the same kernel fields bit for bit (key by key: dtype, shape, bytes; no reordering needed) and
the same history of a 10 ms standing run on the ground (with the soft flesh layer), bit for bit.

The run deck is a master file that *INCLUDEs the shipped deck and adds the setup (ground as
*RIGIDWALL_PLANAR on the feet with the protocol's friction, gravity as *LOAD_BODY_Z, *CONTROL_TERMINATION,
*CONTROL_TIMESTEP with a constant LCTM curve as the maximum step, *DATABASE_NODOUT); the direct model gets the
same setup as kernel blocks.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pedcert.data import reference_file
from pedcert.deck import Deck, read_deck
from pedcert.deck.writer import deck_text
from pedcert.fe.contact import DEFAULT_SCALE
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigidwall import RigidWall, RigidWallBlock
from pedcert.loadcase.cases import load_setup
from pedcert.pedestrian.builder import build_am50, place_in_vehicle
from pedcert.pedestrian.deck_export import NODE_BASE, pedestrian_deck, reference_deck_text
from pedcert.pedestrian.kernel_blocks import pedestrian_blocks
from pedcert.solve import compile_deck
from pedcert.units import G_PROTOCOL
from tests.unit.fields_compare import assert_same_fields

T_END = 10.0  # ms (the flesh costs about 13 ms a step; 1000 steps per road)
DT_OUT = 1.0  # ms
DT_MAX = 0.01  # ms, the standing tests' maximum step (*CONTROL_TIMESTEP LCTM in the deck)
FEET = ("foot_r", "foot_l")


@pytest.fixture(scope="module")
def model():
    return place_in_vehicle(build_am50())


def _setup_text(model, pedestrian_file) -> str:
    """Master deck: the pedestrian as an include plus the standing setup."""
    mu = float(load_setup()["ground"]["friction"])
    d = Deck()
    feet = np.concatenate(
        [model.segments[s].part_id * NODE_BASE + 1 + np.arange(len(model.segments[s].nodes)) for s in FEET]
    )
    d.add_node_set(90, feet, title="feet on the ground")
    d.add_curve(90, [0.0, 1000.0], [G_PROTOCOL, G_PROTOCOL], title="gravity")
    d.add_curve(91, [0.0, 1000.0], [DT_MAX, DT_MAX], title="maximum time step")
    d.add("CONTROL_TERMINATION", endtim=T_END)
    d.add("CONTROL_TIMESTEP", lctm=91)
    d.add("LOAD_BODY_Z", lcid=90, sf=1.0)
    d.add("RIGIDWALL_PLANAR", nsid=90, xt=0.0, yt=0.0, zt=0.0, xh=0.0, yh=0.0, zh=1.0, fric=mu)
    d.add("CONTROL_CONTACT", rwpnal=-DEFAULT_SCALE)  # a penalty wall on every node, rigid ones too
    d.add("DATABASE_NODOUT", dt=DT_OUT)
    text = deck_text(d)
    first, rest = text.split("\n", 1)
    return "\n".join([first, "*INCLUDE", str(pedestrian_file), rest])


def _direct(model) -> FEModel:
    """The same run from the kernel blocks (no deck)."""
    b = pedestrian_blocks(model)
    mu = float(load_setup()["ground"]["friction"])
    feet = np.concatenate([b.shell_rows[s] for s in FEET])
    wall = RigidWall("RW1", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), feet, fs=mu, fd=mu, sfs=DEFAULT_SCALE)
    return FEModel(
        nodes=b.nodes,
        control=Control(t_end=T_END, dt_out=DT_OUT, dt_max=DT_MAX, gravity=(0.0, 0.0, -G_PROTOCOL)),
        history_nodes=list(range(len(b.names))),
        stages=[*b.stages, RigidWallBlock([wall])],
    )


@pytest.fixture(scope="module")
def both(model, tmp_path_factory):
    shipped = reference_file("reference_pedestrian_am50.k")
    assert shipped.read_text(encoding="latin-1") == reference_deck_text(), "re-export the reference deck"
    run = tmp_path_factory.mktemp("road") / "standing.k"
    run.write_text(_setup_text(model, shipped.resolve()))
    deck_model, report = compile_deck(read_deck(run))
    return deck_model, _direct(model), report


def test_deck_and_kernel_blocks_give_the_same_kernel_fields(both):
    deck_model, direct, _ = both
    fa, fb = deck_model.compile(), direct.compile()
    assert_same_fields(fa, fb)
    # the fields hold what the deck says: 14 joints with their own (non-global) axes and finite stops
    frames = fa["joint_frame"]
    assert frames.shape == (14, 3, 3)
    np.testing.assert_array_equal(frames[0], [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    assert np.isfinite(fa["joint_stop_min"]).all() and (fa["joint_stop_min"] < 0).all()


@pytest.mark.skipif(
    not __import__("importlib").util.find_spec("pedcert._core"), reason="the compiled kernel is not built"
)
def test_standing_run_is_bitwise_the_same(both):
    """10 ms on the ground: identical step count, time, channels and node histories. The run did something:
    the penalty ground force oscillates about the weight 77 kg * g = 0.755 kN (sample mean over 1..10 ms
    within 10 %; measured 0.79 kN) while every landmark stays within 0.1 mm (measured 0.014 mm; 0.0002 mm
    before the flesh)."""
    from pedcert.fe.simulate import run_model

    deck_model, direct, _ = both
    ha, hb = run_model(deck_model), run_model(direct)
    assert ha.status == hb.status == "finished"
    assert ha.steps == hb.steps
    np.testing.assert_array_equal(ha.time, hb.time)
    assert sorted(ha.channels) == sorted(hb.channels)
    for k in ha.channels:
        assert np.asarray(ha.channels[k]).tobytes() == np.asarray(hb.channels[k]).tobytes(), k
    for k in ("node_x", "node_v", "node_a", "final_node_x", "final_node_v"):
        assert np.asarray(getattr(ha, k)).tobytes() == np.asarray(getattr(hb, k)).tobytes(), k
    assert np.mean(ha.channels["rigidwall_RW1_fz"][1:]) == pytest.approx(77.0 * G_PROTOCOL, rel=0.1)
    assert np.linalg.norm(ha.node_x - ha.node_x[:1], axis=2).max() < 0.1


def test_zero_stop_means_no_stop_on_both_roads(model):
    """LS-DYNA: NSA/PSA = 0 is "no stop". A range bound of 0 in the model gives no stop in the kernel blocks
    and NSA = 0 in the deck (no stop in the compiled deck); a range that excludes the built posture cannot be
    written as LS-DYNA stops and is rejected by both."""
    m = dataclasses.replace(model, joints=list(model.joints))
    m.joints[0] = dataclasses.replace(m.joints[0], rom=((0.0, 30.0), (-20.0, 0.0), (-40.0, 40.0)))
    j = pedestrian_blocks(m).joints.joints[0]
    assert j.stop_min == pytest.approx((-np.inf, np.radians(-20.0), np.radians(-40.0)))
    assert j.stop_max == pytest.approx((np.radians(30.0), np.inf, np.radians(40.0)))
    d = pedestrian_deck(m)
    rec = d.joint_stiffness[1]
    assert (rec["nsaph"], rec["psat"]) == (0.0, 0.0)
    d.add("CONTROL_TERMINATION", endtim=1.0)
    compiled, _ = compile_deck(d)
    (joints,) = [s for s in compiled.stages if type(s).__name__ == "Joints"]
    assert joints.joints[0].stop_min == j.stop_min and joints.joints[0].stop_max == j.stop_max
    m.joints[0] = dataclasses.replace(m.joints[0], rom=((5.0, 30.0), (-20.0, 20.0), (-40.0, 40.0)))
    for build in (pedestrian_blocks, pedestrian_deck):
        with pytest.raises(ValueError, match="excludes the built posture"):
            build(m)


def test_varying_lctm_is_rejected_with_its_line(model, tmp_path):
    """The kernel takes one maximum step: a time-varying LCTM curve is an error naming the keyword's line."""
    from pedcert.deck import DeckError

    text = _setup_text(model, reference_file("reference_pedestrian_am50.k").resolve())
    lines = text.split("\n")
    at = lines.index("*CONTROL_TIMESTEP") + 2  # 1-based line of its card
    p = tmp_path / "bad.k"
    last = "1000.".rjust(20) + ".01".rjust(20)  # the second point of curve 91
    assert text.count(last) == 1
    p.write_text(text.replace(last, "1000.".rjust(20) + ".02".rjust(20)))
    with pytest.raises(DeckError, match="LCTM: curve 91 varies in time") as e:
        compile_deck(read_deck(p))
    assert e.value.line == at
