"""The twelve TB 024 load cases as data (DESIGN.md §3), read from the protocol setup file."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

from pedcert.data import reference_file
from pedcert.units import kph_to_mm_per_ms

SETUP_FILE = ("protocol", "tb024_v1_setup.toml")


@dataclass(frozen=True)
class LoadCase:
    """One vehicle shape at one collision speed, e.g. FCR40."""

    vehicle: str  # FCR, MPV, RDS, SUV
    speed_kph: float

    @property
    def name(self) -> str:
        return f"{self.vehicle}{self.speed_kph:.0f}"

    @property
    def speed(self) -> float:
        """Collision speed, mm/ms (= m/s)."""
        return kph_to_mm_per_ms(self.speed_kph)


def load_setup(path: Path | None = None) -> dict:
    """The harmonised setup table; raises ValueError naming the file on a bad entry."""
    path = path or reference_file(*SETUP_FILE)
    with open(path, "rb") as fh:
        try:
            setup = tomllib.load(fh)
        except tomllib.TOMLDecodeError as err:
            raise ValueError(f"{path}: not valid TOML: {err}") from None
    for section in ("load_cases", "contact_pedestrian_vehicle", "ground", "gravity", "output", "termination"):
        if section not in setup:
            raise ValueError(f"{path}: section [{section}] is missing")
    return setup


def all_cases(setup: dict | None = None) -> list[LoadCase]:
    """FCR30 ... SUV50 in table 7 order (vehicle-major, speed-minor)."""
    setup = setup or load_setup()
    lc = setup["load_cases"]
    return [LoadCase(v, float(s)) for v in lc["vehicles"] for s in lc["speeds_kph"]]


def select_cases(spec: str | None, setup: dict | None = None) -> list[LoadCase]:
    """Cases named in a comma list such as "FCR40,SUV30" (None or "all": all twelve)."""
    cases = all_cases(setup)
    if spec is None or spec.strip().lower() in ("", "all"):
        return cases
    by_name = {c.name: c for c in cases}
    chosen = []
    for token in spec.split(","):
        name = token.strip().upper()
        if name not in by_name:
            raise ValueError(f"unknown load case '{token.strip()}'; expected one of {', '.join(by_name)}")
        if by_name[name] not in chosen:
            chosen.append(by_name[name])
    return chosen
