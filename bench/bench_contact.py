"""Contact cost per cycle for 2 000 and 20 000 segments, and the scaling exponent.

Model: a sheet of point-mass nodes carrying N/2 segments (side A) sliding at 10 m/s under
gravity over a fixed plane of N/2 segments (side B), every node in contact, so both passes,
the friction return map and broad-phase rebuilds (as the sheet travels) are all exercised.
Cost per cycle = (time with contact - same run without contact) / steps (see timed()).

    python bench/bench_contact.py [--steps 2000] [--threads 1]
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

from pedcert.fe.contact import ContactBlock, Interface, Surface
from pedcert.fe.model import Control, FEModel
from pedcert.fe.simulate import kernel_build_info, run_model
from pedcert.verification.contact import G, plane_grid


def model(n_seg: int, steps: int, threads: int, contact: bool) -> FEModel:
    side = round(np.sqrt(n_seg / 2))
    pn, ps = plane_grid(side, side, 10.0)  # fixed plane, 10 mm segments
    an, aseg = plane_grid(side - 2, side - 2, 10.0, 10.0, 10.0, 0.0)  # sheet, 5 mm offset grid
    an[:, :2] += 5.0
    aseg = Surface(aseg + len(pn)).flipped()
    n = len(pn) + len(an)
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    vel = np.zeros((n, 3))
    vel[len(pn) :, 0] = 10.0
    stages = [ContactBlock([Interface("C", aseg, Surface(ps), fs=0.3, fd=0.3, vdc=20.0)])] if contact else []
    return FEModel(
        nodes=np.vstack([pn, an]),
        point_mass=np.r_[np.zeros(len(pn)), np.full(len(an), 1e-3)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=steps * 1e-3, dt_out=1.0, dt_max=1e-3, gravity=(0, 0, -G), threads=threads),
        stages=stages,
    ), ps.shape[0] + aseg.n


def timed(m: FEModel) -> tuple[float, object]:
    """One thread: CPU seconds of this process (the machine is shared, wall time would count
    the others). More threads: wall seconds (CPU time would count the threads' spin-waits)."""
    clock = time.process_time if m.control.threads == 1 else time.perf_counter
    t0 = clock()
    h = run_model(m)
    return clock() - t0, h


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    cpu = "unknown"
    if os.path.exists("/proc/cpuinfo"):
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    print(
        f"machine: {platform.node()} {platform.machine()} {cpu}, {os.cpu_count()} cores; "
        f"kernel build {kernel_build_info()}; threads {args.threads}; steps {args.steps}; "
        f"load average {os.getloadavg()[0]:.2f}"
    )
    cost = {}
    for target in (2000, 20000):
        with_c, nseg = model(target, args.steps, args.threads, True)
        without, _ = model(target, args.steps, args.threads, False)
        tc, h = timed(with_c)
        tb, _ = timed(without)
        per = (tc - tb) / args.steps
        cost[target] = per
        fz = h.channels["contact_C_fz"][-1]
        weight = with_c.point_mass.sum() * G
        print(
            f"{nseg:6d} segments: {per * 1e6:8.1f} us/cycle contact, "
            f"{per * 1e9 / nseg:6.0f} ns per segment-cycle "
            f"({tc:.2f} s with, {tb:.2f} s without); "
            f"status {h.status}; normal force / weight at end {fz / weight:.4f}"
        )
    k = np.log(cost[20000] / cost[2000]) / np.log(10.0)
    print(f"scaling exponent (cost ~ N^k): k = {k:.2f}")


if __name__ == "__main__":
    main()
