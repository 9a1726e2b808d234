"""Keyword deck -> :class:`~pedcert.deck.model.Deck`, strictly.

``read_deck(path, ignore=())`` reads the master file and its includes in order (parameters
and transformations must be defined before use, as in LS-DYNA). Every keyword, option or
field value the reader cannot represent is a :class:`DeckError` naming file, line and
keyword; keywords the user lists in ``ignore`` are skipped and recorded in
``Deck.ignored``. After reading, ids are checked for duplicates and every reference
(nodes, parts, sections, materials, hourglass, curves, sets) for existence.

Bulk keywords (``*NODE``, ``*ELEMENT_*``) are read column-wise with numpy; only odd lines
(free format, parameters, Fortran reals, errors) go through the scalar card reader.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from pedcert.deck import fields as fl
from pedcert.deck.bulk import BulkReader, width_in
from pedcert.deck.checks import check_deck, scale_curves
from pedcert.deck.errors import DeckError
from pedcert.deck.lexer import Block, lex
from pedcert.deck.model import Curve, Deck, IdSet, Part, Record
from pedcert.deck.parameters import Parameters
from pedcert.deck.schema import ALIASES, MAT_NUMBERS, NO_EFFECT, SPECS, Card, Field, card, resolved
from pedcert.deck.transforms import Context, affine_from_rows

#: Includes nested deeper than this are refused (a chain, or a loop through distinct names);
#: each level costs three Python frames.
MAX_INCLUDE_DEPTH = 64
#: At most this many file reads per deck, counting a file once per inclusion: 19 files that each
#: include the next twice are 2^18 reads. A real model includes tens to hundreds of files.
MAX_INCLUDE_READS = 4096

_MAT_NUM = re.compile(r"^MAT_(S?)0*(\d{1,3})(_.*)?$")

PART_CARDS = (card("pid:i@id:part secid:i@sec mid:i@mat eosid:i hgid:i@hg grav:i adpopt:i tmid:i"),)
PART_INERTIA_CARDS = (
    card("xc:f~L yc:f~L zc:f~L tm:f~M ircs:i nodeid:i@node"),
    card("ixx:f~I ixy:f~I ixz:f~I iyy:f~I iyz:f~I izz:f~I"),
    card("vtx:f~V vty:f~V vtz:f~V vrx:f~W vry:f~W vrz:f~W"),
)
PART_INERTIA_IRCS = card("xl:f yl:f zl:f xlip:f ylip:f zlip:f cid:i")
_INCLUDE_TRANSFORM_CARDS = (
    card("idnoff:i ideoff:i idpoff:i idmoff:i idsoff:i idfoff:i iddoff:i"),
    card("idroff:i unused:s prefix:s suffix:s"),
    card("fctmas:f=1 fcttim:f=1 fctlen:f=1 fcttem:s incout1:i"),
    card("tranid:i"),
)
_TRANSFORM_ROW = card("option:s a1:f a2:f a3:f a4:f a5:f a6:f a7:f")
_PARAM_CARD = card("p1:s v1:s p2:s v2:s p3:s v3:s p4:s v4:s")
_PARAM_EXPR = card("p:s expr:s70")


MODEL_SPECIAL = (
    "NODE",
    "ELEMENT_SHELL",
    "ELEMENT_SHELL_THICKNESS",
    "ELEMENT_SOLID",
    "ELEMENT_BEAM",
    "ELEMENT_DISCRETE",
    "ELEMENT_MASS",
    "PART",
    "PART_INERTIA",
)
CONTROL_SPECIAL = (
    "KEYWORD",
    "END",
    "TITLE",
    "INCLUDE",
    "INCLUDE_PATH",
    "INCLUDE_PATH_RELATIVE",
    "INCLUDE_TRANSFORM",
    "PARAMETER",
    "PARAMETER_EXPRESSION",
    "DEFINE_TRANSFORMATION",
)


def canonical_keyword(name: str):
    """Deck keyword -> (schema base name, options, display name); None if not in the schema."""
    name = ALIASES.get(name.upper(), name.upper())
    m = _MAT_NUM.match(name)
    if m:
        num = ("S" + m.group(2).zfill(2)) if m.group(1) else m.group(2).zfill(3)
        if num not in MAT_NUMBERS:
            return None
        name = "MAT_" + MAT_NUMBERS[num] + (m.group(3) or "")
    opts: list[str] = []
    base = name
    while base not in SPECS:
        for o in ("_TITLE", "_ID"):
            if base.endswith(o):
                opts.append(o[1:])
                base = base[: -len(o)]
                break
        else:
            return None
        base = ALIASES.get(base, base)
    return base, frozenset(opts), name


def supported_keywords() -> list[str]:
    return sorted(set(SPECS) | set(MODEL_SPECIAL) | set(CONTROL_SPECIAL) | set(NO_EFFECT))


class _Chunks:
    """Bulk rows collected over blocks, with (file, line) per row for messages."""

    def __init__(self) -> None:
        self.cols: dict[str, list[np.ndarray]] = {}
        self.files: list[str] = []
        self.file_idx: list[np.ndarray] = []
        self.lines: list[np.ndarray] = []

    def add(self, cols: dict[str, np.ndarray], file: str, lines: np.ndarray) -> None:
        for k, v in cols.items():
            self.cols.setdefault(k, []).append(v)
        if file not in self.files:
            self.files.append(file)
        self.file_idx.append(np.full(len(lines), self.files.index(file), np.int32))
        self.lines.append(lines.astype(np.int64))

    def get(self, k: str, dtype, shape) -> np.ndarray:
        if k not in self.cols:
            return np.zeros(shape, dtype)
        return np.concatenate(self.cols[k])

    def where(self, row: int) -> tuple[str, int]:
        fi = np.concatenate(self.file_idx)[row]
        return self.files[int(fi)], int(np.concatenate(self.lines)[row])


class Reader(BulkReader):
    def __init__(self, ignore=()) -> None:
        self.ignore = [s.upper().lstrip("*") for s in ignore]
        self.deck = Deck()
        self.params = Parameters()
        self.transforms: dict[int, np.ndarray] = {}
        self.include_paths: list[Path] = []
        self.stack: list[Path] = []
        self.bulk: dict[str, _Chunks] = {
            k: _Chunks() for k in ("node", "shell", "solid", "beam", "discrete", "mass")
        }
        self.refs: list[tuple] = []  # (kind, id, file, line, keyword, field)
        self.curve_uses: list[tuple] = []  # (lcid, xdim, ydim, file, line, keyword)
        self.where: dict[tuple[str, int], tuple[str, int]] = {}  # (store, id) -> (file, line)
        self.scaled_files: set[str] = set()  # files read with unit factors
        # a *DEFINE_TABLE whose rows give no LCID: (record, rows still without a curve); the next
        # *DEFINE_CURVEs are its curves, in order (LS-DYNA's older table form)
        self.pending_table: tuple | None = None

    # ------------------------------------------------------------------ files
    def read(self, path) -> Deck:
        path = Path(path)
        self.root = path.resolve().parent
        self.n_reads = 0
        self._read_file(path, Context(str(path)), master=True)
        self._table_complete(None)
        self._finish()
        return self.deck

    def _find_include(self, name: str, here: Path, ctx: Context, line: int) -> Path:
        cand = [here.parent / name] + [p / name for p in self.include_paths] + [Path(name)]
        for c in cand:
            if c.is_file():
                return c
        raise DeckError(
            f"include file {name!r} not found (looked in {here.parent} and *INCLUDE_PATH directories)",
            ctx.file,
            line,
            "INCLUDE",
        )

    def _read_file(self, path: Path, ctx: Context, master: bool = False) -> None:
        if ctx.units is not None:
            self.scaled_files.add(str(path))
        rp = path.resolve()
        if rp in self.stack:
            raise DeckError("include loop: file includes itself", str(path))
        if len(self.stack) >= MAX_INCLUDE_DEPTH:
            raise DeckError(f"includes nested deeper than {MAX_INCLUDE_DEPTH} levels", str(path))
        self.n_reads += 1
        if self.n_reads > MAX_INCLUDE_READS:
            raise DeckError(
                f"more than {MAX_INCLUDE_READS} include file reads (files included many times over)",
                str(path),
            )
        self.stack.append(rp)
        self.deck.files.append(str(path))
        try:
            blocks = lex(path)
            if master and not blocks:
                raise DeckError("no keywords: an empty deck", str(path))
            for blk in blocks:
                if blk.keyword == "END":
                    break
                self._block(blk, ctx, path)
        except DeckError as err:
            if err.file == str(path) and not rp.is_relative_to(self.root):
                raise _withheld(err) from None
            raise
        self.stack.pop()

    # ------------------------------------------------------------------ dispatch
    def _err(self, blk: Block, msg: str, line: int | None = None) -> DeckError:
        return DeckError(msg, blk.file, line if line is not None else blk.line, blk.keyword)

    def _ignored(self, name: str) -> bool:
        return any(name == i or name.startswith(i + "_") for i in self.ignore)

    def _table_complete(self, blk: Block | None) -> None:
        """Refuse a keyword (or the end of the deck) while a table still waits for its curves."""
        if self.pending_table is None:
            return
        rec, missing = self.pending_table
        raise DeckError(
            f"table {rec.values['tbid']}: its rows give no LCID, so the next {len(missing)} keyword(s) must "
            f"be its *DEFINE_CURVEs" + (f", found *{blk.keyword}" if blk is not None else ", found the end"),
            rec.file,
            rec.line,
            "DEFINE_TABLE",
        )

    def _block(self, blk: Block, ctx: Context, path: Path) -> None:
        name = blk.keyword
        if name not in ("DEFINE_CURVE", "DEFINE_CURVE_TITLE"):
            self._table_complete(blk)
        counts = self.deck.keyword_counts
        counts[name] = counts.get(name, 0) + 1
        if self._ignored(name):
            self.deck.ignored.append((name, blk.file, blk.line))
            return
        fmt = blk.suffix or ctx.fmt
        if name == "KEYWORD":
            for a in blk.args:
                a = a.upper()
                if a in ("LONG=Y", "LONG=YES"):
                    ctx.fmt = "long"
                elif a in ("I10=Y", "I10=YES"):
                    ctx.fmt = "i10"
                elif a in ("LONG=S", "LONG=N", "I10=N"):
                    ctx.fmt = "std"
            return
        if name == "TITLE":
            cards = blk.cards()
            self.deck.title = cards[0][1].strip() if cards else ""
            return
        if name in NO_EFFECT:
            return
        if name in ("INCLUDE", "INCLUDE_PATH", "INCLUDE_PATH_RELATIVE"):
            return self._include(blk, ctx, path, fmt, name)
        if name == "INCLUDE_TRANSFORM":
            return self._include_transform(blk, ctx, path, fmt)
        if name in ("PARAMETER", "PARAMETER_EXPRESSION"):
            return self._parameter(blk, fmt, name)
        if name == "DEFINE_TRANSFORMATION" or name == "DEFINE_TRANSFORMATION_TITLE":
            return self._define_transformation(blk, ctx, fmt, name.endswith("_TITLE"))
        if name == "NODE":
            return self._nodes(blk, ctx, fmt)
        if name in (
            "ELEMENT_SHELL",
            "ELEMENT_SHELL_THICKNESS",
            "ELEMENT_SOLID",
            "ELEMENT_BEAM",
            "ELEMENT_DISCRETE",
            "ELEMENT_MASS",
        ):
            return self._elements(blk, ctx, fmt, name)
        if name in ("PART", "PART_INERTIA"):
            return self._parts(blk, ctx, fmt, name == "PART_INERTIA")
        canon = canonical_keyword(name)
        if canon is None:
            raise self._err(blk, _unsupported_message(name))
        base, opts, _ = canon
        spec = SPECS[base]
        bad = opts - spec.options
        if bad:
            raise self._err(
                blk,
                f"option _{'/_'.join(sorted(bad))} is not supported for *{base}; supported "
                f"options: {', '.join('_' + o for o in sorted(spec.options)) or 'none'}",
            )
        self._generic(blk, ctx, fmt, base, opts)

    # ------------------------------------------------------------------ scalar cards
    def _parse_card(self, blk: Block, c: Card, text: str, line: int, fmt: str) -> dict:
        if c.title:
            return {c.fields[0].name: text.strip()}
        widths = [width_in(f.width, fmt) for f in c.fields]
        last = c.fields[-1]
        tail = last.type == "s" and last.width >= 70
        if tail:
            widths[-1] = max(len(text), 80)  # a heading takes the rest of the line in every format
        try:
            raw = fl.split_line(text, widths, tail_text=tail)
        except fl.FieldError as e:
            raise self._err(blk, f"{e} (card {' '.join(f.name.upper() for f in c.fields)})", line) from None
        out = {}
        for f, r in zip(c.fields, raw, strict=True):
            out[f.name] = self._value(blk, f, r, line)
        return out

    def _value(self, blk: Block, f: Field, raw: str, line: int):
        s = raw.strip()
        try:
            if not s:
                return f.default
            if s.startswith("&") or s.startswith("-&"):
                v = self.params.lookup(s)
                if f.type == "i":
                    if isinstance(v, str) or v != int(v):
                        raise fl.FieldError(f"parameter {s} = {v!r} is not an integer")
                    return int(v)
                if f.type == "f":
                    if isinstance(v, str):
                        raise fl.FieldError(f"parameter {s} = {v!r} is not a number")
                    return float(v)
                return str(v)
            if f.type == "i":
                v = fl.parse_int(s)
            elif f.type == "f":
                v = fl.parse_real(s)
            else:
                return s
            return f.default if (v == 0 and f.zero_is_default) else v
        except fl.FieldError as e:
            raise self._err(blk, f"field {f.name.upper()}: {e}", line) from None

    def _read_cards(self, blk, cards, fmt, repeat, rows_card=None, first_title=None):
        """Card groups of a block -> list of (values, rows, first line)."""
        lines = blk.cards()
        pos, out = 0, []
        while pos < len(lines):
            if repeat and all(not t.strip() for _, t in lines[pos:]):
                break
            vals: dict = {}
            start = lines[pos][0]
            for k, c in enumerate(cards):
                if c.when is not None and not c.when(vals):
                    continue
                if pos >= len(lines):
                    if c.optional:
                        for cc in cards[k:]:
                            for f in cc.fields:
                                vals.setdefault(f.name, f.default)
                        break
                    names = " ".join(f.name.upper() for f in c.fields)
                    raise self._err(
                        blk,
                        f"truncated: card {k + 1} ({names}) is missing",
                        lines[-1][0] if lines else blk.line,
                    )
                ln, text = lines[pos]
                pos += 1
                vals.update(self._parse_card(blk, c, text, ln, fmt))
            rows = None
            if rows_card is not None:
                rows = []
                while pos < len(lines):
                    ln, text = lines[pos]
                    pos += 1
                    if not text.strip():
                        continue
                    rows.append((ln, self._parse_card(blk, rows_card, text, ln, fmt)))
            out.append((vals, rows, start))
            if not repeat:
                break
        rest = [(ln, t) for ln, t in lines[pos:] if t.strip()]
        if rest:
            raise self._err(
                blk, "unexpected extra card (this keyword takes one entry per keyword line)", rest[0][0]
            )
        return out

    def _finish_values(self, blk, cards, vals, ctx, line, kw):
        """Apply id offsets and unit factors to one parsed card group; record references."""
        for c in cards:
            for f in c.fields:
                if f.name not in vals:
                    continue
                v = vals[f.name]
                if f.ref is not None and f.type == "i" and isinstance(v, int):
                    kind = f.ref
                    if kind.startswith("set:"):
                        kind = _set_kind(vals.get(kind[4:], 0))
                        if kind is None:
                            continue
                    is_id = kind.startswith("id:")
                    kind = kind[3:] if is_id else kind
                    if kind == "table" and v < 0:  # a negative table id is an option (MAT_083: unloading)
                        v = -(-v + ctx.offset("curve"))
                        vals[f.name] = v
                        self.refs.append((kind, -v, blk.file, line, kw, f.name))
                    elif kind == "table" and v > 0:
                        v = v + ctx.offset("curve")
                        vals[f.name] = v
                        self.refs.append((kind, v, blk.file, line, kw, f.name))
                    elif v > 0:
                        v = v + ctx.offset(kind)
                        vals[f.name] = v
                        if not is_id:
                            self.refs.append((kind, v, blk.file, line, kw, f.name))
                            if kind == "curve" and f.dim:
                                xd, yd = f.dim.split("/")
                                self.curve_uses.append((v, xd, yd, blk.file, line, kw))
                elif f.dim is not None and f.type == "f" and f.ref is None:
                    vals[f.name] = v * ctx.unit_factor(f.dim)
        return vals

    def _place(self, blk, spec, vals, ctx, line):
        if ctx.affine is None:
            return
        for trip in spec.points:
            p = ctx.apply_points(np.array([[vals[k] for k in trip]]))[0]
            for k, x in zip(trip, p, strict=True):
                vals[k] = float(x)
        if spec.vectors:
            try:
                r = ctx.rotation()
            except ValueError as e:
                raise self._err(blk, str(e), line) from None
            for trip in spec.vectors:
                p = r @ np.array([vals[k] for k in trip])
                for k, x in zip(trip, p, strict=True):
                    vals[k] = float(x)

    def _generic(self, blk, ctx, fmt, base, opts):
        spec = SPECS[base]
        cards = resolved(base, opts)
        kw = base + "".join("_" + o for o in sorted(opts))
        groups = self._read_cards(blk, cards, fmt, spec.repeat, spec.rows)
        if not groups and not spec.rows and spec.cards:
            raise self._err(blk, "no data cards")
        for vals, rows, line in groups:
            if spec.check is not None:
                msg = spec.check(vals)
                if msg:
                    raise self._err(blk, msg, line)
            self._finish_values(blk, cards, vals, ctx, line, kw)
            if spec.id_kind in ("nset", "pset", "sset", "eset") and vals.get(spec.id_field, 0) > 0:
                vals[spec.id_field] += ctx.offset(spec.id_kind)
            self._place(blk, spec, vals, ctx, line)
            prow = None
            if rows is not None:
                prow = [self._finish_values(blk, [spec.rows], r, ctx, ln, kw) for ln, r in rows]
            title = (
                vals.pop("title", "") if "TITLE" in opts and spec.id_card is None else vals.get("heading", "")
            )
            self._store(blk, spec, kw, vals, prow, title, line, ctx)

    def _store(self, blk, spec, kw, vals, rows, title, line, ctx):
        store = spec.store
        d = self.deck
        if spec.id_field is not None:
            key = vals[spec.id_field]
            if key <= 0:
                raise self._err(blk, f"{spec.id_field.upper()} must be a positive id, found {key}", line)
            if (store, key) in self.where:
                f0, l0 = self.where[(store, key)]
                raise self._err(
                    blk, f"duplicate {spec.id_field.upper()} {key} (first defined at {f0}:{l0})", line
                )
            self.where[(store, key)] = (blk.file, line)
        if store == "curves":
            if not rows:
                raise self._err(blk, "curve has no points", line)
            a = np.array([r["a"] for r in rows])
            o = np.array([r["o"] for r in rows])
            if np.any(np.diff(a) <= 0):
                raise self._err(blk, f"curve {vals['lcid']}: abscissae must increase strictly", line)
            c = Curve(
                vals["lcid"],
                a,
                o,
                vals["sfa"],
                vals["sfo"],
                vals["offa"],
                vals["offo"],
                vals["sidr"],
                vals["lcint"],
                title,
                blk.file,
                line,
                ctx.units,
            )
            d.curves[c.lcid] = c
            if self.pending_table is not None:
                rec, missing = self.pending_table
                rec.rows[missing.pop(0)]["lcid"] = c.lcid
                self.curve_uses.append((c.lcid, "1", "P", rec.file, rec.line, rec.keyword))
                if not missing:
                    self.pending_table = None
        elif store == "tables":
            if not rows:
                raise self._err(blk, f"table {vals['tbid']} has no rows (VALUE, LCID)", line)
            rec = Record(kw, vals, rows, title, blk.file, line)
            d.tables[vals["tbid"]] = rec
            missing = [i for i, r in enumerate(rows) if r["lcid"] == 0]
            if missing and len(missing) != len(rows):
                raise self._err(blk, f"table {vals['tbid']}: give LCID on every row or on none", line)
            if missing:
                self.pending_table = (rec, missing)
        elif store in ("nsets", "psets", "esets"):
            ids = [r[f"id{i}"] for r in rows for i in range(1, 9)]
            ids = np.array([i for i in ids if i != 0], np.int64)
            vals_ = {k: v for k, v in vals.items() if k != "sid"}
            getattr(d, store)[vals["sid"]] = IdSet(vals["sid"], ids, title, vals_, blk.file, line)
        elif store == "ssets":
            if any(r[f"a{i}"] != 0.0 for r in rows for i in range(1, 5)):
                raise self._err(blk, "segment attributes A1-A4 are not supported (leave them blank)", line)
            seg = np.array([[r["n1"], r["n2"], r["n3"], r["n4"]] for r in rows], np.int64).reshape(-1, 4)
            vals_ = {k: v for k, v in vals.items() if k != "sid"}
            d.ssets[vals["sid"]] = IdSet(vals["sid"], seg, title, vals_, blk.file, line)
        elif store == "history_nodes":
            if rows is not None:
                for r in rows:
                    for i in range(1, 9):
                        if r[f"id{i}"]:
                            d.history_nodes.append(
                                Record(kw, {"id": r[f"id{i}"], "heading": ""}, None, "", blk.file, line)
                            )
            else:
                d.history_nodes.append(Record(kw, vals, None, vals.get("heading", ""), blk.file, line))
        else:
            rec = Record(kw, vals, rows, title, blk.file, line)
            target = getattr(d, store)
            if isinstance(target, dict):
                target[vals[spec.id_field]] = rec
            else:
                target.append(rec)

    # ------------------------------------------------------------------ control keywords
    def _include(self, blk, ctx, path, fmt, name):
        cards = blk.cards()
        if not cards:
            raise self._err(blk, "file name card is missing")
        if not cards[0][1].strip():
            raise self._err(blk, "file name card is blank", cards[0][0])
        lines = [(ln, t) for ln, t in cards if t.strip()]
        names = _join_continued(lines)
        for ln, fname in names:
            if name == "INCLUDE":
                child = self._find_include(fname, path, ctx, ln)
                self._read_file(child, ctx.child(str(child), blk.suffix or ctx.fmt))
            else:
                p = Path(fname)
                if not p.is_absolute():
                    p = path.parent / p
                self.include_paths.append(p)

    def _include_transform(self, blk, ctx, path, fmt):
        lines = blk.cards()
        if not lines:
            raise self._err(blk, "truncated: file name card is missing")
        (ln0, raw), rest = lines[0], lines[1:]
        if raw.rstrip().endswith(" +"):
            raise self._err(blk, "continued include file names are not supported in *INCLUDE_TRANSFORM", ln0)
        fname = raw.strip()
        if not fname:
            raise self._err(blk, "file name card is blank", ln0)
        sub = Block(
            blk.keyword, blk.args, blk.suffix, blk.file, ln0, [t for _, t in rest], [ln for ln, _ in rest]
        )
        groups = self._read_cards(sub, list(_INCLUDE_TRANSFORM_CARDS), fmt, False)
        vals = groups[0][0] if groups else {}
        for k in ("fctmas", "fcttim", "fctlen"):
            if vals.get(k, 1.0) <= 0.0:
                raise self._err(blk, f"{k.upper()} must be positive")
        if vals.get("fcttem", "").strip():
            raise self._err(blk, "FCTTEM (temperature conversion) is not supported")
        if vals.get("prefix", "").strip() or vals.get("suffix", "").strip():
            raise self._err(blk, "PREFIX/SUFFIX are not supported")
        affine = None
        tr = vals.get("tranid", 0)
        if tr:
            tr += ctx.offset("define")
            if tr not in self.transforms:
                raise self._err(blk, f"TRANID {tr} is not defined (define *DEFINE_TRANSFORMATION before it)")
            affine = self.transforms[tr]
        offsets = {
            k: vals.get(k, 0)
            for k in ("idnoff", "ideoff", "idpoff", "idmoff", "idsoff", "idfoff", "iddoff", "idroff")
        }
        units = tuple(vals.get(k, 1.0) for k in ("fctmas", "fcttim", "fctlen"))
        units = None if units == (1.0, 1.0, 1.0) else units
        child = self._find_include(fname, path, ctx, ln0)
        self._read_file(child, ctx.child(str(child), blk.suffix or ctx.fmt, offsets, affine, units))

    def _parameter(self, blk, fmt, name):
        for ln, text in blk.cards():
            if not text.strip():
                continue
            try:
                if name == "PARAMETER":
                    if "," in text:
                        parts = [p.strip() for p in text.split(",")]
                        if len(parts) % 2:
                            parts.append("")
                    else:
                        parts = fl.split_line(text, [width_in(10, fmt)] * 8)
                    for k in range(0, len(parts), 2):
                        self.params.define(parts[k], parts[k + 1])
                else:
                    w = width_in(10, fmt)
                    self.params.define_expression(text[:w], text[w:])
            except fl.FieldError as e:
                raise self._err(blk, str(e), ln) from None

    def _define_transformation(self, blk, ctx, fmt, titled):
        lines = blk.cards()
        if titled:
            lines = lines[1:]
        if not lines:
            raise self._err(blk, "truncated: TRANID card is missing")
        ln, text = lines[0]
        tid = self._parse_card(blk, card("tranid:i"), text, ln, fmt)["tranid"] + ctx.offset("define")
        rows = []
        for ln, text in lines[1:]:
            if not text.strip():
                continue
            r = self._parse_card(blk, _TRANSFORM_ROW, text, ln, fmt)
            rows.append((r["option"].upper(), [r[f"a{i}"] for i in range(1, 8)], ln))
        try:
            m = affine_from_rows([(o, a) for o, a, _ in rows])
        except ValueError as e:
            bad = next((ln for o, _, ln in rows if o not in ("TRANSL", "SCALE", "ROTATE")), blk.line)
            raise self._err(blk, str(e), bad) from None
        if tid in self.transforms:
            raise self._err(blk, f"duplicate TRANID {tid}")
        self.transforms[tid] = m

    # ------------------------------------------------------------------ parts
    def _parts(self, blk, ctx, fmt, inertia):
        lines = blk.cards()
        pos = 0
        while pos < len(lines):
            if all(not t.strip() for _, t in lines[pos:]):
                break
            ln0, title = lines[pos]
            pos += 1
            if pos >= len(lines):
                raise self._err(
                    blk, "truncated: card 2 (PID SECID MID EOSID HGID GRAV ADPOPT TMID) is missing", ln0
                )
            ln, text = lines[pos]
            pos += 1
            v = self._parse_card(blk, PART_CARDS[0], text, ln, fmt)
            self._finish_values(blk, PART_CARDS, v, ctx, ln, blk.keyword)
            ivals = None
            if inertia:
                ic = list(PART_INERTIA_CARDS)
                ivals = {}
                for k, c in enumerate(ic):
                    if pos >= len(lines):
                        raise self._err(blk, f"truncated: inertia card {k + 3} is missing", lines[-1][0])
                    lnc, t = lines[pos]
                    pos += 1
                    ivals.update(self._parse_card(blk, c, t, lnc, fmt))
                if ivals["ircs"] == 1:
                    if pos >= len(lines):
                        raise self._err(blk, "truncated: IRCS=1 needs the local-axes card", lines[-1][0])
                    lnc, t = lines[pos]
                    pos += 1
                    ivals.update(self._parse_card(blk, PART_INERTIA_IRCS, t, lnc, fmt))
                    raise self._err(
                        blk,
                        "IRCS=1 (inertia in local axes) is not supported; give the "
                        "tensor in global axes (IRCS=0)",
                        lnc,
                    )
                if ivals["nodeid"] != 0:
                    raise self._err(
                        blk, "NODEID (centre of mass at a node) is not supported; give XC YC ZC", ln
                    )
                self._finish_values(blk, PART_INERTIA_CARDS, ivals, ctx, ln, blk.keyword)
                if ctx.affine is not None:
                    try:
                        r = ctx.rotation()
                    except ValueError as e:
                        raise self._err(blk, str(e), ln) from None
                    c = ctx.apply_points(np.array([[ivals["xc"], ivals["yc"], ivals["zc"]]]))[0]
                    ivals["xc"], ivals["yc"], ivals["zc"] = (float(x) for x in c)
                    t = np.array(
                        [
                            [ivals["ixx"], ivals["ixy"], ivals["ixz"]],
                            [ivals["ixy"], ivals["iyy"], ivals["iyz"]],
                            [ivals["ixz"], ivals["iyz"], ivals["izz"]],
                        ]
                    )
                    t = r @ t @ r.T
                    for k, (i, j) in {
                        "ixx": (0, 0),
                        "ixy": (0, 1),
                        "ixz": (0, 2),
                        "iyy": (1, 1),
                        "iyz": (1, 2),
                        "izz": (2, 2),
                    }.items():
                        ivals[k] = float(t[i, j])
                    for trip in (("vtx", "vty", "vtz"), ("vrx", "vry", "vrz")):
                        p = r @ np.array([ivals[k] for k in trip])
                        for k, x in zip(trip, p, strict=True):
                            ivals[k] = float(x)
            pid = v["pid"]
            if pid <= 0:
                raise self._err(blk, f"PID must be a positive id, found {pid}", ln)
            if pid in self.deck.parts:
                p0 = self.deck.parts[pid]
                raise self._err(blk, f"duplicate PID {pid} (first defined at {p0.file}:{p0.line})", ln)
            self.deck.parts[pid] = Part(
                pid,
                title.strip(),
                v["secid"],
                v["mid"],
                v["eosid"],
                v["hgid"],
                v["grav"],
                v["adpopt"],
                v["tmid"],
                ivals,
                blk.file,
                ln,
            )
            if v["eosid"] or v["tmid"]:
                raise self._err(
                    blk,
                    "EOSID and TMID must be blank (equations of state and thermal "
                    "materials are not supported)",
                    ln,
                )
            if v["secid"] == 0 or v["mid"] == 0:
                raise self._err(blk, "SECID and MID are required", ln)

    # ------------------------------------------------------------------ finish
    def _finish(self) -> None:
        d = self.deck
        n = self.bulk["node"]
        d.node_id = n.get("id", np.int64, (0,))
        d.node_xyz = n.get("xyz", np.float64, (0, 3))
        d.node_tc = n.get("tc", np.int64, (0,))
        d.node_rc = n.get("rc", np.int64, (0,))
        s = self.bulk["shell"]
        d.shell_id, d.shell_pid = s.get("id", np.int64, (0,)), s.get("pid", np.int64, (0,))
        d.shell_nodes, d.shell_thickness = s.get("nodes", np.int64, (0, 4)), s.get("thickness", float, (0, 4))
        s = self.bulk["solid"]
        d.solid_id, d.solid_pid = s.get("id", np.int64, (0,)), s.get("pid", np.int64, (0,))
        d.solid_nodes = s.get("nodes", np.int64, (0, 8))
        s = self.bulk["beam"]
        d.beam_id, d.beam_pid = s.get("id", np.int64, (0,)), s.get("pid", np.int64, (0,))
        d.beam_nodes, d.beam_flags = s.get("nodes", np.int64, (0, 3)), s.get("flags", np.int64, (0, 5))
        s = self.bulk["discrete"]
        d.discrete_id, d.discrete_pid = s.get("id", np.int64, (0,)), s.get("pid", np.int64, (0,))
        d.discrete_nodes, d.discrete_vid = s.get("nodes", np.int64, (0, 2)), s.get("vid", np.int64, (0,))
        d.discrete_s, d.discrete_pf = s.get("s", float, (0,)), s.get("pf", np.int64, (0,))
        d.discrete_offset = s.get("offset", float, (0,))
        s = self.bulk["mass"]
        d.mass_id, d.mass_nid = s.get("id", np.int64, (0,)), s.get("nid", np.int64, (0,))
        d.mass_mass, d.mass_pid = s.get("mass", float, (0,)), s.get("pid", np.int64, (0,))
        scale_curves(self)
        check_deck(d, self)


def _set_kind(styp: int):
    return {0: "sset", 1: "eset", 2: "pset", 3: "part", 4: "nset", 6: "pset"}.get(styp)


def _join_continued(lines):
    """File names may continue on the next card when a line ends with ' +'."""
    out, cur, first = [], "", None
    for ln, t in lines:
        t = t.rstrip()
        if first is None:
            first = ln
        if t.endswith(" +"):
            cur += t[:-2].strip()
            continue
        out.append((first, cur + t.strip()))
        cur, first = "", None
    if cur:
        out.append((first, cur))
    return out


def _unsupported_message(name: str) -> str:
    fam = name.split("_")[0]
    near = [k for k in supported_keywords() if k.split("_")[0] == fam]
    hint = f"; supported *{fam}_ keywords: {', '.join('*' + k for k in near[:12])}" if near else ""
    return f"keyword not supported by pedcert (pass --ignore {name} to skip it){hint}"


def _withheld(err: DeckError) -> DeckError:
    """``err`` without the text of the file it points to: quoted fragments and an unknown keyword
    name are replaced (an include outside the deck's folder may be any file on the machine)."""
    msg = re.sub(r"'[^']*'|\"[^\"]*\"", "<text not shown>", err.message)
    kw = err.keyword
    if kw and kw not in SPECS and kw not in MODEL_SPECIAL + CONTROL_SPECIAL:
        msg = msg.replace(kw, "<keyword>")
        kw = None
    return DeckError(f"{msg} (file outside the deck's folder: its text is not shown)", err.file, err.line, kw)


def read_deck(path, ignore=()) -> Deck:
    """Read a keyword deck and its includes; see the module docstring."""
    return Reader(ignore).read(path)
