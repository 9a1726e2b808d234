"""Piecewise-linear J2 plasticity: uniaxial-path flow stress follows the hardening curve.

Closed forms in pedcert.verification.elements.plastic_hardening; 1 % tolerance (elastic part
~sigma/E handled exactly, quasi-static homogeneous drive).
"""

import numpy as np
import pytest

from pedcert.fe.materials import MaterialTable, Part, Plastic
from pedcert.verification.elements import plastic_hardening


def test_flow_stress_follows_hardening_curve_solid_and_shell():
    for fig in plastic_hardening():
        assert fig.passed, fig


def test_bad_yield_curve_is_named():
    from pedcert.fe.hexas import HexaBlock, brick_mesh
    from pedcert.fe.model import Control, FEModel
    from pedcert.fe.simulate import run_model

    nodes, elems = brick_mesh(1, 1, 1, 1.0, 1.0, 1.0)
    mat = Plastic(rho=7.85e-6, E=210.0, nu=0.3, curve=((0.01, 0.25), (0.05, 0.3)))
    model = FEModel(
        nodes=nodes,
        control=Control(t_end=0.01),
        stages=[MaterialTable([mat], [Part(0)]), HexaBlock(elems, [0])],
    )
    with pytest.raises(ValueError, match="must start at plastic strain 0"):
        run_model(model)
    assert np.isfinite(mat.E)
