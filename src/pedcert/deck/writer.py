"""Deck -> fixed-format keyword text that :func:`read_deck` reads back to the same model.

Portable by default (issue 21: OpenRadioss's LS-DYNA reader misread pedcert's long-format cards and
took a comma line inside a fixed-format curve for other numbers): every keyword in its standard
fixed columns (8/10/16/20 as the schema gives them), one format per keyword, never a free-format
line. A real is written with Python's shortest round-trip text (``repr``) when that fits its field,
else rounded to the most significant digits that fit (:func:`fixed_real`). The Deck builder API
rounds the same way when a value is added (:func:`portable`), so an in-memory Deck and its written
file hold the same numbers and a generated model solved from its file is bit for bit the model that
ran. ``long=True`` (or ``Deck.long_format``) writes every keyword in long format (``*KEYWORD +``,
20-wide fields) instead. Integers and strings that do not fit their field are an error. One flat file
is written: includes, parameters and transformations have been resolved by the reader.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pedcert.deck.model import Deck, Record
from pedcert.deck.schema import SPECS, Card, resolved

LONG = 20  # field width of every card in long format


def _real(v: float) -> str:
    s = repr(float(v))
    if "e" in s:
        m, e = s.split("e")
        s = f"{m}e{int(e)}"
    elif s.endswith(".0") and len(s) > 4:
        s = s[:-1]  # "123.0" -> "123."
    if s.startswith("0.") and len(s) > 2:
        s = s[1:]
    elif s.startswith("-0.") and len(s) > 3:
        s = "-" + s[2:]
    return s


def fixed_real(v: float, width: int) -> str:
    """The text of ``v`` in a ``width``-wide field: the exact shortest text if it fits, else ``v`` rounded
    to the most significant digits whose text fits. (The rounded value's own text is this text, so
    rounding twice changes nothing.)"""
    s = _real(v)
    if len(s) <= width:
        return s
    for digits in range(16, 0, -1):
        for t in (_real(float(f"{float(v):.{digits}g}")), _exponent(float(v), digits)):
            if len(t) <= width:
                return t
    raise ValueError(f"{v!r} does not fit a {width}-wide field")


def _exponent(v: float, digits: int) -> str:
    """``v`` to ``digits`` significant digits in exponent form, trailing zeros dropped ("1.2345e11")."""
    m, e = f"{v:.{digits - 1}e}".split("e")
    if "." in m:
        m = m.rstrip("0").rstrip(".")
    return f"{m}e{int(e)}"


def portable(v, width: int):
    """``v`` (a float or an array) rounded as :func:`fixed_real` writes it in a ``width``-wide field."""
    a = np.asarray(v, dtype=float)
    if a.ndim == 0:
        return float(fixed_real(float(a), width))
    flat = a.ravel().tolist()
    out = [x if len(_real(x)) <= width else float(fixed_real(x, width)) for x in flat]
    return np.array(out, dtype=float).reshape(a.shape)


def _text(v, typ: str, width: int, where: str) -> str:
    if typ == "f":
        return fixed_real(v, width)
    t = str(int(v)) if typ == "i" else ("" if v is None else str(v))
    if len(t) > width:
        raise ValueError(f"{where}: {t!r} does not fit its {width}-wide field")
    return t


class _Lines:
    """Card lines of one block: (value, type) per field with the field's standard width."""

    def __init__(self, keyword: str, long: bool) -> None:
        self.keyword, self.long = keyword, long
        self.out: list[str] = []

    def title(self, text: str) -> None:
        t = text.strip()
        self.out.append(" " + t if t[:1] in ("*", "$") else t)  # never read back as keyword/comment

    def add(self, values: list, types: str, widths: list[int], long_widths: list[int] | None = None) -> None:
        ws = (long_widths or [LONG] * len(widths)) if self.long else widths
        where = f"*{self.keyword}"
        texts = [_text(v, t, w, where) for v, t, w in zip(values, types, ws, strict=True)]
        self.out.append("".join(t.rjust(w) for t, w in zip(texts, ws, strict=True)).rstrip())

    def emit(self, out: list[str]) -> None:
        out.append(f"*{self.keyword}" + (" +" if self.long else ""))
        out.extend(self.out)


def _card(lines: _Lines, c: Card, vals: dict) -> None:
    lines.add([vals.get(f.name, f.default) for f in c.fields], "".join(f.type for f in c.fields), c.widths)


def _record(out: list[str], rec: Record, long: bool) -> None:
    from pedcert.deck.reader import canonical_keyword

    base, opts, _ = canonical_keyword(rec.keyword)
    spec = SPECS[base]
    if rec.title and "TITLE" in spec.options and "TITLE" not in opts and "ID" not in opts:
        opts = opts | {"TITLE"}
    kw = base + "".join("_" + o for o in sorted(opts))
    lines = _Lines(kw, long)
    vals = dict(rec.values)
    for c in resolved(base, opts):
        if c.title:
            lines.title(rec.title)
            continue
        if c.when is not None and not c.when(vals):
            continue
        _card(lines, c, vals)
    for r in rec.rows or []:
        _card(lines, spec.rows, r)
    lines.emit(out)


def _bulk(out, keyword, columns, types, widths, long: bool):
    """Columns (list of 1-d arrays) -> one block of fixed-column lines, text built per column."""
    n = len(columns[0])
    if n == 0:
        return
    ws = [LONG] * len(widths) if long else widths
    texts = []
    for col, t, w in zip(columns, types, ws, strict=True):
        if t == "i":
            tx = [str(v) for v in col.tolist()]
            if max(map(len, tx)) > w:
                raise ValueError(f"*{keyword}: an integer does not fit its {w}-wide field")
        else:
            tx = [fixed_real(v, w) for v in col.tolist()]
        texts.append([x.rjust(w) for x in tx])
    out.append(f"*{keyword}" + (" +" if long else ""))
    out.extend("".join(row) for row in zip(*texts, strict=True))


def deck_text(deck: Deck, long: bool | None = None) -> str:
    """The deck as keyword text; ``long`` (default: ``deck.long_format``) writes long format."""
    long = deck.long_format if long is None else long
    out: list[str] = ["*KEYWORD"]
    if deck.title:
        t = deck.title.strip()
        out += ["*TITLE", " " + t if t[:1] in ("*", "$") else t]
    d = deck
    if len(d.node_id):
        cols = [d.node_id, d.node_xyz[:, 0], d.node_xyz[:, 1], d.node_xyz[:, 2], d.node_tc, d.node_rc]
        _bulk(out, "NODE", cols, "ifffii", [8, 16, 16, 16, 8, 8], long)
    for p in d.parts.values():
        lines = _Lines("PART_INERTIA" if p.inertia is not None else "PART", long)
        lines.title(p.title)
        lines.add([p.pid, p.secid, p.mid, p.eosid, p.hgid, p.grav, p.adpopt, p.tmid], "iiiiiiii", [10] * 8)
        if p.inertia is not None:
            from pedcert.deck.reader import PART_INERTIA_CARDS

            for c in PART_INERTIA_CARDS:
                _card(lines, c, p.inertia)
        lines.emit(out)
    for store in ("sections", "materials", "hourglass", "tables"):
        for rec in getattr(d, store).values():
            _record(out, rec, long)
    for c in d.curves.values():
        lines = _Lines("DEFINE_CURVE_TITLE" if c.title else "DEFINE_CURVE", long)
        if c.title:
            lines.title(c.title)
        lines.add([c.lcid, c.sidr, c.sfa, c.sfo, c.offa, c.offo, 0, c.lcint], "iiffffii", [10] * 8)
        for a, o in zip(c.a.tolist(), c.o.tolist(), strict=True):
            lines.add([a, o], "ff", [20, 20])
        lines.emit(out)
    # elements
    if len(d.shell_id):
        th = d.shell_thickness
        has = ~np.isnan(th).all(axis=1)
        plain = ~has
        if plain.any():
            cols = [d.shell_id[plain], d.shell_pid[plain]] + [d.shell_nodes[plain, k] for k in range(4)]
            _bulk(out, "ELEMENT_SHELL", cols, "iiiiii", [8] * 6, long)
        if has.any():
            for i in np.nonzero(has)[0]:
                lines = _Lines("ELEMENT_SHELL_THICKNESS", long)
                lines.add([d.shell_id[i], d.shell_pid[i], *d.shell_nodes[i]], "iiiiii", [8] * 6)
                lines.add([0.0 if np.isnan(t) else t for t in th[i]], "ffff", [16] * 4)
                lines.emit(out)
    if len(d.solid_id):
        cols = [d.solid_id, d.solid_pid] + [d.solid_nodes[:, k] for k in range(8)]
        _bulk(out, "ELEMENT_SOLID", cols, "i" * 10, [8] * 10, long)
    if len(d.beam_id):
        cols = [d.beam_id, d.beam_pid] + [d.beam_nodes[:, k] for k in range(3)]
        cols += [d.beam_flags[:, k] for k in range(5)]
        _bulk(out, "ELEMENT_BEAM", cols, "i" * 10, [8] * 10, long)
    if len(d.discrete_id):
        cols = [d.discrete_id, d.discrete_pid, d.discrete_nodes[:, 0], d.discrete_nodes[:, 1]]
        cols += [d.discrete_vid, d.discrete_s, d.discrete_pf, d.discrete_offset]
        _bulk(out, "ELEMENT_DISCRETE", cols, "iiiiifif", [8, 8, 8, 8, 8, 16, 8, 16], long)
    if len(d.mass_id):
        cols = [d.mass_id, d.mass_nid, d.mass_mass, d.mass_pid]
        _bulk(out, "ELEMENT_MASS", cols, "iifi", [8, 8, 16, 8], long)
    # sets
    for store, kw in (
        ("nsets", "SET_NODE_LIST"),
        ("psets", "SET_PART_LIST"),
        ("esets", "SET_SHELL_LIST"),
        ("ssets", "SET_SEGMENT"),
    ):
        for s in getattr(d, store).values():
            lines = _Lines(kw + ("_TITLE" if s.title else ""), long)
            if s.title:
                lines.title(s.title)
            v = s.values
            lines.add(
                [s.sid]
                + [v.get(k, 0.0) for k in ("da1", "da2", "da3", "da4")]
                + [str(v.get("solver", "MECH"))],
                "iffffs",
                [10] * 6,
            )
            ids = np.asarray(s.ids)
            if store == "ssets":
                for row in ids.reshape(-1, 4).tolist():
                    lines.add(row, "iiii", [10] * 4)
            else:
                flat = ids.ravel().tolist()
                for k in range(0, len(flat), 8):
                    chunk = flat[k : k + 8]
                    lines.add(chunk, "i" * len(chunk), [10] * len(chunk))
            lines.emit(out)
    for rec in d.coords.values():
        _record(out, rec, long)
    for store in ("joints", "extra_nodes", "rigid_merges", "interpolations"):
        for rec in getattr(d, store):
            _record(out, rec, long)
    for rec in d.joint_stiffness.values():
        _record(out, rec, long)
    if d.history_nodes:
        lines = _Lines("DATABASE_HISTORY_NODE_ID", long)
        for r in d.history_nodes:
            # the heading is the 70 columns after the id in both formats (LS-DYNA's card)
            lines.add([r.values["id"], str(r.values.get("heading", ""))], "is", [10, 70], [LONG, 70])
        lines.emit(out)
    for rec in d.setup:
        _record(out, rec, long)
    out.append("*END")
    return "\n".join(out) + "\n"


def write_deck(deck: Deck, path, long: bool | None = None) -> Path:
    path = Path(path)
    path.write_text(deck_text(deck, long), encoding="latin-1")
    return path
