"""write -> read reproduces the model bit for bit: the builder API rounds each real to what its field holds
(issue 21: standard columns by default, long format as an option), so the file holds the Deck's numbers."""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.deck import Deck, read_deck, write_deck
from pedcert.deck.writer import _real, portable
from tests.unit.deck_samples import assert_decks_equal, render


def test_sample_round_trip(tmp_path):
    src = tmp_path / "in.k"
    src.write_text(render("std"))
    a = read_deck(src)
    write_deck(a, tmp_path / "out.k")
    b = read_deck(tmp_path / "out.k")
    assert_decks_equal(a, b)
    write_deck(b, tmp_path / "out2.k")
    assert (tmp_path / "out.k").read_text() == (tmp_path / "out2.k").read_text()


@pytest.mark.parametrize("long", [False, True])
def test_builder_round_trip_bitwise(tmp_path, long):
    """Random doubles of every magnitude: the Deck holds them rounded to their field (16 columns of *NODE,
    20 in long format), and the file reads back those numbers bit for bit."""
    rng = np.random.default_rng(12345)
    n = 500
    xyz = rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-12, 12, size=(n, 3))
    d = Deck(title="builder", long_format=long)
    d.add_nodes(np.arange(1, n + 1) * 7, xyz)
    quads = np.arange(1, 401).reshape(100, 4) * 7
    d.add_shells(np.arange(1, 101), 1, quads)
    d.add_shells([101], 1, [[7, 14, 21]], thickness=[[0.1, 0.2, 0.30000000000000004, np.nan]])
    d.add_solids([200], 2, [np.arange(1, 9) * 7])
    d.add_masses([300], 7, 1.0 / 3.0)
    d.add("SECTION_SHELL", secid=1, t1=1.1, t2=1.1, t3=1.1, t4=1.1)
    d.add("SECTION_SOLID", secid=2)
    d.add("MAT_ELASTIC", mid=1, ro=7.85e-6, e=210.0, pr=0.3)
    d.add("MAT_020", title="rigid steel", mid=2, ro=7.85e-6, e=210.0, pr=0.3)
    d.add_part(1, "skin", secid=1, mid=1)
    d.add_part(
        2, "bone", secid=2, mid=2, inertia={"xc": 1 / 3, "tm": 2.0 / 3.0, "ixx": 1e-7, "iyy": 2.0, "izz": 3.0}
    )
    d.add_curve(5, [0.0, 1 / 3, 2.0], [0.0, 2 / 3, 1e-300], title="odd values")
    d.add_node_set(1, [7, 14, 21], title="HEAD")
    d.add_part_set(2, [1, 2], title="LEGS")
    d.add_history_node(7, "HC")
    d.add("CONSTRAINED_JOINT_SPHERICAL_ID", title="neck", jid=3, n1=7, n2=14)
    d.add("CONTROL_TERMINATION", endtim=123.456789012345678)
    write_deck(d, tmp_path / "b.k")
    text = (tmp_path / "b.k").read_text()
    assert ("*NODE +" in text) == long and ("," in text.split("*NODE")[1]) is False
    b = read_deck(tmp_path / "b.k")
    assert_decks_equal(d, b)
    held = portable(xyz, 20 if long else 16)
    assert np.array_equal(b.node_xyz.view(np.int64), held.view(np.int64))
    # 16 columns hold at least 10 significant digits at any magnitude ("-1.367792702e-10"), 20 at least 14
    np.testing.assert_allclose(b.node_xyz, xyz, rtol=1e-13 if long else 1e-9)
    assert b.materials[2].title == "rigid steel" and b.joints[0].title == "neck"


def test_real_text_is_exact():
    for v in (0.1, -0.1, 1e-300, -1.2345678901234567e-5, 5e-324, 1.7976931348623157e308, 123.0, 0.0, -0.0):
        assert float(_real(v)) == v and np.signbit(float(_real(v))) == np.signbit(v)
