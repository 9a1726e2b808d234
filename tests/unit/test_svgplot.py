"""The dossier's SVG plotter: round ticks, curve simplification within its tolerance, NaN gaps."""

import numpy as np
import pytest

from pedcert.report.svgplot import Panel, grid_svg, nice_ticks, simplify, tick_label


@pytest.mark.parametrize(
    ("lo", "hi", "expected"),
    [
        (0.0, 137.0, [0, 25, 50, 75, 100, 125]),  # 137/25 = 5.5 intervals, 137/50 = 2.7
        (-1.0, 1.0, [-1, -0.5, 0, 0.5, 1]),  # 2/0.5 = 4, 2/0.25 = 8
        (949.0, 1060.0, [960, 980, 1000, 1020, 1040, 1060]),  # 111/20 = 5.55, 111/25 = 4.44
    ],
)
def test_nice_ticks(lo, hi, expected):
    assert np.allclose(nice_ticks(lo, hi), expected)


def test_tick_labels_use_the_decimals_of_the_step():
    t = nice_ticks(-1.0, 1.0)
    assert [tick_label(v, t) for v in t] == ["\u22121.0", "\u22120.5", "0.0", "0.5", "1.0"]


def test_simplify_keeps_a_line_within_tolerance_and_every_spike():
    """y = x^2/2000 on x in [0, 200): the chord of a 10-point run deviates at most
    (10^2/4)/2000 * ... < 0.02 units, so runs collapse to their ends; a spike of 5 units at x = 101
    exceeds the 0.3-unit tolerance and its run is kept point by point."""
    x = np.arange(200.0)
    y = x**2 / 2000.0
    keep = simplify(x, y)
    assert keep.size <= 21 and keep[0] == 0 and keep[-1] == 199
    chord = np.interp(x, x[keep], y[keep])
    assert np.max(np.abs(chord - y)) <= 0.3
    y[101] += 5.0
    keep = simplify(x, y)
    assert set(range(100, 110)) <= set(keep.tolist())


def test_nan_splits_the_path_and_an_empty_panel_says_why():
    x = np.arange(50.0)
    y = np.where((x > 20) & (x < 25), np.nan, x)
    p = Panel("HC_x [mm]: passed", lines=[(x, y, "submission")])
    svg = grid_svg([p, Panel("HC_z [mm]: n/a", note="channel not submitted")], 3, 150.0, "t")
    d = svg.split('stroke="#000000"')[0].rsplit('d="', 1)[1]
    assert d.count("M") == 2  # one move before the gap, one after
    assert "channel not submitted" in svg and "nan" not in svg.lower()
