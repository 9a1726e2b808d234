"""Regressions of the contact detection at edges and corners of solid faces (issue 4 follow-up).

Each case has a closed-form answer that a node-to-segment contact must reproduce:

- two free rigid cubes, head-on and face to face: by symmetry no spin, and an undamped impact
  of equal masses exchanges the velocities (e = 1) with no contact energy left afterwards;
- the same cubes with a partial face overlap: a frictionless eccentric impact, whose impulse
  follows from the effective mass of the contact point along the normal;
- a node falling onto a block's top face just inside its top edge: it lies behind the plane
  of the side face and within that face's projection band, but it never moved through the
  side face, so only the top face (normal +z) may push it: no lateral velocity;
- a node sliding on a floor into a wall (concave corner) is held by both faces at once.

Before the fix, the first two picked a segment whose plane the node merely lay in (g at
round-off level, the cube's side face) and kept it (tracked contact), so the corner nodes lost
the face-to-face spring: spin 0.148 rad/ms, 8.5 % of the energy stuck in the contact; offset
(2, 0) left 24 % in the contact. The third was captured by the side face and pushed sideways.

Tolerances: the restitution of an undamped penalty impact differs from 1 by at most about
(omega dt)^2 = 0.5 f_s (test_contact.test_undamped_impact_gains_no_energy); f_s = 0.1 here.
"""

import numpy as np
import pytest

from pedcert.fe.contact import ContactBlock, Interface, Surface
from pedcert.fe.hexas import brick_mesh
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigid import RigidBodies, RigidBody
from pedcert.fe.simulate import run_model
from pedcert.verification.contact import G, plane_grid, slider

RHO = 7.85e-6  # kg/mm^3, steel (textbook)
A = 10.0  # mm, cube edge
M = RHO * A**3  # kg
I0 = M * A**2 / 6.0  # kg mm^2, cube about its centre
SFS = 0.1  # f_s of eq. 6 (LS-DYNA default SLSFAC = 0.1)


def _cubes(offset=(0.0, 0.0), v0=2.0, t_end=1.0, dt=1e-3):
    """Cube A on [0, 10]^3 moving at v0 along x; cube B 1 mm further along x, shifted by offset
    in (y, z), at rest. One hexahedron each, all faces in the contact, SOFT=2, no friction."""
    n, e = brick_mesh(1, 1, 1, A, A, A)
    nb = n + np.array([A + 1.0, offset[0], offset[1]])
    nodes = np.vstack([n, nb])
    ca, cb = n.mean(axis=0), nb.mean(axis=0)
    bodies = [
        RigidBody(tuple(range(8)), M, tuple(ca), I0 * np.eye(3), velocity=(v0, 0.0, 0.0), record=True),
        RigidBody(tuple(range(8, 16)), M, tuple(cb), I0 * np.eye(3), record=True),
    ]
    sa = Surface.from_hexa_faces(e, nodes, part=0)
    sb = Surface.from_hexa_faces(e + 8, nodes, part=1)
    model = FEModel(
        nodes=nodes,
        control=Control(t_end=t_end, dt_out=0.01, dt_max=dt),
        stages=[RigidBodies(bodies), ContactBlock([Interface("AB", sa, sb, sfs=SFS)])],
    )
    return model, ca, cb


def _body(h, b):
    ch = h.channels
    v = np.array([ch[f"rigid_{b}_v{a}"][-1] for a in "xyz"])
    w = np.array([ch[f"rigid_{b}_w{a}"][-1] for a in "xyz"])
    return v, w


def test_head_on_rigid_cubes_do_not_spin_and_return_the_contact_energy():
    """Equal free rigid cubes, face to face along x, A at v0 = 2 mm/ms: momentum m v0 is
    conserved exactly; by symmetry the contact forces have no moment about either CoG, so
    omega = 0 (round-off); e = 1 exchanges the velocities, v_A -> 0, v_B -> v0 within 0.5 f_s v0;
    after separation the contact energy is ~0 (within 0.5 f_s of E0, the penalty onset error)."""
    v0 = 2.0
    model, _, _ = _cubes(v0=v0)
    h = run_model(model)
    assert h.status == "finished", h.message
    (va, wa), (vb, wb) = _body(h, 0), _body(h, 1)
    np.testing.assert_allclose(M * (va + vb), [M * v0, 0.0, 0.0], rtol=0, atol=1e-12 * M * v0)
    assert np.abs(wa).max() < 1e-9 and np.abs(wb).max() < 1e-9  # was 0.148 rad/ms
    assert abs(va[0]) <= 0.5 * SFS * v0  # was 0.318
    assert vb[0] == pytest.approx(v0, abs=0.5 * SFS * v0)
    e0 = 0.5 * M * v0**2
    ch = h.channels
    assert ch["contact_AB_force"].max() > 0.0 and ch["contact_AB_force"][-1] == 0.0
    assert abs(ch["energy_contact"][-1]) <= 0.5 * SFS * e0  # was 8.5 % of e0
    assert ch["contact_AB_elastic_energy"][-1] == 0.0
    assert ch["energy_kinetic"][-1] == pytest.approx(e0, rel=0.5 * SFS)
    # Energy balance: the work of the contact forces is integrated with the velocities of the
    # pairs it acts on, so kinetic + contact energy is the initial kinetic energy, exactly once
    # the contact is over, and during it within the error of the kinetic energy from mean
    # velocities, (omega dt)^2/4 (test_contact.test_undamped_impact_gains_no_energy).
    assert ch["energy_total"][-1] == pytest.approx(e0, rel=1e-9)
    np.testing.assert_allclose(ch["energy_total"], e0, rtol=0.5 * SFS / 4)


@pytest.mark.parametrize("offset", [(2.0, 3.0), (2.0, 0.0), (0.0, 3.0), (5.0, 5.0)])
def test_offset_rigid_cubes_eccentric_impulse(offset):
    """Partial face overlap: the frictionless contact pushes along x at the centroid p of the
    overlap [dy, 10] x [dz, 10] (the nodes in contact sit at its corners symmetrically).
    Rigid-body impact with r = p - c: the contact point's inverse mass along x is
    1/m (1 + (r_y^2 + r_z^2) m / I) per body, so with e = 1 the impulse is
    J = 2 v0 / (2/m (1 + 6 (r_y^2 + r_z^2) / a^2)); v_A = v0 - J/m, v_B = J/m,
    omega_A = I^-1 (r_A x (-J e_x)), omega_B = I^-1 (r_B x J e_x). Linear and angular momentum
    are conserved exactly, kinetic energy within 0.5 f_s; the impulse within 1 % (the bodies
    turn during contact; measured < 0.2 %; before the fix offset (2, 0) gave v_A = 0.73 v0,
    the closed form 0.057 v0). The reporter's (2, 3) case did not gain energy on the code of
    this commit's parent (KE +0.03 %) and is kept as a check."""
    v0 = 2.0
    model, ca, cb = _cubes(offset, v0=v0)
    h = run_model(model)
    assert h.status == "finished", h.message
    (va, wa), (vb, wb) = _body(h, 0), _body(h, 1)
    dy, dz = offset
    p = np.array([A, 0.5 * (A + dy), 0.5 * (A + dz)])
    ra, rb = p - ca, p - cb
    inv_m = 2.0 / M * (1.0 + 6.0 * (ra[1] ** 2 + ra[2] ** 2) / A**2)
    J = 2.0 * v0 / inv_m
    assert va[0] == pytest.approx(v0 - J / M, abs=0.01 * J / M)
    assert vb[0] == pytest.approx(J / M, rel=0.01)
    np.testing.assert_allclose(wa, np.cross(ra, [-J, 0.0, 0.0]) / I0, atol=0.01 * J / M / A)
    np.testing.assert_allclose(wb, np.cross(rb, [J, 0.0, 0.0]) / I0, atol=0.01 * J / M / A)
    # Momentum (linear, and angular about the origin with the CoGs at the end).
    ch = h.channels
    xa = np.array([ch[f"rigid_0_{a}"][-1] for a in "xyz"])
    xb = np.array([ch[f"rigid_1_{a}"][-1] for a in "xyz"])
    np.testing.assert_allclose(M * (va + vb), [M * v0, 0.0, 0.0], atol=1e-12 * M * v0)
    L0 = np.cross(ca, [M * v0, 0.0, 0.0])
    L1 = np.cross(xa, M * va) + np.cross(xb, M * vb) + I0 * (wa + wb)
    np.testing.assert_allclose(L1, L0, atol=1e-9 * np.abs(L0).max())
    e0 = 0.5 * M * v0**2
    ek = 0.5 * M * (va @ va + vb @ vb) + 0.5 * I0 * (wa @ wa + wb @ wb)
    assert ch["energy_kinetic"][-1] == pytest.approx(ek, rel=1e-6)
    assert ek == pytest.approx(e0, rel=0.5 * SFS)
    assert abs(ch["energy_contact"][-1]) <= 0.5 * SFS * e0  # was 24 % for (2, 0)
    assert ch["contact_AB_elastic_energy"][-1] == 0.0


def test_node_past_the_top_edge_is_not_caught_by_the_side_face():
    """Four point masses (0.25 kg, one 10 mm quad) fall at v0 = 10 mm/ms onto a fixed 30 mm
    block whose six faces are all in the contact. Two of them lie delta = 5 um inside the top
    edge x = 20: behind the plane of the side face x = 20 and within its projection band (edge
    tolerance 0.02 of the half-width, 0.3 mm) while still above the top face, and within one
    step's travel of it (1.5 v0 dt = 15 um). They never moved through the side face, so only
    the top face (normal +z, no friction) pushes them: v_x = v_y = 0 exactly, and each node
    rebounds with v_z = +v0 within 0.5 f_s v0 (point mass on an immovable segment)."""
    v0, dt, delta = 10.0, 1e-3, 0.005
    n, e = brick_mesh(1, 1, 1, 30.0, 30.0, 30.0)
    block = n + np.array([-10.0, -10.0, -30.0])
    bn, bs = slider((15.0 - delta, 5.0, 0.5), 10.0, len(block))
    nodes = np.vstack([block, bn])
    nn = len(nodes)
    fixed = np.zeros((nn, 3), dtype=bool)
    fixed[: len(block)] = True
    vel = np.zeros((nn, 3))
    vel[len(block) :, 2] = -v0
    model = FEModel(
        nodes=nodes,
        point_mass=np.r_[np.zeros(len(block)), np.full(4, 0.25)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=0.3, dt_out=dt, dt_max=dt),
        history_nodes=list(range(len(block), nn)),
        stages=[ContactBlock([Interface("EDGE", Surface(bs), Surface.from_hexa_faces(e, nodes), sfs=SFS)])],
    )
    assert np.isclose(bn[:, 0].max(), 20.0 - delta)
    h = run_model(model)
    assert h.status == "finished", h.message
    v = h.final_node_v[len(block) :]
    assert np.abs(v[:, :2]).max() < 1e-12 * v0  # the side face pushed the edge nodes sideways
    np.testing.assert_allclose(v[:, 2], v0, atol=0.5 * SFS * v0)
    ch = h.channels
    assert ch["contact_EDGE_elastic_energy"][-1] == 0.0
    assert abs(ch["energy_contact"][-1]) <= 0.5 * SFS * ch["energy_kinetic"][0]


def test_concave_corner_holds_floor_and_wall():
    """Four point masses (0.25 kg, a 10 mm quad) rest on a fixed floor (z = 0) under gravity and
    slide without friction at v0 = 2 mm/ms into a fixed wall (x = 20, normal -x). Each node
    touches two faces at once: the wall turns it back, v_x -> -v0 within 0.5 f_s v0 (e = 1),
    while the floor keeps holding it: penetration stays at the static m g / k (2e-7 mm; bound
    1e-5 mm), no vertical velocity is left, and the energy is conserved (no VDC, the floor is
    horizontal). A single contact per node either let the nodes through the wall (min
    penetration keeps the floor) or through the floor (the wall takes the node over)."""
    v0, dt = 2.0, 1e-3
    pn, ps = plane_grid(2, 2, 50.0, -50.0, -50.0)
    off = len(pn)
    wn = np.array([[20.0, -50.0, -10.0], [20.0, -50.0, 40.0], [20.0, 50.0, 40.0], [20.0, 50.0, -10.0]])
    ws = np.array([[off, off + 1, off + 2, off + 3]])
    bn, bs = slider((0.0, 0.0, 0.0), 10.0, off + 4)
    nodes = np.vstack([pn, wn, bn])
    nn = len(nodes)
    fixed = np.zeros((nn, 3), dtype=bool)
    fixed[: off + 4] = True
    vel = np.zeros((nn, 3))
    vel[off + 4 :, 0] = v0
    model = FEModel(
        nodes=nodes,
        point_mass=np.r_[np.zeros(off + 4), np.full(4, 0.25)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=20.0, dt_out=0.1, dt_max=dt, gravity=(0, 0, -G)),
        history_nodes=list(range(off + 4, nn)),
        stages=[ContactBlock([Interface("CORNER", Surface(bs), Surface(ps) + Surface(ws), sfs=SFS)])],
    )
    h = run_model(model)
    assert h.status == "finished", h.message
    assert h.node_x[:, :, 0].max() < 20.0 + 0.01  # the wall held (max penetration v0/omega = 9 um)
    assert h.node_x[:, :, 2].min() > -1e-5  # the floor held
    v = h.final_node_v[off + 4 :]
    np.testing.assert_allclose(v[:, 0], -v0, atol=0.5 * SFS * v0)
    assert np.abs(v[:, 1:]).max() < 1e-3 * v0
    e = h.channels["energy_total"]
    assert e[-1] == pytest.approx(e[0], rel=0.5 * SFS)
