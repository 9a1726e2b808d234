"""The in-memory result of one load case and of a set of cases (DESIGN.md §4).

This is the contract between the producers (pedcert's kernel, LS-DYNA readers, CSV and
ISO-MME readers) and the consumers (criteria, rule checks, dossier, exports). Units are
pedcert's: mm, ms, kg, kN, J; head acceleration in g, velocities in m/s. Time is shifted
so that t = 0 is C, the first lower-extremity–bumper contact (thesis 2.4.2); readers of
foreign results may deliver solver time instead (``time_base = "raw"``) and leave the shift
to the checks, which recompute C from the submitted forces anyway.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: Sensors of the harmonised outputs (thesis appendix C-1; DESIGN.md §4).
SENSOR_NAMES = ("HC", "C7", "T8", "T12", "AC", "KR", "KL", "MR", "ML")
#: Resultant contact-force groups, kN. LEGS_BUMPER is the lower extremities (both legs) against
#: the bumper: the contact that defines C (thesis 2.4.2). STRUCK_LEG_BUMPER is the struck-side
#: (right) leg against the bumper (ISO-MME 10BUMP0200VHFOR0, REFERENCES.md §2); STRUCK_LEG_GV
#: the right leg against the whole GV (thesis 4.1.5 template "right leg - GV"); TORSO_BUMPER
#: the torso against the bumper (ISO-MME 10BUMP0700VHFOR0).
FORCE_GROUPS = (
    "HBM_GV", "HEAD_GV", "ARMS_GV", "STRUCK_LEG_GV", "HBM_BUMPER", "HBM_BONNET",
    "LEGS_BUMPER", "STRUCK_LEG_BUMPER", "TORSO_BUMPER",
)  # fmt: skip
#: Head signals: acceleration in g, velocities in m/s.
HEAD_SIGNALS = ("acc_res", "acc_z", "vel_res", "vel_rel_res")
#: Energy channels, J.
ENERGY_NAMES = ("kinetic", "internal", "hourglass", "contact", "external_work", "total")


@dataclass
class CaseResult:
    """One load case, sampled on a common time base.

    Arrays share the length n of ``time_ms``. ``sensors[name]`` is (n, 3) in the moving
    vehicle frame; ``forces``, ``head`` and ``energy`` entries are (n,).
    """

    case: str  # e.g. "FCR40"
    time_ms: np.ndarray  # (n,) ms, t = 0 at C (or solver time when time_base == "raw")
    sensors: dict[str, np.ndarray] = field(default_factory=dict)
    forces: dict[str, np.ndarray] = field(default_factory=dict)
    head: dict[str, np.ndarray] = field(default_factory=dict)
    energy: dict[str, np.ndarray] = field(default_factory=dict)
    added_mass_kg: np.ndarray | None = None  # (n,) of the whole model (the producer's glstat)
    hbm_added_mass_kg: np.ndarray | None = None  # (n,) of the HBM's parts only, when supplied
    added_mass_rel: np.ndarray | None = None  # (n,) producer's relative added mass, fraction (info)
    deleted_mass_kg: np.ndarray | None = None  # (n,) kg, the HBM's solids deleted so far (PSFAIL)
    timestep_ms: np.ndarray | None = None  # (n,)
    vehicle_x_mm: np.ndarray | None = None  # (n,) vehicle displacement
    vehicle_vx: np.ndarray | None = None  # (n,) m/s
    model_mass_kg: float | None = None  # the HBM's mass (rule set quality.added_mass_reference)
    c_ms: float | None = None  # absolute time of C in the raw run
    h_ms: float | None = None  # H on the shifted time base
    hit_ms: float | None = None  # declared HIT (recomputed by the checks)
    hivel: float | None = None  # m/s
    wad_mm: float | None = None
    status: str = "ok"  # ok, no_head_impact, unstable, error
    message: str = ""
    landmarks: dict[str, np.ndarray] = field(default_factory=dict)  # initial posture points, (3,) mm
    provenance: dict[str, str] = field(default_factory=dict)  # source files, SHA-256, solver
    time_base: str = "c"  # "c": t = 0 at C (pedcert's outputs); "raw": solver time, shifted by the checks
    #: Problems a reader met and worked around, for the verdict: (channel, severity, message),
    #: severity "warning" or "error" (e.g. an ISO-MME channel code pedcert does not know).
    reader_findings: list[tuple[str, str, str]] = field(default_factory=list)
    #: Median output interval (ms) of each source file before a reader resampled it to the
    #: 0.1 ms grid, e.g. {"nodout": 1.0}; the checks hold it to thesis 4.1.5 like time_ms.
    source_interval_ms: dict[str, float] = field(default_factory=dict)

    @property
    def n(self) -> int:
        return int(np.asarray(self.time_ms).shape[0])


@dataclass
class ResultSet:
    """Cases by name plus the set's metadata (producer, deck, settings)."""

    cases: dict[str, CaseResult] = field(default_factory=dict)
    meta: dict[str, str] = field(default_factory=dict)

    def __contains__(self, name: str) -> bool:
        return name in self.cases

    def __getitem__(self, name: str) -> CaseResult:
        return self.cases[name]
