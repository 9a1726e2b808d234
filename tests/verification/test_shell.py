"""Belytschko–Tsay shells: cantilever, hourglass share, membrane patch tests (quads, triangles)."""

import numpy as np
import pytest

from pedcert.fe.materials import Elastic, MaterialTable, Part, Rigid
from pedcert.fe.model import Control, FEModel
from pedcert.fe.shells import ShellBlock, plate_mesh
from pedcert.fe.simulate import run_model
from pedcert.verification.elements import (
    STEEL,
    TOL_PATCH,
    _heavy_patch,
    patch_tests,
    shell_cantilever,
    shell_hourglass_share,
)


def test_cantilever_tip_deflection_matches_beam_theory():
    """delta = q L^4 / (8 E I) = 0.013752 mm for the self-weight of a 100 x 10 x 2 mm steel
    strip (nu = 0); time mean of the undamped response over whole periods; 5 % (issue 2)."""
    (fig,) = shell_cantilever()
    assert fig.passed, fig


def test_hourglass_share_small_and_energy_balanced_in_eccentric_bending():
    """E_hg < 1 % of E_int under an eccentric tip mass; E_kin + E_int + E_hg = W_ext to 1e-6."""
    for fig in shell_hourglass_share():
        assert fig.passed, fig


def test_shell_membrane_patch_quads():
    """Interior nodes of an irregular quad patch keep v = L x0 (constant strain is exact)."""
    fig = patch_tests()[2]
    assert fig.passed, fig


def test_shell_membrane_patch_triangles():
    """The same patch split into degenerate triangles (node 4 = node 3): constant strain
    triangles reproduce any linear field exactly, and their hourglass modes vanish."""
    rng = np.random.default_rng(7)
    nodes, quads = plate_mesh(3, 3, 30.0, 30.0)
    boundary = np.any((nodes[:, :2] == 0.0) | (nodes[:, :2] == 30.0), axis=1)
    jitter = rng.uniform(-3.0, 3.0, nodes.shape)
    jitter[:, 2] = 0.0
    nodes = nodes + np.where(boundary[:, None], 0.0, jitter)
    tris = np.vstack([quads[:, [0, 1, 2, 2]], quads[:, [0, 2, 3, 3]]])
    L2 = np.array([[1e-3, 2e-4, 0.0], [-3e-4, -6e-4, 0.0], [0.0, 0.0, 0.0]])
    stages = [MaterialTable([STEEL], [Part(0)]), ShellBlock(tris, np.zeros(len(tris), dtype=np.int64), 1.0)]
    _, err = _heavy_patch(nodes, boundary, L2, 0.05, stages, 1)
    assert err < TOL_PATCH


def test_rigid_shell_part_is_skipped_and_bad_input_named():
    """A rigid-material shell part adds no mass here (the rigid stage owns it), so its
    unconstrained nodes are reported as massless; a foam shell is refused."""
    nodes, elems = plate_mesh(1, 1, 10.0, 10.0)
    model = FEModel(
        nodes=nodes,
        control=Control(t_end=0.01),
        stages=[MaterialTable([Rigid(rho=7.85e-6)], [Part(0)]), ShellBlock(elems, [0], 1.0)],
    )
    with pytest.raises(ValueError, match="has no mass"):
        run_model(model)
    model.stages[1] = ShellBlock(elems, [0], -1.0)
    model.stages[0] = MaterialTable([Elastic(7.85e-6, 210.0, 0.3)], [Part(0)])
    with pytest.raises(ValueError, match="shell_elem_thickness"):
        run_model(model)
