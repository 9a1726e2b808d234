"""Contact with the element and rigid-body stages: rigid-body segments (body-mass shares),
shell thickness read from the shell stage, colliding elastic hexahedron blocks."""

import numpy as np
import pytest

from pedcert.fe.contact import ContactBlock, Interface, Surface
from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Elastic, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigid import RigidBodies, RigidBody
from pedcert.fe.rigidwall import RigidWall, RigidWallBlock
from pedcert.fe.shells import ShellBlock
from pedcert.fe.simulate import run_model
from pedcert.verification.contact import G, clamped_oscillator, plane_grid, slider


def _rigid_slider_model(wall: bool, dt=1e-3, sfs=0.0025, vdc=20.0):
    pn, ps = plane_grid(2, 2, 100.0, -100.0, -100.0)
    bn, bs = slider((45.0, 45.0, 0.5), 10.0, len(pn))
    n = len(pn) + 4
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    body = RigidBody(
        nodes=tuple(range(len(pn), n)),
        mass=2.0,
        cog=(45.0, 45.0, 0.5),
        inertia=np.diag([100.0, 100.0, 200.0]),
        velocity=(0.0, 0.0, -1.0),
    )
    if wall:
        stage = RigidWallBlock(
            [RigidWall("W", (0, 0, 0), (0, 0, 1), np.arange(len(pn), n), vdc=vdc, sfs=sfs)]
        )
    else:
        stage = ContactBlock([Interface("C", Surface(bs), Surface(ps), vdc=vdc, sfs=sfs)])
    return FEModel(
        nodes=np.vstack([pn, bn]),
        fixed=fixed,
        control=Control(t_end=1.0, dt_out=dt, dt_max=dt),
        history_nodes=[len(pn)],
        stages=[RigidBodies([body]), stage],
    )


@pytest.mark.parametrize("wall", [False, True])
def test_rigid_body_drop_uses_body_mass_shares(wall):
    """A 2 kg rigid body whose contact surface is one 10 mm quad: each of its 4 nodes carries
    a quarter of the body mass (equal areas), so the four node springs sum to
    k = 0.5 f_s M / dt^2 and the body is the clamped damped oscillator of the point-mass ball
    drop (no adhesion, clamped_oscillator): omega = sqrt(0.5 f_s)/dt, restitution 0.5717
    (VDC 20 %) within 2 zeta omega dt = 1.4 %, contact time 0.0791 ms within 1.5 steps (onset
    and release between samples, damping on v^{n-1/2}). Same for the rigid wall (M/4 per node)."""
    h = run_model(_rigid_slider_model(wall))
    assert h.status == "finished", h.message
    zeta, sfs, dt = 0.2, 0.0025, 1e-3
    ref = clamped_oscillator(zeta, np.sqrt(0.5 * sfs) / dt, 1.0)
    assert h.node_v[-1, 0, 2] == pytest.approx(ref["restitution"], rel=2 * zeta * np.sqrt(0.5 * sfs))
    force = h.channels["rigidwall_W_force" if wall else "contact_C_force"]
    assert np.count_nonzero(force) * dt == pytest.approx(ref["duration"], abs=1.5 * dt)


def test_shell_thickness_comes_from_the_shell_stage():
    """Contact segments given without a thickness take it from the shell element with the same
    nodes: a point-mass slider settles on a fixed 2 mm shell at z = 2/2 = 1.0 mm."""
    pn, ps = plane_grid(1, 1, 100.0, -50.0, -50.0)
    bn, bs = slider((0.0, 0.0, 1.001), 10.0, len(pn))
    n = len(pn) + 4
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    model = FEModel(
        nodes=np.vstack([pn, bn]),
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25)],
        fixed=fixed,
        control=Control(t_end=5.0, dt_max=1e-3, gravity=(0, 0, -G)),
        history_nodes=[len(pn)],
        stages=[
            MaterialTable([Elastic(rho=7.85e-6, E=210.0, nu=0.3)], [Part(0)]),
            ShellBlock(ps, np.zeros(1, dtype=np.int64), 2.0),
            ContactBlock([Interface("C", Surface(bs), Surface(ps), vdc=20.0)]),
        ],
    )
    h = run_model(model)
    assert h.status == "finished", h.message
    assert h.node_x[-1, 0, 2] == pytest.approx(1.0, abs=2e-5)  # a 1 um drop; without the offset: 0


def test_colliding_elastic_blocks_conserve_momentum():
    """Two elastic 10 mm cubes (2x2x2 hexahedra, E = 10 MPa, rho = 1e-6 kg/mm^3): A at 2 m/s
    hits B at rest face-on and off-centre (5 mm) with friction 0.3 and VDC 20 %. Contact
    forces are equal and opposite and the elements' internal forces sum to zero, so momentum
    is conserved (issue: < 0.5 %; round-off here); total energy does not grow (< 1 %)."""
    na, ea = brick_mesh(2, 2, 2, 10.0, 10.0, 10.0)
    nb, eb = brick_mesh(2, 2, 2, 10.0, 10.0, 10.0)
    nb = nb + np.array([10.5, 5.0, 2.0])
    nodes = np.vstack([na, nb])
    eb = eb + len(na)
    vel = np.zeros_like(nodes)
    vel[: len(na), 0] = 2.0
    sa = Surface.from_hexa_faces(ea, nodes, part=0)
    sb = Surface.from_hexa_faces(eb, nodes, part=1)
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        control=Control(t_end=2.0, dt_out=0.01, dt_max=1e-2),
        stages=[
            MaterialTable([Elastic(rho=1e-6, E=0.01, nu=0.3)], [Part(0), Part(0)]),
            HexaBlock(np.vstack([ea, eb]), np.r_[np.zeros(len(ea)), np.ones(len(eb))].astype(np.int64)),
            ContactBlock([Interface("AB", sa, sb, fs=0.3, fd=0.3, vdc=20.0)]),
        ],
    )
    h = run_model(model)
    assert h.status == "finished", h.message
    assert h.channels["contact_AB_force"].max() > 0
    mass = h.node_mass
    p0 = (mass[:, None] * vel).sum(axis=0)
    p1 = (mass[:, None] * h.final_node_v).sum(axis=0)
    assert np.abs(p1 - p0).max() < 1e-9 * np.abs(p0).max()
    # B has been pushed: it carries a good share of the momentum at the end.
    pb = (mass[len(na) :, None] * h.final_node_v[len(na) :]).sum(axis=0)
    assert pb[0] > 0.3 * p0[0]
    e = h.channels["energy_total"]
    assert e.max() <= e[0] * 1.01
