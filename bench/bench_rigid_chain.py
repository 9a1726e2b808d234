"""Cost per cycle of a 15-body, 14-joint articulated chain (issue 3 benchmark).

The pedestrian's articulated skeleton is about this size; the figure tells its share of a
load case's run time. Runs the chain of pedcert.verification.cases (15 rods of 0.5-30 kg, one node
each, no output channels) with its 14 body-body spherical joints, falling freely under
gravity (the ground joint removed), then with generalized stiffness, damping and stops on
all three axes of every joint, and prints ns per cycle.
Usage: python bench/bench_rigid_chain.py [steps]
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # no idle BLAS threads in the CPU time

import platform
import sys
import time

import numpy as np

from pedcert.fe.simulate import run_model
from pedcert.verification.rigid import hanging_chain_model


def one(steps: int, generalized: bool) -> float:
    dt = 1e-3
    model = hanging_chain_model(t_end=steps * dt, dt=dt, record=False)
    model.control = type(model.control)(**{**model.control.__dict__, "dt_out": steps * dt / 10})
    model.history_nodes = []
    model.stages[1].joints.pop(0)  # 14 body-body joints, no ground
    if generalized:
        for j in model.stages[1].joints:
            j.stiffness, j.damping = (1.0, 1.0, 1.0), (0.1, 0.1, 0.1)
            j.stop_min, j.stop_max, j.stop_stiffness = (-1.0,) * 3, (1.0,) * 3, (50.0,) * 3
    best = np.inf
    for _ in range(3):
        t0 = time.process_time()
        h = run_model(model)
        best = min(best, time.process_time() - t0)
        assert h.ok, h.message
    return best / h.steps * 1e9


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def main() -> None:
    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    print(
        f"machine: {cpu_model()}, {platform.system()}; CPU time of this process, best of 3 x {steps} cycles"
    )
    print(f"15 bodies + 14 spherical penalty joints:                       {one(steps, False):.0f} ns/cycle")
    print(f"  same with generalized stiffness, damping and stops on 3 axes: {one(steps, True):.0f} ns/cycle")


if __name__ == "__main__":
    main()
