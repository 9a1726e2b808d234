"""The per-case worker of ``pedcert run``: assemble, run the kernel, write ``OUT/cases/<CASE>.h5``.

A ``CaseRunner`` for :func:`pedcert.loadcase.campaign.run_cases`. The per-case file is written whatever the
kernel's outcome (the partial history of an unstable run too), so a failing case keeps its record.
Settings (``CaseJob.settings``): element_size (mm), foam_form (1 | 2), dt_mass_scale (ms), dt_max
(ms), t_end (ms, tests), threshold (kN), progress (bool: print a line per progress report).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from pedcert.loadcase.campaign import CaseJob, CaseOutcome

#: Defaults of ``pedcert run`` (pedcert choices, reported in the run report).
DEFAULT_SETTINGS = {
    "element_size": 40.0,  # mm, GV mesh; coarser than the 20 mm GV default to fit the 2-core budget
    "foam_form": 1,  # one-point foam hexahedra (the SRI foam costs 5x the whole rest of a step)
    # ms: selective mass scaling of the elements below this step (the 1.3 mm steel bonnet sets
    # 2.2e-3 ms at 40 mm); the added mass is an output and a quality figure (< 3 %, thesis 2.2.5)
    "dt_mass_scale": 0.005,
    "dt_max": 0.02,  # ms
    "tssfac": 0.9,  # safety factor on the stable step (LS-DYNA's default)
    # one foam hexahedron through the depth (vehicles.kernel_blocks.collapse_foam_layers: the layered
    # foam inverts under the rigid leg before the end stop acts)
    "foam_single_layer": True,
    # foam columns whose outer face has an edge below this fraction of the element size are tied
    # to the vehicle body (vehicles.kernel_blocks: the lateral-end slivers of the GV mesh invert)
    "sliver_ratio": 0.5,
    "threshold": 0.0,  # kN, rule set force_nonzero_threshold_kn
    "hivel_offset": 0.1,  # ms, rule set hivel_offset_ms
    "progress": True,  # a progress line per kernel report on stderr
}


def case_file(out_dir: Path, case: str) -> Path:
    return Path(out_dir) / "cases" / f"{case}.h5"


def run_case(job: CaseJob) -> CaseOutcome:
    """Build, run and write one case; never raises for a kernel failure (the outcome says it)."""
    from pedcert.fe.simulate import run_model
    from pedcert.loadcase.assemble import assemble_case, prepare_decks
    from pedcert.loadcase.cases import select_cases
    from pedcert.loadcase.outputs import DELETED_SOLIDS_NOTE, case_result
    from pedcert.loadcase.pedestrian_input import load_pedestrian
    from pedcert.results.case import ResultSet
    from pedcert.results.hdf5 import write_results

    s = {**DEFAULT_SETTINGS, **job.settings}
    case = select_cases(job.case)[0]
    t0 = time.perf_counter()
    master = job.master
    if master is None:  # a single case outside `pedcert run` (tests, benchmarks)
        ped = load_pedestrian(job.deck)
        master = prepare_decks([case], Path(job.out_dir) / "decks", s, pedestrian=ped)[case.name].master
    cm = assemble_case(master, case, s, threshold=s["threshold"], threads=int(s.get("threads", 1)))
    t_build = time.perf_counter() - t0
    t_end = cm.model.control.t_end

    shown = [-1]  # last 5 % mark printed (cases run in parallel processes: one line per mark)

    def progress(t: float, step: int) -> bool:
        mark = int(20.0 * t / t_end)
        if s.get("progress") and mark > shown[0]:
            shown[0] = mark
            wall = time.perf_counter() - t1
            eta = wall / max(t, 1e-9) * (t_end - t)
            bar = "#" * (mark // 2) + "." * (10 - mark // 2)
            print(
                f"  {job.case:6s} [{bar}] t = {t:6.1f} / {t_end:.1f} ms (bounded end; a head impact stops "
                f"it {cm.model.control.stop_margin:g} ms later), step {step}, ETA {eta:5.0f} s",
                file=sys.stderr,
            )
        return True

    t1 = time.perf_counter()
    h = run_model(cm.model, stop_channel=cm.stop_channel, progress=progress)
    t_run = time.perf_counter() - t1
    res, notes = case_result(cm, h, s["threshold"], s["hivel_offset"])
    res.provenance = {
        "producer": "pedcert run",
        "deck": str(cm.deck),
        "kernel_status": h.status,
        "kernel_message": h.message,
        "steps": str(h.steps),
        "end_time_ms": f"{h.end_time:.4f}",
        "wall_build_s": f"{t_build:.2f}",
        "wall_kernel_s": f"{t_run:.2f}",
        "initial_gap_mm": f"{cm.gap_mm:.4f}",
        "min_node_distance_mm": f"{cm.min_distance_mm:.3f}",
        "settings": json.dumps({**cm.settings}, sort_keys=True),
        "counts": json.dumps(cm.counts, sort_keys=True),
        "notes": " | ".join(notes + cm.notes),
    }
    path = case_file(job.out_dir, job.case)
    write_results(ResultSet({job.case: res}, {"case": job.case}), path)
    # a finished case that deleted solids says so on its line (the note is also in the provenance)
    deleted = [n for n in notes if DELETED_SOLIDS_NOTE in n]
    return CaseOutcome(
        job.case,
        res.status,
        res.message or "; ".join(deleted),
        path,
        res.c_ms,
        res.h_ms,
        res.hit_ms,
        res.hivel,
        res.wad_mm,
    )
