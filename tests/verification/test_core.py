"""Kernel core: integration of point masses, output, input validation."""

import numpy as np
import pytest

from pedcert.fe.model import Control, FEModel, Sensor
from pedcert.fe.simulate import inspect_model, run_model
from pedcert.verification.cases import free_fall


def test_free_fall_is_exact():
    """z(t) = z0 - g t^2/2 and KE = W_ext = m g (z0 - z): central differences are exact
    for constant acceleration, so only round-off remains."""
    for fig in free_fall():
        assert fig.passed, fig


def test_uniform_motion_and_sampling():
    """A free point mass moves as x = x0 + v t; samples fall every dt_out."""
    model = FEModel(
        nodes=np.array([[1.0, 2.0, 3.0]]),
        velocity=np.array([[4.0, -1.0, 0.5]]),
        point_mass=np.array([1.0]),
        control=Control(t_end=1.0, dt_out=0.1, dt_max=1e-3),
        history_nodes=[0],
        sensors=[Sensor("P", (0,))],
    )
    h = run_model(model)
    assert h.status == "finished"
    assert h.time.shape == (11,)
    np.testing.assert_allclose(h.time, np.arange(11) * 0.1, atol=1.1e-3)
    expected = np.array([1.0, 2.0, 3.0]) + np.outer(h.time, [4.0, -1.0, 0.5])
    np.testing.assert_allclose(h.node_x[:, 0, :], expected, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(h.sensor_x[:, 0, :], h.node_x[:, 0, :])
    np.testing.assert_allclose(h.channels["energy_kinetic"], 0.5 * (16 + 1 + 0.25), rtol=1e-12)


def test_fixed_dof_stays():
    """A node fixed in z under gravity does not move; its x velocity persists."""
    model = FEModel(
        nodes=np.zeros((1, 3)),
        velocity=np.array([[1.0, 0.0, 0.0]]),
        point_mass=np.array([1.0]),
        fixed=np.array([[False, False, True]]),
        control=Control(t_end=2.0, gravity=(0, 0, -9.81e-3)),
        history_nodes=[0],
    )
    h = run_model(model)
    assert np.all(h.node_x[:, 0, 2] == 0.0)
    np.testing.assert_allclose(h.final_node_x[0], [2.0, 0.0, 0.0], atol=1e-9)


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (lambda f: f.pop("control_t_end"), "control_t_end' is missing"),
        (lambda f: f.__setitem__("node_x0", np.zeros((1, 2))), "node_x0' has shape (1, 2)"),
        (lambda f: f.__setitem__("node_point_mass", np.array([-1.0])), "negative mass"),
        (lambda f: f.__setitem__("output_history_node", np.array([5])), "out of range"),
        (lambda f: f.__setitem__("typo_field", np.zeros(1)), "belongs to no kernel stage"),
        (lambda f: f.__setitem__("control_gravty", np.zeros(3)), "control_gravty' is not read by any"),
        (lambda f: f.__setitem__("node_fixd", np.zeros((1, 3), dtype=np.int64)), "node_fixd' is not read"),
        (lambda f: f.__setitem__("node_point_mass", np.array([0.0])), "has no mass"),
    ],
)
def test_bad_input_names_the_field(mutate, message):
    model = FEModel(
        nodes=np.zeros((1, 3)), point_mass=np.array([1.0]), control=Control(t_end=1.0), history_nodes=[0]
    )
    fields = model.compile()
    mutate(fields)
    from pedcert.fe.simulate import run_fields

    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        run_fields(fields)


def test_inspect_reports_mass():
    model = FEModel(nodes=np.zeros((2, 3)), point_mass=np.array([1.5, 2.5]), control=Control(t_end=1.0))
    info = inspect_model(model)
    assert info["nodes"] == 2
    assert info["node_mass_total"] == pytest.approx(4.0)
    assert "energy_total" in info["channels"]
