"""The pedestrian deck of a load case: read, checked against the deck conventions, setup stripped.

DESIGN.md §7: sensors are ``*DATABASE_HISTORY_NODE_ID`` with table C-1 headings, body regions are
part sets titled HEAD, ARMS, LEGS, STRUCK_LEG. ``pedcert run`` takes the setup from the protocol, so
the deck's own setup keywords that the protocol replaces are dropped here and listed (the run
report names each with file and line); the deck's other setup keywords (e.g. its own contacts)
stay and are honoured or refused by the compiler like in ``pedcert solve``.

Placement (DESIGN.md §2, issue 8 "Setup") is by translation only, so the deck must already stand
in the vehicle frame: upright (z up, feet on z = 0), facing -y, struck-side (right) side towards
the vehicle at -x. That is checked on the sensors: HC above AC, and KR at smaller x than KL.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pedcert.deck import Deck, DeckError, read_deck
from pedcert.deck.model import Record
from pedcert.solve.setup import base_keyword

#: Setup keywords the protocol replaces (ground, gravity, initial state, termination, outputs).
OVERRIDDEN = (
    "CONTROL_TERMINATION",
    "CONTROL_TIMESTEP",
    "DATABASE_NODOUT",
    "DATABASE_RCFORC",
    "DATABASE_GLSTAT",
    "DATABASE_MATSUM",
    "LOAD_BODY_X",
    "LOAD_BODY_Y",
    "LOAD_BODY_Z",
    "RIGIDWALL_PLANAR",
    "INITIAL_VELOCITY",
    "INITIAL_VELOCITY_GENERATION",
    "INITIAL_VELOCITY_RIGID_BODY",
)
#: The one *CONTROL_SOLID of a model: the master joins the deck's PSFAIL parts with the vehicle foam's.
MERGED = "CONTROL_SOLID"
#: Part sets the load case's contacts and force groups are made of (DESIGN.md §7).
REQUIRED_SETS = ("HEAD", "ARMS", "LEGS", "STRUCK_LEG")
#: Sensors without which a case cannot be placed or evaluated (HC: H, HIVel, WAD; AC, KR, KL: placement).
REQUIRED_SENSORS = ("HC", "AC", "KR", "KL")
#: Sensors of the harmonised outputs (DESIGN.md §4); missing ones are reported, not fatal.
OUTPUT_SENSORS = ("HC", "C7", "T8", "T12", "AC", "KR", "KL", "MR", "ML")


class PedestrianDeckError(ValueError):
    """The pedestrian deck does not follow the deck conventions (the message names the file)."""


@dataclass
class PedestrianInput:
    deck: Deck  # setup records of OVERRIDDEN removed
    source: str  # the file read (or "bundled reference pedestrian AM50")
    path: Path
    sha256: str  # of the deck file as given (master file only)
    overridden: list[tuple[str, str, int]] = field(default_factory=list)  # (keyword, file, line)
    missing_sensors: list[str] = field(default_factory=list)
    psfail_parts: list[int] = field(default_factory=list)  # the deck's *CONTROL_SOLID PSFAIL parts
    control_solid: Record | None = None  # that *CONTROL_SOLID (removed from deck.setup)

    @property
    def part_ids(self) -> list[int]:
        """Parts with elements (the pedestrian's contact surfaces), in id order; a part set titled CONTACT
        names them instead (e.g. skin shells over solid flesh, whose bone-side faces must not be in it)."""
        d = self.deck
        by = d.part_sets_by_title()
        if "CONTACT" in by:
            return sorted(int(p) for p in by["CONTACT"].ids)
        used = set(np.unique(d.shell_pid).tolist()) | set(np.unique(d.solid_pid).tolist())
        return sorted(int(p) for p in used)

    @property
    def sets(self) -> dict[str, int]:
        """Part set id by title for the DESIGN §7 regions (and TORSO if the deck has it)."""
        by = self.deck.part_sets_by_title()
        return {t: int(by[t].sid) for t in (*REQUIRED_SETS, "TORSO") if t in by}

    def sensor_xyz(self, name: str) -> np.ndarray:
        d = self.deck
        return d.node_xyz[d.node_rows([d.sensors()[name]])[0]].copy()

    def element_nodes(self) -> np.ndarray:
        """(n, 3) mm: the nodes of the pedestrian's shells and solids (what can touch the vehicle)."""
        d = self.deck
        ids = np.unique(np.concatenate([d.shell_nodes.ravel(), d.solid_nodes.ravel()]))
        return d.node_xyz[d.node_rows(ids)]


def load_pedestrian(path: Path | None = None) -> PedestrianInput:
    """Read and check the pedestrian deck at ``path`` (default: the bundled reference AM50)."""
    from pedcert.data import reference_file

    bundled = path is None
    path = Path(reference_file("reference_pedestrian_am50.k") if bundled else path)
    source = "bundled reference pedestrian AM50" if bundled else str(path)
    deck = read_deck(path)
    overridden = [(r.keyword, r.file, r.line) for r in deck.setup if base_keyword(r) in OVERRIDDEN]
    deck.setup = [r for r in deck.setup if base_keyword(r) not in OVERRIDDEN]
    psfail_parts, control_solid = _take_control_solid(deck)
    by = deck.part_sets_by_title()
    missing = [t for t in REQUIRED_SETS if t not in by]
    if missing:
        raise PedestrianDeckError(
            f"{path}: part set(s) {', '.join(missing)} missing: the load case needs *SET_PART_LIST_TITLE "
            f"sets titled {', '.join(REQUIRED_SETS)} (DESIGN.md section 7)"
        )
    known = set(deck.parts)
    for title in REQUIRED_SETS:
        s = by[title]
        bad = [int(p) for p in s.ids if int(p) not in known]
        if bad:
            raise DeckError(f"part set {title} names undefined part(s) {bad}", s.file, s.line, "SET_PART")
    sensors = deck.sensors()
    lacking = [s for s in REQUIRED_SENSORS if s not in sensors]
    if lacking:
        raise PedestrianDeckError(
            f"{path}: sensor(s) {', '.join(lacking)} missing: the load case needs "
            f"*DATABASE_HISTORY_NODE_ID nodes with headings {', '.join(REQUIRED_SENSORS)} "
            "(DESIGN.md section 7)"
        )
    ped = PedestrianInput(
        deck,
        source,
        path,
        hashlib.sha256(path.read_bytes()).hexdigest(),
        overridden,
        [s for s in OUTPUT_SENSORS if s not in sensors],
        psfail_parts,
        control_solid,
    )
    hc, ac, kr, kl = (ped.sensor_xyz(n) for n in ("HC", "AC", "KR", "KL"))
    if not hc[2] > ac[2]:
        raise PedestrianDeckError(
            f"{path}: HC (z {hc[2]:.1f}) is not above AC (z {ac[2]:.1f}): the deck must stand z-up"
        )
    if not kr[0] < kl[0]:
        raise PedestrianDeckError(
            f"{path}: KR (x {kr[0]:.1f}) is not at smaller x than KL (x {kl[0]:.1f}): pedcert places the "
            "pedestrian by translation only, so the deck must face -y with its struck-side (right) side "
            "towards the vehicle at -x (DESIGN.md section 2)"
        )
    if not len(ped.part_ids):
        raise PedestrianDeckError(f"{path}: the deck has no shell or solid elements to contact the vehicle")
    return ped


def _take_control_solid(deck: Deck) -> tuple[list[int], Record | None]:
    """Remove the deck's *CONTROL_SOLID and return its PSFAIL parts and the record: a model has one
    *CONTROL_SOLID, and the case master writes it for pedestrian and vehicle together (the record's
    other fields as the deck set them, PSFAIL on the joined set)."""
    recs = [r for r in deck.setup if base_keyword(r) == MERGED]
    if not recs:
        return [], None
    if len(recs) > 1:
        raise DeckError(
            f"a second *CONTROL_SOLID (the first is at {recs[0].file}:{recs[0].line}): a model has one",
            recs[1].file,
            recs[1].line,
            MERGED,
        )
    rec = recs[0]
    deck.setup = [r for r in deck.setup if r is not rec]
    sid = int(rec.get("psfail", 0) or 0)
    if not sid:
        return [], rec
    pset = deck.psets.get(sid)
    if pset is None:
        raise DeckError(f"PSFAIL: part set {sid} is not defined", rec.file, rec.line, MERGED)
    bad = [int(p) for p in pset.ids if int(p) not in deck.parts]
    if bad:
        raise DeckError(f"PSFAIL: part set {sid} names undefined part(s) {bad}", rec.file, rec.line, MERGED)
    return sorted(int(p) for p in pset.ids), rec
