"""Issue 20: dossier.html as a reviewer's browser shows it (headless Chromium, Debian ``chromium``).

The dossier carries no script; a probe page next to it loads it in an iframe and reports what is
visible (non-zero box, not hidden): the banner, the failed rules, every figure at the full width
of its block, each legend. Chromium's console log must hold no message from the dossier.
Marked ``browser``; skipped with the reason when chromium is not installed (.ci/run installs it).
"""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest

from pedcert.report.dossier import render_html
from pedcert.rules.checks import check_result_set
from pedcert.rules.ruleset import load_ruleset
from pedcert.testing import corridor_set_around, synthetic_result_set

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (Debian package chromium)"),
]

PROBE = """<!DOCTYPE html><html><body>
<iframe id="f" src="dossier.html" style="width: 1280px; height: 1000px"></iframe>
<pre id="out">pending</pre>
<script>
document.getElementById("f").addEventListener("load", function () {
  var d = this.contentDocument, out = [];
  function shown(el) {
    if (!el) return false;
    var r = el.getBoundingClientRect(), s = d.defaultView.getComputedStyle(el);
    return r.width > 0 && r.height > 0 && s.visibility !== "hidden" && s.display !== "none";
  }
  var b = d.querySelector(".banner");
  out.push("banner=" + (shown(b) ? b.textContent : "HIDDEN"));
  d.querySelectorAll("#cases tbody tr").forEach(function (tr) {
    var c = tr.querySelector(".failed-rules");
    out.push("rules " + tr.cells[0].textContent + "=" + (shown(c) ? c.textContent : "HIDDEN"));
  });
  d.querySelectorAll("div.figure").forEach(function (f) {
    var s = f.querySelector(":scope > svg"), lg = f.querySelector(".legend");
    out.push("figure " + f.id + " shown=" + shown(s) + " width=" +
             Math.round(100 * s.getBoundingClientRect().width / f.getBoundingClientRect().width) +
             " legend=" + (lg === null ? "none" : shown(lg)));
  });
  document.getElementById("out").textContent = out.join("\\n");
});
</script></body></html>
"""


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    rs = load_ruleset()
    signals = list(rs.value("trajectory.signals")) + list(rs.value("force.signals"))
    res = synthetic_result_set()
    cset = corridor_set_around(res, signals)
    res.cases["FCR40"].sensors["HC"][700, 0] += 50.0  # HC_x of FCR40 fails
    d = tmp_path_factory.mktemp("browser")
    render_html(check_result_set(res, rs, cset), cset, d / "dossier.html")
    (d / "probe.html").write_text(PROBE, encoding="utf-8")
    run = subprocess.run(
        [CHROMIUM, "--headless", "--disable-gpu", "--no-sandbox", "--allow-file-access-from-files",
         "--enable-logging=stderr", "--v=0", "--virtual-time-budget=10000",
         f"--user-data-dir={d / 'profile'}", "--dump-dom", (d / "probe.html").as_uri()],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    m = re.search(r'<pre id="out">(.*?)</pre>', run.stdout, re.S)
    assert m and m.group(1) != "pending", run.stderr[-2000:]
    return m.group(1).splitlines(), run.stderr


def test_no_console_message_from_the_dossier(page):
    _, log = page
    console = [ln for ln in log.splitlines() if "CONSOLE" in ln and "dossier.html" in ln]
    assert console == []


def test_banner_and_failed_rules_are_visible(page):
    lines, _ = page
    assert lines[0] == "banner=NOT CERTIFIED – FAIL"
    rules = dict(ln.split("=", 1) for ln in lines if ln.startswith("rules "))
    assert len(rules) == 12
    assert "HC_x" in rules["rules FCR40"]
    assert rules["rules SUV30"] == "–"


def test_every_figure_visible_at_full_width_with_its_legend(page):
    lines, _ = page
    figs = [ln for ln in lines if ln.startswith("figure ")]
    assert len(figs) == 13  # HIT chart + 12 cases
    for ln in figs:
        assert "shown=true width=100" in ln, ln
    assert sum("legend=true" in ln for ln in figs) == 12
