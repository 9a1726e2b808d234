"""SAE J211-1 CFC filter against its closed-form gain."""

import numpy as np
import pytest

from pedcert.cfc import cfc_coefficients, cfc_filter

DT_MS = 0.1  # the impactor runs' output interval (10 kHz)


@pytest.mark.parametrize("cfc", [60.0, 180.0, 600.0])
@pytest.mark.parametrize("ratio", [0.25, 1.0, 1.667, 3.0])
def test_sine_gain_is_the_two_pass_butterworth_response(cfc, ratio):
    """A sine at f = ratio x CFC keeps amplitude 1 / (1 + (tan(pi f T) / tan(pi fd T))^4) with fd =
    2.0775 CFC (forward + backward pass), and no phase shift; at f = 1.667 CFC that is -3 dB."""
    f = ratio * cfc
    t = np.arange(0.0, 400.0, DT_MS)  # ms
    x = np.sin(2 * np.pi * f * t * 1e-3)
    y = cfc_filter(x, DT_MS, cfc)
    T = DT_MS * 1e-3
    gain = 1.0 / (1.0 + (np.tan(np.pi * f * T) / np.tan(np.pi * 2.0775 * cfc * T)) ** 4)
    mid = slice(len(t) // 4, 3 * len(t) // 4)  # away from the ends
    fit = np.linalg.lstsq(
        np.column_stack([np.sin(2 * np.pi * f * t[mid] * 1e-3), np.cos(2 * np.pi * f * t[mid] * 1e-3)]),
        y[mid],
        rcond=None,
    )[0]
    assert fit[0] == pytest.approx(gain, abs=2e-4)  # in phase
    assert abs(fit[1]) < 2e-4  # phaseless
    if ratio == 1.667 and cfc <= 180.0:  # at CFC 600 and 10 kHz the bilinear warp moves it: 0.72
        assert gain == pytest.approx(1 / np.sqrt(2), abs=0.01)


def test_constant_passes_unchanged_and_coefficients_are_j211s():
    """Unit DC gain (a0 + a1 + a2 = 1 - b1 - b2); CFC 60 at 10 kHz: wa = tan(2 pi 60 2.0775 / 2e4)."""
    a, b = cfc_coefficients(60.0, 1e-4)
    assert a.sum() == pytest.approx(1.0 - b.sum(), rel=1e-14)
    wa = np.tan(2 * np.pi * 60 * 2.0775 * 1e-4 / 2)
    assert a[0] == pytest.approx(wa**2 / (1 + np.sqrt(2) * wa + wa**2), rel=1e-14)
    np.testing.assert_allclose(cfc_filter(np.full(50, 3.5), DT_MS, 60.0), 3.5, rtol=1e-12)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="NaN"):
        cfc_filter([0.0, np.nan, 1.0], DT_MS, 180.0)
    with pytest.raises(ValueError, match="above what a sample interval"):
        cfc_filter(np.zeros(10), DT_MS, 3000.0)
    with pytest.raises(ValueError, match="at least 3 samples"):
        cfc_filter([1.0], DT_MS, 180.0)
