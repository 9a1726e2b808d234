"""The dossier renders for full and partial result sets as well-formed XHTML; JUnit and JSON shapes."""

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from pedcert.report.dossier import render_html
from pedcert.rules.checks import NO_LANDMARKS, check_result_set
from pedcert.rules.junit import write_junit
from pedcert.rules.ruleset import load_ruleset
from pedcert.rules.verdict import write_json
from pedcert.testing import corridor_set_around, synthetic_result_set

XHTML = "{http://www.w3.org/1999/xhtml}"
SVG = "{http://www.w3.org/2000/svg}"
SECTIONS = ("summary", "hit", "corridors", "quality", "posture", "findings", "parameters", "provenance")


@pytest.fixture(scope="module")
def rs():
    return load_ruleset()


@pytest.fixture(scope="module")
def full(rs):
    res = synthetic_result_set()
    signals = list(rs.value("trajectory.signals")) + list(rs.value("force.signals"))
    cset = corridor_set_around(res, signals)
    res.cases["FCR40"].sensors["HC"][700, 0] += 50.0  # one exceedance to mark
    return check_result_set(res, rs, cset, inputs=[{"path": "synthetic", "sha256": "0" * 64}]), cset


@pytest.fixture(scope="module")
def partial(rs):
    res = synthetic_result_set(["FCR40", "SUV50"])
    res.cases["SUV50"].sensors["T12"][50:60] = np.nan
    return check_result_set(res, rs, None)


def _sections(path):
    root = ET.parse(path).getroot()  # strict XML parser: raises on malformed markup
    assert root.tag == f"{XHTML}html"
    ids = {el.get("id") for el in root.iter(f"{XHTML}div")}
    for s in SECTIONS:
        assert s in ids, s
    return root


def test_full_dossier(tmp_path, full):
    verdict, cset = full
    p = render_html(verdict, cset, tmp_path / "dossier.html")
    root = _sections(p)
    figures = [d for d in root.iter(f"{XHTML}div") if d.get("class") == "figure"]
    svgs = [el for d in figures for el in d if el.tag == f"{SVG}svg"]
    assert len(svgs) == 13  # HIT overview + one figure (7 signal panels) per case
    # every case figure carries its legend, the window-end line explained
    legends = ["".join(p.itertext()) for d in figures for p in d if p.get("class") == "legend"]
    window = "window end: the earlier of H and the corridor end"
    assert len(legends) == 12 and all(window in t for t in legends)
    text = p.read_text()
    # Self-contained: no external resource of any kind (namespace URIs are only names).
    for needle in ('href="http', "href='http", "src=", "<link", "<script", "url(http", "@import"):
        assert needle not in text, needle
    assert "FAIL" in text and "synthetic-test" in text and "NOT official" in text
    assert "first exceedance" in text
    assert text.count('<tr><td class="l">FCR40</td>') >= 2


def test_partial_dossier(tmp_path, partial):
    p = render_html(partial, None, tmp_path / "dossier.html")
    _sections(p)
    text = p.read_text()
    assert "missing" in text and NO_LANDMARKS in text and "no corridor set" in text
    assert "sensors/T12" in text  # the NaN finding names the channel


def test_verdict_json_shape(tmp_path, full):
    verdict, _ = full
    d = json.loads(write_json(verdict, tmp_path / "v.json").read_text())
    assert d["passed"] is False and d["rule_set"]["name"] == "tb024-v1-am50"
    assert d["corridor_set"]["name"] == "synthetic-test" and d["corridor_set"]["official"] is False
    c = d["cases"]["FCR40"]
    for k in ("status", "hit_ms", "hit_ref_ms", "hit_min_ms", "hit_max_ms", "checks"):
        assert k in c
    rules = {ch["rule"] for ch in c["checks"]}
    assert {"HIT", "HC_x", "HBM_GV", "quality.hourglass", "posture"} <= rules
    ch = next(x for x in c["checks"] if x["rule"] == "HC_x")
    assert set(ch) >= {"rule", "passed", "value", "limits", "worst_time_ms", "margin"}
    assert ch["passed"] is False and ch["worst_time_ms"] == pytest.approx(68.0)


def test_junit(tmp_path, partial):
    root = ET.parse(write_junit(partial, tmp_path / "j.xml")).getroot()
    suites = {s.get("name"): s for s in root.iter("testsuite")}
    assert len(suites) == 12
    fcr = suites["FCR40"]
    assert int(fcr.get("tests")) == len(partial.cases["FCR40"].checks)
    assert int(fcr.get("failures")) == 0 and int(fcr.get("skipped")) == 8  # 7 corridors + posture
    assert suites["MPV30"].find("testcase/failure").get("type") == "missing"
    assert int(suites["SUV50"].get("failures")) >= 1
