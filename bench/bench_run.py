"""Benchmark of `pedcert run`: one load case, optionally the full twelve, wall times and the split
of a step between elements, contact and output.

    python bench/bench_run.py                 # FCR40, 20 ms, and the split (about 3 minutes)
    python bench/bench_run.py --case SUV50 --t-end 200
    python bench/bench_run.py --full          # the twelve cases, 2 workers (long)

The split is measured by running the same case three times for a short interval: the full model,
without the pedestrian-vehicle and end-stop contacts, and with output every step instead of every
0.1 ms; the differences give the contact and output shares, the rest is elements + rigid + joints.
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time
from pathlib import Path


def machine() -> str:
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return f"{platform.node()}: {cpu}, {os.cpu_count()} cores, load average {load:.1f}"


def split(case: str, t_end: float) -> dict[str, float]:
    import dataclasses

    from pedcert.fe.contact import ContactBlock
    from pedcert.fe.simulate import run_model
    from pedcert.loadcase.assemble import assemble_case, prepare_decks
    from pedcert.loadcase.cases import select_cases
    from pedcert.loadcase.runner import DEFAULT_SETTINGS

    s = {**DEFAULT_SETTINGS, "t_end": t_end}
    c = select_cases(case)[0]
    tmp = tempfile.mkdtemp()
    master = prepare_decks([c], Path(tmp), s)[case].master

    def build():
        return assemble_case(master, c, s)

    def per_step(cm) -> float:
        t = time.perf_counter()
        h = run_model(cm.model)
        return (time.perf_counter() - t) / max(h.steps, 1) * 1e3

    full = per_step(build())
    cm = build()
    cb = next(st for st in cm.model.stages if isinstance(st, ContactBlock))
    cb.interfaces, cb.groups = [], []
    no_contact = per_step(cm)
    cm = build()
    cm.model.control = dataclasses.replace(cm.model.control, dt_out=1e-9)
    every_step = per_step(cm)
    return {
        "ms_per_step_full": full,
        "ms_per_step_no_contact": no_contact,
        "ms_per_step_output_every_step": every_step,
        "contact_share": (full - no_contact) / full,
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default="FCR40")
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--full", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()

    from pedcert.loadcase.assemble import prepare_decks
    from pedcert.loadcase.campaign import CaseJob, run_cases
    from pedcert.loadcase.cases import all_cases
    from pedcert.loadcase.runner import DEFAULT_SETTINGS, run_case

    print(machine())
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        o = run_case(CaseJob(args.case, Path(d), settings={"t_end": args.t_end, "progress": False}))
        print(f"{args.case} to {args.t_end} ms: {time.perf_counter() - t:.1f} s wall, status {o.status}")
    sp = split(args.case, min(args.t_end, 5.0))
    print(
        f"per step: {sp['ms_per_step_full']:.2f} ms; without contact {sp['ms_per_step_no_contact']:.2f} ms "
        f"(contact share {100 * sp['contact_share']:.0f} %); "
        f"output every step {sp['ms_per_step_output_every_step']:.2f} ms"
    )
    if args.full:
        with tempfile.TemporaryDirectory() as d:
            settings = {**DEFAULT_SETTINGS, "progress": False}
            decks = prepare_decks(all_cases(), Path(d) / "decks", settings)
            jobs = [
                CaseJob(c.name, Path(d), settings=settings, master=decks[c.name].master) for c in all_cases()
            ]
            t = time.perf_counter()
            outs = run_cases(jobs, run_case, workers=args.workers)
            print(f"twelve cases, {args.workers} workers: {time.perf_counter() - t:.1f} s wall")
            for o in outs:
                print(f"  {o.case}: {o.status} {o.wall_s:.1f} s")


if __name__ == "__main__":
    main()
