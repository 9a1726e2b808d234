"""Decks other readers take as written (issue 21): every deck pedcert writes is in the standard fixed
columns (no `*KEYWORD +` long format, no comma line inside a fixed-format card, 80 columns), and a
second, independent fixed-column parse (tests/unit/fixed_columns.py) reads the same numbers as
pedcert's strict reader. Long format stays an option and reads back the same model."""

from __future__ import annotations

import numpy as np

from pedcert.deck import read_deck, write_deck
from pedcert.deck.schema import SPECS, resolved
from pedcert.deck.writer import deck_text, fixed_real, portable
from tests.unit.fixed_columns import portability_problems, read_fixed


def _compare(path):
    text = path.read_text(encoding="latin-1")
    assert portability_problems(text) == []
    d, f = read_deck(path), read_fixed(text)
    ids = np.array([n[0] for n in f["nodes"]])
    np.testing.assert_array_equal(ids, d.node_id)
    assert np.array_equal(np.array([n[1:] for n in f["nodes"]]).reshape(-1, 3), d.node_xyz)
    if f["shells"]:
        np.testing.assert_array_equal(np.array(f["shells"])[:, 2:], d.shell_nodes)
    if f["solids"]:
        np.testing.assert_array_equal(np.array(f["solids"])[:, 2:], d.solid_nodes)
    assert [m[2] for m in f["masses"]] == d.mass_mass.tolist()
    assert sorted(f["curves"]) == sorted(d.curves)
    for lcid, pts in f["curves"].items():
        c = d.curves[lcid]
        assert np.array_equal(pts[:, 0], c.a) and np.array_equal(pts[:, 1], c.o), lcid
    names = ("xc", "yc", "zc", "tm", "ircs", "nodeid", "ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    for pid, vals in f["inertia"].items():
        ii = d.parts[pid].inertia
        assert vals[: len(names)] == [float(ii[k]) for k in names], pid
    for mid, vals in f["mats"].items():
        rec = d.materials[mid]
        from pedcert.deck.reader import canonical_keyword

        base, opts, _ = canonical_keyword(rec.keyword)
        first = next(c for c in resolved(base, opts) if not c.title)
        for fld, v in zip(first.fields[1:], vals, strict=False):
            if fld.type == "f":
                assert float(rec.get(fld.name, fld.default)) == v, (mid, fld.name)
    return d


def test_fixed_real_rounds_to_the_field_and_is_stable():
    assert fixed_real(-564.2791180658245, 16) == "-564.27911806582"
    assert fixed_real(9.800000000000001e-10, 20) == "9.8e-10"  # the 21-character text rounds to 16 digits
    assert fixed_real(19.0 - 1.8e-14, 10) == "19.0"
    for v in (1.040752e-6, -1.58727e-15, 123456789012.5, 1 / 3, -2 / 3e-30):
        for w in (10, 16, 20):
            t = fixed_real(v, w)
            assert len(t) <= w and fixed_real(float(t), w) == t
            assert portable(v, w) == float(t)


def test_vehicle_deck_reads_alike_in_both_parsers(tmp_path):
    from pedcert.vehicles.export import write_deck as write_vehicle

    write_vehicle("FCR", tmp_path / "fcr.k", 60.0)
    d = _compare(tmp_path / "fcr.k")
    assert len(d.curves) == 5 and len(d.node_id) > 1000


def test_shipped_pedestrian_deck_reads_alike_in_both_parsers():
    from pedcert.data import reference_file

    d = _compare(reference_file("reference_pedestrian_am50.k"))
    assert len(d.parts) > 15 and any(p.inertia is not None for p in d.parts.values())


def test_small_solve_decks_read_alike_and_long_format_is_an_option(tmp_path):
    from tests.unit.solve_decks import bar_on_plate, cube_on_wall

    for k, deck in enumerate((bar_on_plate(), cube_on_wall())):
        _compare(write_deck(deck, tmp_path / f"d{k}.k"))
        text = deck_text(deck, long=True)
        assert "*NODE +" in text and "*CONTROL_TERMINATION +" in text
        (tmp_path / f"l{k}.k").write_text(text)
        a, b = read_deck(tmp_path / f"d{k}.k"), read_deck(tmp_path / f"l{k}.k")
        assert np.array_equal(a.node_xyz, b.node_xyz)
        assert [r.values for r in a.setup] == [r.values for r in b.setup]
    assert "MAT_LOW_DENSITY_FOAM" in SPECS  # the schema the writer lays the cards out by
