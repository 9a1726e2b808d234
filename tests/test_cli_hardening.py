"""Issue 20, findings 9, 11, 12: every option validated at the CLI, outputs checked writable before
any compute, and the remaining tracebacks as one line with exit 2."""

from __future__ import annotations

import h5py
import pytest
from typer.testing import CliRunner

from pedcert.cli import app


def _run(args):
    res = CliRunner().invoke(app, [str(a) for a in args])
    text = res.output
    assert "Traceback" not in text, text
    assert res.exception is None or isinstance(res.exception, SystemExit), (text, res.exception)
    return res.exit_code, text


@pytest.fixture
def results_h5(tmp_path):
    from pedcert.results.hdf5 import write_results
    from pedcert.testing import synthetic_result_set

    return write_results(synthetic_result_set(["FCR40"]), tmp_path / "results.h5")


@pytest.fixture
def not_a_dir(tmp_path):
    f = tmp_path / "afile"
    f.write_text("x")
    return f


# --- finding 9: unbounded options ------------------------------------------------------------


@pytest.mark.parametrize("n", ["100000", "3000", "0", "-1"])
@pytest.mark.parametrize("cmd", [["solve", "deck.k"], ["run", "--decks-only"], ["gv", "impactor", "FCR"]])
def test_threads_out_of_range_is_refused(tmp_path, cmd, n):
    code, text = _run([*cmd, "--threads", n, "--out", tmp_path / "o"])
    assert code == 2, text
    assert "--threads" in text and "expected an integer from 1 to" in text


@pytest.mark.parametrize("speed", ["nan", "inf", "-40", "1e9"])
def test_gv_export_speed_must_be_a_finite_speed(tmp_path, speed):
    code, text = _run(["gv", "export", "FCR", "-o", tmp_path / "v.k", "--speed", speed])
    assert code == 2 and "--speed" in text and "km/h" in text, text
    assert not (tmp_path / "v.k").exists()


@pytest.mark.parametrize("ratio", ["nan", "inf", "-1", "2"])
def test_gv_export_sliver_ratio_must_be_in_range(tmp_path, ratio):
    code, text = _run(["gv", "export", "FCR", "-o", tmp_path / "v.k", "--sliver-ratio", ratio])
    assert code == 2 and "--sliver-ratio" in text, text


@pytest.mark.parametrize("opt", ["--max-hit-delta", "--max-distance", "--max-force-delta"])
@pytest.mark.parametrize("value", ["nan", "-1", "inf"])
def test_compare_gates_must_be_finite_and_non_negative(results_h5, opt, value):
    code, text = _run(["compare", results_h5, results_h5, opt, value])
    assert code == 2 and opt in text, text


@pytest.mark.parametrize(
    "cmd", [["run", "--decks-only", "--cases", ""], ["run", "--decks-only", "--cases", " , "]]
)
def test_empty_case_list_is_not_all_twelve(tmp_path, cmd):
    code, text = _run([*cmd, "--out", tmp_path / "o"])
    assert code == 2 and "--cases" in text and "empty" in text, text


def test_gv_impactor_empty_cases_refused(tmp_path):
    code, text = _run(["gv", "impactor", "FCR", "--cases", "", "--out", tmp_path / "o"])
    assert code == 2 and "--cases" in text, text


def test_solve_ignore_typo_is_refused(tmp_path):
    from pedcert.deck import write_deck
    from tests.unit.solve_decks import bar_on_plate

    deck = write_deck(bar_on_plate(t_end=0.01), tmp_path / "bar.k")
    code, text = _run(["solve", deck, "--out", tmp_path / "o", "--ignore", "CONTROL_TERMINATON"])
    assert code == 2, text
    assert "--ignore CONTROL_TERMINATON" in text and "matches no keyword of the deck" in text
    assert not (tmp_path / "o").exists()


# --- finding 11: writability before compute ---------------------------------------------------


def test_solve_into_an_unwritable_folder_fails_before_the_kernel(tmp_path, not_a_dir, monkeypatch):
    from pedcert.deck import write_deck
    from pedcert.fe import simulate
    from tests.unit.solve_decks import bar_on_plate

    def no_kernel(*a, **k):
        raise AssertionError("the kernel ran before the output folder was checked")

    monkeypatch.setattr(simulate, "run_model", no_kernel)
    deck = write_deck(bar_on_plate(t_end=0.01), tmp_path / "bar.k")
    code, text = _run(["solve", deck, "--out", not_a_dir / "o"])
    assert code == 2 and "cannot write" in text and str(not_a_dir) in text, text


def test_gv_impactor_into_an_unwritable_folder_fails_first(not_a_dir):
    code, text = _run(
        ["gv", "impactor", "FCR", "--cases", "1", "--out", not_a_dir / "o", "--element-size", "60"]
    )
    assert code == 2 and "cannot write" in text and str(not_a_dir) in text, text


# --- finding 12: the remaining tracebacks ------------------------------------------------------


def test_corridors_show_plot_unwritable(tmp_path, not_a_dir):
    from pedcert.rules.corridors import write_corridor_set
    from pedcert.testing import corridor_set_around, synthetic_result_set

    c = write_corridor_set(corridor_set_around(synthetic_result_set(["FCR40"]), ["HC_z"]), tmp_path / "c.h5")
    code, text = _run(["corridors", "show", c, "--plot", not_a_dir / "c.pdf"])
    assert code == 2 and "cannot write" in text, text


def test_compare_json_unwritable(results_h5, not_a_dir):
    code, text = _run(["compare", results_h5, results_h5, "--json", not_a_dir / "c.json"])
    assert code == 2 and "cannot write" in text and str(not_a_dir) in text, text


def test_run_decks_only_out_is_a_file(not_a_dir):
    code, text = _run(["run", "--decks-only", "--cases", "FCR40", "--out", not_a_dir])
    assert code == 2 and str(not_a_dir) in text and "not a folder" in text, text


def test_gv_show_plot_unknown_format(tmp_path):
    code, text = _run(["gv", "show", "FCR", "--plot", tmp_path / "f.docx", "--element-size", "60"])
    assert code == 2 and "f.docx" in text and "format" in text, text


@pytest.mark.parametrize("t_end", ["0.1", "nan", "-1"])
def test_gv_impactor_t_end_too_short(tmp_path, t_end):
    code, text = _run(["gv", "impactor", "FCR", "--cases", "1", "--t-end", t_end, "--out", tmp_path / "o"])
    assert code == 2 and "--t-end" in text, text


def test_posture_csv_with_a_huge_field(tmp_path):
    p = tmp_path / "big.csv"
    p.write_text("name,x,y,z\nHC," + "1" * 2_000_000 + ",0,0\n")
    code, text = _run(["posture", p])
    assert code == 2 and str(p) in text, text


def test_posture_csv_not_utf8_names_the_file(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_bytes(b"name,x,y,z\nHC,1,2,\xff\xfe\n")
    code, text = _run(["posture", p])
    assert code == 2 and str(p) in text and "UTF-8" in text, text


def test_mapping_toml_not_utf8_names_the_file(tmp_path):
    m = tmp_path / "map.toml"
    m.write_bytes(b'[units]\nlength = "mm\xff"\n')
    (tmp_path / "run").mkdir()
    code, text = _run(["check", tmp_path / "run", "--from", "lsdyna", "--map", m, "--out", tmp_path / "o"])
    assert code == 2 and str(m) in text and "UTF-8" in text, text


def test_rule_set_toml_not_utf8_names_the_file(tmp_path, results_h5):
    r = tmp_path / "rules.toml"
    r.write_bytes(b'name = "x\xff"\n')
    code, text = _run(["check", results_h5, "--rule-set", r, "--out", tmp_path / "o"])
    assert code == 2 and str(r) in text and "UTF-8" in text, text


@pytest.mark.parametrize("link", ["soft", "external"])
def test_results_h5_channel_link_to_nothing(tmp_path, results_h5, link):
    with h5py.File(results_h5, "r+") as fh:
        g = fh["cases/FCR40/forces"]
        name = next(iter(g))
        del g[name]
        g[name] = h5py.SoftLink("/nowhere") if link == "soft" else h5py.ExternalLink("missing.h5", "/x")
    code, text = _run(["check", results_h5, "--out", tmp_path / "o", "--no-pdf"])
    assert code == 2 and f"/cases/FCR40/forces/{name}" in text and "link" in text, text


def test_results_h5_attribute_not_a_number(tmp_path, results_h5):
    with h5py.File(results_h5, "r+") as fh:
        fh["cases/FCR40"].attrs["hivel"] = "fast"
        fh["cases/FCR40"].attrs["source_interval_ms.rcforc"] = "often"
    code, text = _run(["check", results_h5, "--out", tmp_path / "o", "--no-pdf"])
    assert code == 2 and str(results_h5) in text and "is not a number" in text, text


def test_kernel_material_error_names_the_mid_and_deck_line(tmp_path):
    """Finding 12: the kernel says "material 0" (its row); the message adds the deck's MID and line."""
    from pedcert.deck import write_deck
    from tests.unit.solve_decks import bar_on_plate

    d = bar_on_plate(t_end=0.01)
    d.materials[1].values["pr"] = 0.7
    deck = write_deck(d, tmp_path / "bad.k")
    line = next(k for k, t in enumerate(deck.read_text().splitlines(), 1) if t.startswith("*MAT_ELASTIC"))
    code, text = _run(["solve", deck, "--out", tmp_path / "o"])
    assert code == 2, text
    # the record's line is its first card, the one after the keyword line
    assert f"material 0 (deck: *MAT_ELASTIC MID 1 of part 1, {deck}:{line + 1})" in text
