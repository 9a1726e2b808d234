"""Seeded mutations of valid decks: the reader returns a model or raises DeckError, nothing else.

Mutations: truncation, deleted/duplicated/swapped lines, garbage in a field, random bytes,
mangled keyword lines. A model that reads must also inspect and survive write -> read.
"""

from __future__ import annotations

import random
import time

import pytest

from pedcert.deck import DeckError, read_deck, write_deck
from pedcert.deck.inspect import inspect_deck
from tests.unit.deck_samples import render

GARBAGE = [
    "abc",
    "1.2.3",
    "&nope",
    "-&",
    ",,,,,,,,,,,",
    "nan",
    "1e999",
    "99999999",
    "-1",
    "*",
    "$",
    "\t",
    "1D",
    "+",
    "é",
    "\x00",
    "9" * 30,
    "0",
]


def _mutate(rng: random.Random, text: str) -> str:
    lines = text.split("\n")
    op = rng.randrange(8)
    i = rng.randrange(len(lines))
    if op == 0:  # truncate anywhere
        return text[: rng.randrange(len(text))]
    if op == 1:
        del lines[i]
    elif op == 2:
        lines.insert(i, lines[rng.randrange(len(lines))])
    elif op == 3:
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    elif op == 4:  # garbage into a field position
        ln = lines[i].ljust(80)
        k = rng.randrange(0, 80, 8)
        g = rng.choice(GARBAGE)
        lines[i] = (ln[:k] + g.rjust(8) + ln[k + 8 :]).rstrip()
    elif op == 5:  # random bytes
        b = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 12))).decode("latin-1")
        k = rng.randrange(len(lines[i]) + 1)
        lines[i] = lines[i][:k] + b + lines[i][k:]
    elif op == 6:  # mangle a keyword line
        kws = [n for n, t in enumerate(lines) if t.startswith("*")]
        n = rng.choice(kws)
        lines[n] = lines[n] + rng.choice(["_TITLE", "_ID", "X", " +", "%", "_INERTIA", "_THICKNESS", ""])
    else:  # blank a line
        lines[i] = ""
    return "\n".join(lines)


@pytest.mark.parametrize("fmt", ["std", "free", "long"])
def test_fuzz_reader(tmp_path, fmt):
    rng = random.Random({"std": 1, "free": 2, "long": 3}[fmt])
    base = render(fmt)
    ok = err = 0
    t0 = time.perf_counter()
    for n in range(150):
        text = base
        for _ in range(rng.randrange(1, 4)):
            text = _mutate(rng, text)
        p = tmp_path / f"f{n}.k"
        p.write_bytes(text.encode("latin-1", errors="replace"))
        try:
            d = read_deck(p)
        except DeckError as e:
            assert e.file is not None and "\n" not in str(e)
            err += 1
            continue
        ok += 1
        inspect_deck(d)
        # Written in the standard columns, a value that does not fit its field is rounded to it (issue 21);
        # the written deck then reads back and rewrites itself unchanged.
        # (one extra write, no extra read: the reader's time budget below stays what it was)
        once = read_deck(write_deck(d, tmp_path / f"w{n}.k"))
        write_deck(once, tmp_path / f"v{n}.k")
        assert (tmp_path / f"w{n}.k").read_bytes() == (tmp_path / f"v{n}.k").read_bytes()
    assert time.perf_counter() - t0 < 30
    assert ok > 5 and err > 50, (ok, err)
