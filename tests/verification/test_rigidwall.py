"""Rigid planar walls: penalty (eq. 6 against an immovable partner), damping, friction, finite extent."""

import numpy as np
import pytest

from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigidwall import RigidWall, RigidWallBlock
from pedcert.fe.simulate import run_model
from pedcert.verification.contact import G, fitted_acceleration, incline_model, wall_drop


def test_wall_drop_matches_damped_oscillator():
    """Restitution 0.5717 for VDC 20 %: the clamped (no-adhesion) damped oscillator (see wall_drop)."""
    for fig in wall_drop():
        assert fig.passed, fig


def test_stick_on_wall_and_slide():
    """tan 15 deg < 0.3: stays (< 1e-4 mm in 30 ms); tan 30 deg > 0.3: a = g(sin - mu cos) within 2 %."""
    h = run_model(incline_model(15.0, 0.3, 0.3, wall=True))
    assert abs(h.node_x[-1, 0, 0] - h.node_x[0, 0, 0]) < 1e-4
    th = np.radians(30.0)
    h = run_model(incline_model(30.0, 0.3, 0.3, wall=True))
    assert fitted_acceleration(h) == pytest.approx(G * (np.sin(th) - 0.3 * np.cos(th)), rel=0.02)
    ft = np.hypot(h.channels["rigidwall_GROUND_fx"], h.channels["rigidwall_GROUND_fy"])
    assert np.all(ft <= 0.3 * np.maximum(h.channels["rigidwall_GROUND_fz"], 0) * (1 + 1e-9) + 1e-15)


def _bouncer(nodes, vel, wall: RigidWall, t_end=30.0, gravity=(0, 0, -G)):
    return FEModel(
        nodes=np.asarray(nodes, dtype=float),
        point_mass=np.ones(len(nodes)),
        velocity=np.asarray(vel, dtype=float),
        control=Control(t_end=t_end, dt_out=0.01, dt_max=1e-3, gravity=gravity),
        history_nodes=list(range(len(nodes))),
        stages=[RigidWallBlock([wall])],
    )


def test_finite_wall_catches_only_inside_its_rectangle():
    """Wall 100 x 50 mm from (0, 0, 0) along x, then y: a node above (50, 25) bounces, one above
    (150, 25) and one above (50, -10) fall past."""
    wall = RigidWall("W", (0, 0, 0), (0, 0, 1), np.arange(3), vdc=20.0, edge=(1, 0, 0), size=(100.0, 50.0))
    h = run_model(
        _bouncer(
            [[50, 25, 1], [150, 25, 1], [50, -10, 1]], [[0, 0, -1]] * 3, wall, t_end=3.0, gravity=(0, 0, 0)
        )
    )
    assert h.node_v[-1, 0, 2] > 0.4
    assert h.node_v[-1, 1, 2] == -1.0 and h.node_v[-1, 2, 2] == -1.0


def test_wall_work_closes_the_energy_balance():
    """A point mass bouncing under gravity with VDC 20 % and friction: the wall's work is external
    work, so energy_total - energy_external_work stays at its initial value (to the O((omega dt)^2)
    error of the kinetic energy during the impacts), while the wall has taken energy out (< 0)."""
    wall = RigidWall("W", (0, 0, 0), (0, 0, 1), np.array([0]), fs=0.3, fd=0.3, vdc=20.0)
    h = run_model(_bouncer([[0, 0, 1.0]], [[0.5, 0, 0]], wall, t_end=80.0))
    bal = h.channels["energy_total"] - h.channels["energy_external_work"]
    np.testing.assert_allclose(bal, bal[0], atol=0.5 * 0.1 / 4 * h.channels["energy_total"][0])
    assert h.channels["rigidwall_W_work"][-1] < 0
    # Finally resting in z and still sliding in x (0.5 m/s less mu g t): F_z = m g, F_x = -mu m g.
    assert h.node_v[-1, 0, 0] > 0.1
    assert h.channels["rigidwall_W_fz"][-1] == pytest.approx(G, rel=1e-9)
    assert h.channels["rigidwall_W_fx"][-1] == pytest.approx(-0.3 * G, rel=1e-9)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (dict(vdc=100.0), "vdc is percent"),
        (dict(sfs=3.0), "sfs must be"),
        (dict(size=(10.0, 0.0)), "needs an edge"),
    ],
)
def test_bad_wall_is_named(change, message):
    from dataclasses import replace

    wall = replace(RigidWall("W", (0, 0, 0), (0, 0, 1), np.array([0])), **change)
    with pytest.raises(ValueError, match=message):
        _bouncer([[0, 0, 1]], [[0, 0, 0]], wall).compile()


def test_kernel_rejects_bad_wall_fields():
    from pedcert.fe.simulate import run_fields

    f = _bouncer([[0, 0, 1]], [[0, 0, 0]], RigidWall("W", (0, 0, 0), (0, 0, 1), np.array([0]))).compile()
    f["rigidwall_normal"] = np.zeros((1, 3))
    with pytest.raises(ValueError, match="rigidwall_normal"):
        run_fields(f)
    f = _bouncer([[0, 0, 1]], [[0, 0, 0]], RigidWall("W", (0, 0, 0), (0, 0, 1), np.array([0]))).compile()
    f["rigidwall_node"] = np.array([4])
    with pytest.raises(ValueError, match="rigidwall_node"):
        run_fields(f)
