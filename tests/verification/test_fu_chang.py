"""*MAT_FU_CHANG_FOAM (MAT_083) in the thesis's form (issue 21, thesis appendix B): loading curves by
strain rate through a table, one unloading curve, principal-stress form. Closed forms
(solver_core/include/pedcert/fu_chang.hpp):

* uniaxial loading of one hexahedron (no lateral coupling, so the nominal stress is the force over the
  reference area): nominal stress = the table's curves interpolated at the strain rate r,
  log-log  sigma = sigma_1^(1 - t) sigma_2^t,  t = ln(r / r_1) / ln(r_2 / r_1),
  linear   sigma = (1 - t) sigma_1 + t sigma_2,  t = (r - r_1) / (r_2 - r_1),
  the lowest or highest curve outside the rates; r is v / L (SFLAG 1, engineering) or
  v / (L (1 - e)) (SFLAG 0, true strain rate) for a top face moving at v;
* unloading from e_max below the largest strain: u(e) sigma(e_max) / u(e_max) (u the unloading curve),
  so one cycle 0 -> e_max -> 0 dissipates, per unit volume,
  int_0^emax sigma de - (sigma(e_max) / u(e_max)) int_0^emax u de,
  which is the internal energy left when the element is back at zero strain;
* the one-point element's hourglass work never turns negative.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")

from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import FuChang, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.fe.simulate import run_model

SIZE = 10.0  # mm, the cube's edge
LOAD = ((0.0, 0.0), (0.1, 2.0e-4), (0.5, 3.0e-4), (0.8, 1.2e-3))  # GPa, a bumper-like loading curve
FAST = ((0.0, 0.0), (0.1, 4.0e-4), (0.5, 5.0e-4), (0.8, 2.4e-3))  # the same foam at 1000/s
UNLOAD = ((0.0, 0.0), (0.3, 1.0e-5), (0.6, 5.0e-5), (0.8, 1.2e-3))


def thesis_foam(**kw) -> FuChang:
    """TBID < 0: the unloading curve, then two equivalent loading curves (1/s and 1000/s): rate-free."""
    return FuChang(rho=7e-8, e=2e-3, table=((1e-3, LOAD), (1.0, LOAD)), unloading=UNLOAD, **kw)


def rate_foam(**kw) -> FuChang:
    return FuChang(rho=7e-8, e=2e-3, table=((1e-3, LOAD), (1.0, FAST)), **kw)


def _cube(mat, vel_top: float, mass: float, t_end: float, g: float = 0.0, dt_max: float = 2e-3):
    nodes, elems = brick_mesh(1, 1, 1, SIZE, SIZE, SIZE)
    top = nodes[:, 2] == SIZE
    vel = np.zeros_like(nodes)
    vel[top, 2] = vel_top
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        fixed=np.column_stack([nodes[:, 0] == 0.0, nodes[:, 1] == 0.0, nodes[:, 2] == 0.0]),
        point_mass=np.where(top, mass, 0.0),
        # the law alone: no bulk viscosity; dt_max resolves the steep unloading curve in time
        control=Control(
            t_end=t_end, dt_out=0.01, dt_max=dt_max, gravity=(0.0, 0.0, g), bulk_q1=0.0, bulk_q2=0.0
        ),
        history_nodes=list(range(8)),
        stages=[MaterialTable([mat], [Part(0, hexa_form=1)]), HexaBlock(elems, np.zeros(1, dtype=np.int64))],
    )
    h = run_model(model)
    assert h.ok, h.message
    force = np.sum(
        h.node_mass[top][None, :] * (h.node_a[:, top, 2] - g), axis=1
    )  # the foam's force on the top
    strain = (SIZE - np.mean(h.node_x[:, top, 2], axis=1)) / SIZE
    return h, strain, force / SIZE**2


def _constant_rate(mat, rate: float, strain_end: float = 0.6):
    """Top face at v = rate L: heavy masses (their speed changes by < 1e-6 over the run)."""
    v = rate * SIZE
    t_end = strain_end / rate
    mass = 1e6 * 2.4e-3 * SIZE**2 * t_end / v / 4
    return _cube(mat, -v, mass, t_end, dt_max=min(2e-3, t_end / 5000))


def _poly(points, e):
    x, y = np.asarray(points).T
    return np.interp(e, x, y)


@pytest.mark.parametrize(("log_log", "rate"), [(True, 0.03), (False, 0.03), (True, 2.0), (False, 5e-4)])
def test_loading_at_a_constant_engineering_rate_interpolates_the_table(log_log, rate):
    """SFLAG 1, r = v / L: between the rows log-log or linear, outside them the nearest row; 1e-5."""
    mat = rate_foam(log_log=log_log, sflag=1)
    _h, e, s = _constant_rate(mat, rate)
    sel = e > 0.02  # past the running average's start-up (12 steps from rate 0)
    s1, s2 = _poly(LOAD, e[sel]), _poly(FAST, e[sel])
    if rate <= 1e-3:
        want = s1
    elif rate >= 1.0:
        want = s2
    elif log_log:
        t = np.log(rate / 1e-3) / np.log(1.0 / 1e-3)
        want = s1 ** (1 - t) * s2**t
    else:
        t = (rate - 1e-3) / (1.0 - 1e-3)
        want = (1 - t) * s1 + t * s2
    np.testing.assert_allclose(s[sel], want, rtol=1e-5)
    np.testing.assert_allclose(mat.loading(e[sel], rate), want, rtol=1e-12)


def test_true_strain_rate_grows_as_the_foam_compacts():
    """SFLAG 0: r = v / (L (1 - e)) rises from 0.03 to 0.075 /ms by e = 0.6; log-log. The running average
    lags the rising rate by about 11 steps (a relative rate error below 2e-3 here): within 1e-3."""
    mat = rate_foam(log_log=True, sflag=0)
    v_rate = 0.03
    _h, e, s = _constant_rate(mat, v_rate)
    sel = e > 0.02
    r = v_rate / (1.0 - e[sel])
    t = np.log(r / 1e-3) / np.log(1.0 / 1e-3)
    want = _poly(LOAD, e[sel]) ** (1 - t) * _poly(FAST, e[sel]) ** t
    np.testing.assert_allclose(s[sel], want, rtol=1e-3)
    # and it is not the engineering rate's answer
    t_eng = np.log(v_rate / 1e-3) / np.log(1.0 / 1e-3)
    eng = _poly(LOAD, e[sel]) ** (1 - t_eng) * _poly(FAST, e[sel]) ** t_eng
    assert np.max(np.abs(s[sel] / eng - 1)) > 0.02


@pytest.mark.parametrize(("rflag", "sraf"), [(1, 0), (2, 0), (0, 1)])
def test_rate_measures_agree_in_uniaxial_compression(rflag, sraf):
    """Uniaxial, no lateral strain: the compressed direction's rate (RFLAG 1) and the volumetric rate
    (RFLAG 2) are the same; the mean of the last 12 values (SRAF 1) of a constant rate is that rate."""
    mat = rate_foam(log_log=True, sflag=1, rflag=rflag, sraf=sraf)
    _h, e, s = _constant_rate(mat, 0.03)
    sel = e > 0.02
    np.testing.assert_allclose(s[sel], mat.loading(e[sel], 0.03), rtol=1e-5)


def test_cycle_loads_along_the_table_unloads_along_the_scaled_curve_and_dissipates_the_area():
    """The thesis's form (TBID < 0: one unloading curve, two equivalent loading curves): compressed to
    e_max = 0.6 and released by a parabolic path (top masses launched down, pulled back by g); stresses
    on the loading and the scaled unloading curve within 1e-5; the internal energy back at zero strain
    is the area between the curves, 1000 mm^3 x 2.9e-5 GPa = 0.029 J, within 1e-4."""
    mat = thesis_foam()
    e_max, t_half = 0.6, 2.0
    v0 = e_max * SIZE * 2.0 / t_half
    g = v0 / t_half
    h, e, s = _cube(mat, -v0, 1e6 * 6e-4 * SIZE**2 / (4 * g), 2 * t_half, g=g)
    k = int(np.argmax(e))
    assert e[k] == pytest.approx(e_max, rel=1e-4)
    em = e[k]
    load, unload = slice(5, k + 1), slice(k + 1, len(e) - 5)
    np.testing.assert_allclose(s[load], _poly(LOAD, e[load]), rtol=1e-5)
    want_u = _poly(UNLOAD, e[unload]) * _poly(LOAD, em) / _poly(UNLOAD, em)
    np.testing.assert_allclose(s[unload], want_u, rtol=1e-5, atol=1e-12)
    np.testing.assert_allclose(mat.unloading_stress(e[unload], em, _poly(LOAD, em)), want_u, rtol=1e-12)
    # closed-form area for e_max = 0.6: int L = 1.55e-4, scale 6e-4 / 5e-5 = 12, int u = 1.05e-5
    area = 1.55e-4 - 12.0 * 1.05e-5
    assert area == pytest.approx(2.9e-5)
    w = h.channels["energy_internal"]
    assert abs(e[-1]) < 1e-5  # the masses are 1e6 times the force over g: the path deviates by ~1e-6
    assert w[-1] == pytest.approx(SIZE**3 * area, rel=1e-4)
    assert w[k] == pytest.approx(SIZE**3 * 1.55e-4, rel=1e-4)  # the loading work at e_max


def test_without_an_unloading_curve_it_unloads_along_the_lowest_rate_curve():
    """TBID > 0, HU = 0 (LS-DYNA's default unloading): a rate-free table is then nonlinear elastic, so a
    full cycle returns the loading work (internal energy back to 0 within 1e-4 of the peak)."""
    mat = FuChang(rho=7e-8, e=2e-3, table=((1e-3, LOAD), (1.0, LOAD)))
    e_max, t_half = 0.6, 2.0
    v0 = e_max * SIZE * 2.0 / t_half
    g = v0 / t_half
    h, e, s = _cube(mat, -v0, 1e6 * 6e-4 * SIZE**2 / (4 * g), 2 * t_half, g=g)
    w = h.channels["energy_internal"]
    np.testing.assert_allclose(s[5:-5], _poly(LOAD, e[5:-5]), rtol=1e-5, atol=1e-12)
    assert abs(w[-1]) < 1e-4 * w.max()


@pytest.mark.parametrize("form", [1, 2])
def test_thesis_form_hourglass_work_never_negative_and_energy_balances(form):
    """A 2 x 2 x 2 block of the thesis-form foam, top thrown down at 6 mm/ms and sheared (the hourglass
    modes loaded), compacted and rebounding: hourglass energy >= 0 at every output (form 1; form 2 has
    none) and the total energy constant within 0.5 %."""
    a = 10.0
    nodes, elems = brick_mesh(2, 2, 2, a, a, a)
    top = nodes[:, 2] == a
    vel = np.zeros_like(nodes)
    vel[top, 2] = -6.0
    vel[top, 0] = 0.5 * np.sign(nodes[top, 1] - 0.5 * a) + 0.3
    vel[top, 1] = 0.3 * np.sign(nodes[top, 0] - 0.5 * a)
    fixed = np.zeros((len(nodes), 3), bool)
    fixed[nodes[:, 2] == 0.0] = True
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        point_mass=np.where(top, 1.0e-3, 0.0),
        fixed=fixed,
        control=Control(t_end=5.0, dt_out=0.01),
        history_nodes=list(range(len(nodes))),
        stages=[
            MaterialTable([thesis_foam()], [Part(0, hexa_form=form)]),
            HexaBlock(elems, np.zeros(len(elems), dtype=np.int64)),
        ],
    )
    h = run_model(model)
    assert h.ok, h.message
    strain = 1.0 - h.node_x[:, top, 2].mean(axis=1) / a
    assert strain.max() > 0.3
    e_hg, e0 = h.channels["energy_hourglass"], h.channels["energy_total"][0]
    if form == 1:
        assert e_hg.max() > 1e-5 * e0
    assert e_hg.min() >= -1e-9 * e0, f"hourglass energy {e_hg.min():.3e} J"
    assert np.abs(h.channels["energy_total"] - e0).max() / e0 < 5e-3


@pytest.mark.parametrize(
    ("mat", "needle"),
    [
        (FuChang(rho=7e-8, e=2e-3, table=((1.0, LOAD), (1e-3, FAST))), "strain rates must increase"),
        (FuChang(rho=7e-8, e=2e-3, table=((1e-3, ((0.0, 0.0), (0.5, 0.0))),)), "the first segment must rise"),
        (FuChang(rho=7e-8, e=0.0, table=((1e-3, LOAD),)), "needs a positive tension modulus E"),
    ],
)
def test_the_kernel_refuses_a_table_it_cannot_run(mat, needle):
    with pytest.raises(ValueError, match=r"material 0 \(Fu Chang\).*" + needle):
        _cube(mat, -1.0, 1.0, 0.1)
