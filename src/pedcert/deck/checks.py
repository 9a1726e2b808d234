"""Checks after reading: duplicate ids, dangling references, element/section/material kinds,
and the unit conversion of curves (which needs to know what each curve is used for).

``check_deck(deck, reader)`` raises :class:`DeckError` with the file and line of the
offending card; ``reader`` supplies the per-row sources of bulk data and the references
collected while reading (``None`` for decks built through the API: then messages carry
``<api>``).
"""

from __future__ import annotations

import numpy as np

from pedcert.deck.coordinates import check_coordinate_systems
from pedcert.deck.errors import DeckError
from pedcert.deck.model import Deck
from pedcert.deck.transforms import Context


def _dup_check(ids: np.ndarray, chunks, what: str, kw: str) -> None:
    if len(ids) < 2:
        return
    order = np.argsort(ids, kind="stable")
    s = ids[order]
    dup = np.nonzero(s[1:] == s[:-1])[0]
    if len(dup):
        r0, r1 = int(order[dup[0]]), int(order[dup[0] + 1])
        if chunks is not None:
            f0, l0 = chunks.where(r0)
            f1, l1 = chunks.where(r1)
            raise DeckError(f"duplicate {what} {int(s[dup[0]])} (first defined at {f0}:{l0})", f1, l1, kw)
        raise DeckError(f"duplicate {what} {int(s[dup[0]])}", keyword=kw)


def _missing(ids: np.ndarray, known: np.ndarray) -> np.ndarray:
    """Mask of ids (nonzero) that are not in known."""
    return (ids != 0) & ~np.isin(ids, known)


def check_deck(d: Deck, reader=None) -> None:
    """Duplicate ids and dangling references; raises DeckError with file and line."""
    b = reader.bulk if reader is not None else {}
    _dup_check(d.node_id, b.get("node"), "node id", "NODE")
    for kind, kw in (
        ("shell", "ELEMENT_SHELL"),
        ("solid", "ELEMENT_SOLID"),
        ("beam", "ELEMENT_BEAM"),
        ("discrete", "ELEMENT_DISCRETE"),
        ("mass", "ELEMENT_MASS"),
    ):
        _dup_check(getattr(d, f"{kind}_id"), b.get(kind), "element id", kw)
    pids = np.array(sorted(d.parts), np.int64)
    for kind, kw in (
        ("shell", "ELEMENT_SHELL"),
        ("solid", "ELEMENT_SOLID"),
        ("beam", "ELEMENT_BEAM"),
        ("discrete", "ELEMENT_DISCRETE"),
    ):
        nodes = getattr(d, f"{kind}_nodes")
        pid = getattr(d, f"{kind}_pid")
        bad = _missing(pid, pids) | (pid == 0)
        miss = _missing(nodes, d.node_id)
        req = {"shell": 4, "solid": 8, "beam": 2, "discrete": 2}[kind]  # triangles repeat N3, tets N4
        zero = (nodes[:, :req] == 0).any(axis=1)
        for mask, what in ((bad, "part"), (zero, "zero"), (miss.any(axis=1), "node")):
            rows = np.nonzero(mask)[0]
            if len(rows):
                r = int(rows[0])
                f, ln = b[kind].where(r) if kind in b else ("<api>", 0)
                if what == "part":
                    msg = f"element {int(getattr(d, f'{kind}_id')[r])}: part {int(pid[r])} is not defined"
                elif what == "zero":
                    msg = f"element {int(getattr(d, f'{kind}_id')[r])}: N1-N{req} must all be given"
                else:
                    nn = nodes[r][miss[r]]
                    msg = f"element {int(getattr(d, f'{kind}_id')[r])}: node {int(nn[0])} is not defined"
                raise DeckError(msg, f, ln, kw)
    if len(d.mass_id):
        rows = np.nonzero(_missing(d.mass_nid, d.node_id) | (d.mass_nid == 0))[0]
        if len(rows):
            f, ln = b["mass"].where(int(rows[0])) if "mass" in b else ("<api>", 0)
            raise DeckError(
                f"mass element {int(d.mass_id[rows[0]])}: node {int(d.mass_nid[rows[0]])} is not defined",
                f,
                ln,
                "ELEMENT_MASS",
            )
    # parts -> sections, materials, hourglass
    for p in d.parts.values():
        for what, key, store in (
            ("section", p.secid, d.sections),
            ("material", p.mid, d.materials),
            ("hourglass", p.hgid, d.hourglass),
        ):
            if key and key not in store:
                raise DeckError(f"part {p.pid}: {what} {key} is not defined", p.file, p.line, "PART")
    # element kind <-> section kind <-> material family
    for kind, sec_kw in (
        ("shell", "SECTION_SHELL"),
        ("solid", "SECTION_SOLID"),
        ("beam", "SECTION_BEAM"),
        ("discrete", "SECTION_DISCRETE"),
    ):
        for pid in np.unique(getattr(d, f"{kind}_pid")).tolist():
            p = d.parts[pid]
            sk = d.sections[p.secid].keyword
            if not sk.startswith(sec_kw):
                raise DeckError(
                    f"part {pid} has {kind} elements but section {p.secid} is *{sk} (needs *{sec_kw})",
                    p.file,
                    p.line,
                    "PART",
                )
            mk = d.materials[p.mid].keyword
            sec = d.sections[p.secid]
            if (
                kind == "discrete"
                and sec.values.get("dro", 0) == 1
                and reader is not None
                and (d.materials[p.mid].file in reader.scaled_files or sec.file in reader.scaled_files)
            ):
                raise DeckError(
                    f"part {pid}: rotational springs (DRO=1) cannot be unit-converted by "
                    f"*INCLUDE_TRANSFORM (their fields are per radian); convert the file first",
                    p.file,
                    p.line,
                    "PART",
                )
            discrete_mat = mk.startswith(("MAT_SPRING_", "MAT_DAMPER_"))
            if discrete_mat != (kind == "discrete"):
                need = (
                    "a *MAT_SPRING_/*MAT_DAMPER_ material" if kind == "discrete" else "a continuum material"
                )
                raise DeckError(
                    f"part {pid} has {kind} elements but material {p.mid} is *{mk} (needs {need})",
                    p.file,
                    p.line,
                    "PART",
                )
    known = {
        "node": None,
        "part": d.parts,
        "mat": d.materials,
        "sec": d.sections,
        "hg": d.hourglass,
        "curve": d.curves,
        "nset": d.nsets,
        "pset": d.psets,
        "sset": d.ssets,
        "eset": d.esets,
        "coord": d.coords,
    }
    if reader is not None and reader.refs:
        # one vectorised membership test per kind, then the first failure in reading order
        refs = reader.refs
        kinds = np.array([r[0] for r in refs])
        ids = np.array([r[1] for r in refs], np.int64)
        ok = np.ones(len(refs), bool)
        for kind in np.unique(kinds).tolist():
            sel = kinds == kind
            if kind == "node":
                pool = d.node_id
            elif kind == "elem":
                pool = d.shell_id
            elif kind == "table":  # a table field may also name a curve (one row)
                pool = np.array(sorted(set(d.curves) | set(d.tables)), np.int64)
            else:
                pool = np.array(sorted(known[kind]), np.int64)
            ok[sel] = np.isin(ids[sel], pool)
        if not ok.all():
            kind, v, f, ln, kw, fname = refs[int(np.nonzero(~ok)[0][0])]
            label = {
                "nset": "node set",
                "pset": "part set",
                "sset": "segment set",
                "eset": "shell set",
                "mat": "material",
                "sec": "section",
                "hg": "hourglass",
                "elem": "shell",
                "coord": "coordinate system",
                "table": "table or curve",
            }.get(kind, kind)
            raise DeckError(f"{fname.upper()} refers to {label} {v}, which is not defined", f, ln, kw)
    for tid, t in d.tables.items():
        if tid in d.curves:
            c = d.curves[tid]
            raise DeckError(
                f"table {tid} has the id of curve {tid} ({c.file}:{c.line}); tables and curves share ids",
                t.file,
                t.line,
                "DEFINE_TABLE",
            )
    check_coordinate_systems(d)
    for s in d.psets.values():
        miss = [int(i) for i in s.ids if i not in d.parts]
        if miss:
            raise DeckError(
                f"part set {s.sid}: part {miss[0]} is not defined", s.file, s.line, "SET_PART_LIST"
            )
    for p in d.parts.values():
        mat = d.materials.get(p.mid)
        if p.inertia is not None and mat is not None and not mat.keyword.startswith("MAT_RIGID"):
            raise DeckError(
                f"part {p.pid}: *PART_INERTIA needs a *MAT_RIGID material", p.file, p.line, "PART_INERTIA"
            )


def scale_curves(reader) -> None:
    """Scale curves read under FCTMAS/FCTTIM/FCTLEN on the axis dimensions of their uses."""
    d = reader.deck
    uses: dict[int, set] = {}
    where = {}
    for lcid, xd, yd, f, ln, kw in reader.curve_uses:
        uses.setdefault(lcid, set()).add((xd, yd))
        where.setdefault(lcid, (f, ln, kw))
    for c in d.curves.values():
        if c.unit_scale is None:
            continue
        u = uses.get(c.lcid)
        if not u:
            raise DeckError(
                f"curve {c.lcid} comes from a file with unit factors but no supported keyword "
                f"uses it, so its units are unknown",
                c.file,
                c.line,
                "DEFINE_CURVE",
            )
        if len(u) > 1:
            f, ln, kw = where[c.lcid]
            raise DeckError(
                f"curve {c.lcid} is used with different units ({sorted(u)}); cannot convert it", f, ln, kw
            )
        xd, yd = next(iter(u))
        if "?" in (xd, yd):
            f, ln, kw = where[c.lcid]
            raise DeckError(
                f"curve {c.lcid}: units depend on an option pedcert cannot resolve here", f, ln, kw
            )
        ctx = Context(c.file, units=c.unit_scale)
        c.sfa *= ctx.unit_factor(xd)
        c.sfo *= ctx.unit_factor(yd)
        c.unit_scale = None
