"""Issue 20, findings 4, 6, 8, 14: expression bombs, include fan-out, truncated decks, foreign includes."""

from __future__ import annotations

import time

import pytest

from pedcert.deck import DeckError, read_deck

HEAD = "*KEYWORD\n*PARAMETER_EXPRESSION\n"


@pytest.mark.parametrize(
    ("expr", "message"),
    [
        ("9**9**9", "beyond the limit 1e\\+100"),
        ("10**1000000", "beyond the limit 1e\\+100"),
        ("1e308*10", "beyond the limit 1e\\+100"),
        ("2**400", "beyond the limit 1e\\+100"),
        ("+".join(["1"] * 600), "more than 500 operations"),
    ],
)
def test_expression_bombs_are_refused_quickly_with_file_and_line(tmp_path, expr, message):
    """Finding 4: 9**9**9 hung (Python integer power); 10**1000000 ended in an OverflowError
    traceback. Expressions are evaluated in double precision with a magnitude and size bound."""
    p = tmp_path / "bomb.k"
    p.write_text(HEAD + f"R BIG     {expr}\n*END\n")
    t0 = time.perf_counter()
    with pytest.raises(DeckError, match=message) as err:
        read_deck(p)
    assert time.perf_counter() - t0 < 2.0
    assert f"{p}:3" in str(err.value)


def test_integer_parameter_expression_out_of_int64_is_refused(tmp_path):
    p = tmp_path / "i.k"
    p.write_text(HEAD + "I BIG     1e30\n*END\n")
    with pytest.raises(DeckError, match="not an integer in range"):
        read_deck(p)


def test_ordinary_expressions_unchanged(tmp_path):
    p = tmp_path / "ok.k"
    p.write_text(HEAD + "R A       2**0.5*3\nI N       7/2+int(2.5)\nR B       &A*1e20\n*END\n")
    d = read_deck(p)
    assert d is not None


def test_include_fan_out_is_refused_quickly(tmp_path):
    """Finding 6: 19 files each including the next twice is 2^18 reads (over a minute); refused
    after MAX_INCLUDE_READS file reads with the limit named."""
    from pedcert.deck.reader import MAX_INCLUDE_READS

    for k in range(19):
        body = "*KEYWORD\n" + (f"*INCLUDE\nf{k + 1}.k\n" * 2 if k < 18 else "") + "*END\n"
        (tmp_path / f"f{k}.k").write_text(body)
    t0 = time.perf_counter()
    with pytest.raises(DeckError, match=f"more than {MAX_INCLUDE_READS} include file reads"):
        read_deck(tmp_path / "f0.k")
    assert time.perf_counter() - t0 < 10.0


def test_deep_include_chain_is_an_error_not_a_recursion_traceback(tmp_path):
    from pedcert.deck.reader import MAX_INCLUDE_DEPTH

    n = 400
    for k in range(n):
        body = "*KEYWORD\n" + (f"*INCLUDE\nf{k + 1}.k\n" if k < n - 1 else "") + "*END\n"
        (tmp_path / f"f{k}.k").write_text(body)
    with pytest.raises(DeckError, match=f"includes nested deeper than {MAX_INCLUDE_DEPTH}"):
        read_deck(tmp_path / "f0.k")


NODE_DECK = "*KEYWORD\n*NODE\n       1             0.0             0.0             0.0\n"


def test_deck_cut_mid_card_is_an_error(tmp_path):
    """Finding 8: a deck cut in the middle of a card (no *END, last line without newline)."""
    p = tmp_path / "cut.k"
    p.write_text(NODE_DECK + "       2             1.0          ")
    with pytest.raises(
        DeckError, match=r"truncated: the last line ends mid-card \(no newline, no \*END\)"
    ) as e:
        read_deck(p)
    assert f"{p}:4" in str(e.value)


def test_deck_without_end_but_complete_lines_reads(tmp_path):
    p = tmp_path / "ok.k"
    p.write_text(NODE_DECK)
    assert read_deck(p).node_id.tolist() == [1]


@pytest.mark.parametrize("text", ["", "\n\n", "$ only a comment\n"])
def test_empty_deck_is_an_error(tmp_path, text):
    """Finding 8: an empty file read as an empty deck."""
    p = tmp_path / "empty.k"
    p.write_text(text)
    with pytest.raises(DeckError, match="no keywords: an empty deck"):
        read_deck(p)


def test_solve_refuses_a_deck_without_nodes(tmp_path):
    from typer.testing import CliRunner

    from pedcert.cli import app

    p = tmp_path / "nothing.k"
    p.write_text("*KEYWORD\n*CONTROL_TERMINATION\n       1.0\n*END\n")
    res = CliRunner().invoke(app, ["solve", str(p), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2, res.output
    assert "has no *NODE" in res.output and "Traceback" not in res.output


@pytest.mark.parametrize("cards", ["*INCLUDE\n\n", "*INCLUDE\n"])
def test_blank_include_name_is_an_error(tmp_path, cards):
    """Finding 8: *INCLUDE with a blank (or missing) file card was silently ignored."""
    p = tmp_path / "m.k"
    p.write_text(NODE_DECK + cards + "*END\n")
    with pytest.raises(DeckError, match=r"\*INCLUDE: file name card is (blank|missing)"):
        read_deck(p)


def _foreign(tmp_path, text):
    deck, lib = tmp_path / "deck", tmp_path / "lib"
    deck.mkdir()
    lib.mkdir()
    (lib / "shared.k").write_text(text)
    m = deck / "m.k"
    m.write_text(NODE_DECK + f"*INCLUDE\n{lib / 'shared.k'}\n*END\n")
    return m


@pytest.mark.parametrize(
    "text",
    [
        "SECRET-TOKEN-42 root:x:0:0\n",
        "*KEYWORD\n*NODE\n       2 SECRET-TOKEN-42             0.0             0.0\n",
        "*SECRET_TOKEN_42\n 1\n",
    ],
)
def test_error_in_a_foreign_include_does_not_echo_its_content(tmp_path, text):
    """Finding 14: an include outside the deck's folder is followed, but an error in it names file
    and line only, never its text."""
    m = _foreign(tmp_path, text)
    with pytest.raises(DeckError) as e:
        read_deck(m)
    msg = str(e.value)
    assert str(tmp_path / "lib" / "shared.k") in msg
    assert "SECRET" not in msg and "root:x" not in msg
    assert "outside the deck's folder" in msg


def test_foreign_include_is_still_followed(tmp_path):
    m = _foreign(
        tmp_path, "*KEYWORD\n*NODE\n       2             1.0             0.0             0.0\n*END\n"
    )
    assert read_deck(m).node_id.tolist() == [1, 2]


def test_error_in_own_tree_still_shows_the_text(tmp_path):
    p = tmp_path / "m.k"
    p.write_text("*KEYWORD\n*NODE\n       2 BADVALUE             0.0             0.0\n*END\n")
    with pytest.raises(DeckError, match="BADVALUE"):
        read_deck(p)
