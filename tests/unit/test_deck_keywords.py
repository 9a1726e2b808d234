"""Keyword variants: 2-card solids, shell thickness cards, include format suffixes, materials."""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.deck import DeckError, read_deck

NODES = "*NODE\n" + "".join(
    f"{i + 1:8d}{x:16.1f}{y:16.1f}{z:16.1f}\n"
    for i, (x, y, z) in enumerate(
        [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    )
)
PARTS = """*PART
solid
         1         1         1
*SECTION_SOLID
         1         1
*MAT_FU_CHANG_FOAM
         1   5.0e-8    1.0e-4       0.0     1.0e3       0.0       0.1         1
       0.0       0.0       0.0       0.0         0       0.0       0.0      0.95
*DEFINE_CURVE_TITLE
foam loading
         1
0.0, 0.0
0.5, 1.9e-5
0.85, 6.2e-5
"""


def _deck(tmp_path, text, name="d.k"):
    p = tmp_path / name
    p.write_text("*KEYWORD\n" + text + "*END\n")
    return p


def test_two_card_solid_and_fu_chang(tmp_path):
    d = read_deck(
        _deck(
            tmp_path,
            NODES + PARTS + "*ELEMENT_SOLID\n       1       1\n"
            "       1       2       3       4       5       6       7       8\n",
        )
    )
    assert d.solid_nodes.tolist() == [[1, 2, 3, 4, 5, 6, 7, 8]]
    m = d.materials[1]
    assert m.keyword == "MAT_FU_CHANG_FOAM" and m.values["tbid"] == 1 and m.values["hu"] == 0.95
    assert m.values["d0"] == 0.0  # optional cards 3-4 absent: defaults
    assert d.curves[1].title == "foam loading"


def test_two_card_solid_truncated(tmp_path):
    with pytest.raises(DeckError, match=r"d\.k:26: \*ELEMENT_SOLID: truncated: node card missing"):
        read_deck(_deck(tmp_path, NODES + PARTS + "*ELEMENT_SOLID\n       1       1\n"))


def test_fu_chang_needs_its_table(tmp_path):
    """The analytic form (TBID blank) is not read; the table form is (tests/unit/test_solve_fu_chang.py)."""
    bad = PARTS.replace("       0.1         1\n", "       0.1         0\n")
    with pytest.raises(DeckError, match=r"d\.k:17: \*MAT_FU_CHANG_FOAM: TBID is blank: only the tabulated"):
        read_deck(_deck(tmp_path, NODES + bad))


def test_shell_thickness_cards(tmp_path):
    text = (
        NODES
        + """*PART
skin
         1         1         1
*SECTION_SHELL
         1
       1.0       1.0       1.0       1.0
*MAT_ELASTIC
         1   7.85e-6     210.0       0.3
*ELEMENT_SHELL_THICKNESS
       1       1       1       2       3       4
             0.5             0.5             0.6
"""
    )
    d = read_deck(_deck(tmp_path, text))
    np.testing.assert_array_equal(d.shell_thickness, [[0.5, 0.5, 0.6, np.nan]])


def test_include_format_suffix(tmp_path):
    long_nodes = "*KEYWORD\n*NODE\n" + f"{7:20d}{1.5:20.6f}{2.5:20.6f}{3.5:20.6f}\n*END\n"
    (tmp_path / "long.k").write_text(long_nodes)
    i10 = "*KEYWORD\n*NODE\n" + f"{123456789:10d}{1.0:16.3f}{2.0:16.3f}{3.0:16.3f}\n*END\n"
    (tmp_path / "i10.k").write_text(i10)
    d = read_deck(_deck(tmp_path, "*INCLUDE +\nlong.k\n*INCLUDE %\ni10.k\n"))
    assert d.node_id.tolist() == [7, 123456789]
    assert d.node_xyz.tolist() == [[1.5, 2.5, 3.5], [1.0, 2.0, 3.0]]


def test_unit_scaled_curve_needs_known_use(tmp_path):
    (tmp_path / "c.k").write_text("*KEYWORD\n*DEFINE_CURVE\n         5\n0,0\n1,1\n*END\n")
    main = "*INCLUDE_TRANSFORM\nc.k\n\n\n    1000.0    1000.0       1.0\n\n"
    with pytest.raises(
        DeckError, match=r"curve 5 comes from a file with unit factors but no supported keyword"
    ):
        read_deck(_deck(tmp_path, main))


def test_material_by_number_and_name_alike(tmp_path):
    a = read_deck(_deck(tmp_path, "*MAT_001\n         1   7.85e-6     210.0       0.3\n", "a.k"))
    b = read_deck(_deck(tmp_path, "*MAT_ELASTIC\n         1   7.85e-6     210.0       0.3\n", "b.k"))
    c = read_deck(_deck(tmp_path, "*MAT_1_TITLE\nsteel\n         1   7.85e-6     210.0       0.3\n", "c.k"))
    assert a.materials[1].values == b.materials[1].values == c.materials[1].values
    assert c.materials[1].title == "steel"


def test_zero_means_default_where_the_manual_says_so(tmp_path):
    d = read_deck(
        _deck(
            tmp_path,
            "*DEFINE_CURVE\n         1         0       0.0       0.0       1.0\n0,0\n1,2\n"
            "*HOURGLASS\n         1         4       0.0\n",
        )
    )
    np.testing.assert_array_equal(d.curves[1].x, [1.0, 2.0])  # SFA 0 -> 1, OFFA 1
    np.testing.assert_array_equal(d.curves[1].y, [0.0, 2.0])  # SFO 0 -> 1
    assert d.hourglass[1].values["qm"] == 0.1


def test_builder_docstring_example(tmp_path, monkeypatch):
    """The builder example in pedcert.deck.model's docstring runs and reads back."""
    import pedcert.deck.model as model

    src = model.__doc__.split("::", 1)[1].split("\n\n``Deck.add", 1)[0]
    code = "\n".join(line[4:] for line in src.strip("\n").splitlines())
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "model-docstring", "exec"), {})
    d = read_deck(tmp_path / "impactor.k")
    assert d.sensors() == {"HC": 3} and len(d.shell_id) == 1 and d.curves[1].y.tolist() == [0.0, 2.0]


def test_line_numbers_in_two_card_forms(tmp_path):
    """Errors in the second card of a 2-card solid or a thickness card name that card's line."""
    text = (
        NODES
        + PARTS
        + (
            "*ELEMENT_SOLID\n       1       1\n$ comment\n       1       2       3       4       5"
            "       6       7     x.y\n"
        )
    )
    with pytest.raises(DeckError, match=r"d\.k:28: \*ELEMENT_SOLID: field N8: expected an integer"):
        read_deck(_deck(tmp_path, text))
