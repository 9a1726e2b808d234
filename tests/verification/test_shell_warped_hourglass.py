"""Membrane hourglass of a warped Belytschko-Tsay shell under rigid rotation.

In the element frame the four nodes of a warped quad sit at heights z_a = zbar (1, -1, 1, -1) (the
frame's normal is perpendicular to both diagonals). A rigid rotation omega about the in-plane axis
e2 moves node a in-plane by omega_y z_a: exactly the membrane hourglass pattern. Without a
correction the stiffness-form hourglass sees the rate q = sum gamma_a v_ax = 4 zbar omega_y and
stores Q = k q t, so a sheet that only turns takes hourglass work W = k (4 zbar omega_y t)^2 / 2.
This was the 68 of 70 J of the GV bonnet impactor's hourglass energy (issue 21). The kernel removes
the rotation (read from the normal velocities, omega_x = sum B2_a v_az, omega_y = -sum B1_a v_az)
from the membrane hourglass rates, so the rigid rotation stores nothing to first order in omega t.

Closed form 1: heavy nodes (1e7 kg) driven with v = omega x r about the element centre for t with
omega t = 1e-3: W_hg < 1e-4 of k (4 zbar omega t)^2 / 2 (the remainder is of order (omega t)^2).
Closed form 2: the conjugate normal forces keep the power balanced: a free warped 2 x 2 patch with
random initial velocities (no external work) keeps E_kin + E_int + E_hg within 0.5 % of its value at
the first output over 20 ms, with 20 % of it in the hourglass modes (the reported kinetic energy and
the staggered central-difference velocities differ by about 0.1 % here; the normal forces with the
wrong sign drift by more).
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")

from pedcert.fe.materials import Elastic, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.fe.shells import ShellBlock, plate_mesh
from pedcert.fe.simulate import run_model

E, NU, RHO, T = 210.0, 0.3, 7.85e-6, 1.0  # GPa, -, kg/mm^3, mm
SIDE, ZBAR, QM = 40.0, 2.0, 0.1  # mm, mm, hourglass coefficient


def _warped_quad() -> tuple[np.ndarray, np.ndarray]:
    nodes, elems = plate_mesh(1, 1, SIDE, SIDE)
    nodes[:, 0] -= 0.5 * SIDE
    nodes[:, 1] -= 0.5 * SIDE
    nodes[elems[0], 2] = ZBAR * np.array([1.0, -1.0, 1.0, -1.0])
    return nodes, elems


def _run(nodes, elems, velocity, masses, t_end):
    model = FEModel(
        nodes=nodes,
        velocity=velocity,
        point_mass=np.full(len(nodes), masses),
        control=Control(t_end=t_end, dt_out=t_end / 50, bulk_q1=0.0, bulk_q2=0.0),
        stages=[
            MaterialTable([Elastic(rho=RHO, E=E, nu=NU)], [Part(0, hourglass_coef=QM, shell_nip=2)]),
            ShellBlock(elems, np.zeros(len(elems), np.int64), T),
        ],
    )
    h = run_model(model)
    assert h.status == "finished", h.message
    return h


def test_rigid_rotation_of_a_warped_shell_stores_no_membrane_hourglass_energy():
    nodes, elems = _warped_quad()
    omega_y, t_end = 1.0e-3, 1.0  # rad/ms, ms: omega t = 1e-3
    velocity = np.cross(np.array([0.0, omega_y, 0.0]), nodes)
    h = _run(nodes, elems, velocity, 1.0e7, t_end)
    # the uncorrected stiffness k = QM Em t A (B.B) / 8, A = SIDE^2, B.B = 2 / SIDE^2 (square)
    em = E / (1 - NU**2)
    bb = 4 * 2 * (0.5 / SIDE) ** 2  # sum over 4 nodes of B1^2 + B2^2, |B1| = |B2| = 1 / (2 SIDE)
    k = QM * em * T * SIDE**2 * bb / 8.0
    w_uncorrected = 0.5 * k * (4 * ZBAR * omega_y * t_end) ** 2
    w_hg = float(np.asarray(h.channels["part_0_hourglass"])[-1])
    assert abs(w_hg) < 1e-4 * w_uncorrected, (w_hg, w_uncorrected)


def test_free_warped_patch_conserves_energy_with_the_warping_corrected_hourglass():
    nodes, elems = plate_mesh(2, 2, SIDE, SIDE)
    rng = np.random.default_rng(7)
    nodes[:, 2] = rng.uniform(-ZBAR, ZBAR, len(nodes))  # every element warped
    velocity = rng.uniform(-1.0, 1.0, (len(nodes), 3)) * 1.0e-1  # mm/ms
    h = _run(nodes, elems, velocity, 1.0e-2, 20.0)
    hourglass = np.asarray(h.channels["energy_hourglass"])
    total = np.asarray(h.channels["energy_kinetic"]) + np.asarray(h.channels["energy_internal"]) + hourglass
    assert hourglass.max() > 0.1 * total[0]  # the hourglass modes are exercised
    np.testing.assert_allclose(total[1:], total[1], rtol=5e-3)
