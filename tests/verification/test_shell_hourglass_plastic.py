"""Hourglass control of a plastic Belytschko-Tsay shell follows the section's current tangent.

The stiffness-form hourglass of the one-point shell is k = QM Em t A (B.B) / 8 for the in-plane modes
(Em = E / (1 - nu^2)). With the elastic modulus the modes of a yielding steel sheet stayed elastic-stiff
(0.1 x 210 GPa against a 0.355 GPa tangent): 22 % of the GV bonnet impactor's energy went into them
(issue 21). The kernel scales k with the section's tangent ratio r = sum w E_t / E / sum w over the
through-thickness points, E_t / E = H / (E + H) on the yield surface (H the hardening slope), 1 inside.

Closed form 1: one square element, its nodes driven at constant velocity (1e7 kg each) by a uniform
x-stretch plus the in-plane hourglass mode hv = (1, -1, 1, -1) in y. With a yield stress of 1e-9 GPa the
points are on the yield surface from the first step, so the hourglass work of the plastic element is
exactly r = H / (E + H) times that of the same element with an elastic material (the motion, and so
A, B and the hourglass rates, are identical in both runs).

Closed form 2: the hourglass work stays >= 0 when the element yields, unloads and reloads (the stored
forces are scaled with the stiffness when it falls, Q <- Q r / r_old, as for the foam).
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")

from pedcert.fe.materials import Elastic, MaterialTable, Part, Plastic
from pedcert.fe.model import Control, FEModel
from pedcert.fe.shells import ShellBlock, plate_mesh
from pedcert.fe.simulate import run_model

E, NU, RHO, H = 210.0, 0.3, 7.85e-6, 0.355  # GPa, -, kg/mm^3, GPa (the GV bonnet steel's tangent)
A = 40.0  # mm, element side
HV = np.array([1.0, -1.0, 1.0, -1.0])


def _run(material, masses: float, t_end: float, stretch: float, hourglass: float):
    nodes, elems = plate_mesh(1, 1, A, A)
    corner = elems[0]  # node rows in element order, so the hourglass pattern follows hv
    vel = np.zeros_like(nodes)
    vel[:, 0] = stretch * (nodes[:, 0] - 0.5 * A) / A
    vel[corner, 1] = hourglass * HV
    fixed = np.zeros((len(nodes), 3), bool)
    fixed[:, 2] = True
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        point_mass=np.full(len(nodes), masses),
        fixed=fixed,
        control=Control(t_end=t_end, dt_out=t_end / 100, bulk_q1=0.0, bulk_q2=0.0),
        stages=[
            MaterialTable([material], [Part(0, hourglass_coef=0.1, shell_nip=2)]),
            ShellBlock(elems, np.zeros(1, np.int64), 1.3),
        ],
    )
    h = run_model(model)
    assert h.status == "finished", h.message
    return np.asarray(h.channels["part_0_hourglass"])


def test_a_yielded_shell_hourglass_stiffness_is_the_tangent_ratio_of_the_elastic_one():
    args = dict(masses=1.0e7, t_end=0.2, stretch=0.02, hourglass=0.005)  # strain rate 5e-4 /ms
    elastic = _run(Elastic(rho=RHO, E=E, nu=NU), **args)
    plastic = _run(Plastic(rho=RHO, E=E, nu=NU, curve=((0.0, 1e-9), (1.0, 1e-9 + H * E / (E - H)))), **args)
    # yield curve slope (plastic modulus) Hp = E H / (E - H), so E Hp / (E + Hp) = H: the tangent is H
    hp = H * E / (E - H)
    r = hp / (E + hp)
    assert elastic[-1] > 0.0
    # rtol 1e-6: the element forces differ between the runs, so the 1e7 kg nodes' velocities differ by
    # F dt / m (about 1e-8 relative here); the old kernel gave a ratio of 1 instead of r = 0.0017
    np.testing.assert_allclose(plastic[1:], r * elastic[1:], rtol=1e-6)


def test_an_elastic_state_of_a_plastic_shell_keeps_the_elastic_stiffness():
    args = dict(masses=1.0e7, t_end=0.2, stretch=0.02, hourglass=0.005)
    elastic = _run(Elastic(rho=RHO, E=E, nu=NU), **args)
    stiff = _run(Plastic(rho=RHO, E=E, nu=NU, curve=((0.0, 10.0), (1.0, 11.0))), **args)  # never yields
    np.testing.assert_array_equal(stiff, elastic)  # r = 1 exactly: the same stiffness bit for bit


def test_plastic_shell_hourglass_work_stays_non_negative_through_yield_unload_and_reload():
    # 1 g nodes thrown in the hourglass mode: the element yields, rebounds elastically, reloads.
    hg = _run(
        Plastic(rho=RHO, E=E, nu=NU, curve=((0.0, 0.05), (1.0, 0.05 + H))),
        masses=1.0e-3, t_end=2.0, stretch=2.0, hourglass=2.0,
    )  # fmt: skip
    assert hg.max() > 0.0
    assert hg.min() >= 0.0
