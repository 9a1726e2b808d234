"""Issue 20, finding 13: ISO-MME packs: bad channel files are errors, NaN is reported, duplicates
refused, bracketed test names found, and DYNASAUR packs with a time channel read."""

from __future__ import annotations

import re

import numpy as np
import pytest

from pedcert.results.isomme import read_case_isomme, write_case_isomme
from pedcert.testing import synthetic_case


@pytest.fixture
def pack(tmp_path):
    return write_case_isomme(synthetic_case("FCR40"), tmp_path)


def _chan(folder, k=1):
    return folder / "Channel" / f"{folder.name}.{k:03d}"


def _n_channels(folder):
    return len([p for p in (folder / "Channel").iterdir() if re.fullmatch(r"\.\d{3}", p.suffix)])


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "no 'Channel code' line"),
        (bytes(range(256)) * 4, "not UTF-8 text"),
        (b"random words, nothing else\n", "no 'Channel code' line"),
    ],
)
def test_broken_channel_file_is_an_error(pack, content, message):
    f = _chan(pack, 3)
    f.write_bytes(content)
    with pytest.raises(ValueError, match=message) as e:
        read_case_isomme(pack)
    assert str(f) in str(e.value)


def test_nan_in_a_channel_is_reported(pack):
    f = _chan(pack, 3)
    lines = f.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("Number of samples")) + 10
    lines[k] = "NaN"
    lines[k + 1] = "inf"
    f.write_text("\n".join(lines) + "\n")
    cr = read_case_isomme(pack)
    msgs = [m for _, _, m in cr.reader_findings]
    assert any(str(f) in m and "2 NaN/inf value(s)" in m for m in msgs), msgs


def test_duplicate_channel_is_refused(pack):
    n = _n_channels(pack)
    src = _chan(pack, 3)
    dup = _chan(pack, n + 1)
    dup.write_text(src.read_text())
    with pytest.raises(ValueError, match="given twice") as e:
        read_case_isomme(pack)
    assert src.name in str(e.value) and dup.name in str(e.value)


def test_test_name_with_brackets_is_found(tmp_path, pack):
    new = tmp_path / "FCR_40kph_AM50[run1]"
    pack.rename(new)
    for p in list(new.rglob("FCR_40kph_AM50.*")):
        p.rename(p.with_name(p.name.replace("FCR_40kph_AM50", "FCR_40kph_AM50[run1]")))
    cr = read_case_isomme(new)
    assert cr.case == "FCR40"


def test_comment_scalar_not_a_number_names_the_file(pack):
    mme = pack / f"{pack.name}.mme"
    mme.write_text(mme.read_text().replace("pedcert.hivel=", "pedcert.hivel=fast"))
    with pytest.raises(ValueError, match=r"pedcert\.hivel") as e:
        read_case_isomme(pack)
    assert str(mme) in str(e.value)


def _dynasaur(pack, times):
    """Rewrite the pack as DYNASAUR writes it: time as its own channel (code 00TIRS000000TI00,
    transducer type Time), Sampling interval and Time of first sample NOVALUE in every file."""
    head = [
        "Name of the channel         :Time",
        "Channel code                :00TIRS000000TI00",
        "Unit                        :ms",
        "Transducer type             :Time",
        "Sampling interval           :NOVALUE",
        "Time of first sample        :NOVALUE",
        f"Number of samples           :{len(times)}",
    ]
    for k in range(1, _n_channels(pack) + 1):
        f = _chan(pack, k)
        text = f.read_text()
        if "TIRS" in text.split("Channel code", 1)[1].splitlines()[0]:
            f.write_text("\n".join(head) + "\n" + "\n".join(repr(float(t)) for t in times) + "\n")
            continue
        text = re.sub(r"(Sampling interval\s*:).*", r"\1NOVALUE", text)
        text = re.sub(r"(Time of first sample\s*:).*", r"\1NOVALUE", text)
        f.write_text(text)


def test_dynasaur_pack_with_a_time_channel_reads(pack):
    ref = synthetic_case("FCR40")
    _dynasaur(pack, list(np.asarray(ref.time_ms, float)))
    cr = read_case_isomme(pack)
    np.testing.assert_array_equal(cr.time_ms, ref.time_ms)
    assert not [m for _, sev, m in cr.reader_findings if "uniform" in m]


def test_dynasaur_time_channel_not_uniform_is_said(pack):
    ref = synthetic_case("FCR40")
    t = np.asarray(ref.time_ms, float).copy()
    t[100:] += 0.05  # one step of 0.15 ms
    _dynasaur(pack, list(t))
    cr = read_case_isomme(pack)
    np.testing.assert_array_equal(cr.time_ms, t)
    msgs = [m for _, _, m in cr.reader_findings if "not uniform" in m]
    assert msgs and "0.15" in msgs[0], cr.reader_findings
