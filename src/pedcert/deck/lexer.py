"""Lines -> keyword blocks, with file and line numbers kept for every card.

A block is a keyword line (``*`` in column 1) and the lines up to the next keyword line.
Comment lines (``$`` in column 1) stay in the block and are skipped by the card readers, so
line numbers need no bookkeeping. The keyword line's format suffix (``+`` long, ``%`` I10,
``-`` standard) and arguments (``*KEYWORD LONG=Y``) are split off here.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

from pedcert.deck.errors import DeckError

#: Field-width formats: standard (8/10/16 wide), I10 (fields under 10 widened to 10), long (20).
FORMATS = ("std", "i10", "long")
_SUFFIX = {"+": "long", "%": "i10", "-": "std"}


@dataclass
class Block:
    keyword: str  # upper case, without '*' and format suffix
    args: list[str]  # further tokens on the keyword line
    suffix: str | None  # "long" / "i10" / "std" if the keyword line forces a format
    file: str
    line: int  # 1-based line number of the keyword line
    lines: list[str]  # the lines after it, comments included
    linenos: list[int] | None = None  # line numbers of ``lines`` if not consecutive (sub-blocks)

    def line_of(self, i: int) -> int:
        return self.linenos[i] if self.linenos is not None else self.line + 1 + i

    def cards(self) -> list[tuple[int, str]]:
        """(line number, text) of the data lines (comments dropped, trailing blanks kept)."""
        return [(self.line_of(i), t) for i, t in enumerate(self.lines) if t[:1] != "$"]

    def sub(self, pairs: list[tuple[int, str]]) -> Block:
        """A block of selected (index, text) lines of this one, keeping their line numbers."""
        return Block(
            self.keyword,
            self.args,
            self.suffix,
            self.file,
            self.line,
            [t for _, t in pairs],
            [self.line_of(i) for i, _ in pairs],
        )


def read_text(path: Path) -> str:
    try:
        data = path.read_bytes()
    except OSError as e:
        raise DeckError(f"cannot read file: {e.strerror}", file=str(path)) from None
    # latin-1 maps every byte; non-ASCII in numeric fields is rejected by the field readers.
    return data.decode("latin-1")


def split_keyword_line(text: str, file: str, line: int) -> tuple[str, list[str], str | None]:
    toks = text[1:].split()
    if not toks:
        raise DeckError("empty keyword line ('*' with no name)", file=file, line=line)
    name, rest = toks[0].upper(), toks[1:]
    suffix = None
    if name[-1:] in _SUFFIX:
        suffix = _SUFFIX[name[-1]]
        name = name[:-1]
    args = []
    for t in rest:
        if t in _SUFFIX:
            suffix = _SUFFIX[t]
        else:
            args.append(t)
    if not name or not all(c.isalnum() or c in "_-" for c in name):
        raise DeckError(f"malformed keyword name {toks[0]!r}", file=file, line=line)
    return name, args, suffix


def lex(path: Path) -> list[Block]:
    text = read_text(path)
    lines = text.splitlines()
    file = str(path)
    starts = [i for i, t in enumerate(lines) if t[:1] == "*"]
    blocks = []
    if starts:
        junk = [i for i in range(starts[0]) if lines[i].strip() and lines[i][:1] != "$"]
        if junk:
            raise DeckError(
                f"data line before the first keyword: {lines[junk[0]].strip()[:30]!r}",
                file=file,
                line=junk[0] + 1,
            )
    elif any(t.strip() and t[:1] != "$" for t in lines):
        raise DeckError(
            "no keyword ('*' in column 1) found; is this an LS-DYNA keyword file?", file=file, line=1
        )
    # A file cut in the middle of a card: its last line is data without a newline and no *END
    # closes the deck (an editor's file ends with a newline; a truncated copy need not).
    if (
        text
        and not text.endswith(("\n", "\r"))
        and lines
        and lines[-1][:1] not in ("*", "$")
        and lines[-1].strip()
    ):
        if not any(lines[i][1:].split()[:1] and lines[i][1:].split()[0].upper() == "END" for i in starts):
            raise DeckError(
                "truncated: the last line ends mid-card (no newline, no *END)", file=file, line=len(lines)
            )
    starts.append(len(lines))
    for a, b in itertools.pairwise(starts):
        name, args, suffix = split_keyword_line(lines[a], file, a + 1)
        blocks.append(Block(name, args, suffix, file, a + 1, lines[a + 1 : b]))
    return blocks
