"""Closed-form verification cases of the kernel, shared by `pedcert demo` and the tests.

Each case builds a tiny model, runs it, and compares one quantity with its closed-form
value. Tolerances live here, with the reason, so tests and the demo agree.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np

from pedcert.fe.model import Control, FEModel
from pedcert.fe.simulate import run_model
from pedcert.verification.contact import CONTACT_CASES
from pedcert.verification.elements import CASES as ELEMENT_CASES
from pedcert.verification.figure import Figure
from pedcert.verification.rigid import RIGID_CASES

__all__ = ["CASES", "Figure", "free_fall", "run_all"]


def free_fall(threads: int = 1) -> list[Figure]:
    """A point mass released from rest under gravity: z(t) = z0 - g t^2 / 2.

    Central differences integrate constant acceleration exactly, so the tolerance is
    round-off only (1e-9).
    """
    g, t_end, z0 = 9.81e-3, 100.0, 1000.0
    model = FEModel(
        nodes=np.array([[0.0, 0.0, z0]]),
        point_mass=np.array([2.0]),
        control=Control(t_end=t_end, dt_max=1e-2, gravity=(0.0, 0.0, -g), threads=threads),
        history_nodes=[0],
    )
    h = run_model(model)
    t = h.time[-1]
    return [
        Figure("free fall (point mass, g)", "z at end [mm]", h.node_x[-1, 0, 2], z0 - 0.5 * g * t * t, 1e-9),
        Figure(
            "free fall (point mass, g)",
            "energy balance KE/W_ext",
            h.channels["energy_kinetic"][-1],
            h.channels["energy_external_work"][-1],
            1e-9,
        ),
    ]


#: Every case the demo runs, in order: the core's, then each stage module's.
CASES: list[Callable[..., list[Figure]]] = [free_fall, *ELEMENT_CASES, *RIGID_CASES, *CONTACT_CASES]


def run_all(threads: int = 1) -> Iterator[Figure]:
    for case in CASES:
        yield from case(threads=threads)
