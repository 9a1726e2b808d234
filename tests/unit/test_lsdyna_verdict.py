"""End to end: the same physical result given as pedcert HDF5, as LS-DYNA ASCII and as binout
gets the same verdict and the same numbers (a pass, a HIT failure, a corridor failure).

Needs the check pipeline (pedcert.rules, pedcert.testing, pedcert.results.hdf5); skipped on a
tree without it. The synthetic cases come from pedcert.testing (closed-form C, H, HIT, HIVel).
"""

import importlib.util

import numpy as np
import pytest

from pedcert.results.case import ResultSet
from pedcert.results.lsdyna.convert import read_lsdyna_results
from pedcert.results.lsdyna.export import write_case_as_lsdyna

checks = pytest.importorskip("pedcert.rules.checks", reason="check pipeline not in this tree")
ruleset = pytest.importorskip("pedcert.rules.ruleset", reason="check pipeline not in this tree")
testing = pytest.importorskip("pedcert.testing", reason="check pipeline not in this tree")
hdf5 = pytest.importorskip("pedcert.results.hdf5", reason="check pipeline not in this tree")

CASE = "FCR40"  # the synthetic vehicle runs at 11.1 m/s, i.e. a 40 km/h case


@pytest.fixture(scope="module")
def rules():
    rs = ruleset.load_ruleset()
    rs.hit_limits = {CASE: rs.hit_limits[CASE]}
    return rs


@pytest.fixture(scope="module")
def signals(rules):
    return list(rules.value("trajectory.signals")) + list(rules.value("force.signals"))


def _formats(cr, tmp_path) -> dict[str, ResultSet]:
    h5 = hdf5.write_results(ResultSet(cases={CASE: cr}), tmp_path / "results.h5")
    out = {"hdf5": hdf5.read_results_h5(h5)}
    map_path = write_case_as_lsdyna(cr, tmp_path / "ascii" / CASE)
    out["ascii"] = read_lsdyna_results(map_path.parent, None, None)
    if importlib.util.find_spec("lasso") is not None:
        map_path = write_case_as_lsdyna(cr, tmp_path / "binout" / CASE, binout=True)
        out["binout"] = read_lsdyna_results(map_path.parent, None, None)
    return out


def _verdicts(cr, tmp_path, rules, cset=None):
    return {
        k: checks.check_result_set(rs, rules, cset).cases[CASE] for k, rs in _formats(cr, tmp_path).items()
    }


def _same(verdicts):
    ref = verdicts["hdf5"]
    for fmt, cv in verdicts.items():
        assert cv.status == ref.status, fmt
        assert cv.hit_ms == pytest.approx(ref.hit_ms, abs=1e-9), fmt
        assert f"{cv.hivel:.2f}" == f"{ref.hivel:.2f}", fmt
        states = {c.rule: c.state for c in cv.checks}
        assert states == {c.rule: c.state for c in ref.checks}, fmt
        for c, r in zip(cv.checks, ref.checks, strict=True):
            if r.margin is None:
                continue
            # nodout prints 5 significant digits: a global x of ~1.5 m is resolved to 0.1 mm; the
            # worst sample of a constant-band corridor is a tie, so margins are compared, not values
            tol = 0.11 if c.unit == "mm" else 1e-4 * max(1.0, abs(r.margin))
            assert c.margin == pytest.approx(r.margin, abs=tol), (fmt, c.rule)
            if c.rule == "HIT" or c.rule.startswith("quality."):
                assert c.value == pytest.approx(r.value, rel=1e-4, abs=1e-9), (fmt, c.rule)
    return ref


@pytest.mark.parametrize("time_base", ["c", "raw"])
def test_pass_is_the_same_from_every_format(tmp_path, rules, signals, time_base):
    nominal = testing.synthetic_case(CASE, time_base=time_base)
    cset = testing.corridor_set_around(ResultSet(cases={CASE: testing.synthetic_case(CASE)}), signals)
    ref = _same(_verdicts(nominal, tmp_path, rules, cset))
    assert ref.status == "passed"
    assert ref.hit_ms == pytest.approx(138.1, abs=1e-9)  # table 7 reference, by construction


def test_hit_failure_is_the_same_from_every_format(tmp_path, rules):
    late = testing.synthetic_case(CASE, hit_ms=150.0)  # FCR40 limits 128.4 .. 143.0 ms
    ref = _same(_verdicts(late, tmp_path, rules))
    assert ref.status == "failed"
    hit = {c.rule: c for c in ref.checks}["HIT"]
    assert hit.state == "failed" and hit.value == pytest.approx(150.0, abs=1e-9)


def test_corridor_failure_is_the_same_from_every_format(tmp_path, rules, signals):
    cset = testing.corridor_set_around(ResultSet(cases={CASE: testing.synthetic_case(CASE)}), signals)
    wide = testing.synthetic_case(CASE, gain=1.5)  # trajectories 50 % further: outside the +/- 20 mm band
    verdicts = _verdicts(wide, tmp_path, rules, cset)
    ref = _same(verdicts)
    assert ref.status == "failed"
    failed = {c.rule for c in ref.checks if c.state == "failed"}
    assert "HC_x" in failed and "HIT" not in failed
    first = {c.rule: c for c in ref.checks}["HC_x"].first_exceedance_ms
    # Within one 0.1 ms corridor sample: the 5 printed digits of nodout can move the crossing to the
    # next sample (89.5 -> 89.6 ms); 1e-9 only absorbs the float sum 89.6 = 89.60000000000001.
    for cv in verdicts.values():
        first_f = {c.rule: c for c in cv.checks}["HC_x"].first_exceedance_ms
        assert first_f == pytest.approx(first, abs=0.1 + 1e-9)


def test_signals_survive_the_lsdyna_road_to_the_printed_digit(tmp_path):
    cr = testing.synthetic_case(CASE)
    rs = _formats(cr, tmp_path)["ascii"]
    back = rs[CASE]
    t0 = cr.time_ms[0]
    np.testing.assert_allclose(back.time_ms, cr.time_ms - t0, atol=1e-9)
    for g, f in cr.forces.items():
        np.testing.assert_allclose(back.forces[g], f, rtol=1e-5, atol=1e-12)  # %12.5E
        assert np.array_equal(back.forces[g] > 0, f > 0)  # C and H see the same first non-zero sample
    for s in ("HC", "T12", "AC"):
        np.testing.assert_allclose(back.sensors[s], cr.sensors[s], rtol=1e-4, atol=0.2)  # %12.4E of ~2 m
    np.testing.assert_allclose(back.head["vel_rel_res"], cr.head["vel_rel_res"], rtol=1e-3, atol=2e-3)
