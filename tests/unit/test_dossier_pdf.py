"""Issue 20: the PDF dossier is the dossier's XHTML printed by WeasyPrint; read here as a reviewer
reads it, through ``pdftotext`` (Debian poppler-utils): the banner and the corridor set it rests
on, the failed rules, table headers with units, hashes whole, nothing beyond the page edge, no
page holding one lone figure. Without WeasyPrint, ``check --pdf`` is one line naming the extra.
"""

from __future__ import annotations

import hashlib
import re
import shutil
import subprocess

import pytest

from pedcert.report.dossier import dossier_html, render_pdf
from pedcert.report.pdf import PdfUnavailable, require_pdf
from pedcert.rules.checks import check_result_set
from pedcert.rules.ruleset import load_ruleset
from pedcert.testing import corridor_set_around, reference_landmarks, synthetic_result_set

A4_WIDTH_PT = 595.28  # ISO 216: 210 mm
RIGHT_MARGIN_PT = 12 / 25.4 * 72  # the template's @page margin


def _why_not() -> str | None:
    try:
        require_pdf()
    except PdfUnavailable as exc:
        return str(exc)
    if shutil.which("pdftotext") is None:
        return "pdftotext not installed (Debian poppler-utils; .ci/run installs it)"
    return None


needs_pdf = pytest.mark.skipif(_why_not() is not None, reason=_why_not() or "")
INPUT_SHA = hashlib.sha256(b"pedcert test input").hexdigest()


def _verdict(landmarks: bool, exceed: bool):
    rs = load_ruleset()
    signals = list(rs.value("trajectory.signals")) + list(rs.value("force.signals"))
    res = synthetic_result_set()
    cset = corridor_set_around(res, signals)
    if exceed:
        res.cases["FCR40"].sensors["HC"][700, 0] += 50.0  # HC_x of FCR40 leaves its corridor
    if landmarks:
        lm = reference_landmarks()
        for cr in res.cases.values():
            cr.landmarks = dict(lm)
    inputs = [{"path": "/data/submission/results.h5", "sha256": INPUT_SHA}]
    return check_result_set(res, rs, cset, inputs=inputs, rule_set_sha256="ab" * 32), cset


def _text(pdf, *args: str) -> str:
    return subprocess.run(
        ["pdftotext", *args, str(pdf), "-"], check=True, capture_output=True, text=True
    ).stdout


def _flat(text: str) -> str:
    return " ".join(text.split())


@pytest.fixture(scope="module")
def failed_pdf(tmp_path_factory):
    if _why_not():
        pytest.skip(_why_not())
    v, cset = _verdict(landmarks=False, exceed=True)
    return render_pdf(v, cset, tmp_path_factory.mktemp("pdf") / "dossier.pdf")


@needs_pdf
def test_banner_rests_on_the_corridor_set_and_failed_rules_are_named(failed_pdf):
    text = _flat(_text(failed_pdf, "-layout"))
    assert "NOT CERTIFIED – FAIL" in text
    rests_on = "rule set tb024-v1-am50 v1; corridor set synthetic-test (NOT official); 12 load case(s)"
    assert f"rests on: {rests_on}" in text
    assert re.search(r"FCR40 failed HC_x \d", text), "the summary row names the failed rule"
    assert "pedcert dossier – NOT CERTIFIED – FAIL" in text  # every page's footer
    assert re.search(r"page 1 of \d+", text)


@needs_pdf
def test_tables_carry_their_headers_with_units(failed_pdf):
    text = _flat(_text(failed_pdf, "-raw"))
    for header in ("HIT [ms]", "reference [ms]", "HIVel [m/s]", "WAD [mm]", "deviation [%]", "value [%]",
                   "limit [%]", "SHA-256", "first exceedance [ms]", "worst value [unit]"):  # fmt: skip
        assert header in text, header


@needs_pdf
def test_hashes_whole_and_nothing_beyond_the_page_edge(failed_pdf):
    text = _text(failed_pdf, "-layout")
    assert INPUT_SHA in text and "ab" * 32 in text  # on one line, not cut or wrapped
    bbox = _text(failed_pdf, "-bbox")
    widths = [float(w) for w in re.findall(r'<page width="([\d.]+)"', bbox)]
    assert widths and all(abs(w - A4_WIDTH_PT) < 1 for w in widths)
    x_max = [float(x) for x in re.findall(r'xMax="([\d.]+)"', bbox)]
    assert max(x_max) <= A4_WIDTH_PT - RIGHT_MARGIN_PT + 1.0


@needs_pdf
def test_figures_have_company_and_their_legend(failed_pdf):
    pages = _text(failed_pdf, "-layout").split("\f")
    legend = "window end: the earlier of H and the corridor end"
    assert sum(p.count(legend) for p in pages) == 12  # one legend under each case figure
    for k, page in enumerate(pages):
        if page.count(legend) == 1:
            # a page with one figure must also hold something else: a table (its "note"
            # column) or a section heading
            assert "note" in page or "Quality criteria" in page or "Trajectory" in page, f"page {k + 1}"


@needs_pdf
def test_certified_banner_in_the_pdf(tmp_path):
    v, cset = _verdict(landmarks=True, exceed=False)
    assert v.certified
    text = _flat(_text(render_pdf(v, cset, tmp_path / "d.pdf", html=dossier_html(v, cset)), "-layout"))
    banner = "CERTIFIED (every rule of every load case evaluated and passed; corridor set synthetic-test"
    assert banner in text
    assert "NOT CERTIFIED" not in text


def test_check_pdf_without_weasyprint_is_one_line_naming_the_extra(tmp_path, monkeypatch):
    """No WeasyPrint: exit 2 before any work, one line naming pedcert[pdf], no traceback, no files."""
    import sys

    from typer.testing import CliRunner

    from pedcert.cli import app
    from pedcert.results.hdf5 import write_results

    p = write_results(synthetic_result_set(["FCR40"]), tmp_path / "results.h5")
    monkeypatch.setitem(sys.modules, "weasyprint", None)  # import weasyprint -> ImportError
    out = tmp_path / "o"
    r = CliRunner().invoke(app, ["check", str(p), "--case", "FCR40", "--out", str(out), "--pdf"])
    assert r.exit_code == 2, r.output
    lines = r.output.strip().splitlines()
    assert lines == [
        "pedcert check: the PDF dossier needs WeasyPrint, which is not installed: "
        "pip install 'pedcert[pdf]' (or drop --pdf)"
    ]
    assert "Traceback" not in r.output and not out.exists()
