"""The reference pedestrian in another arm posture: thesis 4.1.3 / 4.2.2 arm postures 1, 2, 3.

Table Appendix C-2 (reference_data/pedestrian/arm_postures_c2.csv) gives, per HBM (THUMS, GHBMC) and
arm posture, the sagittal upper-arm angles Ty, Uy and the elbow angles V, W. The builder
(:func:`pedcert.pedestrian.builder.build_am50`) takes them as its [posture] arm angles; nothing else
changes: the arms have no solved length scale (de Leva lengths at the stature), so the body is the
same and only the arms move; the joint preloads are solved again for the new posture (the model
stands in equilibrium at t = 0). The frontal angles Tx, Ux, which table C-2 does not give, stay at
table C-3 (100 deg).

A whole-body posture of table C-2 (postures 4-11) is not built: the builder solves the leg-length and
trunk-length scales from the AC and HC heights (a leg, torso or head variant would change the body's
segment lengths, not only its posture), and it has no shoe-sole angle (postures 7, 8) and no torso or
neck angle (C7x, postures 5, 6, 10, 11). :data:`WHOLE_BODY_REFUSAL` says so where a study asks for one.
"""

from __future__ import annotations

import copy
import itertools

from pedcert.data import reference_file
from pedcert.pedestrian.tables import TableError, read_table

ARM_POSTURE_TABLE = ("pedestrian", "arm_postures_c2.csv")
ANGLES = ("right_upper_arm_y", "left_upper_arm_y", "right_elbow", "left_elbow")
WHOLE_BODY_REFUSAL = (
    "whole-body posture variants (thesis 4.2.2, table C-2 postures 4-11) cannot be built: "
    "pedcert.pedestrian.builder solves the leg-length and trunk-length scales from the AC and HC "
    "heights, so a leg, torso or head variant would change the body's segment lengths, not only its "
    "posture, and the builder has no shoe-sole angle (postures 7, 8) and no torso or neck angle "
    '(C7x, postures 5, 6, 10, 11); postures 1-3 differ only in the arms: use kind = "arm_posture" '
    "(levels 1, 2, 3), or give a repositioned deck as study.deck (one study per posture)"
)


def load_arm_postures() -> dict[tuple[str, int], dict[str, float]]:
    """(hbm, posture) -> the four builder angles (deg), from table C-2."""
    path = reference_file(*ARM_POSTURE_TABLE)
    out: dict[tuple[str, int], dict[str, float]] = {}
    for row in read_table(path, ("hbm", "posture", *ANGLES), numeric=("posture", *ANGLES)):
        p = row["posture"]
        if p != int(p):
            raise TableError(f"{path}:{row['_line']}: posture must be an integer, found {p}")
        key = (str(row["hbm"]), int(p))
        if key in out:
            raise TableError(f"{path}:{row['_line']}: {key[0]} posture {key[1]} repeats")
        out[key] = {a: float(row[a]) for a in ANGLES}
    return out


def arm_posture_parameters(hbm: str, posture: int, par: dict | None = None) -> dict:
    """The builder parameters (default: the bundled ones) with table C-2's arm angles of ``hbm``
    posture ``posture``. Raises ValueError naming the choices for an unknown pair."""
    from pedcert.pedestrian.anthropometry import load_builder_parameters

    table = load_arm_postures()
    if (hbm, posture) not in table:
        have = ", ".join(f"{h} {p}" for h, p in sorted(table))
        raise ValueError(f"table C-2 has no arm posture {hbm} {posture}; it has {have}")
    par = copy.deepcopy(load_builder_parameters() if par is None else par)
    par["posture"].update(table[(hbm, posture)])
    return par


def check_no_initial_overlap(model) -> None:
    """No shell node inside the shape of a segment it is not jointed to (the model would start in
    contact with itself). Raises ValueError naming the two segments."""
    jointed = {frozenset((j.parent, j.child)) for j in model.joints}
    for a, b in itertools.combinations(model.segments.values(), 2):
        if frozenset((a.name, b.name)) in jointed:
            continue
        if b.shape.level(a.nodes).min() <= 1.0 or a.shape.level(b.nodes).min() <= 1.0:
            raise ValueError(f"the {a.name} and {b.name} shells overlap in this posture")


def build_arm_posture(hbm: str, posture: int):
    """The reference pedestrian in table C-2's arm posture, placed in the vehicle frame."""
    from pedcert.pedestrian.builder import build_am50, place_in_vehicle

    model = build_am50(arm_posture_parameters(hbm, posture))
    try:
        check_no_initial_overlap(model)
    except ValueError as err:
        raise ValueError(f"arm posture {hbm} {posture}: {err}") from None
    return place_in_vehicle(model)


def arm_posture_deck_text(hbm: str, posture: int) -> str:
    """Keyword text of the reference pedestrian in that arm posture (as the shipped deck is written)."""
    from pedcert.pedestrian.deck_export import pedestrian_deck_text

    return pedestrian_deck_text(build_arm_posture(hbm, posture))
