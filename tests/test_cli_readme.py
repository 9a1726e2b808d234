"""Issue 20, dossier section: README commands as written, and help that reads like click's."""

from __future__ import annotations

import re
from pathlib import Path

from typer.testing import CliRunner

from pedcert.cli import app

README = Path(__file__).resolve().parents[1] / "README.md"


def test_help_shows_no_bool_type_for_flags_and_upper_case_arguments():
    res = CliRunner().invoke(app, ["solve", "--help"], terminal_width=120)
    assert res.exit_code == 0
    assert "Usage: pedcert solve [OPTIONS] DECK" in res.output
    res = CliRunner().invoke(app, ["check", "--help"], terminal_width=120)
    assert "<bool>" not in res.output and "{" not in res.output.split("\n", 3)[1]


def test_run_mapping_name_is_found_by_check(tmp_path):
    """`run --write-decks` writes lsdyna_mapping.toml; check without --map must pick it up."""
    from pedcert.results.lsdyna.convert import _find_map

    (tmp_path / "lsdyna_mapping.toml").write_text("")
    assert _find_map(tmp_path).name == "lsdyna_mapping.toml"


def test_readme_pedestrian_commands_carry_their_required_output():
    """`pedcert pedestrian landmarks` and `plot` need -o; the README must show it."""
    text = README.read_text()
    line = next(ln for ln in text.splitlines() if ln.startswith("`pedcert pedestrian export"))
    for sub in ("landmarks", "plot"):
        assert re.search(rf"{sub} -o \S+", line), line
