"""Longitudinal waves in a hex bar and a shell strip, and the elastic energy drift.

Closed form: free-free bar, first mode period T = 2 L / c, c = sqrt(E / rho) = 5172.2 m/s;
tolerance 2 % (issue 2). Energy drift over 10 periods < 1 % (issue 2). The cases and their
tolerances live in pedcert.verification.elements.
"""

from pedcert.verification.elements import bar_waves


def test_bar_and_strip_wave_speed_and_energy_drift():
    figs = bar_waves()
    assert len(figs) == 4
    for fig in figs:
        assert fig.passed, fig
