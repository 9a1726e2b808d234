"""*MAT_LOW_DENSITY_FOAM as LS-DYNA users write it (issue 21): any N-point loading curve, HU and SHAPE.

Closed forms (solver_core/include/pedcert/foam.hpp):

* uniaxial loading along the curve: nominal stress = the curve's value at the nominal strain (each
  principal direction its own law, no lateral coupling);
* a full unload from the largest loading energy Wmax returns int_0^Wmax (HU + (1 - HU)(W/Wmax)^SHAPE) dW,
  so one cycle dissipates (1 - HU) SHAPE / (SHAPE + 1) of the loading energy;
* table B-6's law "a full unload dissipates AB" is HU = 0, SHAPE = AB / (1 - AB), and gave the
  histories of the three-slope kernel before issue 21 bit for bit (reference made by
  tests/data/foam/README.md with that kernel); since the kernel computes the principal stretches with
  its own closed form (sym3.hpp, issue 20 item 15) they agree with it to round-off (1.5e-13 mm of
  17 mm, 1.4e-15 of the internal energy, measured), and the current kernel's histories are kept bit for
  bit in b6_ab_law_current.npz (a model change regenerates it, as tests/data/foam/README.md says);
* the one-point element's hourglass work never turns negative through compaction and rebound.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")

from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Foam, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.fe.simulate import run_model
from pedcert.verification.elements import foam_figures, foam_nonlinear_curve

REFERENCE = Path(__file__).resolve().parents[1] / "data" / "foam" / "b6_ab_law_reference.npz"
CURRENT = REFERENCE.with_name("b6_ab_law_current.npz")


def _b6_pair_model(form: int) -> FEModel:
    """The model of tests/data/foam/README.md: a 2 x 2 x 2 block of two B-6-kind foams (AB 0.5 and
    0.95), top thrown down and sheared, base fixed."""
    a = 10.0
    nodes, elems = brick_mesh(2, 2, 2, a, a, a)
    top = nodes[:, 2] == a
    vel = np.zeros_like(nodes)
    vel[top, 2] = -6.0
    vel[top, 0] = 0.5 * np.sign(nodes[top, 1] - 0.5 * a) + 0.3
    vel[top, 1] = 0.3 * np.sign(nodes[top, 0] - 0.5 * a)
    fixed = np.zeros((len(nodes), 3), bool)
    fixed[nodes[:, 2] == 0.0] = True
    foams = [
        Foam.b6(rho=5.0e-8, T1=2.0e-3, T2=2.0e-4, T3=2.0e-2, E1=0.05, E2=0.6, AB=0.5),
        Foam.b6(rho=7e-8, T1=6.337e-05, T2=7.743e-05, T3=5.127e-04, E1=0.2999, E2=0.8497, AB=0.95),
    ]
    return FEModel(
        nodes=nodes,
        velocity=vel,
        point_mass=np.where(top, 1.0e-3, 0.0),
        fixed=fixed,
        control=Control(t_end=5.0, dt_out=0.05),
        history_nodes=list(range(len(nodes))),
        stages=[
            MaterialTable(foams, [Part(0, hexa_form=form), Part(1, hexa_form=form)]),
            HexaBlock(elems, (np.arange(8) % 2).astype(np.int64)),
        ],
    )


@pytest.mark.parametrize("form", [1, 2])
def test_b6_law_histories_match_the_three_slope_kernel_to_round_off(form):
    """Same law, other eigen-decomposition: coordinates within 1e-12 of their 17 mm scale (measured
    1.5e-13 mm), energies within 1e-13 relative (measured 1.4e-15); a wrong law differs at 1e-3 and up."""
    ref = np.load(REFERENCE)
    h = run_model(_b6_pair_model(form))
    assert h.ok, h.message
    scale = np.abs(ref[f"x{form}"]).max()
    assert np.abs(h.node_x - ref[f"x{form}"]).max() <= 1e-12 * scale
    for k in ("energy_internal", "energy_hourglass", "energy_total"):
        r = ref[f"{k}{form}"]
        assert np.abs(h.channels[k] - r).max() <= 1e-13 * np.abs(r).max(), k


@pytest.mark.parametrize("form", [1, 2])
def test_b6_law_histories_bit_identical_to_the_current_kernel_reference(form):
    ref = np.load(CURRENT)
    h = run_model(_b6_pair_model(form))
    assert h.ok, h.message
    assert np.array_equal(h.node_x, ref[f"x{form}"])
    assert np.array_equal(h.node_v, ref[f"v{form}"])
    for k in ("energy_internal", "energy_hourglass", "energy_total"):
        assert np.array_equal(h.channels[k], ref[f"{k}{form}"]), k


def test_b6_reading_is_hu_0_and_shape_ab_over_1_minus_ab():
    f = Foam.b6(rho=1e-8, T1=1e-4, T2=1e-5, T3=1e-3, E1=0.3, E2=0.8, AB=0.95)
    assert (f.hu, f.shape) == (0.0, 0.95 / (1.0 - 0.95))
    assert f.dissipated_fraction == pytest.approx(0.95, rel=1e-14)


def test_twelve_point_curve_loads_along_the_curve_and_unloads_by_hu_shape():
    """A 12-point seat-foam-like curve to 85 %, HU = 0.2, SHAPE = 3: stress on the curve within 3 %
    (the mass-driven cube's inertia, TOL_FOAM_CURVE); dissipated fraction 0.8 x 3 / 4 = 0.6 within 5 %."""
    for fig in foam_nonlinear_curve():
        assert fig.passed, fig


@pytest.mark.parametrize(("hu", "shape"), [(0.0, 1.0), (0.6, 0.5), (0.5, 2.0)])
def test_energy_per_cycle_from_hu_and_shape(hu, shape):
    """(1 - HU) SHAPE / (SHAPE + 1) = 0.5, 0.1333, 0.3333 within 5 % (TOL_FOAM_AB), both forms."""
    x = [0.0, 0.1, 0.4, 0.7, 0.9]
    y = [0.0, 1.0e-5, 1.6e-5, 4.0e-5, 2.0e-4]
    foam = Foam.from_curve(5.0e-8, x, y, hu=hu, shape=shape)
    assert foam.dissipated_fraction == pytest.approx((1 - hu) * shape / (shape + 1))
    for fig in foam_figures(foam, f"HU {hu} SHAPE {shape}", 0.8):
        assert fig.passed, fig


def test_n_point_foam_hourglass_work_never_negative_through_compaction_and_rebound():
    """One-point element, a 6-point curve with a stiff compaction end, HU = 0.1, SHAPE = 4: top thrown
    down and sheared (the hourglass mode loaded), compacted and rebounding; hourglass energy >= 0 at
    every output and the energy balance within 0.1 %."""
    a = 10.0
    foam = Foam.from_curve(
        5.0e-8, [0.0, 0.04, 0.3, 0.55, 0.7, 0.9], [0.0, 8e-5, 1.2e-4, 3e-4, 2e-3, 2e-2], hu=0.1, shape=4.0
    )
    nodes, elems = brick_mesh(1, 1, 1, a, a, a)
    top = nodes[:, 2] == a
    vel = np.zeros_like(nodes)
    vel[top, 2] = -10.0
    vel[top, 0] = np.sign(nodes[top, 1] - 0.5 * a)
    fixed = np.zeros((len(nodes), 3), bool)
    fixed[~top] = True
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        point_mass=np.where(top, 1.0e-3, 0.0),
        fixed=fixed,
        control=Control(t_end=6.0, dt_out=0.01),
        history_nodes=list(np.flatnonzero(top)),
        stages=[
            MaterialTable([foam], [Part(0, hourglass_coef=0.1, hexa_form=1)]),
            HexaBlock(elems, np.zeros(1, dtype=np.int64)),
        ],
    )
    h = run_model(model)
    assert h.ok, h.message
    strain = 1.0 - h.node_x[:, :, 2].mean(axis=1) / a
    assert strain.max() > 0.55  # into the compaction segment (slope 6.8 MPa against 0.7 MPa before)
    assert h.node_v[-1, :, 2].mean() > 0.0  # rebounding
    e_hg, e0 = h.channels["energy_hourglass"], h.channels["energy_total"][0]
    assert e_hg.max() > 1e-4 * e0
    assert e_hg.min() >= -1e-9 * e0, f"hourglass energy {e_hg.min():.3e} J"
    assert np.abs(h.channels["energy_total"] - e0).max() / e0 < 1e-3


def test_tension_cut_off_holds_the_stress_at_tc():
    """A cube pulled along z by 1 kg top masses launched at 0.5 mm/ms (the foam's force changes their
    speed by < 1e-3): nominal stress T1 e (T1 = 1e-4 GPa) up to TC = 2 kPa, then TC (FAIL = 0); 3 %."""
    a, v, tc = 10.0, 0.5, 2.0e-6
    foam = Foam.from_curve(5.0e-8, [0.0, 0.1, 0.5], [0.0, 1e-5, 2e-5], tc=tc)
    nodes, elems = brick_mesh(1, 1, 1, a, a, a)
    top = nodes[:, 2] == a
    fixed = np.column_stack([nodes[:, 0] == 0.0, nodes[:, 1] == 0.0, nodes[:, 2] == 0.0])
    vel = np.zeros_like(nodes)
    vel[top, 2] = v
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        fixed=fixed,
        point_mass=np.where(top, 1.0, 0.0),
        control=Control(t_end=1.2, dt_out=0.01, bulk_q1=0.0, bulk_q2=0.0),
        history_nodes=list(range(8)),
        stages=[MaterialTable([foam], [Part(0)]), HexaBlock(elems, np.zeros(1, dtype=np.int64))],
    )
    h = run_model(model)
    assert h.ok, h.message
    stress = -np.sum(h.node_mass[top][None, :] * h.node_a[:, top, 2], axis=1) / a**2
    e = np.mean(h.node_x[:, top, 2], axis=1) / a - 1.0
    low, high = (e > 0.004) & (e < 0.015), e > 0.03
    assert low.any() and high.any()
    np.testing.assert_allclose(stress[low], 1e-4 * e[low], rtol=0.03)
    np.testing.assert_allclose(stress[high], tc, rtol=0.03)


def write_current() -> None:
    """Regenerate b6_ab_law_current.npz with the installed kernel (tests/data/foam/README.md)."""
    out = {}
    for form in (1, 2):
        h = run_model(_b6_pair_model(form))
        assert h.ok, h.message
        out[f"x{form}"], out[f"v{form}"] = h.node_x, h.node_v
        for k in ("energy_internal", "energy_hourglass", "energy_total"):
            out[f"{k}{form}"] = h.channels[k]
    np.savez_compressed(CURRENT, **out)
