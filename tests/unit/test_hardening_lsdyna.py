"""Issue 20, finding 5: a corrupted LS-DYNA ASCII line is an error with its line number, never a
silent skip that shifts the data by a sample."""

from __future__ import annotations

from pathlib import Path

import pytest

from pedcert.results.errors import ResultsInputError
from pedcert.results.lsdyna.glstat import read_glstat
from pedcert.results.lsdyna.matsum import read_matsum
from pedcert.results.lsdyna.nodout import read_nodout
from pedcert.results.lsdyna.rcforc import read_rcforc
from pedcert.results.lsdyna.sleout import read_sleout

DATA = Path(__file__).resolve().parents[1] / "data" / "lsdyna"
READERS = {
    "rcforc_tricky": read_rcforc,
    "glstat_tricky": read_glstat,
    "matsum_tricky": read_matsum,
    "nodout_tricky": read_nodout,
    "sleout_tricky": read_sleout,
}


def _data_lines(lines: list[str]) -> list[int]:
    """Indices of lines carrying an E-format number after the two header lines."""
    import re

    return [k for k, ln in enumerate(lines) if k > 1 and re.search(r"\d\.\d+[EeDd]?[+-]\d", ln)]


@pytest.mark.parametrize("name", list(READERS))
@pytest.mark.parametrize("garbage", ["\x00\x13\x7f", "#@!x "])
def test_garbage_at_the_start_of_a_data_line_is_an_error_with_its_line(tmp_path, name, garbage):
    lines = (DATA / name).read_text(encoding="latin-1").splitlines()
    k = _data_lines(lines)[2]
    lines[k] = garbage + lines[k]
    p = tmp_path / name.split("_")[0]
    p.write_text("\n".join(lines) + "\n", encoding="latin-1")
    with pytest.raises(ResultsInputError, match=rf"line {k + 1}\b") as e:
        READERS[name](p)
    assert str(p) in str(e.value)


@pytest.mark.parametrize("name", list(READERS))
def test_a_one_megabyte_line_is_an_error(tmp_path, name):
    lines = (DATA / name).read_text(encoding="latin-1").splitlines()
    lines.insert(3, "x" * 1_000_000)
    p = tmp_path / name.split("_")[0]
    p.write_text("\n".join(lines) + "\n", encoding="latin-1")
    with pytest.raises(ResultsInputError, match=r"line 4: 1000000 characters, longer than 1024"):
        READERS[name](p)


def test_rcforc_garbage_on_twenty_lines_does_not_shift_forces(tmp_path):
    """The campaign's case: 20 master/slave lines with garbage in front were dropped and every
    later state shifted by one sample."""
    lines = (DATA / "rcforc_tricky").read_text(encoding="latin-1").splitlines()
    idx = [k for k, ln in enumerate(lines) if ln.lstrip().startswith(("slave", "master"))][:20]
    for k in idx:
        lines[k] = "\x1b[0m" + lines[k]
    p = tmp_path / "rcforc"
    p.write_text("\n".join(lines) + "\n", encoding="latin-1")
    with pytest.raises(ResultsInputError, match=rf"line {idx[0] + 1}: control characters"):
        read_rcforc(p)


@pytest.mark.parametrize("name", list(READERS))
def test_the_fixtures_still_read(name):
    READERS[name](DATA / name)
