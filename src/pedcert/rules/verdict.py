"""Verdict dataclasses and their JSON form (issue 9, "Outputs")."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from pedcert.results.case import CaseResult

NO_LANDMARKS = "not evaluated: no landmarks in the result set"
#: The headline of a complete pass of every case against a demonstration corridor set (issue 18).
DEMO_PASS = "PASS against demonstration corridors — not a certification"

#: Named states of one check. Only "passed" and "failed" are evaluated states.
STATES = (
    "passed",
    "failed",
    "no corridor set",  # no corridor set given to the check
    "no corridor",  # the corridor set has no corridor for this case and signal
    "not evaluated",  # e.g. posture without landmarks
)


@dataclass
class Check:
    rule: str  # "HIT", "HC_x", ..., "HBM_GV", "quality.hourglass", ..., "posture"
    state: str
    value: float | None = None
    limits: list[float] | None = None  # [lower, upper]; None where no limit applies
    worst_time_ms: float | None = None
    margin: float | None = None  # distance to the nearest limit, negative outside
    unit: str = ""
    message: str = ""
    first_exceedance_ms: float | None = None
    samples_outside: int | None = None
    window_ms: list[float] | None = None

    @property
    def passed(self) -> bool | None:
        return {"passed": True, "failed": False}.get(self.state)

    def to_json(self) -> dict:
        d = {
            "rule": self.rule,
            "passed": self.passed,
            "state": self.state,
            "value": self.value,
            "limits": self.limits,
            "worst_time_ms": self.worst_time_ms,
            "margin": self.margin,
            "unit": self.unit,
            "message": self.message,
        }
        for k in ("first_exceedance_ms", "samples_outside", "window_ms"):
            if getattr(self, k) is not None:
                d[k] = getattr(self, k)
        return d


@dataclass
class Finding:
    """A problem in the submitted data, naming case and channel (never a crash)."""

    case: str
    channel: str
    kind: str  # missing_case, missing_channel, nan, units, time, declared_hit, warning, ...
    message: str
    severity: str = "error"  # error (fails the case), warning, or info (a figure for the reader)

    def to_json(self) -> dict:
        return {
            "case": self.case,
            "channel": self.channel,
            "kind": self.kind,
            "severity": self.severity,
            "message": self.message,
        }


@dataclass
class CaseVerdict:
    case: str
    status: str  # passed, failed, missing
    producer_status: str = ""
    hit_ms: float | None = None
    hit_ref_ms: float | None = None
    hit_min_ms: float | None = None
    hit_max_ms: float | None = None
    declared_hit_ms: float | None = None
    c_ms: float | None = None  # C on the submission's time base
    h_ms: float | None = None  # H on the aligned time base (t = 0 at C)
    hivel: float | None = None
    hivel_method: str = ""
    wad_mm: float | None = None
    checks: list[Check] = field(default_factory=list)
    findings: list[Finding] = field(default_factory=list)
    aligned: CaseResult | None = None  # the submission on t = 0 at C, for plots (not serialised)

    @property
    def complete(self) -> bool:
        """Every rule evaluated (passed or failed). Posture without landmarks is not evaluated:
        a certification needs the landmarks (``pedcert check --landmarks FILE``)."""
        return self.status != "missing" and all(c.passed is not None for c in self.checks)

    def not_evaluated(self) -> list[tuple[str, str]]:
        """(rule, why) of every rule that was neither passed nor failed."""
        if self.status == "missing":
            return [("case", "load case missing")]
        return [(c.rule, c.state if c.state != "not evaluated" else c.message) for c in self.checks
                if c.passed is None]  # fmt: skip

    def to_json(self) -> dict:
        return {
            "status": self.status,
            "producer_status": self.producer_status,
            "hit_ms": self.hit_ms,
            "hit_ref_ms": self.hit_ref_ms,
            "hit_min_ms": self.hit_min_ms,
            "hit_max_ms": self.hit_max_ms,
            "declared_hit_ms": self.declared_hit_ms,
            "c_ms": self.c_ms,
            "h_ms": self.h_ms,
            "hivel": self.hivel,
            "hivel_method": self.hivel_method,
            "wad_mm": self.wad_mm,
            "complete": self.complete,
            "checks": [c.to_json() for c in self.checks],
            "findings": [f.to_json() for f in self.findings],
        }


@dataclass
class Verdict:
    passed: bool
    rule_set: dict
    corridor_set: dict
    cases: dict[str, CaseVerdict]
    findings: list[Finding] = field(default_factory=list)  # not tied to one case
    inputs: list[dict] = field(default_factory=list)  # {path, sha256}
    parameters: list[dict] = field(default_factory=list)  # rule-set parameters with sources
    pedcert_version: str = ""
    created: str = ""
    result_meta: dict = field(default_factory=dict)
    #: Which load cases were asked for: {"cases": [...], "full": bool, "rule_set_cases": n}.
    #: A subset (``--case``) is never a certification.
    scope: dict = field(default_factory=dict)
    #: The checking process: command line, host, pedcert version, git commit (pedcert.provenance).
    checker: dict = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        return all(c.complete for c in self.cases.values())

    @property
    def full_scope(self) -> bool:
        return bool(self.scope.get("full", True))

    @property
    def demonstration(self) -> bool:
        """The corridor set is a demonstration set (built from pedcert's own pedestrian variants)."""
        return (self.corridor_set or {}).get("demonstration") is True

    @property
    def certified(self) -> bool:
        """Every rule of every load case of the rule set evaluated and passed, against corridors that
        can certify: never against a demonstration set (issue 18)."""
        return self.passed and self.complete and self.full_scope and not self.demonstration

    @property
    def headline(self) -> str:
        """CERTIFIED only for a complete pass of every case; else FAIL or a qualified PASS."""
        if self.certified:
            cs = self.corridor_set or {}
            on = (
                f"corridor set {cs['name']} ({'official' if cs.get('official') is True else 'not official'})"
                if cs.get("name")
                else "no corridor set"
            )
            return f"CERTIFIED (every rule of every load case evaluated and passed; {on})"
        if not self.passed:
            return "FAIL"
        if self.complete and self.full_scope:  # only a demonstration set stops this from certifying
            return DEMO_PASS
        if not self.complete:
            n = sum(len(w) for w in self.not_evaluated().values())
            return f"PASS (incomplete: {n} rule(s) not evaluated; not a certification)"
        return "PASS (subset of the load cases; not a certification)"

    def not_evaluated(self) -> dict[str, list[str]]:
        """Reason -> the "CASE rule" entries not evaluated for it."""
        out: dict[str, list[str]] = {}
        for name, cv in self.cases.items():
            for rule, why in cv.not_evaluated():
                out.setdefault(why, []).append(f"{name} {rule}")
        return out

    def counts(self) -> dict[str, int]:
        out = {"passed": 0, "failed": 0, "not evaluated": 0}
        for cv in self.cases.values():
            for c in cv.checks:
                out["passed" if c.passed else "failed" if c.passed is False else "not evaluated"] += 1
        return out

    def to_json(self) -> dict:
        return {
            "passed": self.passed,  # every evaluated rule passed
            "complete": self.complete,  # every rule evaluated
            "certified": self.certified,  # passed and complete over every case, not a demonstration set
            "demonstration_corridors": self.demonstration,  # the corridor set cannot certify
            "scope": self.scope or {"cases": list(self.cases), "full": True},
            "not_evaluated": self.not_evaluated(),
            "rule_set": self.rule_set,
            "corridor_set": self.corridor_set,
            "pedcert_version": self.pedcert_version,
            "created": self.created,
            "checker": self.checker,
            "inputs": self.inputs,
            "result_meta": self.result_meta,
            "parameters": self.parameters,
            "findings": [f.to_json() for f in self.findings],
            "cases": {k: v.to_json() for k, v in self.cases.items()},
        }


def _clean(x):
    """JSON has no NaN/inf: write them as null."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    return x


def write_json(verdict: Verdict, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(_clean(verdict.to_json()), indent=2, allow_nan=False) + "\n")
    return path
