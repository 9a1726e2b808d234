"""Landmark tables as CSV (name,x,y,z in mm): how landmarks of any model reach `pedcert posture`
until they can be read from a keyword deck, and how the reference pedestrian's landmarks are exported."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

#: pedcert's bound on a landmark row (a name and three numbers; csv's own field limit is 131072).
MAX_LINE_CHARS = 1000


def read_landmarks_csv(path: Path) -> dict[str, np.ndarray]:
    """Read 'name,x,y,z' rows; '#' lines are comments; an optional header row 'name,x,y,z' is skipped."""
    path = Path(path)
    out: dict[str, np.ndarray] = {}
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as err:
        raise ValueError(
            f"{path}: not UTF-8 text (byte 0x{err.object[err.start]:02x} at offset {err.start})"
        ) from None
    for no, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        if len(line) > MAX_LINE_CHARS:
            raise ValueError(f"{path}:{no}: line of {len(line)} characters; a landmark row is 'name,x,y,z'")
        try:
            cells = [c.strip() for c in next(csv.reader([line]))]
        except csv.Error as err:
            raise ValueError(f"{path}:{no}: not a CSV row ({err})") from None
        if [c.lower() for c in cells] == ["name", "x", "y", "z"]:
            continue
        if len(cells) != 4:
            raise ValueError(f"{path}:{no}: expected 'name,x,y,z', found {len(cells)} field(s)")
        try:
            xyz = np.array([float(c) for c in cells[1:]])
        except ValueError:
            raise ValueError(f"{path}:{no}: coordinates of '{cells[0]}' must be numbers (mm)") from None
        if not all(math.isfinite(v) for v in xyz):
            raise ValueError(f"{path}:{no}: coordinates of '{cells[0]}' must be finite")
        if cells[0] in out:
            raise ValueError(f"{path}:{no}: landmark '{cells[0]}' given twice")
        out[cells[0]] = xyz
    if not out:
        raise ValueError(f"{path}: no landmark rows")
    return out


def landmarks_csv_text(landmarks: dict[str, np.ndarray], comment: str = "") -> str:
    buf = io.StringIO()
    for line in comment.splitlines():
        buf.write(f"# {line}\n")
    buf.write("name,x,y,z\n")
    for name, p in landmarks.items():
        buf.write(f"{name},{p[0]:.4f},{p[1]:.4f},{p[2]:.4f}\n")
    return buf.getvalue()
