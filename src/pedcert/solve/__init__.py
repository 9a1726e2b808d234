"""``pedcert solve DECK``: run a keyword deck as the deck defines it (DESIGN §7, §9).

``solve_deck(path, out_dir)`` reads the deck, compiles it with :func:`compile_deck` (the one
road into the kernel, also for ``pedcert run``'s in-memory decks), runs the kernel and writes
LS-DYNA ASCII outputs plus ``solve.h5``. Bad or unsupported input raises
:class:`~pedcert.deck.DeckError` naming file and line.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from pedcert.solve.compile import CompileReport, compile_deck

__all__ = [
    "CompileReport",
    "KernelInputError",
    "SolveReport",
    "compile_deck",
    "contact_headings",
    "solve_deck",
]


class KernelInputError(ValueError):
    """The compiled model was refused by a stage block or the kernel (its message names the field).

    A deck that compiles should not get here; it means a value the compiler passed on is out of
    the kernel's range (e.g. a zero density), so the CLI treats it as bad input (exit 2)."""


@dataclass
class SolveReport:
    status: str  # "finished", "unstable", "error", "interrupted" (Ctrl-C; the history so far)
    message: str
    steps: int
    end_time: float  # ms
    wall_time: float  # s, kernel run only
    n_nodes: int
    files: list[Path] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    ignored: list[tuple[str, str, int]] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.status == "finished"


def contact_headings(deck) -> dict[int, str]:
    """Contact and transducer id -> heading, with the default ids of pedcert.solve.setup (contacts
    numbered 1.. in deck order, then transducers after them)."""
    recs = [r for r in deck.setup if r.keyword.upper().startswith("CONTACT_")]
    is_t = [r.keyword.upper().startswith("CONTACT_FORCE_TRANSDUCER") for r in recs]
    ordered = [r for r, t in zip(recs, is_t, strict=True) if not t] + [
        r for r, t in zip(recs, is_t, strict=True) if t
    ]
    out = {}
    for k, rec in enumerate(ordered, start=1):
        cid = int(rec.get("cid", 0)) or k
        out[cid] = str(rec.get("heading", "") or rec.title or "").strip()
    return out


def deck_message(message: str, deck, rep: CompileReport) -> str:
    """A kernel message with its element and part rows also given as the deck's ids."""
    import re

    ids = {"hexa": deck.solid_id, "shell": deck.shell_id}

    def sub(m):
        kind, e, p = m.group(1), int(m.group(2)), int(m.group(3))
        try:
            return f"{m.group(0)} (deck: element {int(ids[kind][e])} of part {rep.part_ids[p]})"
        except (IndexError, KeyError):
            return m.group(0)

    def mat(m):
        # The kernel's material rows are the deck's parts in order (one material per part).
        try:
            pid = rep.part_ids[int(m.group(1))]
            rec = deck.materials[deck.parts[pid].mid]
        except (IndexError, KeyError):
            return m.group(0)
        mid = deck.parts[pid].mid
        return f"{m.group(0)} (deck: *{rec.keyword} MID {mid} of part {pid}, {rec.file}:{rec.line})"

    message = re.sub(r"(hexa|shell) element (\d+) of part (\d+)", sub, message)
    return re.sub(r"\bmaterial (\d+)\b", mat, message)


def solve_deck(path, out_dir=None, threads: int = 1, ignore=()) -> SolveReport:
    """Solve the deck at ``path``; outputs go to ``out_dir`` (default: the deck's folder)."""
    from pedcert.deck import DeckError, read_deck
    from pedcert.fe import simulate
    from pedcert.solve.outputs import write_outputs
    from pedcert.staging import ensure_writable

    path = Path(path)
    deck = read_deck(path, ignore=ignore)
    try:
        model, rep = compile_deck(deck, threads=threads, ignore=ignore)
    except DeckError:
        raise
    except ValueError as e:  # a pedcert.fe block refused what the deck gave it
        raise KernelInputError(f"{path}: {e}") from None
    # An --ignore that skipped nothing is a typo (the keyword it meant would run unnoticed).
    done = {kw.upper().lstrip("*") for kw, _, _ in rep.ignored}
    for ig in (k.upper().lstrip("*") for k in ignore):
        if not any(kw == ig or kw.startswith(ig + "_") for kw in done):
            raise DeckError(f"--ignore {ig}: matches no keyword of the deck (a typo?)", str(path))
    ensure_writable(Path(out_dir) if out_dir is not None else path.parent)  # before the kernel runs
    t0 = time.perf_counter()
    try:
        h = simulate.run_model(model)
    except ValueError as e:
        raise KernelInputError(
            f"{path}: the kernel refused the compiled model: {deck_message(str(e), deck, rep)}"
        ) from None
    wall = time.perf_counter() - t0
    files = write_outputs(
        Path(out_dir) if out_dir is not None else path.parent, h, model, rep, contact_headings(deck)
    )
    return SolveReport(
        h.status,
        deck_message(h.message, deck, rep),
        h.steps,
        h.end_time,
        wall,
        model.n_nodes,
        files,
        rep.notes,
        rep.ignored,
    )
