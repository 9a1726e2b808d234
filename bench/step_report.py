"""Step-time report per load case (issue 17): which elements set the step, how much mass the scaling adds
where (pedestrian, vehicle), and how many steps each case took.

    python bench/step_report.py                     # the twelve cases at the run's settings (about 1 minute)
    python bench/step_report.py --run OUT           # also the steps of a finished `pedcert run` folder
    python bench/step_report.py --dt-mass-scale 0.01 --cases FCR40,RDS40   # what a larger target would add
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path


def run_steps(run_dir: Path | None, case: str) -> int | None:
    """Steps the case took in a finished run folder (its case file's provenance), if there."""
    if run_dir is None or not (run_dir / "cases" / f"{case}.h5").exists():
        return None
    from pedcert.results.hdf5 import read_results_h5

    res = read_results_h5(run_dir / "cases" / f"{case}.h5")
    steps = res.cases[case].provenance.get("steps")
    return int(steps) if steps else None


def main() -> None:
    from pedcert.loadcase.assemble import assemble_case, prepare_decks
    from pedcert.loadcase.cases import select_cases
    from pedcert.loadcase.runner import DEFAULT_SETTINGS
    from pedcert.loadcase.steps import step_report

    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", default="")
    ap.add_argument("--run", type=Path, default=None)
    ap.add_argument("--dt-mass-scale", type=float, default=None)
    args = ap.parse_args()
    s = dict(DEFAULT_SETTINGS)
    if args.dt_mass_scale is not None:
        s["dt_mass_scale"] = args.dt_mass_scale
    cases = select_cases(args.cases or None)
    with tempfile.TemporaryDirectory() as tmp:
        decks = prepare_decks(cases, Path(tmp), s)
        for c in cases:
            cm = assemble_case(decks[c.name].master, c, s)
            print("\n".join(step_report(cm, run_steps(args.run, c.name)).lines()))


if __name__ == "__main__":
    main()
