"""Shells stay stable at the stable step for every Poisson ratio (no energy growth).

An undamped free plate with a small random velocity field conserves energy: E_total(t) may
oscillate between kinetic and internal but never grow. Before the rotary-inertia fix, square
quads with nu = 0 and t = 0.05 mm collapsed within 45 steps (review R1)."""

import numpy as np
import pytest

from pedcert.fe.materials import Elastic, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.fe.shells import ShellBlock, plate_mesh
from pedcert.fe.simulate import run_model

#: Bound on E_total / E_total(0). A random nodal velocity field excites grid-scale modes near
#: w dt ~ 1.8, whose kinetic energy from averaged half-step velocities is measured with an error
#: of order (w dt)^2 (tens of percent, seen: +25 %); an instability grows exponentially (seen
#: before the fix: x 7e10). A factor 2 separates the two.
TOL_ENERGY_GROWTH = 1.0


@pytest.mark.parametrize("kind", ["quad", "tri"])
@pytest.mark.parametrize("nu", [0.0, 0.1, 0.3, 0.45])
@pytest.mark.parametrize("t", [0.05, 0.2])
def test_free_plate_energy_bounded(kind, nu, t):
    rng = np.random.default_rng(2)
    nodes, q = plate_mesh(6, 6, 6.0, 6.0)
    elems = q if kind == "quad" else np.vstack([q[:, [0, 1, 2, 2]], q[:, [0, 2, 3, 3]]])
    model = FEModel(
        nodes=nodes,
        velocity=rng.normal(size=nodes.shape) * 1e-4,
        control=Control(t_end=1.0, dt_out=0.05, dt_max=1.0),
        stages=[
            MaterialTable([Elastic(rho=7.85e-6, E=210.0, nu=nu)], [Part(0, shell_nip=3)]),
            ShellBlock(elems, np.zeros(len(elems), dtype=np.int64), t),
        ],
    )
    h = run_model(model)
    assert h.status == "finished", h.message
    et = h.channels["energy_total"]
    assert et.max() <= et[0] * (1 + TOL_ENERGY_GROWTH)


def test_energy_blow_up_is_reported_unstable_not_finished():
    """A run whose energy explodes must end 'unstable', not 'finished' (review R1).

    Known-unstable input: a 1 kg, 10 mm point-mass contact segment dropped on a fixed plane
    through 20 duplicated interfaces at f_s = 2 (each one eq. 6 with omega dt = 1, stacked:
    omega dt = sqrt(0.5 f_s 20) = 4.5 > 2). (R1's 'finegrid' input, a 10 mm segment on a 1 mm
    grid, became stable when the contact fix of review K3c made eq. 6 hold per interface.)
    If a later fix makes this input stable, the first assertion tells so: then pick another
    unstable input, the check itself must keep being tested."""
    from pedcert.fe.contact import ContactBlock, Interface, Surface
    from pedcert.verification.contact import G, plane_grid, slider

    pn, ps = plane_grid(1, 1, 100.0, -50.0, -50.0)
    bn, bs = slider((0.0, 0.0, 0.2), 10.0, len(pn))
    nodes = np.vstack([pn, bn])
    fixed = np.zeros((len(nodes), 3), bool)
    fixed[: len(pn)] = True
    vel = np.zeros((len(nodes), 3))
    vel[len(pn) :, 2] = -1.0
    model = FEModel(
        nodes=nodes,
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=2.0, dt_out=0.01, dt_max=1e-3, gravity=(0, 0, -G)),
        stages=[ContactBlock([Interface(f"C{i}", Surface(bs), Surface(ps), sfs=2.0) for i in range(20)])],
    )
    h = run_model(model)
    assert h.channels["energy_kinetic"].max() > 2 * h.channels["energy_kinetic"][0], "input became stable"
    assert h.status == "unstable"
    assert "energy balance broken" in h.message
