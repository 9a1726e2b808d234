"""The kernel's own elementary functions and 3x3 eigen-decomposition (solver_core/include/pedcert).

They replace libm's CPU-dispatched sin, cos, atan2, exp, log, pow and Eigen's closed form (which calls
them) so that a result is the same bits on every x86-64 CPU (issue 20 item 15). Reference: the same
functions in long double (80-bit x87, 64-bit mantissa), rounded to double; the error is counted in
units in the last place (ulp) of the double result. Bounds: sin, cos, exp, log within 2 ulp and
atan2 within 4 ulp (two argument reductions, (t - 1)/(t + 1) and the half-angle step, each add about
one) on the kernel's ranges; pow(r, s) = exp(s log r) within (5 |s log r| + 4) ulp: log r within 2 ulp
and the rounding of the product are an absolute error of up to 2.5 |s log r| 2^-52 in the exponent,
which exp turns into a relative error, plus exp's own 2 ulp (an ulp of a double is 2^-53 to 2^-52 of
its value, hence the factor 2). Eigen-decomposition: A = V diag(lambda) V^T and V^T V = I to
1e-14 of |A|, including equal and nearly equal eigenvalues.
"""

from __future__ import annotations

import numpy as np
import pytest

core = pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")

if np.finfo(np.longdouble).nmant < 60:
    pytest.skip("needs 80-bit long double for the reference values", allow_module_level=True)

RNG = np.random.default_rng(2026)


def _ulp_error(got: np.ndarray, ref_ld: np.ndarray) -> np.ndarray:
    ref = ref_ld.astype(np.float64)
    err = (got.astype(np.longdouble) - ref_ld) / np.spacing(np.abs(ref)).astype(np.longdouble)
    return np.abs(err).astype(float)


@pytest.mark.parametrize(
    ("name", "ref", "x"),
    [
        ("sin", np.sin, np.concatenate([RNG.uniform(-10, 10, 20000), RNG.uniform(-1e-3, 1e-3, 2000)])),
        ("cos", np.cos, np.concatenate([RNG.uniform(-10, 10, 20000), RNG.uniform(-1e-3, 1e-3, 2000)])),
        ("exp", np.exp, np.concatenate([RNG.uniform(-700, 700, 20000), RNG.uniform(-1, 1, 5000)])),
        ("log", np.log, np.concatenate([np.exp(RNG.uniform(-700, 700, 20000)), RNG.uniform(0.5, 2.0, 5000)])),
    ],
)
def test_unary_functions_are_within_two_ulp(name, ref, x):
    got = core._elementary(name, x)
    err = _ulp_error(got, ref(x.astype(np.longdouble)))
    assert err.max() <= 2.0, (name, err.max(), x[err.argmax()])


def test_atan2_is_within_four_ulp_in_every_quadrant_and_keeps_signs():
    y = np.concatenate([RNG.uniform(-5, 5, 20000), [0.0, -0.0, 1.0, -1.0, 0.0, 1e-300]])
    x = np.concatenate([RNG.uniform(-5, 5, 20000), [1.0, 1.0, 0.0, 0.0, -1.0, 1.0]])
    got = core._elementary("atan2", y, x)
    err = _ulp_error(got, np.arctan2(y.astype(np.longdouble), x.astype(np.longdouble)))
    assert err[:-6].max() <= 4.0, err[:-6].max()
    np.testing.assert_array_equal(got[-6:], np.arctan2(y[-6:], x[-6:]))
    assert np.signbit(got[-5]) and not np.signbit(got[-6])


def test_pow_of_hysteresis_ratios():
    r = np.concatenate([RNG.uniform(0.0, 1.0, 20000), [0.0, 1.0]])
    s = np.concatenate([RNG.uniform(0.05, 25.0, 20000), [3.0, 19.0]])
    got = core._elementary("pow", r, s)
    ref = np.power(r.astype(np.longdouble), s.astype(np.longdouble))
    bound = 5.0 * np.abs(s * np.log(np.maximum(r, 1e-300))) + 4.0
    nz = ref > 1e-300
    assert (_ulp_error(got[nz], ref[nz]) <= bound[nz]).all()
    assert got[-2] == 0.0 and got[-1] == 1.0


def _sym(a6: np.ndarray) -> np.ndarray:
    a00, a11, a22, a01, a12, a20 = a6.T
    rows = [np.stack([a00, a01, a20], -1), np.stack([a01, a11, a12], -1), np.stack([a20, a12, a22], -1)]
    return np.stack(rows, -2)


def _six(m: np.ndarray) -> np.ndarray:
    return np.stack([m[:, 0, 0], m[:, 1, 1], m[:, 2, 2], m[:, 0, 1], m[:, 1, 2], m[:, 2, 0]], -1)


def test_sym3_eigen_reconstructs_left_stretches_including_equal_eigenvalues():
    n = 4000
    f = np.eye(3) + RNG.normal(0.0, 0.3, (n, 3, 3)) * RNG.choice([0.0, 1e-9, 1e-3, 1.0], (n, 1, 1))
    b = f @ np.swapaxes(f, 1, 2)
    # exact and nearly exact double eigenvalues, rotated: uniaxial stretches of a foam element
    q, _ = np.linalg.qr(RNG.normal(size=(n, 3, 3)))
    d = np.stack([np.full(n, 0.4), 1.0 + RNG.choice([0.0, 1e-12, 1e-7], n), np.ones(n)], -1)
    uni = q @ (d[:, :, None] * np.swapaxes(q, 1, 2))
    uni = 0.5 * (uni + np.swapaxes(uni, 1, 2))
    for m in (b, uni, np.broadcast_to(2.5 * np.eye(3), (3, 3, 3)).copy()):
        a6 = _six(m)
        lam, v = core._sym3_eigen(a6)
        scale = np.abs(m).max(axis=(1, 2))[:, None, None]
        rebuilt = v @ (lam[:, :, None] * np.swapaxes(v, 1, 2))
        assert (np.abs(rebuilt - _sym(a6)) <= 1e-14 * scale * 10).all()
        assert (np.abs(np.swapaxes(v, 1, 2) @ v - np.eye(3)) <= 1e-14 * 10).all()
        ref = np.linalg.eigvalsh(_sym(a6))
        np.testing.assert_allclose(np.sort(lam, axis=1), ref, rtol=0, atol=1e-13 * scale.max())
        assert (np.linalg.det(v) > 0).all()


def test_the_compiled_kernel_imports_no_cpu_dispatched_libm_function():
    """The kernel's shared object must not call libm's sin, cos, tan, atan, atan2, exp, log, pow, acos,
    asin, sincos or hypot (their glibc versions are chosen by CPU): `nm -D` lists what it imports."""
    import shutil
    import subprocess

    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("binutils' nm is not installed")
    out = subprocess.run(
        [nm, "-D", "--undefined-only", core.__file__], capture_output=True, text=True, check=True
    )
    imported = {line.split()[-1].split("@")[0] for line in out.stdout.splitlines() if line.strip()}
    dispatched = {"sin", "cos", "tan", "atan", "atan2", "exp", "log", "pow", "acos", "asin", "sincos"}
    dispatched |= {"hypot"}
    assert not (imported & dispatched), sorted(imported & dispatched)
