"""ISO-MME 1.6 export and import with the TB 024 pedestrian certification channel codes.

Layout per case (REFERENCES.md §2, after DYNASAUR's TB 024 export)::

    <TEST>/<TEST>.mme            test header, ``Key<padded to 28>:value`` lines
    <TEST>/Channel/<TEST>.chn    channel summary, ``Name of channel 001:<code> / <name>``
    <TEST>/Channel/<TEST>.001    one file per channel: header lines, then one value per line

``<TEST>`` is e.g. ``FCR_30kph_AM50``. Channel codes come from
``reference_data/isomme_channels_tb024.csv``; times in ms, lengths mm, forces kN, energies J,
masses kg, accelerations g, velocities m/s. HIT and WAD are one-sample channels. pedcert's
other scalars (c_ms, h_ms, HIVel, status, model mass, time base) are ``Comments`` lines
``pedcert.<key>=<value>`` in the .mme file. On import, channels in another unit of the same
kind (m, N, s, kJ, ...) are converted; a ``?`` in a table code matches any character (an
exact code wins). A channel whose code is not in the table is skipped and becomes a warning
finding of the case (``CaseResult.reader_findings``): it cannot be checked, but it must not
stop the rest of the pack from being read.
"""

from __future__ import annotations

import csv
import glob
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pedcert.data import reference_file
from pedcert.results.case import CaseResult, ResultSet
from pedcert.results.channels import assemble, flatten, unit_factor

KEY_WIDTH = 28
SIZE = "AM50"


@dataclass(frozen=True)
class ChannelCode:
    signal: str
    code: str
    unit: str
    name: str
    source: str


def channel_table() -> list[ChannelCode]:
    """The bundled code table (validated: unique signals and codes)."""
    path = reference_file("isomme_channels_tb024.csv")
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(ln for ln in fh if not ln.startswith("#")))
    out = [ChannelCode(r["signal"], r["code"], r["unit"], r["name"], r["source"]) for r in rows]
    for attr in ("signal", "code"):
        vals = [getattr(c, attr) for c in out]
        if len(set(vals)) != len(vals):
            raise ValueError(f"{path}: duplicate {attr}")
    return out


def match_code(code: str, by_code: dict[str, ChannelCode]) -> ChannelCode | None:
    """The table entry for ``code``: exact match first, then a pattern with ``?`` wildcards."""
    if code in by_code:
        return by_code[code]
    for pattern, cc in by_code.items():
        if "?" in pattern and len(pattern) == len(code):
            if all(p == "?" or p == c for p, c in zip(pattern, code, strict=True)):
                return cc
    return None


def mme_test_name(case: str) -> str:
    m = re.fullmatch(r"([A-Z]+)(\d+)", case)
    return f"{m[1]}_{m[2]}kph_{SIZE}" if m else case


def case_name(test: str) -> str:
    m = re.fullmatch(r"([A-Za-z]+)_(\d+)kph(?:_\w+)?", test)
    return f"{m[1].upper()}{m[2]}" if m else test


def _line(key: str, value) -> str:
    return f"{key:<{KEY_WIDTH}}:{value}"


def _fmt(x: float) -> str:
    return repr(float(x)) if np.isfinite(x) else "NaN"


def write_case_isomme(cr: CaseResult, root: str | Path) -> Path:
    """Write one case as ``root/<TEST>/``; returns that folder."""
    test = mme_test_name(cr.case)
    folder = Path(root) / test
    chan_dir = folder / "Channel"
    chan_dir.mkdir(parents=True, exist_ok=True)
    codes = {c.signal: c for c in channel_table()}
    flat = flatten(cr)
    t = flat["time_ms"]
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    chans: list[tuple[ChannelCode, np.ndarray, float]] = []
    skipped = []
    for sig, values in flat.items():
        if sig in codes:
            chans.append((codes[sig], values, float(t[0])))
        else:
            skipped.append(sig)
    for sig in ("hit_ms", "wad_mm"):
        v = getattr(cr, sig)
        if v is not None:
            chans.append((codes[sig], np.array([float(v)]), 0.0))
    mme = [
        _line("Data format edition number", "1.6"),
        _line("Laboratory name", "pedcert"),
        _line("Customer name", "Euro NCAP"),
        _line("Title", f"TB 024 pedestrian certification {cr.case}"),
        _line("Type of the test", "Pedestrian"),
        _line("Subtype of the test", "Certification"),
        _line("Size", SIZE),
        _line("Number of test objects", 1),
    ]
    scal = {"case": cr.case, "time_base": cr.time_base, "status": cr.status, "message": cr.message}
    for k in ("c_ms", "h_ms", "hivel", "model_mass_kg"):
        if getattr(cr, k) is not None:
            scal[k] = repr(float(getattr(cr, k)))
    for k, v in scal.items():
        mme.append(_line("Comments", f"pedcert.{k}={str(v).replace(chr(10), ' ')}"))
    if skipped:
        mme.append(_line("Comments", f"pedcert.not_exported={','.join(skipped)}"))
    (folder / f"{test}.mme").write_text("\n".join(mme) + "\n", encoding="utf-8")
    chn = [_line("Instrumentation standard", "ISO 6487"), _line("Number of channels", len(chans))]
    for i, (code, values, t0) in enumerate(chans, start=1):
        chn.append(_line(f"Name of channel {i:03d}", f"{code.code} / {code.name}"))
        head = [
            _line("Name of the channel", code.name),
            _line("Laboratory channel code", "NOVALUE"),
            _line("Customer channel code", "NOVALUE"),
            _line("Channel code", code.code),
            _line("Location", "NOVALUE"),
            _line("Direction", code.code[-2] if code.code[-2] in "XYZR" else "NOVALUE"),
            _line("Filter class", "NOVALUE"),
            _line("Channel frequency class", "NOVALUE"),
            _line("Unit", code.unit),
            _line("Transducer type", "NOVALUE"),
            _line("Pre-filter type", "NOVALUE"),
            _line("Cut off frequency", "NOVALUE"),
            _line("Channel amplitude class", "NOVALUE"),
            _line("Sampling interval", _fmt(dt) if values.size > 1 else "NOVALUE"),
            _line("Bit resolution", "NOVALUE"),
            _line("Time of first sample", _fmt(t0)),
            _line("Number of samples", values.size),
            _line("Comments", f"pedcert.signal={code.signal}; code source: {code.source}"),
        ]
        body = "\n".join(_fmt(x) for x in values)
        (chan_dir / f"{test}.{i:03d}").write_text("\n".join(head) + "\n" + body + "\n", encoding="utf-8")
    (chan_dir / f"{test}.chn").write_text("\n".join(chn) + "\n", encoding="utf-8")
    return folder


def write_isomme_set(rs: ResultSet, root: str | Path) -> Path:
    root = Path(root)
    for cr in rs.cases.values():
        write_case_isomme(cr, root)
    return root


def _header(lines: list[str], where: str) -> tuple[dict[str, list[str]], int]:
    """Header key -> values (keys may repeat), and the index of the first data line."""
    out: dict[str, list[str]] = {}
    for i, ln in enumerate(lines):
        if ":" in ln and not re.match(r"^\s*[-+0-9.eEnaN]+\s*$", ln):
            k, _, v = ln.partition(":")
            out.setdefault(k.strip(), []).append(v.strip())
        else:
            return out, i
    return out, len(lines)


def _text(path: Path) -> str:
    """A header or channel file as text; ValueError naming it when it is not UTF-8."""
    try:
        return path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as err:
        raise ValueError(
            f"{path}: not UTF-8 text (byte 0x{err.object[err.start]:02x} at offset {err.start})"
        ) from None


def _time_base(t: np.ndarray, f: Path) -> str | None:
    """None when the time channel is uniform to float round-off, else what is wrong with it."""
    if t.size < 2:
        return None
    d = np.diff(t)
    if not np.isfinite(t).all() or (d <= 0).any():
        raise ValueError(f"{f}: the time channel is not finite and strictly increasing")
    dt = float(np.median(d))
    dev = float(np.max(np.abs(d - dt)))
    if dev <= 1e-6 * max(dt, abs(float(t[-1]))):
        return None
    i = int(np.argmax(np.abs(d - dt)))
    return (
        f"{f}: time channel not uniform: step {d[i]:.6g} ms at sample {i + 1} (t = {t[i]:.6g} ms) "
        f"against the median {dt:.6g} ms; the samples are taken at their own times"
    )


def read_case_isomme(folder: str | Path) -> CaseResult:
    """Read one ``<TEST>/`` folder; ValueError names the file and the field on bad content.

    The time base is the time channel (code ``??TIRS??????TI?0``, as DYNASAUR writes it, with
    "Sampling interval" and "Time of first sample" NOVALUE) when there is one (a non-uniform one
    is read as it is and reported); otherwise those two header fields of the sampled channels.
    """
    folder = Path(folder)
    mmes = sorted(folder.glob("*.mme"))
    if not mmes:
        raise ValueError(f"{folder}: no .mme file")
    mme = mmes[0]
    test = mme.stem
    head, _ = _header(_text(mme).splitlines(), str(mme))
    edition = head.get("Data format edition number", ["?"])[0]
    if edition != "1.6":
        raise ValueError(f"{mme}: Data format edition number '{edition}', expected 1.6")
    scal = {}
    for c in head.get("Comments", []):
        if c.startswith("pedcert.") and "=" in c:
            k, _, v = c[8:].partition("=")
            scal[k] = v
    by_code = {c.code: c for c in channel_table()}
    chan_dir = folder / "Channel"
    # glob.escape: a test name may hold [ ] (a glob character class otherwise)
    files = sorted(p for p in chan_dir.glob(f"{glob.escape(test)}.*") if re.fullmatch(r"\d{3}", p.suffix[1:]))
    if not files:
        raise ValueError(f"{chan_dir}: no channel files {test}.001 ...")
    channels: dict[str, np.ndarray] = {}
    source: dict[str, Path] = {}
    sampled: list[tuple[Path, dict, int]] = []
    scalars: dict[str, float] = {}
    unknown = []
    findings: list[tuple[str, str, str]] = []
    for f in files:
        lines = _text(f).splitlines()
        h, i0 = _header(lines, str(f))
        if "Channel code" not in h:
            raise ValueError(f"{f}: no 'Channel code' line; not an ISO-MME channel file")
        code = h["Channel code"][0]
        cc = match_code(code, by_code)
        if cc is None:
            unknown.append(f"{f.name}: {code or '(empty Channel code)'}")
            continue
        if cc.signal in source:
            raise ValueError(
                f"{chan_dir}: channel {cc.signal} given twice ({source[cc.signal].name} and {f.name})"
            )
        source[cc.signal] = f
        try:
            values = np.array([float(x) for x in lines[i0:] if x.strip()], dtype=float)
        except ValueError:
            raise ValueError(f"{f}: a data line is not a number") from None
        n_decl = h.get("Number of samples", [""])[0]
        if not n_decl.isdigit() or int(n_decl) != values.size:
            raise ValueError(f"{f}: Number of samples '{n_decl}' but {values.size} values")
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            findings.append(
                (cc.signal, "warning", f"{f}: {bad.size} NaN/inf value(s), first at sample {int(bad[0]) + 1}")
            )
        unit = h.get("Unit", [""])[0]
        try:
            values = values * unit_factor(unit, cc.unit)
        except ValueError as err:
            raise ValueError(f"{f}: {err} (channel {code})") from None
        if cc.signal in ("hit_ms", "wad_mm"):
            scalars[cc.signal] = float(values[0])
            continue
        channels[cc.signal] = values
        if values.size > 1:
            sampled.append((f, h, values.size))
    if "time_ms" in channels:
        note = _time_base(channels["time_ms"], source["time_ms"])
        if note:
            findings.append(("time_ms", "warning", note))
    else:
        if not sampled:
            raise ValueError(f"{chan_dir}: no time channel and no sampled channel")
        f, h, n_s = sampled[0]
        try:
            t0 = float(h["Time of first sample"][0])
            dt = float(h["Sampling interval"][0])
        except (KeyError, ValueError):
            raise ValueError(
                f"{f}: Time of first sample / Sampling interval missing or not numbers, and the pack "
                "has no time channel (code ??TIRS??????TI?0)"
            ) from None
        channels["time_ms"] = t0 + dt * np.arange(n_s)
    n = channels["time_ms"].size
    for sig, v in channels.items():
        if v.size != n:
            raise ValueError(f"{chan_dir}: channel {sig} has {v.size} samples, time has {n}")
    case = scal.get("case", case_name(test))
    cr = assemble(case, channels, str(folder))
    cr.hit_ms = scalars.get("hit_ms")
    cr.wad_mm = scalars.get("wad_mm")
    for k in ("c_ms", "h_ms", "hivel", "model_mass_kg"):
        if k in scal:
            try:
                setattr(cr, k, float(scal[k]))
            except ValueError:
                raise ValueError(f"{mme}: Comments pedcert.{k}={scal[k][:40]!r} is not a number") from None
    cr.time_base = scal.get("time_base", "c")
    cr.status = scal.get("status", "ok")
    cr.message = scal.get("message", "")
    cr.provenance = {"source": str(folder), "format": "ISO-MME 1.6"}
    for u in unknown:
        cr.reader_findings.append(
            (u.split(": ", 1)[1], "warning", f"{chan_dir}/{u}: channel code not in the TB 024 table; skipped")
        )
    cr.reader_findings.extend(findings)
    return cr


def read_isomme_set(root: str | Path, case: str | None = None) -> ResultSet:
    """A folder of ``<TEST>/`` folders, or one ``<TEST>/`` folder."""
    root = Path(root)
    folders = (
        [root] if list(root.glob("*.mme")) else sorted(p for p in root.iterdir() if list(p.glob("*.mme")))
    )
    if not folders:
        raise ValueError(f"{root}: no ISO-MME test folder (<TEST>/<TEST>.mme)")
    rs = ResultSet(meta={"format": "ISO-MME 1.6", "source": str(root)})
    for f in folders:
        cr = read_case_isomme(f)
        if case is not None and cr.case != case:
            continue
        rs.cases[cr.case] = cr
    if case is not None and case not in rs.cases:
        raise ValueError(f"{root}: case '{case}' not found")
    return rs
