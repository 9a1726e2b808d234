"""ASCII ``rcforc``: resultant contact forces, one line per interface side and state.

Layout (LS-DYNA's)::

      slave           1 time 1.00000E-01  x -1.23450E+00  y  0.00000E+00  z  2.50000E-01 mass  0.00000E+00
      master          1 time 1.00000E-01  x  1.23450E+00  y  0.00000E+00  z -2.50000E-01 mass  0.00000E+00

optionally followed by ``mx my mz`` moments and ``tied``/``tied area`` counts. Every value
follows its label, so a line is cut at the labels (a value can touch its label, as in
``x-1.23450E+00``), never split on whitespace. A state is the run of lines until the first
(side, ID) pair repeats; a last state with fewer lines than the first is dropped and reported.
Lines ``interface number, N, is single surface-resultants are undefined`` are skipped.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pedcert.results.errors import ResultsInputError
from pedcert.results.lsdyna.numbers import (
    OK,
    Flag,
    TextFile,
    format_block,
    format_e,
    header_text,
    legend_lines,
    parse_fortran_float,
    read_legend,
    refuse_damaged,
    write_header,
)

SIDES = ("slave", "master")
_LINE = re.compile(
    r"""^\s*(?P<side>master|slave)\s*(?P<id>-?\d+)\s*time(?P<time>.*?)
    \bx\b(?P<x>.*?)\by\b(?P<y>.*?)\bz\b(?P<z>.*?)\bmass\b(?P<mass>.*?)
    (?:\bmx\b(?P<mx>.*?)\bmy\b(?P<my>.*?)\bmz\b(?P<mz>.*?))?
    (?:\btied\b.*)?$""",
    re.VERBOSE,
)
_VALUE_FIELDS = ("time", "x", "y", "z", "mass")


@dataclass
class Rcforc:
    """Contact resultants in the file's units; entry k is (``ids[k]``, ``sides[k]``)."""

    ids: np.ndarray  # (m,) contact interface IDs
    sides: list[str]  # (m,) "slave" or "master"
    time: np.ndarray  # (ns,)
    force: np.ndarray  # (ns, m, 3) x, y, z force
    mass: np.ndarray  # (ns, m) nodal mass in contact
    moment: np.ndarray | None = None  # (ns, m, 3), when written
    title: str = "pedcert"
    version: str = "ls-dyna (pedcert writer)"
    legend: dict[int, str] = field(default_factory=dict)
    path: Path | None = None
    notes: list[str] = field(default_factory=list)
    flags: list[Flag] = field(default_factory=list)

    def index(self, interface_id: int, side: str) -> int:
        for k, (i, s) in enumerate(zip(self.ids, self.sides, strict=True)):
            if int(i) == interface_id and s == side:
                return k
        raise KeyError((interface_id, side))


def read_rcforc(path: Path) -> Rcforc:
    """Read an ASCII rcforc. A truncated last state is dropped and reported in ``notes``."""
    tf = TextFile.read(path)
    path, lines = tf.path, tf.lines
    title, version = header_text(lines)
    legend = read_legend(lines)
    notes: list[str] = []

    rows: list[tuple[int, re.Match]] = []
    for k, ln in enumerate(lines):
        s = ln.lstrip()
        if not (s.startswith("master") or s.startswith("slave")):
            if k > 1:
                refuse_damaged(path, k, ln, "resultant-force")
            continue
        m = _LINE.match(ln)
        if m is None:
            if k == len(lines) - 1:
                notes.append(f"{path.name}: last line ({k + 1}) is cut short; ignored")
                break
            raise ResultsInputError(path, f"line {k + 1}: not a resultant-force line: {ln.strip()[:60]!r}")
        rows.append((k, m))
    if not rows:
        raise ResultsInputError(path, "no 'master'/'slave' force line found (is this an ASCII rcforc?)")

    keys = [(m.group("side"), int(m.group("id"))) for _, m in rows]
    n_entry = keys.index(keys[0], 1) if keys.count(keys[0]) > 1 else len(keys)
    n_full, rest = divmod(len(rows), n_entry)
    if rest:
        t_last = rows[n_full * n_entry][1].group("time").strip()
        notes.append(
            f"{path.name}: last state (t={t_last}, line {rows[n_full * n_entry][0] + 1}) is truncated "
            f"({rest} of {n_entry} lines); dropped"
        )
        rows = rows[: n_full * n_entry]
    if n_full == 0:
        raise ResultsInputError(path, "no complete state")
    for s in range(1, n_full):
        got = keys[s * n_entry : (s + 1) * n_entry]
        if got != keys[:n_entry]:
            k = rows[s * n_entry][0]
            raise ResultsInputError(path, f"line {k + 1}: interfaces or their order change between states")

    has_moment = rows[0][1].group("mx") is not None
    names = _VALUE_FIELDS + (("mx", "my", "mz") if has_moment else ())
    values = np.empty((len(rows), len(names)))
    flags: list[Flag] = []
    for r, (k, m) in enumerate(rows):
        for c, name in enumerate(names):
            text = m.group(name)
            if text is None:
                raise ResultsInputError(path, f"line {k + 1}: moments missing on this line")
            v, status = parse_fortran_float(text)
            if status != OK:
                if status == "bad":
                    raise ResultsInputError(
                        path, f"line {k + 1}, field {name}: {text.strip()!r} is not a number"
                    )
                if name == "time":
                    raise ResultsInputError(path, f"line {k + 1}: state time is not a number")
                flags.append(Flag(k + 1, name, int(m.group("id")), float(values[r, 0]), status))
            values[r, c] = v
    values = values.reshape(n_full, n_entry, len(names))
    time = values[:, 0, 0].copy()
    return Rcforc(
        ids=np.array([i for _, i in keys[:n_entry]], dtype=np.int64),
        sides=[s for s, _ in keys[:n_entry]],
        time=time,
        force=values[:, :, 1:4].copy(),
        mass=values[:, :, 4].copy(),
        moment=values[:, :, 5:8].copy() if has_moment else None,
        title=title,
        version=version,
        legend=legend,
        path=path,
        notes=notes,
        flags=flags,
    )


def write_rcforc(path: Path, data: Rcforc) -> None:
    """Write ``data`` in LS-DYNA's rcforc layout (NaN is written as an overflow field)."""

    def e(v):
        return format_e(v, 12, 5)

    with open(path, "w", encoding="latin-1", newline="\n") as fh:
        write_header(fh, data.title, data.version)
        fh.write("\n".join(legend_lines(data.legend)) + "\n")
        bad = [s for s in data.sides if s not in SIDES]
        if bad:
            raise ValueError(f"rcforc side must be 'slave' or 'master', got {bad[0]!r}")
        heads = [f"  {side:6s}{int(iid):11d} time" for iid, side in zip(data.ids, data.sides, strict=True)]
        labels = ("  x ", "  y ", "  z ", " mass ") + (
            ("  mx ", "  my ", "  mz ") if data.moment is not None else ()
        )
        for s in range(len(data.time)):
            cols = [data.force[s, :, 0], data.force[s, :, 1], data.force[s, :, 2], data.mass[s]]
            if data.moment is not None:
                cols += [data.moment[s, :, 0], data.moment[s, :, 1], data.moment[s, :, 2]]
            fields = [format_block(c[:, None], 12, 5) for c in cols]
            t = e(data.time[s])
            for k, head in enumerate(heads):
                fh.write(head + t + "".join(lab + f[k] for lab, f in zip(labels, fields, strict=True)) + "\n")
