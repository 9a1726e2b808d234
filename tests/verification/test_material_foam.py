"""Crushable foam (table B-6 reading, DESIGN.md §6): loading curve and dissipated fraction.

Closed form: nominal stress piecewise linear in nominal strain (T1 to E1, T2 to E2, T3 beyond);
a full unload dissipates the fraction AB of the loading energy (foam.hpp). Tolerances 3 % and
5 % (issue 2).
"""

import pytest

from pedcert.fe.materials import Foam
from pedcert.verification.elements import b6_foam, foam_b6_bumper, foam_block_compression, foam_figures


def test_b6_bumper_foam_cycle():
    """Table B-6 bumper: 19.0 kPa at 30 %, 61.6 kPa at 85 %; AB = 0.95."""
    bumper = b6_foam("bumper")
    assert bumper.stress(0.2999) == pytest.approx(19.0e-6, rel=1e-3)
    assert bumper.stress(0.8497) == pytest.approx(61.6e-6, rel=1e-3)
    for fig in foam_b6_bumper():
        assert fig.passed, fig


def test_generic_foam_other_dissipation():
    """A different AB (0.6) and curve, to 75 %: the unloading rule is not tuned to 0.95."""
    foam = Foam.b6(rho=3e-8, T1=2e-4, T2=1e-5, T3=2e-3, E1=0.05, E2=0.6, AB=0.6)
    for fig in foam_figures(foam, "generic foam", 0.75):
        assert fig.passed, fig


def test_bad_foam_parameters_named():
    from pedcert.fe.hexas import HexaBlock, brick_mesh
    from pedcert.fe.materials import MaterialTable, Part
    from pedcert.fe.model import Control, FEModel
    from pedcert.fe.simulate import run_model

    nodes, elems = brick_mesh(1, 1, 1, 1.0, 1.0, 1.0)
    foam = Foam.b6(rho=7e-8, T1=1e-4, T2=1e-5, T3=1e-3, E1=0.5, E2=0.3, AB=0.95)
    model = FEModel(
        nodes=nodes,
        control=Control(t_end=0.01),
        stages=[MaterialTable([foam], [Part(0)]), HexaBlock(elems, [0])],
    )
    with pytest.raises(ValueError, match="knot strains must increase from 0"):
        run_model(model)


def test_b6_foam_block_compression_follows_loading_curve():
    """3 x 3 x 3 block to 80 %, quasi-static: nominal stress on the curve within 3 %."""
    for fig in foam_block_compression():
        assert fig.passed, fig


@pytest.mark.parametrize("region", ["spoiler", "bumper", "grill", "bonnet_lead", "bonnet"])
def test_every_b6_foam_loads_and_dissipates_as_specified(region):
    """All five table B-6 foams (from reference_data), 90 % cycle, both hexahedron forms: the
    curve within 3 %, AB within 5 % (the spoiler's T3 = 30 MPa and the bonnet lead's plateau
    T2 = T3 = 1e-17 GPa included)."""
    for fig in foam_figures(b6_foam(region), f"B-6 {region}", 0.9):
        assert fig.passed, fig


def test_b6_foam_block_stays_stable_and_on_the_curve_at_90_percent():
    """Beyond 70 % crush an earlier F-bar variant of form 2 went unstable; to 90 % both forms must
    finish and stay on the loading curve (3 %)."""
    for fig in foam_block_compression(strain_end=0.9, t_end=45.0):
        assert fig.passed, fig
