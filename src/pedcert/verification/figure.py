"""One verification figure: a measured quantity against its closed-form value."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Figure:
    case: str
    quantity: str
    measured: float
    expected: float
    tolerance: float  # relative

    @property
    def rel_error(self) -> float:
        return abs(self.measured - self.expected) / max(abs(self.expected), 1e-300)

    @property
    def passed(self) -> bool:
        return self.rel_error <= self.tolerance
