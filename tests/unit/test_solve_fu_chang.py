"""`pedcert solve` reads *MAT_FU_CHANG_FOAM (MAT_083) in the thesis's form (issue 21): TBID a
*DEFINE_TABLE of loading curves by strain rate, TBID < 0 its first curve the unloading curve,
_LOG_LOG_INTERPOLATION; fields the kernel cannot honour are refused with file, line and field."""

from __future__ import annotations

import pytest

from pedcert.deck import DeckError, read_deck, write_deck
from pedcert.fe.materials import FuChang, MaterialTable
from pedcert.solve import compile_deck

HEAD = """*KEYWORD
*CONTROL_TERMINATION
       1.0
*NODE
       1             0.0             0.0             0.0
       2            10.0             0.0             0.0
       3            10.0            10.0             0.0
       4             0.0            10.0             0.0
       5             0.0             0.0            10.0
       6            10.0             0.0            10.0
       7            10.0            10.0            10.0
       8             0.0            10.0            10.0
*PART
foam
         1         1         1
*SECTION_SOLID
         1         2
*ELEMENT_SOLID
       1       1       1       2       3       4       5       6       7       8
"""
MAT = """*MAT_FU_CHANG_FOAM_LOG_LOG_INTERPOLATION_TITLE
gv bumper foam
         1    7.0e-8    2.0e-3       0.0     1.0e3       0.0       0.0        -5
       0.0       1.0       0.0       0.0         0       0.0       0.0       0.0
"""
TABLE = """*DEFINE_TABLE
         5
                 0.0                  11
               0.001                  12
                 1.0                  13
"""
LOAD = ((0.0, 0.0), (0.1, 2.0e-4), (0.5, 3.0e-4), (0.8, 1.2e-3))
UNLOAD = ((0.0, 0.0), (0.3, 1.0e-5), (0.6, 5.0e-5), (0.8, 1.2e-3))


def _curve(lcid: int, points) -> str:
    return f"*DEFINE_CURVE\n{lcid:10d}\n" + "".join(f"{x!r:>20}{y!r:>20}\n" for x, y in points)


CURVES = _curve(11, UNLOAD) + _curve(12, LOAD) + _curve(13, LOAD)


F0 = "       0.0"  # a 10-wide zero field
AT_MAT = r"d\.k:21: \*MAT_FU_CHANG_FOAM_LOG_LOG_INTERPOLATION_TITLE: "  # the record's first line (title)


def _deck(tmp_path, text):
    p = tmp_path / "d.k"
    p.write_text(text + "*END\n")
    return p


def _material(model) -> FuChang:
    return next(s for s in model.stages if isinstance(s, MaterialTable)).materials[0]


def test_thesis_form_table_reads_and_compiles(tmp_path):
    """One unloading curve (rate 0, TBID < 0) and two equivalent loading curves, log-log."""
    d = read_deck(_deck(tmp_path, HEAD + MAT + TABLE + CURVES))
    assert d.tables[5].rows[1] == {"value": 0.001, "lcid": 12}
    model, _ = compile_deck(d)
    m = _material(model)
    assert m == FuChang(
        rho=7e-8, e=2e-3, table=((0.001, LOAD), (1.0, LOAD)), unloading=UNLOAD, log_log=True, tc=1e3, sflag=1
    )
    # the written deck reads back to the same material
    again, _ = compile_deck(read_deck(write_deck(d, tmp_path / "w.k")))
    assert _material(again) == m


def test_older_table_form_takes_the_curves_that_follow(tmp_path):
    """Rows without LCID: the next *DEFINE_CURVEs are the table's curves, in order."""
    table = TABLE.replace("                  11", "").replace("                  12", "")
    table = table.replace("                  13", "")
    d = read_deck(_deck(tmp_path, HEAD + MAT + table + CURVES))
    assert [r["lcid"] for r in d.tables[5].rows] == [11, 12, 13]
    m = _material(compile_deck(d)[0])
    assert m.unloading == UNLOAD and m.table == ((0.001, LOAD), (1.0, LOAD))


def test_older_table_form_refuses_a_keyword_between_the_table_and_its_curves(tmp_path):
    table = TABLE.replace("                  11", "").replace("                  12", "")
    table = table.replace("                  13", "")
    with pytest.raises(
        DeckError,
        match=r"d\.k:25: \*DEFINE_TABLE: table 5: its rows give no LCID, so the next 3 keyword\(s\) must be "
        r"its \*DEFINE_CURVEs, found \*SECTION_SHELL",
    ):
        read_deck(_deck(tmp_path, HEAD + MAT + table + "*SECTION_SHELL\n         9\n       1.0\n" + CURVES))


@pytest.mark.parametrize(
    ("old", "new", "needle"),
    [
        (F0 + F0 + "        -5", F0 + "       0.1        -5", "DAMP=0.1 is not supported"),
        (F0 + F0 + "        -5", "       1.0" + F0 + "        -5", "FAIL=1.0 is not supported"),
        ("0" + F0 + F0 + F0 + "\n", "0" + F0 + F0 + "       0.5\n", "HU=0.5 is not"),
        (F0 + "       1.0" + F0 + F0, F0 + "       1.0" + F0 + "       1.0", "TFLAG=1.0 is not"),
        (F0 + "       1.0" + F0 + F0, F0 + "       1.0" + "       3.0" + F0, "RFLAG=3 is not"),
        ("    2.0e-3", F0, "E=0.0 must be > 0"),
    ],
)
def test_a_field_the_kernel_cannot_honour_is_refused_with_file_line_and_field(tmp_path, old, new, needle):
    assert MAT.count(old) >= 1
    d = read_deck(_deck(tmp_path, HEAD + MAT.replace(old, new, 1) + TABLE + CURVES))
    with pytest.raises(DeckError, match=AT_MAT + needle):
        compile_deck(d)


def test_table_rates_must_increase(tmp_path):
    bad = TABLE.replace("               0.001", "                 2.0")
    d = read_deck(_deck(tmp_path, HEAD + MAT + bad + CURVES))
    with pytest.raises(DeckError, match=r"d\.k:25: \*DEFINE_TABLE: table 5: strain rates \(VALUE\) must"):
        compile_deck(d)


def test_table_id_shared_with_a_curve_is_refused(tmp_path):
    with pytest.raises(DeckError, match=r"d\.k:25: \*DEFINE_TABLE: table 5 has the id of curve 5"):
        read_deck(_deck(tmp_path, HEAD + MAT + TABLE + CURVES + _curve(5, LOAD)))


def test_missing_table_is_refused_at_the_material(tmp_path):
    with pytest.raises(DeckError, match=AT_MAT + "TBID refers to table or curve -?5, which is not defined"):
        read_deck(_deck(tmp_path, HEAD + MAT + CURVES))


def test_a_single_curve_tbid_is_one_rate_free_loading_curve(tmp_path):
    mat = MAT.replace("        -5\n", "        12\n").replace("LOG_LOG_INTERPOLATION_", "")
    m = _material(compile_deck(read_deck(_deck(tmp_path, HEAD + mat + CURVES)))[0])
    assert m.table == ((0.0, LOAD),) and m.unloading is None and not m.log_log


def test_fu_chang_on_shells_is_refused(tmp_path):
    text = HEAD.replace("*SECTION_SOLID\n         1         2\n", "*SECTION_SHELL\n         1\n       1.0\n")
    text = text.replace(
        "*ELEMENT_SOLID\n       1       1       1       2       3       4       5       6       7       8\n",
        "*ELEMENT_SHELL\n       1       1       1       2       3       4\n",
    )
    d = read_deck(_deck(tmp_path, text + MAT + TABLE + CURVES))
    with pytest.raises(DeckError, match=r"part 1: \*MAT_FU_CHANG_FOAM needs solid elements"):
        compile_deck(d)
