"""ASCII ``glstat``: global energies, time step and added mass, one block per state.

Layout (LS-DYNA's)::

     dt of cycle      10 is controlled by shell      1234 of part       5
     time...........................   1.00000E-01
     time step......................   1.00000E-03
     kinetic energy.................   4.50000E+02
     hourglass energy ..............   1.00000E+00     <- note the blank before the dots
     total energy / initial energy..   1.00000E+00
     ...
     added mass.....................   0.00000E+00

Each line is a label padded with dots to column 32 and one value. Labels are matched by
name (their set depends on the model and version), values are the text after the dots.
Keys are the binout variable names (``kinetic_energy``, ``energy_ratio``, ``added_mass`` ...).
A state begins at its ``time`` line; a last state that lacks lines the first one had, or whose
last line is cut short, is dropped and reported.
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
    parse_fortran_float,
    refuse_damaged,
    write_header,
)

#: (binout key, ASCII label) in LS-DYNA's order; the writer pads each label with dots to column 32.
LABELS = (
    ("time", "time"),
    ("time_step", "time step"),
    ("kinetic_energy", "kinetic energy"),
    ("internal_energy", "internal energy"),
    ("stonewall_energy", "stonewall energy"),
    ("rb_stopper_energy", "rigid body stopper energy"),
    ("spring_and_damper_energy", "spring and damper energy"),
    ("joint_internal_energy", "joint internal energy"),
    ("hourglass_energy", "hourglass energy "),
    ("system_damping_energy", "system damping energy"),
    ("sliding_interface_energy", "sliding interface energy"),
    ("external_work", "external work"),
    ("eroded_kinetic_energy", "eroded kinetic energy"),
    ("eroded_internal_energy", "eroded internal energy"),
    ("eroded_hourglass_energy", "eroded hourglass energy"),
    ("total_energy", "total energy"),
    ("energy_ratio", "total energy / initial energy"),
    ("energy_ratio_wo_eroded", "energy ratio w/o eroded energy"),
    ("global_x_velocity", "global x velocity"),
    ("global_y_velocity", "global y velocity"),
    ("global_z_velocity", "global z velocity"),
    ("number_of_nodes", "number of nodes"),
    ("number_of_elements", "number of elements"),
    ("nzc", "time per zone cycle.(nanosec)"),
    ("num_bad_shells", "reached the minimum time step"),
    ("added_mass", "added mass"),
    ("percent_increase", "percentage increase"),
)
_KEY_OF = {label.strip(): key for key, label in LABELS}
_INTEGER_KEYS = {"number_of_nodes", "number_of_elements", "nzc", "num_bad_shells"}
_LABEL_LINE = re.compile(r"^\s(?P<label>\S.*?)\.{2,}(?P<value>[^.].*)$")
_CYCLE = re.compile(r"dt of cycle\s*(?P<cycle>\d+)")


def _split(line: str) -> tuple[str, str] | None:
    """(label, value text): by column where the label fills columns 1-32 and ends in a dot (as in
    ' energy ratio w/o eroded energy.', one dot only), else by the run of dots before the value."""
    if len(line) > 32 and line[0] == " " and line[1] != " " and line[31] == ".":
        return line[1:32].rstrip("."), line[32:]
    m = _LABEL_LINE.match(line)
    return (m.group("label"), m.group("value")) if m else None


def _key(label: str) -> str:
    label = label.strip()
    return _KEY_OF.get(label) or re.sub(r"[^a-z0-9]+", "_", label.lower()).strip("_")


@dataclass
class Glstat:
    """Global statistics in the file's units: ``channels[key]`` is (ns,), keys as in binout."""

    time: np.ndarray  # (ns,)
    channels: dict[str, np.ndarray]
    cycle: np.ndarray | None = None  # (ns,), -1 where the file did not say
    title: str = "pedcert"
    version: str = "ls-dyna (pedcert writer)"
    path: Path | None = None
    notes: list[str] = field(default_factory=list)
    flags: list[Flag] = field(default_factory=list)


def read_glstat(path: Path) -> Glstat:
    """Read an ASCII glstat. Stonewall energies of several walls are summed (noted)."""
    tf = TextFile.read(path)
    path, lines = tf.path, tf.lines
    title, version = header_text(lines)
    notes: list[str] = []
    flags: list[Flag] = []
    states: list[dict[str, float]] = []
    starts: list[int] = []
    cycles: list[int] = []
    pending_cycle = -1
    walls = 0
    for k, ln in enumerate(lines[2:], start=2):
        mc = _CYCLE.search(ln)
        if mc:
            pending_cycle = int(mc.group("cycle"))
            continue
        split = _split(ln)
        if split is None:
            refuse_damaged(path, k, ln, "glstat 'label.... value'")
            continue
        label, value_text = split
        key = _key(label)
        if key == "stonewall_energy":
            value_text = value_text.split("wall#")[0]
        if key == "time":
            states.append({})
            starts.append(k)
            cycles.append(pending_cycle)
            pending_cycle = -1
        if not states:
            continue
        if k == len(lines) - 1 and not tf.last_line_complete:
            notes.append(f"{path.name}: last line ({k + 1}) is cut short; ignored")
            states[-1]["__cut__"] = 1.0
            break
        v, status = parse_fortran_float(value_text)
        if status == "bad":
            raise ResultsInputError(
                path, f"line {k + 1}, {label.strip()}: {value_text.strip()!r} is not a number"
            )
        if status != OK:
            if key == "time":
                raise ResultsInputError(path, f"line {k + 1}: state time is not a number")
            flags.append(Flag(k + 1, key, None, states[-1].get("time"), status))
        if key == "stonewall_energy" and key in states[-1]:
            states[-1][key] += v
            walls += 1
            continue
        states[-1][key] = v
    if not states:
        raise ResultsInputError(path, "no 'time....' line found (is this an ASCII glstat?)")
    if walls:
        notes.append(f"{path.name}: stonewall energies of several walls summed")
    first = set(states[0]) - {"__cut__"}
    last = states[-1]
    if "__cut__" in last or not first <= set(last):
        if len(states) == 1:
            raise ResultsInputError(path, "the only state is truncated; no complete state")
        states.pop()
        cycles.pop()
        notes.append(f"{path.name}: last state (line {starts[-1] + 1}) is truncated; dropped")
    keys = [key for key, _ in LABELS if any(key in s for s in states)]
    keys += sorted({key for s in states for key in s} - set(keys) - {"__cut__"})
    channels = {key: np.array([s.get(key, np.nan) for s in states]) for key in keys}
    for key, arr in channels.items():
        if key != "time" and np.isnan(arr).any() and not any(f.field == key for f in flags):
            notes.append(f"{path.name}: '{key}' missing in {int(np.isnan(arr).sum())} state(s); NaN there")
    time = channels.pop("time")
    return Glstat(
        time=time,
        channels=channels,
        cycle=np.array(cycles, dtype=np.int64),
        title=title,
        version=version,
        path=path,
        notes=notes,
        flags=flags,
    )


def write_glstat(path: Path, data: Glstat) -> None:
    """Write ``data`` in LS-DYNA's glstat layout: known keys in LS-DYNA's order, then the rest."""
    label_of = dict(LABELS)
    order = [k for k, _ in LABELS if k in data.channels] + sorted(set(data.channels) - set(label_of))
    with open(path, "w", encoding="latin-1", newline="\n") as fh:
        write_header(fh, data.title, data.version)
        for s in range(len(data.time)):
            cycle = int(data.cycle[s]) if data.cycle is not None and data.cycle[s] >= 0 else s
            fh.write(f"\n\n dt of cycle{cycle:8d} is controlled by load curve\n\n")
            fh.write(f"{' time':.<32s}{format_e(data.time[s], 14, 5)}\n")
            for key in order:
                label = label_of.get(key, key.replace("_", " "))
                v = data.channels[key][s]
                if key == "num_bad_shells":
                    fh.write("\n\n number of shell elements that  \n")
                    fh.write(f"{' ' + label:.<32s}{int(v):5d}\n")
                    continue
                if key == "added_mass":
                    fh.write("\n\n")
                text = f"{int(v):14d}" if key in _INTEGER_KEYS and np.isfinite(v) else format_e(v, 14, 5)
                fh.write(f"{' ' + label:.<32s}{text}\n")
