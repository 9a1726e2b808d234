"""Channel frequency class (CFC) filter of SAE J211-1 (Appendix C) and ISO 6487.

A second-order Butterworth low-pass run forward and then backward over the record (phaseless, fourth
order in effect). J211-1 gives the digital coefficients for a sample interval T (s) and class CFC:

    wd = 2 pi CFC 2.0775,   wa = tan(wd T / 2)
    a0 = wa^2 / (1 + sqrt2 wa + wa^2),   a1 = 2 a0,   a2 = a0
    b1 = -2 (wa^2 - 1) / (1 + sqrt2 wa + wa^2),   b2 = (-1 + sqrt2 wa - wa^2) / (1 + sqrt2 wa + wa^2)
    y[n] = a0 x[n] + a1 x[n-1] + a2 x[n-2] + b1 y[n-1] + b2 y[n-2]

The two passes give the gain 1 / (1 + (tan(pi f T) / wa)^4) at frequency f, which is 1/sqrt2 (-3 dB)
at f = 0.8022 x 2.0775 CFC = 1.667 CFC, J211's F_N.

The ends: the record is extended by its first and last values (``pad`` samples each side) so that
the start-up transient of the recursion falls outside the record; J211 asks for pre- and post-event
data for the same reason.
"""

from __future__ import annotations

import numpy as np


def cfc_coefficients(cfc: float, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(a0, a1, a2), (b1, b2) of one pass (module docstring)."""
    if not cfc > 0 or not dt_s > 0:
        raise ValueError(f"CFC and the sample interval must be positive, got {cfc}, {dt_s}")
    wd = 2.0 * np.pi * cfc * 2.0775
    wa = np.tan(wd * dt_s / 2.0)
    if not 0.0 < wa < np.inf or wd * dt_s / 2.0 >= np.pi / 2:
        raise ValueError(f"CFC {cfc:g} is above what a sample interval of {dt_s:g} s resolves")
    r2 = np.sqrt(2.0)
    den = 1.0 + r2 * wa + wa * wa
    a0 = wa * wa / den
    return np.array([a0, 2.0 * a0, a0]), np.array(
        [-2.0 * (wa * wa - 1.0) / den, (-1.0 + r2 * wa - wa * wa) / den]
    )


def _pass(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    y = np.empty_like(x)
    x1 = x2 = x[0]
    y1 = y2 = x[0]  # at rest at the first value (a0 + a1 + a2 + b1 + b2 = 1: unit DC gain)
    for n, xn in enumerate(x):
        yn = a[0] * xn + a[1] * x1 + a[2] * x2 + b[0] * y1 + b[1] * y2
        x2, x1, y2, y1 = x1, xn, y1, yn
        y[n] = yn
    return y


def cfc_filter(values, dt_ms: float, cfc: float, pad: int | None = None) -> np.ndarray:
    """``values`` (n,) sampled every ``dt_ms`` ms, filtered with class ``cfc`` (Hz); same length.

    ``pad``: samples of constant extension at each end (default: ten periods of F_N = 1.667 CFC)."""
    x = np.asarray(values, dtype=float)
    if x.ndim != 1 or len(x) < 3:
        raise ValueError(f"expected a 1-d record of at least 3 samples, got shape {x.shape}")
    if not np.isfinite(x).all():
        raise ValueError("the record contains NaN or inf")
    dt_s = dt_ms * 1e-3
    a, b = cfc_coefficients(cfc, dt_s)
    if pad is None:
        pad = int(np.ceil(10.0 / (1.667 * cfc * dt_s)))
    ext = np.concatenate([np.full(pad, x[0]), x, np.full(pad, x[-1])])
    y = _pass(_pass(ext, a, b)[::-1], a, b)[::-1]
    return y[pad : pad + len(x)]
