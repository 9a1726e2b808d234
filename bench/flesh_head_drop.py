"""Head of the reference AM50 (rigid skull + 6 mm scalp layer) dropped onto a rigid plate: wall force peak
with and without the flesh (issue 7 measure (b)). The head alone (4.54 kg, no neck), 4.6 m/s normal to the
plate (about the FCR40 HIVel), no gravity, the plate a frictionless rigid wall touching the head's lowest
skin node at t = 0, the step fixed at the load case's 0.005 ms (the wall penalty scales with 1 / dt^2).

    python bench/flesh_head_drop.py [speed m/s]

Prints peak force (kN), time of the peak, the largest scalp compression (mm) and the stable step.
"""

from __future__ import annotations

import dataclasses
import sys

import numpy as np

from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigidwall import RigidWall, RigidWallBlock
from pedcert.fe.simulate import run_model
from pedcert.pedestrian.builder import build_am50, without_flesh
from pedcert.pedestrian.kernel_blocks import pedestrian_blocks

#: ms, the load case's step (loadcase.runner: dt_mass_scale = 0.005, the flesh's own step is above it).
#: The wall is a penalty k = 0.5 sfs m / dt^2 on each node (rigidwall.hpp), so the step sets its stiffness:
#: the drop uses the load case's.
DT = 0.005


def head_only(model):
    head = model.segments["head"]
    return dataclasses.replace(
        model,
        segments={"head": head},
        joints=[],
        sensors={"HC": model.sensors["HC"]},
        landmarks={"HC": model.landmarks["HC"]},
        part_sets={"HEAD": ("head",)},
    )


def drop(model, speed: float) -> dict[str, float]:
    b = pedestrian_blocks(model)
    skin = b.shell_rows["head"]
    lateral = np.array([0.0, -1.0, 0.0])  # the head's right side leads (lateral impact)
    x0 = b.nodes[skin] @ lateral
    front = float(x0.max())
    wall = RigidWall(
        "plate", tuple((front * lateral).tolist()), tuple((-lateral).tolist()), skin, fs=0.0, fd=0.0
    )
    bodies = b.bodies
    bodies.bodies[0] = dataclasses.replace(bodies.bodies[0], velocity=tuple((speed * lateral).tolist()))
    vel = np.zeros_like(b.nodes)
    vel[b.shell_rows["head"]] = speed * lateral
    stages = [s for s in b.stages if s is not b.joints]
    fe = FEModel(
        nodes=b.nodes,
        velocity=vel,
        control=Control(t_end=8.0, dt_out=0.01, dt_max=DT, dt_mass_scale=DT),
        stages=[*stages, RigidWallBlock([wall])],
    )
    h = run_model(fe)
    f = np.asarray(h.channels["rigidwall_plate_force"])
    t = np.asarray(h.time)
    ts = np.asarray(h.channels["timestep"])
    return {"peak_kN": float(f.max()), "t_peak_ms": float(t[f.argmax()]), "dt_min_ms": float(ts.min()),
            "dt0_ms": float(ts[0]), "status": h.status}  # fmt: skip


if __name__ == "__main__":
    v = float(sys.argv[1]) if len(sys.argv) > 1 else 4.6
    m = build_am50()
    for name, mm in (
        ("rigid head (no flesh)", head_only(without_flesh(m))),
        ("head + 6 mm scalp", head_only(m)),
    ):
        print(name, drop(mm, v))
