"""The ``pedcert run`` pipeline as a library call, shared by ``pedcert run`` and ``pedcert study``.

Two steps, so that a caller can report bad input (exit 2) before any simulation starts:

1. :func:`prepare_run` reads the pedestrian deck, writes the case decks (the one road into the
   kernel, :func:`pedcert.loadcase.assemble.prepare_decks`) and compiles one of them up front, so a
   deck the kernel cannot take fails here, named with its file and line, and not as twelve failed cases.
2. :func:`execute_run` runs the cases (:func:`pedcert.loadcase.campaign.run_cases`), merges the per-case files
   into ``OUT/results.h5`` with the run's provenance, exports ISO-MME, writes the run report and,
   unless told not to, runs the checks and the dossier.

Nothing here prints except through the ``on_done`` callback: the CLI parses and prints.
"""

from __future__ import annotations

import datetime
import json
import platform
import time
from collections.abc import Callable
from concurrent.futures import Executor
from dataclasses import dataclass, field
from pathlib import Path

from pedcert.loadcase.campaign import CaseJob, CaseOutcome, default_workers, run_cases
from pedcert.loadcase.cases import LoadCase
from pedcert.loadcase.decks import CaseDeck
from pedcert.loadcase.pedestrian_input import PedestrianInput


@dataclass(frozen=True)
class RunOptions:
    """One ``pedcert run``: the cases, the pedestrian deck (None: the bundled one), the run settings
    (:data:`pedcert.loadcase.runner.DEFAULT_SETTINGS` plus overrides) and where everything goes."""

    cases: list[LoadCase]
    out: Path
    settings: dict
    deck: Path | None = None
    deck_dir: Path | None = None  # default OUT/decks
    workers: int | None = None  # default: one per case up to the cores
    check: bool = True  # the verdict and dossier after the run
    corridors: str | None = None  # corridor-set name or file for the check; None: none
    corridors_default: bool = False  # ``corridors`` is the bundled default set (said in the outputs)
    setup: dict | None = None  # protocol setup (None: the bundled TB 024 setup)
    executor: Executor | None = None  # e.g. a Dask client's executor; None: local processes

    @property
    def decks(self) -> Path:
        return Path(self.deck_dir or Path(self.out) / "decks")


@dataclass
class PreparedRun:
    """The pedestrian as read and the written case decks (by case name)."""

    pedestrian: PedestrianInput
    decks: dict[str, CaseDeck]


@dataclass
class RunResult:
    """What a run produced; ``check_lines`` and ``check_files`` are empty when the checks did not run."""

    outcomes: list[CaseOutcome]
    results_path: Path
    report_path: Path
    wall_s: float
    workers: int
    meta: dict = field(default_factory=dict)
    results: object = None  # the merged ResultSet
    check_lines: list[str] = field(default_factory=list)
    check_files: dict[str, Path] = field(default_factory=dict)
    check_error: str = ""

    @property
    def exit_code(self) -> int:
        from pedcert.loadcase.campaign import exit_code

        return exit_code(self.outcomes)


def prepare_run(opts: RunOptions) -> PreparedRun:
    """Read the deck, write the case decks, compile the first; raises DeckError / ValueError / OSError."""
    from pedcert.loadcase.assemble import prepare_decks
    from pedcert.loadcase.pedestrian_input import load_pedestrian

    ped = load_pedestrian(opts.deck)
    prepared = prepare_decks(opts.cases, opts.decks, opts.settings, pedestrian=ped, setup=opts.setup)
    check_compiles(prepared[opts.cases[0].name].master)
    return PreparedRun(ped, prepared)


def check_compiles(master: Path) -> None:
    """Compile one case deck, so that a deck the kernel cannot take is bad input named with its line."""
    from pedcert.deck import read_deck
    from pedcert.solve import compile_deck

    compile_deck(read_deck(master))


def execute_run(
    opts: RunOptions,
    prepared: PreparedRun,
    *,
    threads: int | None = None,
    on_done: Callable[[CaseOutcome], None] | None = None,
    runner=None,
) -> RunResult:
    """Run the prepared cases and write results.h5, ISO-MME, the run report and (opts.check) the dossier.

    ``runner``: the per-case worker (default :func:`pedcert.loadcase.runner.run_case`).
    """
    from pedcert import __version__
    from pedcert.fe.simulate import kernel_build_info
    from pedcert.loadcase.report import write_run_report
    from pedcert.loadcase.runner import run_case
    from pedcert.results.case import ResultSet
    from pedcert.results.hdf5 import read_results_h5, write_results
    from pedcert.results.isomme import write_isomme_set

    out = Path(opts.out)
    out.mkdir(parents=True, exist_ok=True)
    n_workers = opts.workers or default_workers(len(opts.cases))
    settings = {**opts.settings, "threads": threads or 1}
    jobs = [
        CaseJob(c.name, out, opts.deck, settings, master=prepared.decks[c.name].master) for c in opts.cases
    ]
    started = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    t0 = time.perf_counter()
    outcomes = run_cases(jobs, runner or run_case, workers=n_workers, executor=opts.executor, on_done=on_done)
    wall = time.perf_counter() - t0

    ped = prepared.pedestrian
    rs = ResultSet()
    info: dict[str, dict] = {}
    for o in outcomes:
        if o.result_file is not None and Path(o.result_file).exists():
            cr = read_results_h5(o.result_file)[o.case]
            rs.cases[o.case] = cr
            p = cr.provenance
            info[o.case] = {
                k: p.get(k)
                for k in ("initial_gap_mm", "min_node_distance_mm", "steps", "wall_kernel_s", "counts")
            }
    rs.meta = {
        "pedcert_version": __version__,
        "kernel_build": json.dumps(kernel_build_info(), sort_keys=True),
        "deck": ped.source,
        "deck_sha256": ped.sha256,
        "deck_overridden": json.dumps(ped.overridden),
        "deck_control_solid": json.dumps(
            None
            if ped.control_solid is None
            else [ped.control_solid.file, ped.control_solid.line, len(ped.psfail_parts)]
        ),
        "deck_missing_sensors": json.dumps(ped.missing_sensors),
        "decks": str(opts.decks),
        "rule_set": "tb024-v1-am50",
        "settings": json.dumps(settings, sort_keys=True),
        "start_time": started,
        "end_time": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "host": f"{platform.node()} ({platform.machine()}), {n_workers} worker(s)",
        "wall_total_s": f"{wall:.1f}",
    }
    results_path = write_results(rs, out / "results.h5")
    if rs.cases:
        write_isomme_set(rs, out / "isomme")
    report = write_run_report(out / "run_report.txt", outcomes, settings, rs.meta, info, rs)
    result = RunResult(outcomes, results_path, report, wall, n_workers, rs.meta, rs)
    if opts.check and rs.cases:
        from pedcert.rules.pipeline import check_and_report, summary_lines

        try:
            checked = check_and_report(
                rs,
                input_paths=[results_path],
                out=out,
                pdf=False,
                corridors=opts.corridors,
                corridors_default=opts.corridors_default,
            )
        except (ValueError, OSError) as err:
            result.check_error = str(err)
        else:
            result.check_lines = list(summary_lines(checked.verdict))
            result.check_files = dict(checked.files)
    return result
