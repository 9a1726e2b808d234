"""`pedcert solve` reads *MAT_LOW_DENSITY_FOAM as LS-DYNA users write it (issue 21): any
non-decreasing N-point loading curve from (0, 0), HU, SHAPE, TC; fields the kernel cannot honour are
refused with file and line; a foam deck solved gives the in-memory model's histories bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.deck import Deck, DeckError, read_deck, write_deck
from pedcert.fe.hexas import brick_mesh
from pedcert.fe.materials import Foam, MaterialTable
from pedcert.solve import compile_deck

X12 = [0.0, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
Y12 = [0.0, 4e-6, 6e-6, 6.5e-6, 7e-6, 7.6e-6, 8.5e-6, 1.0e-5, 1.4e-5, 2.4e-5, 5.5e-5, 1.8e-4]


def foam_cube(x=X12, y=Y12, **mat) -> Deck:
    """One 10 mm foam hexahedron, bottom nodes fixed, top thrown down at 2 mm/ms."""
    d = Deck(title="foam cube")
    n, e = brick_mesh(1, 1, 1, 10.0, 10.0, 10.0)
    d.add_nodes(np.arange(1, 9), n)
    d.add_solids([1], 1, e + 1)
    d.add("SECTION_SOLID", secid=1, elform=1)
    d.add_curve(10, x, y, title="seat foam nominal stress GPa vs strain")
    vals = {"mid": 1, "ro": 4.0e-8, "e": 2.0e-4, "lcid": 10, "hu": 0.2, "shape": 3.0} | mat
    d.add("MAT_LOW_DENSITY_FOAM_TITLE", title="seat foam", **vals)
    d.add_part(1, "foam", secid=1, mid=1)
    d.add_node_set(1, [1, 2, 3, 4])
    d.add("BOUNDARY_SPC_SET", nsid=1, dofx=1, dofy=1, dofz=1)
    d.add_node_set(2, [5, 6, 7, 8])
    d.add("INITIAL_VELOCITY", nsid=2, vz=-2.0)
    d.add("CONTROL_TERMINATION", endtim=2.0)
    d.add_history_node(5, "TOP")
    for db in ("NODOUT", "GLSTAT", "MATSUM"):
        d.add(f"DATABASE_{db}", dt=0.05)
    return d


def _foam(model) -> Foam:
    table = next(s for s in model.stages if isinstance(s, MaterialTable))
    return table.materials[0]


def _written(tmp_path, deck: Deck):
    return read_deck(write_deck(deck, tmp_path / "foam.k"))


def test_twelve_point_curve_hu_shape_tc_compile_to_the_kernel_foam(tmp_path):
    model, _ = compile_deck(_written(tmp_path, foam_cube(tc=5e-6)))
    f = _foam(model)
    assert f == Foam.from_curve(4.0e-8, X12, Y12, hu=0.2, shape=3.0, tc=5e-6)
    assert len(f.strain) == 11 and f.strain[-1] == 0.8  # the last point sets the last slope
    assert f.stress(np.array(X12)) == pytest.approx(Y12, rel=1e-12, abs=1e-18)
    assert f.dissipated_fraction == pytest.approx(0.8 * 3.0 / 4.0)


def test_written_foam_deck_solves_to_the_in_memory_model_bit_for_bit(tmp_path):
    from pedcert.fe.simulate import run_model

    deck = foam_cube()
    direct, _ = compile_deck(deck)
    again, _ = compile_deck(_written(tmp_path, deck))
    a, b = run_model(direct), run_model(again)
    assert a.ok and b.ok
    assert np.array_equal(a.node_x, b.node_x)
    assert np.array_equal(a.channels["energy_internal"], b.channels["energy_internal"])
    assert a.channels["energy_internal"].max() > 0.0


@pytest.mark.parametrize(
    ("mat", "needle"),
    [
        ({"damp": 0.1}, "DAMP=0.1 is not supported"),
        ({"beta": 0.5}, "BETA=0.5 is not supported"),
        ({"fail": 1.0}, "FAIL=1.0 is not supported"),
        ({"hu": 1.5}, "HU=1.5 must be in [0, 1]"),
        ({"shape": -1.0}, "SHAPE=-1.0 must be >= 0"),
    ],
)
def test_foam_fields_the_kernel_cannot_honour_are_refused_with_their_line(tmp_path, mat, needle):
    d = _written(tmp_path, foam_cube(**mat))
    with pytest.raises(DeckError, match=needle.replace("[", r"\[").replace("]", r"\]")) as e:
        compile_deck(d)
    assert e.value.line is not None and "foam.k" in str(e.value)


@pytest.mark.parametrize(
    ("x", "y", "needle"),
    [
        ([-0.1, 0.0, 0.5], [-1e-6, 0.0, 1e-5], "at least 2 points starting at (0, 0)"),  # tension branch
        ([0.0, 0.5, 0.9], [0.0, 2e-5, 1e-5], "must not fall (point 3"),
        ([0.1, 0.5, 0.9], [0.0, 1e-5, 2e-5], "at least 2 points starting at (0, 0)"),
        ([0.0, 0.5, 0.9], [0.0, 0.0, 2e-5], "the first segment must rise"),
    ],
)
def test_bad_foam_curve_refused_with_its_line(tmp_path, x, y, needle):
    d = _written(tmp_path, foam_cube(x, y))
    with pytest.raises(DeckError, match=needle.replace("(", r"\(").replace(")", r"\)")) as e:
        compile_deck(d)
    assert e.value.line is not None
