"""Standing under gravity in pedcert's kernel (rigid bodies + penalty joints; ground = rigid wall, mu 0.3).

The protocol has no pre-simulation (thesis 4.1.4): the model must stand still for the 200 ms of a load case.
The joint preloads hold the built posture in static equilibrium at t = 0; the clamped-feet runs check the
preloads and the postural stiffness of the closed two-leg chain apart from the foot-ground contact.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")

from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigidwall import RigidWall, RigidWallBlock
from pedcert.fe.simulate import run_model
from pedcert.loadcase.cases import load_setup
from pedcert.pedestrian.builder import build_am50, place_in_vehicle, without_flesh
from pedcert.pedestrian.kernel_blocks import pedestrian_blocks
from pedcert.units import G_PROTOCOL

UPPER_BODY = ("head", "neck", "thorax", "abdomen", "upper_arm_r", "upper_arm_l", "forearm_r", "forearm_l")


def _stand(
    t_end: float, *, preload: bool = True, push: float = 0.0, dt_out: float = 10.0, ground: bool = False
):
    """Run the placed AM50, feet clamped or (ground=True) free on the ground plane z = 0 with the protocol's
    friction; push = initial forward (-y) velocity of the upper body, m/s."""
    model = place_in_vehicle(build_am50())
    if not ground:
        # feet clamped: a check of the joint preloads and the postural stiffness, which the flesh does not
        # enter; the rigid-only model runs it at a fraction of the cost (flesh on: the ground tests)
        model = without_flesh(model)
    if not preload:
        for j in model.joints:
            j.preload = (0.0, 0.0, 0.0)
    clamp = () if ground else ("foot_r", "foot_l")
    b = pedestrian_blocks(model, fixed_segments=clamp)
    nodes, bodies, names, index, shells = b.nodes, b.bodies, b.names, b.index, b.shell_rows
    stages = list(b.stages)  # rigid segments, joints and the soft flesh layer
    if ground:
        mu = load_setup()["ground"]["friction"]
        feet = np.concatenate([shells["foot_r"], shells["foot_l"]])
        stages.append(
            RigidWallBlock([RigidWall("ground", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), feet, fs=mu, fd=mu)])
        )
    for name in UPPER_BODY if push else ():
        b = index[name]
        bodies.bodies[b] = dataclasses.replace(bodies.bodies[b], velocity=(0.0, -push, 0.0))
    fe = FEModel(
        nodes=nodes,
        control=Control(t_end=t_end, dt_out=dt_out, dt_max=0.01, gravity=(0.0, 0.0, -G_PROTOCOL)),
        history_nodes=list(range(len(names))),
        stages=stages,
    )
    h = run_model(fe)
    assert h.ok, h.message
    disp = np.linalg.norm(h.node_x - h.node_x[:1], axis=2)  # (samples, landmarks) mm
    return h, disp, names


def test_stands_still_for_a_load_case_without_pre_simulation():
    """200 ms under gravity: every sensor moves less than 0.05 mm (measured about 0.002 mm)."""
    _, disp, names = _stand(200.0)
    assert disp.max() < 0.05, dict(zip(names, disp.max(axis=0).round(4), strict=True))


def test_without_the_preloads_the_model_sags():
    """Control: relaxed joint springs let HC drop by tens of mm within 200 ms (so the test above can fail)."""
    _, disp, names = _stand(200.0, preload=False)
    assert disp[:, names.index("HC")].max() > 10.0
    assert disp[:, names.index("USr")].max() > 50.0  # the forearm falls first (elbow 10 N*m/rad)


@pytest.mark.slow
def test_stands_on_the_ground_for_a_load_case():
    """Feet free on the ground (rigid wall, mu 0.3), with the soft flesh layer: 200 ms, every landmark within
    0.1 mm (measured 0.02 rigid-only; with flesh see README), and the ground carries the weight
    77 kg * g = 0.755 kN (within 5 % at the end). Slow since the flesh (3.5k hexahedra at 2x2x2 points)
    costs about 13 ms a step; the default suite stands the flesh model 20 ms on the ground in
    test_pedestrian_one_road.py."""
    h, disp, names = _stand(200.0, ground=True, dt_out=20.0)
    assert disp.max() < 0.1, dict(zip(names, disp.max(axis=0).round(3), strict=True))
    fz = h.channels["rigidwall_ground_fz"]
    assert fz[-1] == pytest.approx(77.0 * G_PROTOCOL, rel=0.05)


@pytest.mark.slow
def test_stands_on_the_ground_for_two_seconds():
    """2 s on the ground: sway of every landmark below 2 mm (measured: HC 0.33 mm)."""
    _, disp, names = _stand(2000.0, ground=True, dt_out=100.0)
    assert disp.max() < 2.0, dict(zip(names, disp.max(axis=0).round(3), strict=True))


@pytest.mark.slow
def test_stands_for_two_seconds_and_recovers_from_a_push():
    """2 s still; then a 0.1 m/s forward push of the upper body stays bounded over 4 s (no collapse)."""
    _, disp, _ = _stand(2000.0, dt_out=100.0)
    assert disp.max() < 0.05
    _, disp, names = _stand(4000.0, push=0.1, dt_out=100.0)
    hc = disp[:, names.index("HC")]
    assert hc.max() < 80.0
    half = len(hc) // 2
    assert hc[half:].max() <= hc[:half].max() + 5.0  # no growth from the first to the second half
