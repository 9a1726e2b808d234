"""`pedcert kinematics` end to end on result sets written by pedcert's own writers (no /work/runs).

The cases are ``pedcert.testing.bending_spine_case``: FCR40 with T = 100 ms, H = 80 ms (maximum
bend atan(60/281) + atan(60/462) = 19.45 deg at 25 ms, reversal and T12 side change at 50 ms); SUV30
with T = 200 ms on a solver time base shifted by 3 ms (maximum at 50 ms, no reversal before H).
"""

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from typer.testing import CliRunner

from pedcert.cli import app
from pedcert.results.case import ResultSet
from pedcert.results.csv_io import write_csv_set
from pedcert.results.hdf5 import write_results
from pedcert.testing import SPINE_HC_UP, SPINE_T12_UP, bending_spine_case


def _set(**fcr) -> ResultSet:
    return ResultSet(
        cases={
            "FCR40": bending_spine_case("FCR40", **fcr),
            "SUV30": bending_spine_case("SUV30", period_ms=200.0, time_shift_ms=3.0),
        },
        meta={"producer": "pedcert.testing"},
    )


@pytest.fixture(scope="module")
def runner():
    return CliRunner()


@pytest.fixture(scope="module")
def h5(tmp_path_factory):
    return write_results(_set(), tmp_path_factory.mktemp("kin") / "results.h5")


def _closed_line(case: str, period: float) -> str:
    """The table line from the closed form (module docstring; roll 0.005 rad/ms, pelvis vx -5 m/s)."""
    w, tq, hit = 0.005, 79.9, 80.0
    v = np.array([-5.0 - SPINE_HC_UP * w * np.cos(w * tq), 0.0, -SPINE_HC_UP * w * np.sin(w * tq)])
    a_end = 60.0 * np.sin(2 * np.pi * hit / period)
    bend = np.degrees(np.arctan(a_end / SPINE_T12_UP) + np.arctan(a_end / (SPINE_HC_UP - SPINE_T12_UP)))
    bmax = np.degrees(np.arctan(60.0 / SPINE_T12_UP) + np.arctan(60.0 / (SPINE_HC_UP - SPINE_T12_UP)))
    rev = (
        f"{period / 2:10.1f}{bend:9.1f}{period / 2:10.1f}"
        if period / 2 < hit
        else f"{'-':>10}{bend:9.1f}{'-':>10}"
    )
    return (
        f"{case:<7}{hit:8.1f}{np.linalg.norm(v):8.2f}{v[0]:8.2f}{v[1] + 0.0:8.2f}{v[2]:8.2f}"
        f"{bmax:10.1f}{period / 4:8.1f}{rev}  pelvis"
    )


def test_table_matches_closed_form(runner, h5):
    r = runner.invoke(app, ["kinematics", str(h5)])
    assert r.exit_code == 0, r.output
    lines = r.output.splitlines()
    assert lines[0].split() == [
        "case", "HIT", "HIVel", "vx@H", "vy@H", "vz@H", "bend", "max", "at", "reversal", "bend@H", "T12",
        "side", "frame",
    ]  # fmt: skip
    assert _closed_line("FCR40", 100.0) in lines
    assert _closed_line("SUV30", 200.0) in lines
    assert "  ARMS_GV                  20.1       3.00     30.0" in lines
    assert "  HBM_BONNET               25.1       5.00     40.0" in lines
    assert "  HEAD_GV                  80.0       0.00        -" in lines


def test_csv_gives_the_same_table(runner, h5, tmp_path):
    write_csv_set(_set(), tmp_path / "csv")
    a = runner.invoke(app, ["kinematics", str(h5)])
    b = runner.invoke(app, ["kinematics", str(tmp_path / "csv"), "--from", "csv"])
    assert b.exit_code == 0, b.output
    assert b.output == a.output


@pytest.mark.parametrize("suffix", [".png", ".svg", ".pdf"])
def test_figures_are_written(runner, h5, tmp_path, suffix):
    out, sp = tmp_path / f"traj{suffix}", tmp_path / f"spine{suffix}"
    r = runner.invoke(
        app, ["kinematics", str(h5), "--case", "SUV30,FCR40", "-o", str(out), "--spine", str(sp),
              "--spine-case", "FCR40"]
    )  # fmt: skip
    assert r.exit_code == 0, r.output
    assert r.output.splitlines()[2].startswith("SUV30")  # the --case order
    assert f"wrote {sp} (FCR40)" in r.output
    for p in (out, sp):
        data = p.read_bytes()
        if suffix == ".png":
            assert data[:8] == b"\x89PNG\r\n\x1a\n"
        elif suffix == ".pdf":
            assert data[:5] == b"%PDF-" and data.rstrip().endswith(b"%%EOF")
        else:
            assert ET.fromstring(data).tag == "{http://www.w3.org/2000/svg}svg"


def test_translation_frame_is_reported(runner, h5):
    r = runner.invoke(app, ["kinematics", str(h5), "--case", "FCR40", "--frame", "translation"])
    assert r.exit_code == 0, r.output
    assert r.output.splitlines()[2].endswith("  translation")
    assert "  note: positions relative to AC by translation only (no pelvis rotation)" in r.output


def test_unknown_case(runner, h5):
    r = runner.invoke(app, ["kinematics", str(h5), "--case", "FCR40,RDS50"])
    assert r.exit_code == 2
    assert r.stderr.strip() == (
        f"pedcert kinematics: {h5}: case(s) RDS50 not in the result set (cases: FCR40, SUV30)"
    )


def test_missing_sensor(runner, tmp_path):
    rs = _set()
    del rs.cases["SUV30"].sensors["T12"]
    p = write_results(rs, tmp_path / "results.h5")
    r = runner.invoke(app, ["kinematics", str(p)])
    assert r.exit_code == 2
    assert r.stderr.strip() == (
        "pedcert kinematics: case SUV30: sensors/T12 not in the result (sensors: AC, ACl, ACr, HC); "
        "the spine kinematics need AC, T12, HC"
    )


def test_unwritable_outputs(runner, h5, tmp_path):
    missing = tmp_path / "no" / "such" / "f.png"
    r = runner.invoke(app, ["kinematics", str(h5), "-o", str(missing)])
    assert r.exit_code == 2
    assert (
        r.stderr.strip()
        == f"pedcert kinematics: -o {missing}: cannot write: {missing.parent} is not a folder"
    )
    r = runner.invoke(app, ["kinematics", str(h5), "--spine", str(tmp_path / "f.jpg")])
    assert r.exit_code == 2
    assert r.stderr.strip() == (
        f"pedcert kinematics: --spine {tmp_path / 'f.jpg'}: unknown figure format '.jpg'; "
        "expected .png, .svg or .pdf"
    )
    folder = tmp_path / "taken.png"
    folder.mkdir()
    r = runner.invoke(app, ["kinematics", str(h5), "-o", str(folder)])
    assert r.exit_code == 2
    assert r.stderr.strip().startswith(f"{folder}: cannot write (")


def test_bad_options(runner, h5):
    r = runner.invoke(app, ["kinematics", str(h5), "--frame", "global"])
    assert r.exit_code == 2
    assert r.stderr.strip() == "pedcert kinematics: --frame global: expected one of auto, pelvis, translation"
    r = runner.invoke(app, ["kinematics", str(h5), "--spine-case", "MPV40", "--case", "FCR40"])
    assert r.exit_code == 2
    assert r.stderr.strip() == "pedcert kinematics: --spine-case MPV40: not among the cases (FCR40)"
    r = runner.invoke(app, ["kinematics", str(h5), "--case", ","])
    assert r.exit_code == 2
    r = runner.invoke(app, ["kinematics", str(h5.parent / "nothing.h5")])
    assert r.exit_code == 2
    assert r.stderr.strip() == f"pedcert kinematics: {h5.parent / 'nothing.h5'}: no such file or folder"
