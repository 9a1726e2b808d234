"""ASCII ``matsum``: energies, momenta, rigid-body velocities and mass per part and state.

Layout (LS-DYNA's)::

     time =   1.0000E-01
     mat.#=    1             inten=   1.0000E+00     kinen=   2.0000E+00
     x-mom=   0.0000E+00     y-mom=   0.0000E+00     z-mom=   0.0000E+00
     x-rbv=   0.0000E+00     y-rbv=   0.0000E+00     z-rbv=   0.0000E+00
                             hgeng=   0.0000E+00     +mass=   0.0000E+00

Every value follows ``label=``; a line is cut at the labels (values never contain ``=``).
Keys are the binout variable names. A last state with fewer parts than the first, or a
cut last line, is dropped and reported.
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
    format_e,
    header_text,
    legend_lines,
    parse_fortran_float,
    read_legend,
    write_header,
)

#: ASCII label -> binout key.
KEYS = {
    "inten": "internal_energy",
    "kinen": "kinetic_energy",
    "eroded_ie": "eroded_internal_energy",
    "eroded_ke": "eroded_kinetic_energy",
    "x-mom": "x_momentum",
    "y-mom": "y_momentum",
    "z-mom": "z_momentum",
    "x-rbv": "x_rbvelocity",
    "y-rbv": "y_rbvelocity",
    "z-rbv": "z_rbvelocity",
    "hgeng": "hourglass_energy",
    "+mass": "mass",
}
_LABEL = re.compile(r"(?P<label>\+?[A-Za-z][\w.#\-]*)\s*=")
_TIME = re.compile(r"^\s*time\s*=(?P<time>.*)$")


@dataclass
class Matsum:
    """Per-part histories in the file's units: ``channels[key]`` is (ns, np), keys as in binout."""

    ids: np.ndarray  # (np,) part IDs
    time: np.ndarray  # (ns,)
    channels: dict[str, np.ndarray]
    title: str = "pedcert"
    version: str = "ls-dyna (pedcert writer)"
    legend: dict[int, str] = field(default_factory=dict)
    path: Path | None = None
    notes: list[str] = field(default_factory=list)
    flags: list[Flag] = field(default_factory=list)

    def index(self, part_id: int) -> int:
        hit = np.flatnonzero(self.ids == part_id)
        if hit.size == 0:
            raise KeyError(part_id)
        return int(hit[0])


def _pairs(line: str) -> list[tuple[str, str]]:
    marks = list(_LABEL.finditer(line))
    return [
        (m.group("label"), line[m.end() : marks[i + 1].start() if i + 1 < len(marks) else len(line)])
        for i, m in enumerate(marks)
    ]


def read_matsum(path: Path) -> Matsum:
    """Read an ASCII matsum."""
    tf = TextFile.read(path)
    path, lines = tf.path, tf.lines
    title, version = header_text(lines)
    legend = read_legend(lines)
    notes: list[str] = []
    flags: list[Flag] = []
    states: list[tuple[float, int, list[tuple[int, dict[str, float]]]]] = []
    cut = False
    for k, ln in enumerate(lines):
        mt = _TIME.match(ln)
        if mt:
            t, status = parse_fortran_float(mt.group("time"))
            if status != OK:
                if k == len(lines) - 1:
                    cut = True
                    break
                raise ResultsInputError(
                    path, f"line {k + 1}: state time {mt.group('time').strip()!r} is not a number"
                )
            states.append((t, k, []))
            continue
        if not states or "=" not in ln or ln.lstrip().startswith("Maximum"):
            continue
        if k == len(lines) - 1 and not tf.last_line_complete:
            cut = True
            break
        pairs = _pairs(ln)
        head = ln[: _LABEL.search(ln).start()] if pairs else ln
        if head.strip():  # something in front of the first 'label=' (a damaged line)
            raise ResultsInputError(
                path, f"line {k + 1}: not a matsum 'label= value' line: {ln.strip()[:40]!r}"
            )
        parts = states[-1][2]
        for label, text in pairs:
            if label == "mat.#":
                try:
                    parts.append((int(text), {}))
                except ValueError:
                    raise ResultsInputError(
                        path, f"line {k + 1}: part number {text.strip()!r} is not an integer"
                    ) from None
                continue
            if not parts:
                raise ResultsInputError(path, f"line {k + 1}: '{label}=' before any 'mat.#='")
            key = KEYS.get(label, label.lower().replace("-", "_").lstrip("+"))
            v, status = parse_fortran_float(text)
            if status == "bad":
                if k == len(lines) - 1:
                    cut = True
                    continue
                raise ResultsInputError(path, f"line {k + 1}, {label}: {text.strip()!r} is not a number")
            if status != OK:
                flags.append(Flag(k + 1, key, parts[-1][0], states[-1][0], status))
            parts[-1][1][key] = v
    if not states:
        raise ResultsInputError(path, "no 'time =' line found (is this an ASCII matsum?)")
    ref_ids = [p for p, _ in states[0][2]]
    ref_keys = set().union(*[set(d) for _, d in states[0][2]]) if states[0][2] else set()
    last_t, last_line, last_parts = states[-1]
    last_ok = [p for p, _ in last_parts] == ref_ids and all(set(d) >= ref_keys for _, d in last_parts)
    if cut or not last_ok:
        if len(states) == 1:
            raise ResultsInputError(path, "the only state is truncated; no complete state")
        states.pop()
        notes.append(f"{path.name}: last state (t={last_t:g}, line {last_line + 1}) is truncated; dropped")
    for t, k, parts in states:
        if [p for p, _ in parts] != ref_ids:
            raise ResultsInputError(path, f"state at line {k + 1} (t={t:g}): parts or their order change")
    keys = [KEYS[lab] for lab in KEYS if KEYS[lab] in ref_keys] + sorted(ref_keys - set(KEYS.values()))
    channels = {
        key: np.array([[d.get(key, np.nan) for _, d in parts] for _, _, parts in states]) for key in keys
    }
    return Matsum(
        ids=np.array(ref_ids, dtype=np.int64),
        time=np.array([t for t, _, _ in states]),
        channels=channels,
        title=title,
        version=version,
        legend=legend,
        path=path,
        notes=notes,
        flags=flags,
    )


def write_matsum(path: Path, data: Matsum) -> None:
    """Write ``data`` in LS-DYNA's matsum layout; absent channels are written as zero."""

    def e(key, s, k):
        arr = data.channels.get(key)
        return format_e(0.0 if arr is None else arr[s, k], 13, 4)

    eroded = "eroded_internal_energy" in data.channels
    with open(path, "w", encoding="latin-1", newline="\n") as fh:
        write_header(fh, data.title, data.version)
        fh.write("\n".join(legend_lines(data.legend)) + "\n")
        for s in range(len(data.time)):
            fh.write(f"\n\n time ={format_e(data.time[s], 13, 4)}\n")
            for k, pid in enumerate(data.ids):
                head = f" mat.#={int(pid):5d}   " if pid < 100000 else f" mat.#={int(pid):8d}"
                line = f"{head}          inten={e('internal_energy', s, k)}"
                line += f"     kinen={e('kinetic_energy', s, k)}"
                if eroded:
                    line += (
                        f"     eroded_ie={e('eroded_internal_energy', s, k)}"
                        f"     eroded_ke={e('eroded_kinetic_energy', s, k)}"
                    )
                fh.write(line + "\n")
                fh.write(
                    f" x-mom={e('x_momentum', s, k)}     y-mom={e('y_momentum', s, k)}"
                    f"     z-mom={e('z_momentum', s, k)}\n"
                )
                fh.write(
                    f" x-rbv={e('x_rbvelocity', s, k)}     y-rbv={e('y_rbvelocity', s, k)}"
                    f"     z-rbv={e('z_rbvelocity', s, k)}\n"
                )
                fh.write(f"{'':25s}hgeng={e('hourglass_energy', s, k)}     +mass={e('mass', s, k)}\n\n\n")
