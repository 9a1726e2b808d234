"""A second, deliberately simple reader of pedcert's written decks: fixed columns sliced by each card's
LS-DYNA field widths, nothing else (no free format, no long format, no parameters). The portable-deck
tests (issue 21) compare what it reads with pedcert's strict reader."""

from __future__ import annotations

import numpy as np

TITLED = ("PART", "PART_INERTIA", "TITLE", "INCLUDE", "INCLUDE_TRANSFORM")  # first line: a title or a file


def blocks(text: str) -> list[tuple[str, list[str]]]:
    """(keyword, data lines) in file order; comments dropped, title lines kept as data."""
    out: list[tuple[str, list[str]]] = []
    for line in text.splitlines():
        if line.startswith("$"):
            continue
        if line.startswith("*"):
            out.append((line[1:].strip(), []))
        elif out:
            out[-1][1].append(line)
    return out


def fields(line: str, widths: list[int]) -> list[str]:
    out, pos = [], 0
    for w in widths:
        out.append(line[pos : pos + w].strip())
        pos += w
    return out


def real(t: str) -> float:
    return float(t) if t else 0.0


def portability_problems(text: str) -> list[str]:
    """Long-format keywords, comma (free-format) data lines and lines beyond 80 columns."""
    bad = []
    for kw, lines in blocks(text):
        if kw.endswith("+"):
            bad.append(f"*{kw}: long format")
        titled = kw.endswith("_TITLE") or kw in TITLED
        for k, line in enumerate(lines):
            if titled and k == 0:
                continue
            if "," in line:
                bad.append(f"*{kw}: free-format line {line!r}")
            if len(line) > 80:
                bad.append(f"*{kw}: {len(line)} columns")
    return bad


def read_fixed(text: str) -> dict:
    """Nodes, shells, solids, masses, curves, part inertias and the first card of each material."""
    nodes, shells, solids, masses, curves, inertia, mats = [], [], [], [], {}, {}, {}
    for kw, lines in blocks(text):
        if kw == "NODE":
            for ln in lines:
                f = fields(ln, [8, 16, 16, 16])
                nodes.append((int(f[0]), real(f[1]), real(f[2]), real(f[3])))
        elif kw == "ELEMENT_SHELL":
            shells += [[int(x) for x in fields(ln, [8] * 6)] for ln in lines]
        elif kw == "ELEMENT_SOLID":
            solids += [[int(x) for x in fields(ln, [8] * 10)] for ln in lines]
        elif kw == "ELEMENT_MASS":
            for ln in lines:
                f = fields(ln, [8, 8, 16, 8])
                masses.append((int(f[0]), int(f[1]), real(f[2])))
        elif kw.startswith("DEFINE_CURVE"):
            body = lines[1:] if kw.endswith("_TITLE") else lines
            lcid = int(fields(body[0], [10])[0])
            pts = [[real(x) for x in fields(ln, [20, 20])] for ln in body[1:]]
            curves[lcid] = np.array(pts)
        elif kw == "PART_INERTIA":
            pid = int(fields(lines[1], [10])[0])
            inertia[pid] = [real(x) for ln in lines[2:5] for x in fields(ln, [10] * 6)]
        elif kw.startswith("MAT_"):
            card = lines[1] if kw.endswith("_TITLE") else lines[0]
            f = fields(card, [10] * 8)
            mats[int(f[0])] = [real(x) for x in f[1:]]
    return {
        "nodes": nodes,
        "shells": shells,
        "solids": solids,
        "masses": masses,
        "curves": curves,
        "inertia": inertia,
        "mats": mats,
    }
