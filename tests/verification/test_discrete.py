"""Discrete springs and dampers: closed-form oscillators, hysteresis, stable step, body coupling."""

import numpy as np
import pytest

from pedcert.fe.curve import Curve
from pedcert.fe.discrete import DiscreteElements, RotationalSpring, Spring
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigid import RigidBodies, RigidBody
from pedcert.fe.simulate import inspect_model, run_fields, run_model
from pedcert.verification.rigid import _zero_crossing_period


def _two_masses(spring: Spring, m=(2.0, 3.0), v=(0.0, 1.0), t_end=20.0, dt_max=1.0, **kw):
    nodes = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]])
    vel = np.array([[v[0], 0, 0], [v[1], 0, 0]])
    return FEModel(
        nodes=nodes,
        velocity=vel,
        point_mass=np.array(m),
        control=Control(t_end=t_end, dt_out=0.01, dt_max=dt_max, **kw),
        stages=[DiscreteElements(springs=[spring])],
        history_nodes=[0, 1],
    )


def test_linear_spring_two_masses_period_and_stable_step():
    """Two point masses (2, 3 kg) on a spring k = 10 kN/mm: T = 2 pi sqrt(m_eff/k),
    m_eff = 1.2 kg -> 2.177 ms; the stable step is 2 sqrt(m_eff/k) = 0.693 ms and the
    kernel's first step is tssfac times it. Measured at tssfac 0.05 (1e-3 rel. period error
    allowed: central differences shorten the period by (w dt)^2/24). KE + IE stays within
    (w dt)^2/8 = 1.25e-3 of its start: the error of kinetic energy from the mean of the half-step
    velocities (the kernel's v^n), not a drift."""
    k, meff = 10.0, 1.2
    model = _two_masses(Spring(0, 1, stiffness=k, record=True), tssfac=0.05)
    info = inspect_model(model)
    assert info["dt0"] == pytest.approx(0.05 * 2 * np.sqrt(meff / k), rel=1e-12)
    h = run_model(model)
    assert _zero_crossing_period(h.time, h.channels["discrete_0_elongation"]) == pytest.approx(
        2 * np.pi * np.sqrt(meff / k), rel=1e-3
    )
    c = h.channels
    bal = c["energy_kinetic"] + c["energy_internal"]
    assert np.abs(bal - bal[0]).max() < 1.3e-3 * bal[0]


def test_loading_unloading_curve_rebound_velocity():
    """A 2 kg mass hits a compression-only spring (other end fixed) at 1 mm/ms; loading slope k1 = 5,
    unloading shape slope k2 = 20 kN/mm. Peak: k1 e^2/2 = m v^2/2; unloading returns only
    F_p^2/(2 k2), so the rebound speed is v sqrt(k1/k2) = 0.5 mm/ms and the lost energy
    m v^2/2 (1 - k1/k2) = 0.75 J stays in internal energy (hysteresis)."""
    load = Curve((-100.0, 0.0, 100.0), (-500.0, 0.0, 0.0))  # compression only
    unload = Curve((-100.0, 0.0, 100.0), (-2000.0, 0.0, 0.0))
    nodes = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]])
    model = FEModel(
        nodes=nodes,
        velocity=np.array([[0, 0, 0], [-1.0, 0, 0]]),
        point_mass=np.array([0.0, 2.0]),
        fixed=np.array([[True] * 3, [False] * 3]),
        control=Control(t_end=5.0, dt_out=0.01, tssfac=0.1),
        stages=[DiscreteElements(springs=[Spring(0, 1, curve=load, unload=unload, record=True)])],
        history_nodes=[1],
    )
    h = run_model(model)
    assert h.node_v[-1, 0, 0] == pytest.approx(0.5, rel=2e-3)
    assert h.channels["energy_internal"][-1] == pytest.approx(0.75, rel=2e-3)
    assert h.channels["energy_kinetic"][-1] == pytest.approx(0.25, rel=4e-3)


def test_linear_damper_exponential_decay():
    """Mass m = 2 kg on a damper c = 0.5 kN ms/mm to a fixed node: v = v0 exp(-c t/m),
    v(4 ms) = exp(-1) v0; all kinetic energy ends as damping energy."""
    model = _two_masses(Spring(0, 1, damping=0.5), m=(0.0, 2.0), t_end=4.0, dt_max=1e-3)
    model.fixed = np.array([[True] * 3, [False] * 3])
    h = run_model(model)
    assert h.node_v[-1, 1, 0] == pytest.approx(np.exp(-1.0), rel=1e-3)
    c = h.channels
    assert (c["energy_kinetic"] + c["energy_damping"])[-1] == pytest.approx(0.5 * 2.0, rel=1e-3)


def test_spring_on_rigid_body_node_moves_the_body():
    """A rigid body (5 kg, any inertia) hanging from a fixed node by a vertical spring on one of
    its nodes, node above the CoG, gravity: vertical oscillation T = 2 pi sqrt(M/k) about the
    static sag M g/k; the force reaches the body through its node (gathered at the CoG)."""
    M, k, g = 5.0, 2.0, 9.81e-3
    nodes = np.array([[0.0, 0.0, 200.0], [0.0, 0.0, 100.0]])
    body = RigidBody(nodes=(1,), mass=M, cog=(0.0, 0.0, 0.0), inertia=np.diag([4e4, 4e4, 1e4]), record=True)
    model = FEModel(
        nodes=nodes,
        fixed=np.array([[True] * 3, [False] * 3]),
        control=Control(t_end=40.0, dt_out=0.01, dt_max=1e-3, gravity=(0, 0, -g)),
        stages=[RigidBodies([body]), DiscreteElements(springs=[Spring(0, 1, stiffness=k)])],
    )
    h = run_model(model)
    z = h.channels["rigid_0_z"]
    assert _zero_crossing_period(h.time, z - (-M * g / k)) == pytest.approx(
        2 * np.pi * np.sqrt(M / k), rel=1e-3
    )
    assert z.min() == pytest.approx(-2 * M * g / k, rel=1e-3)
    assert np.abs(h.channels["rigid_0_wx"]).max() < 1e-12  # force through the CoG line: no rotation


def test_rotational_damper_between_two_bodies():
    """Two bodies spinning about z with w_A = 0, w_B = 0.01 rad/ms joined by a rotational damper
    c: the relative spin decays as exp(-c t/I_eff), I_eff = I_A I_B/(I_A + I_B); angular momentum
    of the pair is conserved (internal torque)."""
    ia, ib, c = 2e4, 1e4, 50.0
    bodies = [
        RigidBody(nodes=(), mass=1.0, cog=(0.0, 0.0, 0.0), inertia=np.diag([3e4, 3e4, ia]), record=True),
        RigidBody(
            nodes=(),
            mass=1.0,
            cog=(0.0, 0.0, 0.0),
            inertia=np.diag([2e4, 2e4, ib]),
            angular_velocity=(0, 0, 0.01),
            record=True,
        ),
    ]
    disc = DiscreteElements(rotational=[RotationalSpring(0, 1, (0, 0, 1), damping=c)])
    ieff = ia * ib / (ia + ib)
    t_end = ieff / c  # one time constant
    model = FEModel(
        nodes=np.zeros((0, 3)),
        control=Control(t_end=t_end, dt_out=1.0, dt_max=1e-2),
        stages=[RigidBodies(bodies), disc],
    )
    h = run_model(model)
    wa, wb = h.channels["rigid_0_wz"], h.channels["rigid_1_wz"]
    assert (wb - wa)[-1] == pytest.approx(0.01 * np.exp(-1.0), rel=1e-3)
    np.testing.assert_allclose(ia * wa + ib * wb, ib * 0.01, rtol=1e-12)


@pytest.mark.parametrize(
    ("over", "message"),
    [
        ({"discrete_node": np.array([[0, 5]])}, "discrete_node' entry 1 = 5 is out of range"),
        ({"discrete_stiffness": np.array([-1.0])}, "must be non-negative"),
        ({"discrete_curve": np.array([0])}, "discrete_curve' entry 0 = 0 is out of range"),
        (
            {
                "discrete_curve_ptr": np.array([0, 2]),
                "discrete_curve_x": np.array([1.0, 0.0]),
                "discrete_curve_y": np.array([0.0, 1.0]),
            },
            "must increase strictly",
        ),
    ],
)
def test_bad_discrete_input_names_the_field(over, message):
    f = _two_masses(Spring(0, 1, stiffness=1.0)).compile()
    f.update(over)
    with pytest.raises(ValueError, match=message):
        run_fields(f)


def test_damped_spring_stable_step():
    """Spring k = 10 kN/mm with damper c = 3 kN ms/mm between 2 and 3 kg: the central-difference
    limit of a damped oscillator, dt = 2/w (sqrt(1 + z^2) - z), w = sqrt(k/m_eff),
    z = c / (2 sqrt(k m_eff)), m_eff = 1.2 kg (0.351 ms); a body-attached end uses the body's
    smallest mass at the node, 1/(1/M + r^2/I_min)."""
    k, c, meff = 10.0, 3.0, 1.2
    w, z = np.sqrt(k / meff), c / (2 * np.sqrt(k * meff))
    model = _two_masses(Spring(0, 1, stiffness=k, damping=c))
    assert inspect_model(model)["dt0"] == pytest.approx(0.9 * 2 / w * (np.sqrt(1 + z * z) - z), rel=1e-12)
    body = RigidBody(nodes=(1,), mass=3.0, cog=(110.0, 0.0, 0.0), inertia=np.diag([50.0, 80.0, 100.0]))
    model = _two_masses(Spring(0, 1, stiffness=k), m=(2.0, 0.0))
    model.stages.insert(0, RigidBodies([body]))
    mb = 1.0 / (1.0 / 3.0 + 10.0**2 / 50.0)
    me = 2.0 * mb / (2.0 + mb)
    assert inspect_model(model)["dt0"] == pytest.approx(0.9 * 2 * np.sqrt(me / k), rel=1e-12)
