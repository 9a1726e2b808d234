"""Fortran number forms in LS-DYNA ASCII output, and the shared text helpers of the readers.

LS-DYNA writes reals with Fortran edit descriptors, so a reader meets more than Python's
``float()`` accepts (REFERENCES.md §4):

- ``1.5D2`` / ``1.5d+02``: double-precision exponent letter;
- ``1.0-3`` / ``-1.2345+100``: exponent without a letter (Fortran drops the ``E`` when a
  three-digit exponent does not fit the field);
- ``*******``: the value did not fit its field at all. It is read as NaN and *flagged*, so a
  caller can refuse it where it matters instead of silently using it.

Fixed-width fields are sliced by column, never split on whitespace: a negative number can
fill its field and touch the previous one.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

_FORTRAN_REAL = re.compile(
    r"""^\s*
    (?P<mant>[+-]?(?:\d+\.?\d*|\.\d+))
    (?:(?:[EeDdQq](?P<exp1>[+-]?\d+))|(?P<exp2>[+-]\d+))?
    \s*$""",
    re.VERBOSE,
)

OK, OVERFLOW, NOT_FINITE, BAD = "ok", "overflow", "not finite", "bad"


@dataclass(frozen=True)
class Flag:
    """One field that did not hold a usable number: where it was and why."""

    line: int  # 1-based line number in the file
    field: str  # e.g. "z-coor"
    entity: int | None  # node, interface or part ID, when the line has one
    time: float | None  # state time in file units, when known
    status: str  # OVERFLOW or NOT_FINITE

    def describe(self) -> str:
        where = f"line {self.line}, field {self.field}"
        if self.entity is not None:
            where += f" of {self.entity}"
        if self.time is not None:
            where += f" at t={self.time:g}"
        what = "'*****' (value too large for its field)" if self.status == OVERFLOW else "NaN/Inf"
        return f"{where}: {what}"


def parse_fortran_float(text: str) -> tuple[float, str]:
    """One field -> (value, status). status is OK, OVERFLOW (all '*'), NOT_FINITE or BAD."""
    s = text.strip()
    if not s:
        return float("nan"), BAD
    if set(s) == {"*"}:
        return float("nan"), OVERFLOW
    m = _FORTRAN_REAL.match(s)
    if m is None:
        low = s.lower().lstrip("+-")
        if low in ("nan", "inf", "infinity"):
            return float("nan"), NOT_FINITE
        return float("nan"), BAD
    exp = m.group("exp1") or m.group("exp2")
    value = float(m.group("mant") + ("e" + exp if exp else ""))
    if not np.isfinite(value):
        return float("nan"), NOT_FINITE
    return value, OK


def parse_column(fields: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """Many fields of one column -> (values, status array). Vectorised fast path, exact fallback."""
    arr = np.asarray(fields, dtype=str)
    try:
        values = arr.astype(np.float64)
        status = np.full(values.shape, OK, dtype=object)
        bad = ~np.isfinite(values)
        if bad.any():
            values[bad] = np.nan
            status[bad] = NOT_FINITE
        return values, status
    except ValueError:
        pass
    values = np.empty(len(fields))
    status = np.empty(len(fields), dtype=object)
    for i, f in enumerate(fields):
        values[i], status[i] = parse_fortran_float(f)
    return values, status


def format_e(value: float, width: int, decimals: int) -> str:
    """C/Fortran ``%width.decimalsE``; a value that is not finite is written as overflow '*'."""
    if not np.isfinite(value):
        return "*" * width
    text = f"{value:{width}.{decimals}E}"
    if len(text) > width:  # three-digit exponent: drop the letter, as Fortran does
        text = text.replace("E", "")
    return text if len(text) <= width else "*" * width


def format_block(values: np.ndarray, width: int, decimals: int) -> list[str]:
    """Rows of ``values`` (m, k) as concatenated ``format_e`` fields: C formatting for the rows
    it prints right, ``format_e`` for rows holding a non-finite value or one too wide for the field."""
    values = np.asarray(values, dtype=float)
    fmt = f"%{width}.{decimals}E" * values.shape[1]
    with np.errstate(divide="ignore"):
        mag = np.abs(values)
        wide = (mag >= 1e100) | ((mag > 0) & (mag < 1e-99))
    longest = 7 + decimals + 4  # sign, digit, point, decimals, E, sign, three exponent digits
    special = ~np.isfinite(values).all(axis=1) | (wide.any(axis=1) if longest > width else False)
    out = [fmt % tuple(row) for row in values.tolist()]
    for r in np.flatnonzero(special):
        out[r] = "".join(format_e(v, width, decimals) for v in values[r])
    return out


def printed(value, width: int, decimals: int) -> np.ndarray:
    """What a field written with ``format_e`` reads back as (NaN where it overflowed)."""
    flat = np.atleast_1d(np.asarray(value, dtype=float)).ravel()
    out = np.array([parse_fortran_float(format_e(v, width, decimals))[0] for v in flat])
    return out.reshape(np.shape(value))


#: pedcert's bound: LS-DYNA's ASCII database lines are at most about 160 characters.
MAX_LINE_CHARS = 1024
_CONTROL = re.compile(r"[\x00-\x08\x0b\x0e-\x1f\x7f-\x9f]")
_E_NUMBER = re.compile(r"\d\.\d+(?:[EeDd][+-]?|[+-])\d")


@dataclass
class TextFile:
    """A file's lines without their newlines, and whether the last line was cut short."""

    path: Path
    lines: list[str]
    last_line_complete: bool

    @classmethod
    def read(cls, path: Path) -> TextFile:
        from pedcert.results.errors import ResultsInputError

        path = Path(path)
        try:
            raw = path.read_bytes()
        except OSError as err:
            raise ResultsInputError(path, f"cannot be read: {err.strerror}") from None
        text = raw.decode("latin-1")
        complete = text.endswith("\n") or not text
        # Control bytes (NUL, ESC, DEL, C1) are never in an ASCII database: a damaged or binary
        # file, refused with the line instead of a parse that skips it and shifts the states.
        bad = _CONTROL.search(text)
        if bad:
            k = text.count("\n", 0, bad.start())
            raise ResultsInputError(
                path,
                f"line {k + 1}: control characters (byte 0x{ord(bad.group()):02x}); a damaged or binary file",
            )
        lines = text.splitlines()
        long = [k for k, n in enumerate(map(len, lines)) if n > MAX_LINE_CHARS]
        if long:
            k = long[0]
            raise ResultsInputError(
                path,
                f"line {k + 1}: {len(lines[k])} characters, longer than {MAX_LINE_CHARS}",
            )
        return cls(path, lines, complete)


def refuse_damaged(path: Path, k: int, line: str, what: str) -> None:
    """Raise for a line a reader does not recognise that carries a number (a data line with
    something in front of it); other unrecognised text (titles, notes) is left alone."""
    from pedcert.results.errors import ResultsInputError

    if _E_NUMBER.search(line):
        raise ResultsInputError(path, f"line {k + 1}: not a {what} line (damaged?): {line.strip()[:40]!r}")


def header_text(lines: list[str]) -> tuple[str, str]:
    """Title (line 1) and the 'ls-dyna ... date ...' line (line 2) of an ASCII database file."""
    title = lines[0][1:].rstrip() if lines else ""
    version = lines[1].strip() if len(lines) > 1 else ""
    return title, version


def write_header(fh, title: str, version: str) -> None:
    """Line 1: one space and the title (72 characters); line 2: the solver/version line."""
    fh.write(f" {title[:72]}\n")
    fh.write(f"{'':25s}{version}\n")


def legend_lines(legend: dict[int, str]) -> list[str]:
    """The {BEGIN LEGEND} block LS-DYNA writes for titled entities (ID in 9 columns, 5 blanks)."""
    if not legend:
        return ["", ""]
    out = ["", "{BEGIN LEGEND}", " Entity #        Title"]
    out += [f"{i:9d}     {t[:80]}" for i, t in legend.items()]
    out += ["{END LEGEND}"]
    return out


def read_legend(lines: list[str]) -> dict[int, str]:
    """Entity titles from a {BEGIN LEGEND} ... {END LEGEND} block (empty if there is none)."""
    legend: dict[int, str] = {}
    inside = False
    for ln in lines[:10000]:
        s = ln.strip()
        if s.startswith("{BEGIN LEGEND"):
            inside = True
            continue
        if s.startswith("{END LEGEND"):
            break
        if inside and s and not s.startswith("Entity"):
            head = ln[:9].strip()
            if head.lstrip("-").isdigit():
                legend[int(head)] = ln[14:].rstrip()
    return legend
