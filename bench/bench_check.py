"""Wall and CPU time of ``pedcert check`` on twelve cases with the full dossier, with and without the PDF.

The command is run as a user runs it (a fresh process: imports, reading, checks, dossier.html,
and with ``--pdf`` the WeasyPrint print of the same XHTML). The result set is a twelve-case
synthetic set (``pedcert.testing``) or ``--results FILE`` (e.g. a ``pedcert run`` output); a
corridor set is built around it so that all 84 corridor rules are evaluated and every figure
carries its band, as in a certification. The CPU model and the load average are printed with
the times: on a shared machine the wall time is only meaningful beside them.

    python bench/bench_check.py [--results results.h5] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pedcert.provenance import cpu_model


def _inputs(d: Path, results: Path | None) -> tuple[Path, Path]:
    from pedcert.results.hdf5 import write_results
    from pedcert.results.readers import read_results
    from pedcert.rules.corridors import write_corridor_set
    from pedcert.rules.ruleset import load_ruleset
    from pedcert.testing import corridor_set_around, synthetic_result_set

    if results is None:
        results = write_results(synthetic_result_set(), d / "results.h5")
    rs = load_ruleset()
    signals = list(rs.value("trajectory.signals")) + list(rs.value("force.signals"))
    cset = corridor_set_around(read_results(results, "auto", None, None), signals)
    return results, write_corridor_set(cset, d / "corridors.h5")


def _time(cmd: list[str]) -> tuple[float, float]:
    """(wall s, CPU s of the child: user + sys)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    run = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if run.returncode not in (0, 1):
        sys.exit(f"bench_check: {' '.join(cmd)} exited {run.returncode}: {run.stderr.strip()[-500:]}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", type=Path, help="a twelve-case result set (default: synthetic)")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        results, corridors = _inputs(d, a.results)
        exe = [sys.executable, "-m", "pedcert.cli", "check", str(results), "--corridors", str(corridors),
               "--allow-incomplete"]  # fmt: skip
        print(f"CPU: {cpu_model()} ({os.cpu_count()} logical)")
        print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        print(f"results: {results if a.results else 'synthetic twelve cases'}; corridors around them")
        for label, extra in (("check + dossier.html", []), ("check + dossier.html + PDF", ["--pdf"])):
            runs = [_time([*exe, "--out", str(d / f"out{k}"), *extra]) for k in range(a.repeat)]
            walls, cpus = [w for w, _ in runs], [c for _, c in runs]
            print(
                f"{label:28s} wall min {min(walls):6.2f} s  median {statistics.median(walls):6.2f} s   "
                f"CPU min {min(cpus):6.2f} s  median {statistics.median(cpus):6.2f} s  ({a.repeat} runs)"
            )
        print(f"load average after:  {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
