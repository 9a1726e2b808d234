"""Sensitivity table of a finished one-factor-at-a-time or points study (issue 18): the change of HIT,
HIVel and WAD per case of every run against the baseline run, as a Markdown table.

    python bench/sensitivity_table.py reference_data/studies/pedestrian_sensitivity.toml --out sensitivity
"""

from __future__ import annotations

import argparse
from pathlib import Path

from pedcert.study.calibrate import (
    check_targets,
    load_targets,
    responses_by_run,
    sensitivity,
    sensitivity_markdown,
)
from pedcert.study.spec import load_study
from pedcert.study.table import read_table


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study", type=Path)
    ap.add_argument("--out", type=Path, required=True, help="The study's output folder (study.csv).")
    a = ap.parse_args(argv)
    st = load_study(a.study)
    rows = read_table(a.out)
    names = [f.name for f in st.factors]
    baseline = {f.name: f.baseline for f in st.factors}
    srows = sensitivity(rows, names, baseline)
    resp = responses_by_run(rows)
    base_run = next(int(r["run"]) for r in rows if all(float(r[n]) == baseline[n] for n in names))
    print(sensitivity_markdown(srows, resp[base_run]))
    targets = load_targets()
    print()
    print(f"targets met per run ({len(st.cases)} cases):")
    for run, r in sorted(resp.items()):
        checks = check_targets(r, targets)
        print(f"  run {run}: {sum(c.met for c in checks)} of {len(checks)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
