"""Kernel throughput: nanoseconds per element-cycle for 10 000 shells and 10 000 hexahedra.

Run: python bench/bench_elements.py [--steps N] [--clock cpu|wall]
One element-cycle = one element's force evaluation plus its share of assembly and the node
update in one time step. Timing: an N-step run minus a 1-step run of the same model (which removes
compilation and set-up), divided by (N - 1) x elements, best of three. The clock: process CPU time
(default; on a shared machine it is much less disturbed by other jobs than wall time, and with one
thread it is the kernel's own cost) or wall time (the figure for two threads, whose CPU time adds up
both cores). Threads: 1 and the machine's cores (OpenMP; results are bit-identical either way).
The load average is printed with the figures. A contact segment pair: bench/bench_contact.py.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import time

import numpy as np

from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Elastic, Foam, MaterialTable, Part, Plastic, Rigid
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigid import RigidBodies, RigidBody
from pedcert.fe.shells import ShellBlock, plate_mesh
from pedcert.fe.simulate import inspect_model, kernel_build_info, run_model

STEEL = Elastic(rho=7.85e-6, E=210.0, nu=0.3)
PLASTIC = Plastic(rho=7.85e-6, E=210.0, nu=0.3, curve=((0.0, 0.2), (0.1, 0.3)))
FOAM = Foam.b6(
    rho=7e-8, T1=6.337e-05, T2=7.743e-05, T3=5.127e-04, E1=0.2999, E2=0.8497, AB=0.95
)  # table B-6 bumper


def shell_model(mat, nip: int, threads: int, t_end: float) -> FEModel:
    nodes, elems = plate_mesh(100, 100, 500.0, 500.0)  # 10 000 quads of 5 mm
    vel = np.zeros_like(nodes)
    vel[:, 2] = np.sin(np.pi * nodes[:, 0] / 500.0) * np.sin(np.pi * nodes[:, 1] / 500.0)
    return FEModel(
        nodes=nodes,
        velocity=vel,
        control=Control(t_end=t_end, dt_out=1.0, dt_max=1.0, threads=threads),
        stages=[
            MaterialTable([mat], [Part(0, shell_nip=nip)]),
            ShellBlock(elems, np.zeros(len(elems), int), 1.0),
        ],
    )


def rigid_shell_model(threads: int, t_end: float) -> FEModel:
    """10 000 shells of a rigid part (one body spinning freely): the element stage skips them; the cost is
    the rigid stage moving their nodes."""
    nodes, elems = plate_mesh(100, 100, 500.0, 500.0)
    body = RigidBody.from_elements(nodes, shells=[(elems, 1.0, 7.85e-6)], velocity=(1.0, 0.0, 0.0),
                                   angular_velocity=(0.0, 0.0, 0.01))  # fmt: skip
    return FEModel(
        nodes=nodes,
        control=Control(t_end=t_end, dt_out=1.0, dt_max=0.001, threads=threads),
        stages=[
            MaterialTable([Rigid(rho=7.85e-6)], [Part(0)]),
            ShellBlock(elems, np.zeros(len(elems), int), 1.0),
            RigidBodies([body]),
        ],
    )


def hexa_model(mat, form: int, threads: int, t_end: float) -> FEModel:
    nodes, elems = brick_mesh(25, 20, 20, 250.0, 200.0, 200.0)  # 10 000 hexahedra of 10 mm
    vel = np.zeros_like(nodes)
    vel[:, 2] = -1.0 * nodes[:, 2] / 200.0
    fixed = np.repeat((nodes[:, 2] == 0.0)[:, None], 3, axis=1)
    return FEModel(
        nodes=nodes,
        velocity=vel,
        fixed=fixed,
        control=Control(t_end=t_end, dt_out=1.0, dt_max=1.0, threads=threads),
        stages=[MaterialTable([mat], [Part(0, hexa_form=form)]), HexaBlock(elems, np.zeros(len(elems), int))],
    )


def ns_per_element_cycle(build, steps: int, clock=time.process_time) -> float:
    dt = inspect_model(build(1e-12))["dt0"]
    times = {}
    for n in (1, steps):
        t_end = dt * (n - 0.5)
        best = float("inf")
        for _ in range(3):  # best of three against a shared machine
            model = build(t_end)
            t0 = clock()
            h = run_model(model)
            best = min(best, clock() - t0)
        if h.status != "finished":
            raise RuntimeError(h.message)
        times[n] = (best, h.steps)
    (t1, s1), (tn, sn) = times[1], times[steps]
    return (tn - t1) / ((sn - s1) * 10_000) * 1e9


def machine() -> str:
    name = platform.processor() or platform.machine()
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        for line in out.splitlines():
            if line.startswith("Model name:"):
                name = line.split(":", 1)[1].strip()
    except OSError:
        pass
    system = f"{platform.system()} {platform.release()}"
    return f"{name}, {os.cpu_count()} logical CPUs, {system}, Python {platform.python_version()}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu")
    args = ap.parse_args()
    clock = time.process_time if args.clock == "cpu" else time.perf_counter
    info = kernel_build_info()
    cores = int(info.get("max_threads", 1))
    print(f"machine: {machine()}")
    print(f"kernel: {info}")
    cases = [
        ("shell BT, elastic, NIP 2", lambda th: lambda t: shell_model(STEEL, 2, th, t)),
        ("shell BT, plastic, NIP 3", lambda th: lambda t: shell_model(PLASTIC, 3, th, t)),
        ("hexa one-point + FB hourglass, elastic", lambda th: lambda t: hexa_model(STEEL, 1, th, t)),
        ("hexa one-point + FB hourglass, B-6 foam", lambda th: lambda t: hexa_model(FOAM, 1, th, t)),
        ("hexa selective-reduced 2x2x2, B-6 foam", lambda th: lambda t: hexa_model(FOAM, 2, th, t)),
        ("shell of a rigid part (rigid stage)", lambda th: lambda t: rigid_shell_model(th, t)),
    ]
    thread_counts = sorted({1, cores})
    print(f"clock: {args.clock}; load average at start {os.getloadavg()[0]:.2f}")
    print(f"{'case (10 000 elements)':42s}" + "".join(f"{f'{th} thread(s)':>16s}" for th in thread_counts))
    for name, make in cases:
        row = [ns_per_element_cycle(make(th), args.steps, clock) for th in thread_counts]
        print(f"{name:42s}" + "".join(f"{v:13.0f} ns" for v in row))
    print(f"load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
