"""Where a load case's time step comes from: the elements' own stable steps, the mass scaling added to
reach the step target, and the number of steps (issue 17).

The kernel reports, at t = 0, each element's physical stable step (CFL of the lumped-mass element before
TSSFAC and mass scaling; ``_core.inspect``) and the mass scaling added per element. Elements whose step
is below ``dt_mass_scale / tssfac`` get mass (``solver_core/src/mass_scaling.cpp``); the step of the run
is then ``dt_mass_scale`` unless a contact or an element's step falls during the run.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: Histogram bins of the element steps, ms (log spaced around the 0.005 ms target).
DT_BINS_MS = (0.0, 0.001, 0.002, 0.003, 0.005, 0.0075, 0.01, 0.02, 0.05, 0.1, np.inf)


@dataclass(frozen=True)
class PartSteps:
    """One deck part: element kind, count, smallest and median physical step (ms), added mass (kg)."""

    part_id: int
    side: str  # "pedestrian" | "vehicle"
    kind: str  # "shell" | "hexa"
    elements: int
    dt_min_ms: float
    dt_median_ms: float
    mass_added_kg: float


@dataclass(frozen=True)
class StepReport:
    case: str
    dt_target_ms: float  # dt_mass_scale
    tssfac: float
    dt_first_ms: float  # the kernel's first step
    parts: list[PartSteps]
    histogram: dict[str, list[int]] = field(default_factory=dict)  # side/kind -> counts per DT_BINS_MS bin
    added_mass_kg: dict[str, float] = field(default_factory=dict)  # side -> kg
    steps: int | None = None  # steps the run took (from its history), if known

    def lines(self) -> list[str]:
        """A plain-text table, as bench/step_report.py prints it."""
        out = [
            f"{self.case}: step target {self.dt_target_ms:g} ms (TSSFAC {self.tssfac:g}), first step "
            f"{self.dt_first_ms:.4g} ms" + (f", {self.steps} steps" if self.steps is not None else ""),
            "  added mass: " + ", ".join(f"{k} {v:.3f} kg" for k, v in self.added_mass_kg.items()),
            "  element steps (physical, ms) per bin "
            + " ".join(_bin_label(i) for i in range(len(DT_BINS_MS) - 1)),
        ]
        for key, counts in self.histogram.items():
            out.append(f"    {key:18s} " + " ".join(f"{c:>7d}" for c in counts))
        out.append("  parts that set the step (smallest physical step first):")
        for p in sorted(self.parts, key=lambda p: p.dt_min_ms)[:8]:
            out.append(
                f"    part {p.part_id:>5d} {p.side:10s} {p.kind:5s} {p.elements:6d} elements, dt min "
                f"{p.dt_min_ms:.4g} ms, median {p.dt_median_ms:.4g} ms, added {p.mass_added_kg:.3f} kg"
            )
        return out


def _bin_label(i: int) -> str:
    lo, hi = DT_BINS_MS[i], DT_BINS_MS[i + 1]
    return f"[{lo:g},{hi:g})" if np.isfinite(hi) else f"[{lo:g},inf)"


def step_report(cm, steps: int | None = None) -> StepReport:
    """The step report of an assembled case (``loadcase.assemble.CaseModel``)."""
    from pedcert.fe.simulate import inspect_model

    model = cm.model
    fields = model.compile()
    info = inspect_model(model)
    veh = set(cm.vehicle_part_rows)
    parts: list[PartSteps] = []
    hist: dict[str, list[int]] = {}
    added = {"pedestrian": 0.0, "vehicle": 0.0}
    for kind in ("shell", "hexa"):
        part = np.asarray(fields.get(f"{kind}_elem_part", np.zeros(0, np.int64)))
        dt = np.asarray(info[f"{kind}_elem_dt"])
        madd = np.asarray(info[f"{kind}_mass_added"])
        for row in np.unique(part):
            sel = part == row
            finite = dt[sel][np.isfinite(dt[sel])]
            if finite.size == 0:
                continue  # rigid or null elements: no step of their own
            side = "vehicle" if int(row) in veh else "pedestrian"
            pid = cm.part_ids[int(row)] if int(row) < len(cm.part_ids) else int(row)
            parts.append(
                PartSteps(
                    int(pid),
                    side,
                    kind,
                    int(finite.size),
                    float(finite.min()),
                    float(np.median(finite)),
                    float(madd[sel].sum()),
                )
            )
            added[side] += float(madd[sel].sum())
            key = f"{side}/{kind}"
            counts, _ = np.histogram(finite, bins=np.asarray(DT_BINS_MS))
            hist[key] = [a + int(b) for a, b in zip(hist.get(key, [0] * len(counts)), counts, strict=True)]
    return StepReport(
        case=cm.case.name,
        dt_target_ms=float(model.control.dt_mass_scale),
        tssfac=float(model.control.tssfac),
        dt_first_ms=float(info["dt0"]),
        parts=parts,
        histogram=dict(sorted(hist.items())),
        added_mass_kg=added,
        steps=steps,
    )
