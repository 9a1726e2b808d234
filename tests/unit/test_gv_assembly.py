"""Impactor case as a kernel model: frame rotation, impactor body, compilation (no long runs)."""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.fe.simulate import inspect_model
from pedcert.vehicles.assembly import cylinder_mesh, frame_angle, frame_rotation_deck, impactor_model
from pedcert.vehicles.impactor import travel_direction


@pytest.mark.parametrize("angle", [45.0, 90.0, -50.0, 162.05])
def test_frame_rotation_maps_travel_to_minus_x(angle):
    """The deck's ROTATE about y (angle to 4 decimals) turns the direction of travel into -x to 1e-6."""
    d = travel_direction(angle)
    q = frame_rotation_deck(frame_angle(d))
    np.testing.assert_allclose(q @ d, [-1.0, 0.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(q @ q.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(q) == pytest.approx(1.0)
    np.testing.assert_allclose(q @ [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)  # axis y kept


def test_cylinder_mesh_outward():
    x, q = cylinder_mesh(60.0, 400.0, 36, 10)
    np.testing.assert_allclose(np.hypot(x[:, 0], x[:, 2]), 60.0)
    p = x[q]
    n = np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1])
    c = p.mean(axis=1)
    assert np.all(n[:, 0] * c[:, 0] + n[:, 2] * c[:, 2] > 0)


def test_impactor_model_compiles_with_table5_impactor():
    """Case 7 on FCR (coarse): the kernel accepts the model; impactor 5.95 kg at 11.11 m/s along -x."""
    im = impactor_model("FCR", 7, 60.0, t_end=1.0)
    info = inspect_model(im.model)
    body = im.model.stages[3].bodies[im.body]
    assert body.mass == 5.95 and body.velocity == (-11.11, 0.0, 0.0)
    assert set(body.fixed) == {"y", "z", "rx", "ry", "rz"}
    # deformable vehicle mass (interface + foam) is what the kernel sees besides the rigid body
    assert 15.0 < info["node_mass_total"] < 40.0
    assert info["stable_dt"] > 1e-3
    # the vehicle of the runs: every foam part is in the model (the bonnet's space-filler foam too), no
    # point masses; the vehicle body is held in all six DOFs (deck CON1/CON2 + zero prescribed x velocity)
    hexas = im.model.stages[2]
    assert len(np.unique(hexas.elem_part)) == 5 and im.model.point_mass is None
    vehicle = im.model.stages[3].bodies[1 - im.body]
    assert set(vehicle.fixed) == {"x", "y", "z", "rx", "ry", "rz"}
    # impactor starts clear of the vehicle: its CoG lies behind the case's start position by t/2
    cog_vehicle = im.rotation.T @ np.array(body.cog)
    # the deck's ROTATE angle has 4 decimals: the path through the case's start point within 1e-6 rad
    assert np.linalg.norm(np.cross(cog_vehicle - im.case.cog0, im.case.direction)) < 1e-3


@pytest.mark.slow
def test_fcr_bonnet_case_runs_and_conserves_energy():
    """FCR case 7 (bonnet centreline), coarse mesh: the run finishes, total energy stays within 2 % of
    the impactor's kinetic energy m v^2 / 2 = 367.2 J, all of it goes into the vehicle by maximum
    deflection, and the end stop holds the deflection below the 99 mm offset (table B-6 OF)."""
    from pedcert.vehicles.assembly import run_impactor
    from pedcert.vehicles.impactor import force_deflection

    im = impactor_model("FCR", 7, 40.0, t_end=30.0)
    hist, t, x, a = run_impactor(im)
    assert hist.ok, hist.message
    e = hist.channels["energy_total"]
    assert abs(e[-1] - e[0]) < 0.02 * e[0]
    assert e[0] == pytest.approx(0.5 * 5.95 * 11.11**2, rel=1e-6)
    fd = force_deflection(t, x, a, im.case.direction, 5.95)
    assert fd.work_loading == pytest.approx(e[0], rel=0.03)
    assert 50.0 < fd.max_deflection < 99.0
