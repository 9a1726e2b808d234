"""Rigid bodies: Newton–Euler integration, DOF constraints, mass properties, determinism."""

import numpy as np
import pytest

from pedcert.fe.discrete import DiscreteElements, RotationalSpring, Spring
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigid import RigidBodies, RigidBody, hexa_moments, shell_moments
from pedcert.fe.simulate import run_fields, run_model
from pedcert.verification.rigid import hanging_chain_model, rigid_torque_free


def test_torque_free_body_conserves_momentum_and_energy_and_flips_about_intermediate_axis():
    """Euler's equations without torque: L and E constant (< 0.1 % over 5000 ms; measured
    ~1e-10 and 1e-15); spin about the intermediate principal axis flips (w2 -> -w2(0)),
    about the minor and major axes it stays (w_k > 0.999 w_k(0))."""
    for fig in rigid_torque_free():
        assert fig.passed, fig


def _pushed_body(g, spring: bool, w0=(0.01, -0.02, 0.03)):
    x = np.array([[0.0, 0.0, 0.0], [100.0, 50.0, -20.0], [-30.0, 80.0, 10.0], [500.0, 400.0, 300.0]])
    inertia = np.array([[4e4, 1e3, -2e3], [1e3, 5e4, 5e2], [-2e3, 5e2, 6e4]])
    body = RigidBody(
        nodes=(0, 1, 2),
        mass=800.0,
        cog=(10.0, 20.0, -5.0),
        inertia=inertia,
        velocity=(11.0, 3.0, -2.0),
        angular_velocity=w0,
        fixed=("y", "z", "rx", "ry", "rz"),
        record=True,
    )
    stages = [RigidBodies([body])]
    if spring:
        stages.append(DiscreteElements(springs=[Spring(3, 1, stiffness=50.0, damping=0.5)]))
    fixed = np.zeros((4, 3), bool)
    fixed[3] = True
    return FEModel(
        nodes=x,
        fixed=fixed,
        control=Control(t_end=20.0, dt_max=1e-3, gravity=g),
        stages=stages,
        history_nodes=[0, 1, 2],
    )


@pytest.mark.parametrize("spring", [False, True])
def test_only_x_free_keeps_other_dofs_bit_exact(spring):
    """The vehicle case: only x translation free. Oblique gravity, an oblique spring on an
    off-CoG node and an initial spin must leave y, z, the rotation and the member nodes' y, z
    exactly at t0 values (bitwise). Without the spring x follows x0 + v0 t + g_x t^2/2
    (central differences are exact for constant acceleration)."""
    g = (2e-3, -3e-3, -9.81e-3)
    model = _pushed_body(g, spring)
    h = run_model(model)
    assert h.ok, h.message
    c = h.channels
    assert np.all(c["rigid_0_y"] == 20.0) and np.all(c["rigid_0_z"] == -5.0)
    for k in ("vy", "vz", "wx", "wy", "wz", "qx", "qy", "qz"):
        assert np.all(c[f"rigid_0_{k}"] == 0.0), k
    assert np.all(c["rigid_0_qw"] == 1.0)
    np.testing.assert_array_equal(
        h.node_x[:, :, 1:], np.broadcast_to(model.nodes[None, :3, 1:], h.node_x[:, :, 1:].shape)
    )
    if not spring:
        t = h.time
        np.testing.assert_allclose(c["rigid_0_x"], 10.0 + 11.0 * t + 0.5 * g[0] * t**2, rtol=0, atol=1e-9)
        np.testing.assert_allclose(h.node_x[:, 1, 0] - c["rigid_0_x"], 90.0, atol=1e-9)
    else:
        assert abs(c["rigid_0_x"][-1] - (10.0 + 11.0 * 20.0)) > 1.0  # the spring did act on x


def test_single_free_rotation_axis_with_products_of_inertia():
    """Rotation about global z only (rx, ry fixed) with a full inertia tensor and a rotational
    spring k about z: T = 2 pi sqrt(I_zz / k), I_zz the global zz component = 6e4 kg mm^2,
    k = 100 kN mm/rad -> 153.9 ms; x, y rotation stay exactly zero."""
    from pedcert.verification.rigid import _zero_crossing_period

    inertia = np.array([[4e4, 1e3, -2e3], [1e3, 5e4, 5e2], [-2e3, 5e2, 6e4]])
    body = RigidBody(
        nodes=(),
        mass=3.0,
        cog=(0.0, 0.0, 0.0),
        inertia=inertia,
        angular_velocity=(0.0, 0.0, 1e-3),
        fixed=("rx", "ry"),
        record=True,
    )
    disc = DiscreteElements(rotational=[RotationalSpring(0, None, (0, 0, 1), stiffness=100.0, record=True)])
    model = FEModel(
        nodes=np.zeros((0, 3)),
        control=Control(t_end=500.0, dt_out=0.1, dt_max=0.01),
        stages=[RigidBodies([body]), disc],
    )
    h = run_model(model)
    period = _zero_crossing_period(h.time, h.channels["discrete_rot_0_angle"])
    assert period == pytest.approx(2 * np.pi * np.sqrt(6e4 / 100.0), rel=1e-4)
    assert np.all(h.channels["rigid_0_wx"] == 0.0) and np.all(h.channels["rigid_0_wy"] == 0.0)


def test_mass_properties_of_hexa_and_shell_parts():
    """Block a x b x c of density rho meshed 2x3x2 hexahedra: m = rho a b c,
    I_xx = m (b^2 + c^2)/12 about the centre. Square plate a x a, thickness t:
    I_xx = I_yy = m (a^2 + t^2)/12, I_zz = m a^2/6."""
    a, b, c, rho = 40.0, 90.0, 20.0, 7.85e-6
    gx, gy, gz = np.meshgrid(np.linspace(0, a, 3), np.linspace(0, b, 4), np.linspace(0, c, 3), indexing="ij")
    x = np.stack([gx.ravel(), gy.ravel(), gz.ravel()], 1) + np.array([5.0, -7.0, 3.0])
    nid = np.arange(x.shape[0]).reshape(3, 4, 3)
    conn = []
    for i in range(2):
        for j in range(3):
            for k in range(2):
                conn.append(
                    [
                        nid[i, j, k],
                        nid[i + 1, j, k],
                        nid[i + 1, j + 1, k],
                        nid[i, j + 1, k],
                        nid[i, j, k + 1],
                        nid[i + 1, j, k + 1],
                        nid[i + 1, j + 1, k + 1],
                        nid[i, j + 1, k + 1],
                    ]
                )
    body = RigidBody.from_elements(x, hexas=[(np.array(conn), rho)])
    m = rho * a * b * c
    assert body.mass == pytest.approx(m, rel=1e-12)
    np.testing.assert_allclose(body.cog, [5 + a / 2, -7 + b / 2, 3 + c / 2], rtol=1e-12)
    np.testing.assert_allclose(
        body.inertia,
        np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) * m / 12,
        rtol=1e-10,
        atol=1e-12 * m * b * b,
    )
    assert len(body.nodes) == x.shape[0]
    t = 2.0
    xs = np.array([[0, 0, 0], [a, 0, 0], [a, a, 0], [0, a, 0]], float)
    mass, _, _ = shell_moments(xs, np.array([[0, 1, 2, 3]]), t, rho)
    plate = RigidBody.from_elements(xs, shells=[(np.array([[0, 1, 2, 3]]), t, rho)], extra_nodes=(0,))
    mp = rho * a * a * t
    assert mass == pytest.approx(mp)
    np.testing.assert_allclose(
        np.diag(plate.inertia), [mp * (a * a + t * t) / 12] * 2 + [mp * a * a / 6], rtol=1e-12
    )
    with pytest.raises(ValueError, match="non-positive volume"):
        hexa_moments(x, np.array(conn)[:, [4, 5, 6, 7, 0, 1, 2, 3]], rho)


def test_two_threads_bitwise_equal_for_multibody_model():
    """Determinism: the 15-body chain (sideways kick) gives identical histories with 1 and 2 threads."""
    runs = []
    for threads in (1, 2):
        model = hanging_chain_model(threads, t_end=10.0)
        model.stages[0].bodies[14].velocity = (0.5, 0.2, 0.0)
        runs.append(run_model(model))
    a, b = runs
    assert a.channels.keys() == b.channels.keys()
    for k in a.channels:
        np.testing.assert_array_equal(a.channels[k], b.channels[k], err_msg=k)
    np.testing.assert_array_equal(a.final_node_x, b.final_node_x)


def _one_body_fields(**over):
    body = RigidBody(nodes=(0,), mass=1.0, cog=(0.0, 0.0, 0.0), inertia=np.eye(3) * 10.0)
    model = FEModel(
        nodes=np.zeros((2, 3)),
        point_mass=np.array([0.0, 1.0]),
        control=Control(t_end=1.0),
        stages=[RigidBodies([body])],
    )
    f = model.compile()
    f.update(over)
    return f


@pytest.mark.parametrize(
    ("over", "message"),
    [
        ({"rigid_body_mass": np.array([-1.0])}, "needs a positive mass"),
        ({"rigid_body_inertia": np.diag([1.0, 1.0, 5.0]).reshape(1, 3, 3)}, "violates I1 \\+ I2 >= I3"),
        ({"rigid_body_inertia": np.array([[[1.0, 0.5, 0], [0, 1, 0], [0, 0, 1]]])}, "not symmetric"),
        ({"rigid_node": np.array([7])}, "rigid_node' entry 0 = 7 is out of range"),
        ({"rigid_body_fixed": np.array([[0, 2, 0, 0, 0, 0]])}, "flags must be 0 or 1"),
        ({"node_point_mass": np.array([1.0, 1.0])}, "has a point mass"),
        ({"node_fixed": np.array([[1, 0, 0], [0, 0, 0]])}, "constrain the body with 'rigid_body_fixed'"),
        (
            {"rigid_node_ptr": np.array([0, 2]), "rigid_node": np.array([0, 0])},
            "belongs to rigid bodies 0 and 0",
        ),
    ],
)
def test_bad_rigid_input_names_the_field(over, message):
    with pytest.raises(ValueError, match=message):
        run_fields(_one_body_fields(**over))


def test_stiff_hexa_block_and_rigid_block_fly_alike():
    """Equivalence: a steel-stiff elastic block (3 x 2 x 1 hexahedra of 10 mm) and a rigid block of
    the same nodes and the same lumped masses (same mass, CoG and inertia tensor of the node
    masses), started with the same rigid velocity field v0 + w0 x r, fly 10 ms under gravity
    (w0 = (0.05, 0.1, 0.2) rad/ms: it tumbles ~2.3 rad about non-principal axes).
    - CoGs coincide within 1e-9 mm (linear momentum is exact in both).
    - Nodes: the elastic block converges to the rigid one at first order in dt. Its
      nodes move on chords, each step stretches the block by (w dt)^2/2 that the
      velocity-gradient strain rate does not see, so it distorts by ~ L |w|^2 T dt / 2
      (0.0097 mm at dt = 1e-3 ms, 10x less at 1e-4: the elastic element's error, not the
      rigid body's). Asserted: deviation < 0.02 mm at dt = 1e-3 ms and ratio of deviations
      between dt = 1e-3 and 2e-4 ms within 5 +- 0.5 (first order)."""
    from pedcert.fe.hexas import HexaBlock, brick_mesh
    from pedcert.fe.materials import Elastic, MaterialTable, Part

    rho = 7.85e-6
    nodes, elems = brick_mesh(3, 2, 1, 30.0, 20.0, 10.0)
    nodes = nodes + np.array([5.0, -3.0, 100.0])
    n = nodes.shape[0]
    node_mass = np.zeros(n)
    np.add.at(node_mass, elems.ravel(), rho * 1000.0 / 8.0)
    mass = node_mass.sum()
    cog = node_mass @ nodes / mass
    r = nodes - cog
    inertia = np.einsum("i,ij,ik->jk", node_mass, r, r)
    inertia = np.trace(inertia) * np.eye(3) - inertia
    w0, v0, g = np.array([0.05, 0.1, 0.2]), np.array([1.0, -0.5, 2.0]), (0.0, 0.0, -9.81e-3)
    vel = v0 + np.cross(w0, r)
    mats = MaterialTable([Elastic(rho=rho, E=210.0, nu=0.3)], [Part(0)])
    hexas = HexaBlock(elems, np.zeros(len(elems), np.int64))
    body = RigidBody(
        nodes=tuple(range(n)),
        mass=mass,
        cog=tuple(cog),
        inertia=inertia,
        velocity=tuple(v0),
        angular_velocity=tuple(w0),
        record=True,
    )
    dev = []
    for dt in (1e-3, 2e-4):
        ctl = Control(t_end=10.0, dt_out=1.0, gravity=g, dt_max=dt)
        he = run_model(FEModel(nodes=nodes, velocity=vel, control=ctl, stages=[mats, hexas]))
        hr = run_model(FEModel(nodes=nodes, control=ctl, stages=[RigidBodies([body])]))
        assert he.ok and hr.ok and he.steps == hr.steps
        dev.append(np.abs(he.final_node_x - hr.final_node_x).max())
        cog_r = np.array([hr.channels[f"rigid_0_{c}"][-1] for c in "xyz"])
        np.testing.assert_allclose(node_mass @ he.final_node_x / mass, cog_r, rtol=0, atol=1e-9)
    assert dev[0] < 0.02, dev
    assert dev[0] / dev[1] == pytest.approx(5.0, abs=0.5), dev


def test_point_masses_join_body_mass_properties():
    """Parallel-axis theorem: a 2 kg body (I = diag(10, 20, 30) kg mm^2 at the origin) plus
    1 kg at (0, 0, 10) mm: m = 3, c = (0, 0, 10/3), I_xx = 10 + 2 (10/3)^2 + 1 (20/3)^2."""
    from pedcert.fe.rigid import with_point_masses

    body = RigidBody(nodes=(0,), mass=2.0, cog=(0.0, 0.0, 0.0), inertia=np.diag([10.0, 20.0, 30.0]))
    x = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 10.0]])
    out = with_point_masses(body, x, [1], [1.0])
    assert out.mass == 3.0 and out.nodes == (0, 1)
    np.testing.assert_allclose(out.cog, [0, 0, 10 / 3])
    ixx = 10 + 2 * (10 / 3) ** 2 + (20 / 3) ** 2
    np.testing.assert_allclose(out.inertia, np.diag([ixx, 20 + ixx - 10, 30.0]), rtol=1e-12, atol=1e-12)


def test_body_from_parts_keeps_the_mass_of_attached_deformable_elements():
    """Two 10 mm hexahedra sharing a face: part 0 rigid (rho0), part 1 elastic (rho1). The body
    of part 0 has the rigid element's mass plus half of the elastic one (its 4 shared nodes,
    1/8 each), so body mass + kernel node mass = rho0 V + rho1 V, and the CoG/inertia
    include those node masses (parallel-axis)."""
    from pedcert.fe.hexas import HexaBlock, brick_mesh
    from pedcert.fe.materials import Elastic, MaterialTable, Part, Rigid
    from pedcert.fe.rigid import body_from_parts
    from pedcert.fe.simulate import inspect_model

    rho0, rho1 = 7.85e-6, 1e-6
    nodes, elems = brick_mesh(2, 1, 1, 20.0, 10.0, 10.0)
    mats = MaterialTable([Rigid(rho=rho0), Elastic(rho=rho1, E=1.0, nu=0.3)], [Part(0), Part(1)])
    model = FEModel(
        nodes=nodes, control=Control(t_end=1.0), stages=[mats, HexaBlock(elems, np.array([0, 1]))]
    )
    body = body_from_parts(model, [0])
    assert body.mass == pytest.approx(rho0 * 1000 + rho1 * 500, rel=1e-12)
    assert len(body.nodes) == 8
    model.stages.append(RigidBodies([body]))
    info = inspect_model(model)
    assert info["node_mass_total"] + body.mass == pytest.approx((rho0 + rho1) * 1000, rel=1e-12)
    cx = (rho0 * 1000 * 5.0 + rho1 * 500 * 10.0) / body.mass
    assert body.cog[0] == pytest.approx(cx, rel=1e-12)
    with pytest.raises(ValueError, match="does not have a Rigid material"):
        body_from_parts(model, [1])


def test_flesh_on_bone_energy_balance():
    """A soft elastic hexa layer (part 1, E = 0.1 MPa like soft tissue) on a rigid hexa core
    (part 0) sharing nodes, spun and thrown under gravity: the layer's forces reach the body
    through the shared nodes, and the kernel's balance E_kin + E_int + E_hg - W_ext stays at
    E_kin(0) within 1 % of the largest internal energy over 20 ms (0.35 % measured; O(dt^2) error of the
    energy measures), while the layer really deforms (E_int > 1e-3 E_kin(0))."""
    from pedcert.fe.hexas import HexaBlock, brick_mesh
    from pedcert.fe.materials import Elastic, MaterialTable, Part, Rigid
    from pedcert.fe.rigid import body_from_parts

    nodes, elems = brick_mesh(4, 2, 2, 40.0, 20.0, 20.0)
    part = np.where(elems[:, 0] % 5 < 2, 0, 1)  # x < 20 mm rigid
    mats = MaterialTable([Rigid(rho=7.85e-6), Elastic(rho=1e-6, E=1e-4, nu=0.3)], [Part(0), Part(1)])
    model = FEModel(
        nodes=nodes,
        control=Control(t_end=20.0, dt_out=0.5, gravity=(0, 0, -9.81e-3)),
        stages=[mats, HexaBlock(elems, part)],
    )
    body = body_from_parts(model, [0], velocity=(1.0, 0.0, 0.5), angular_velocity=(0.0, 0.1, 0.04))
    model.stages.append(RigidBodies([body]))
    r = nodes - np.asarray(body.cog)
    model.velocity = np.asarray(body.velocity) + np.cross(body.angular_velocity, r)
    h = run_model(model)
    assert h.ok, h.message
    c = h.channels
    bal = c["energy_kinetic"] + c["energy_internal"] + c["energy_hourglass"] - c["energy_external_work"]
    assert c["energy_internal"].max() > 1e-3 * c["energy_kinetic"][0]
    assert np.abs(bal - bal[0]).max() < 1e-2 * c["energy_internal"].max()
