"""Selective mass scaling: added mass M (r^2 - 1), r = target / (tssfac dt_e), on uniform meshes."""

from pedcert.verification.elements import mass_scaling


def test_added_mass_time_step_kinetic_energy_and_free_fall():
    for fig in mass_scaling():
        assert fig.passed, fig
