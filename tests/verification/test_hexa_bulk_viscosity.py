"""Bulk viscosity of the hexahedra (LS-DYNA *CONTROL_BULK_VISCOSITY, Q1 = 1.5, Q2 = 0.06 by default).

A 10 mm cube, elastic with nu = 0 (no lateral strain), every node carrying 1e15 kg and moving on the
velocity field v_z = -(v/a) z: the top face closes at v = 1 mm/ms, the element length is
a'(t) = a - v t, the rate tr D = -v / a', the current density rho0 a / a' and the characteristic
length l = V / A_max = a'. The viscous pressure is

    q = rho l (Q1 l trD^2 - Q2 c trD) = rho0 a v (Q1 v + Q2 c) / a',   c = sqrt(E / rho0),

so the top-face stress with the viscosity minus the one without is -q, and the stable step is
tssfac l / (Q + sqrt(Q^2 + c^2)) with Q = Q2 c + Q1 l |trD|. Opening (tr D > 0) adds nothing.
"""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Elastic, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.fe.simulate import run_model

A, V, RHO0, E = 10.0, 1.0, 1.0e-6, 1.0e-3  # mm, mm/ms, kg/mm^3, GPa
Q1, Q2 = 1.5, 0.06
C = np.sqrt(E / RHO0)
T_END = 2.0


def _run(sign: float, q1: float, q2: float, dt_max: float = 0.01):
    nodes, elems = brick_mesh(1, 1, 1, A, A, A)
    vel = np.zeros_like(nodes)
    vel[:, 2] = -sign * V * nodes[:, 2] / A
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        point_mass=np.full(len(nodes), 1e15),
        control=Control(t_end=T_END, dt_out=0.1, dt_max=dt_max, bulk_q1=q1, bulk_q2=q2),
        history_nodes=list(range(len(nodes))),
        stages=[
            MaterialTable([Elastic(RHO0, E, 0.0)], [Part(0)]),
            HexaBlock(elems, np.zeros(1, dtype=np.int64)),
        ],
    )
    return run_model(model)


def _top_stress(h) -> np.ndarray:
    top = h.node_x[0, :, 2] == A
    force = np.sum(h.node_mass[top][None, :] * h.node_a[:, top, 2], axis=1)
    return -force / (A * A)


def test_viscous_pressure_under_compression_is_the_closed_form():
    on, off = _run(1.0, Q1, Q2), _run(1.0, 0.0, 0.0)
    t = on.time
    a_now = A - V * t
    q = RHO0 * A * V * (Q1 * V + Q2 * C) / a_now
    got = _top_stress(on) - _top_stress(off)
    sel = (t > 0.2) & (t < T_END - 0.05)
    # the sampled force is from the last force evaluation (0.01 ms steps: a' differs by < 0.2 %)
    np.testing.assert_allclose(got[sel], -q[sel], rtol=2e-3)
    # its work is dissipated into the internal energy: W = A rho0 a v (Q1 v + Q2 c) ln(a / a')
    w = A * A * RHO0 * A * V * (Q1 * V + Q2 * C) * np.log(A / a_now[-1])
    de = on.channels["energy_internal"][-1] - off.channels["energy_internal"][-1]
    assert de == pytest.approx(w, rel=5e-3)


def test_stable_step_shrinks_with_the_viscosity():
    """The recorded step is the one that ended at the sample, set at the step's start: l = a' there."""
    on = _run(1.0, Q1, Q2, dt_max=1.0)
    dt = on.channels["timestep"]
    length = A - V * (on.time - dt)
    qv = Q2 * C + Q1 * V  # Q1 l |trD| = Q1 v
    expected = 0.9 * length / (qv + np.sqrt(qv * qv + C * C))
    np.testing.assert_allclose(dt[2:], expected[2:], rtol=2e-3)
    assert np.all(dt[2:] < 0.9 * length[2:] / C * 0.95)  # at least 5 % below the step without it


def test_no_viscosity_when_the_element_opens():
    on, off = _run(-1.0, Q1, Q2), _run(-1.0, 0.0, 0.0)
    np.testing.assert_array_equal(_top_stress(on), _top_stress(off))
