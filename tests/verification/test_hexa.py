"""Hexahedra: constant-strain patch tests (one-point and selective-reduced), failures named."""

import numpy as np
import pytest

from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Elastic, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.fe.simulate import inspect_model, run_model
from pedcert.verification.elements import patch_tests


@pytest.mark.parametrize("form", [1, 2])
def test_hex_patch_test_irregular_mesh_is_exact(form):
    """Interior nodes of an irregular 3x3x3 patch keep v = L x0 to round-off."""
    fig = patch_tests()[form - 1]
    assert fig.passed, fig
    assert fig.rel_error < 1e-13  # round-off, not just inside the shared tolerance


def test_mass_and_stable_step_of_a_cube():
    """m = rho V; dt = tssfac h / sqrt(3K / rho) with 3K = E / (1 - 2 nu) (material.cpp)."""
    nodes, elems = brick_mesh(1, 1, 1, 2.0, 2.0, 2.0)
    mat = Elastic(rho=7.85e-6, E=210.0, nu=0.3)
    model = FEModel(
        nodes=nodes,
        control=Control(t_end=0.01),
        stages=[MaterialTable([mat], [Part(0)]), HexaBlock(elems, [0])],
    )
    info = inspect_model(model)
    assert info["node_mass_total"] == pytest.approx(7.85e-6 * 8.0, rel=1e-14)
    assert info["stable_dt"] == pytest.approx(2.0 / np.sqrt(210.0 / (0.4 * 7.85e-6)), rel=1e-14)


def test_inverted_element_is_input_error_and_collapse_is_unstable_with_names():
    nodes, elems = brick_mesh(1, 1, 1, 2.0, 2.0, 2.0)
    mat = MaterialTable([Elastic(rho=7.85e-6, E=210.0, nu=0.3)], [Part(0)])
    bad = elems[:, [4, 5, 6, 7, 0, 1, 2, 3]]  # top and bottom swapped: negative volume
    with pytest.raises(ValueError, match="element 0 of part 0 has a non-positive volume"):
        run_model(FEModel(nodes=nodes, control=Control(t_end=0.01), stages=[mat, HexaBlock(bad, [0])]))
    # Top face driven through the bottom within one step: the run stops as unstable and names
    # the element, part and time. (A slower crush ends as a time-step collapse first.)
    vel = np.zeros_like(nodes)
    vel[nodes[:, 2] > 0, 2] = -1e5
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        point_mass=np.where(nodes[:, 2] > 0, 1e3, 0.0),
        fixed=np.repeat((nodes[:, 2] == 0.0)[:, None], 3, axis=1),
        control=Control(t_end=0.01),
        stages=[mat, HexaBlock(elems, [0])],
    )
    h = run_model(model)
    assert h.status == "unstable"
    assert "hexa element 0 of part 0" in h.message and "t =" in h.message


def test_time_step_collapse_names_the_controlling_element():
    """A slow crush shrinks the element's step dt = h / c; with dt_abort_ratio = 0.9 the run stops
    as unstable once dt < 0.9 dt_first, and names the element and part that set the step."""
    nodes, elems = brick_mesh(2, 1, 1, 4.0, 2.0, 2.0)
    mat = MaterialTable([Elastic(rho=7.85e-6, E=210.0, nu=0.3)], [Part(0), Part(0)])
    vel = np.zeros_like(nodes)
    crushed = (nodes[:, 0] > 3.0) & (nodes[:, 2] > 0)  # top of the second element only
    vel[crushed, 2] = -0.5
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        point_mass=np.where(crushed, 1e3, 0.0),
        fixed=np.repeat((nodes[:, 2] == 0.0)[:, None], 3, axis=1),
        control=Control(t_end=5.0),
        stages=[mat, HexaBlock(elems, [0, 1])],
    )
    fields = model.compile()
    fields["control_dt_abort_ratio"] = np.float64(0.9)
    from pedcert.fe.simulate import run_fields

    h = run_fields(fields)
    assert h.status == "unstable"
    assert "time step collapsed" in h.message
    assert "set by hexa element 1 of part 1" in h.message


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("hexa_elem_node", np.full((1, 8), 99, dtype=np.int64), "out of range"),
        ("hexa_elem_part", np.array([3], dtype=np.int64), "out of range"),
        ("part_hexa_form", np.array([3], dtype=np.int64), "part_hexa_form"),
        ("material_param", np.zeros((1, 10)), "positive density"),
    ],
)
def test_bad_hexa_input_names_the_field(field, value, message):
    from pedcert.fe.simulate import run_fields

    nodes, elems = brick_mesh(1, 1, 1, 2.0, 2.0, 2.0)
    model = FEModel(
        nodes=nodes,
        control=Control(t_end=0.01),
        stages=[MaterialTable([Elastic(7.85e-6, 210.0, 0.3)], [Part(0)]), HexaBlock(elems, [0])],
    )
    f = model.compile()
    f[field] = value
    with pytest.raises(ValueError, match=message):
        run_fields(f)


def test_rigid_rotation_is_stress_free():
    """Objectivity: a 20 mm block (both hexahedron forms) and a shell plate spinning a quarter
    turn about z at 0.05 rad/ms store no strain energy beyond the centrifugal one
    (rho w^2 r^2 ~ 4e-9 GPa, energy ~1e-16 J): E_int < 1e-7 E_kin. Measured: 4e-10 (hexahedra,
    Jaumann), 1.4e-8 (BT shell, frame plus first-order relative-spin correction)."""
    from pedcert.fe.shells import ShellBlock, plate_mesh
    from pedcert.verification.elements import STEEL

    w = 0.05
    for kind in ("hexa1", "hexa2", "shell"):
        if kind.startswith("hexa"):
            nodes, elems = brick_mesh(2, 2, 2, 20.0, 20.0, 20.0)
            nodes -= 10.0
            block = HexaBlock(elems, np.zeros(len(elems), dtype=np.int64))
            part = Part(0, hexa_form=int(kind[-1]))
        else:
            nodes, elems = plate_mesh(2, 2, 20.0, 20.0)
            nodes[:, :2] -= 10.0
            block = ShellBlock(elems, np.zeros(len(elems), dtype=np.int64), 1.0)
            part = Part(0)
        t_end = 0.5 * np.pi / w
        model = FEModel(
            nodes=nodes,
            velocity=np.cross([0.0, 0.0, w], nodes),
            control=Control(t_end=t_end, dt_out=t_end / 10),
            history_nodes=[0],
            stages=[MaterialTable([STEEL], [part]), block],
        )
        h = run_model(model)
        turned = np.degrees(
            np.arctan2(h.node_x[-1, 0, 1], h.node_x[-1, 0, 0]) - np.arctan2(nodes[0, 1], nodes[0, 0])
        )
        assert turned == pytest.approx(90.0, abs=0.01)
        assert h.channels["energy_internal"].max() < 1e-7 * h.channels["energy_kinetic"][0], kind


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
def test_hourglass_mode_stiffness_against_full_integration(nu):
    """The eta-zeta hourglass mode (x-velocity pattern sign(eta) sign(zeta)) of a 10 mm cube:
    the one-point element with QH = 0.1 must resist it less than the fully integrated element
    (an independent formulation, itself stiff in this mode) and by the same share for every nu
    (the stiffness scales with G, as the fully integrated mode does): 1.5 QH = 0.15 within 1 %.
    Before the fix (lambda + 2 mu, no 1/8) it was 2.4x, 4.2x, 13.2x (review R1)."""
    nodes, elems = brick_mesh(1, 1, 1, 10.0, 10.0, 10.0)
    mode = np.sign(nodes[:, 1] - 5.0) * np.sign(nodes[:, 2] - 5.0)
    stiffness = {}
    for form, qh in ((1, 0.1), (2, 0.0)):
        vel = np.zeros_like(nodes)
        vel[:, 0] = 1e-3 * mode
        model = FEModel(
            nodes=nodes,
            velocity=vel,
            point_mass=np.full(8, 1e15),  # quasi-static: force = stiffness x displacement
            control=Control(t_end=0.5, dt_out=0.5, dt_max=1e-2),
            history_nodes=list(range(8)),
            stages=[
                MaterialTable([Elastic(1e-6, 1.0, nu)], [Part(0, hourglass_coef=qh, hexa_form=form)]),
                HexaBlock(elems, [0]),
            ],
        )
        h = run_model(model)
        d = h.node_x[-1, :, 0] - nodes[:, 0]
        f = h.node_mass * h.node_a[-1, :, 0]
        stiffness[form] = -np.dot(f, mode) / np.dot(d, mode)
    assert stiffness[1] / stiffness[2] == pytest.approx(0.15, rel=0.01)
