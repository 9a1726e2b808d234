"""A table-5 impactor case of a generic vehicle as a kernel model: the compiled case deck (one road).

Set-up (thesis 2.5.2, :mod:`pedcert.vehicles.impactor_deck`): the vehicle of the runs (the vehicle deck
with ``RUN_DEFAULTS``: single-layer foam, one-point foam, sliver columns tied to the body) is held; the
rigid cylinder (5.95 kg, 120 x 400 mm, axis y) starts clear of the surface with 11.11 m/s along the
impact direction, all its other degrees of freedom locked; penalty contact (segment-based, soft = 2)
with friction 0.3 against the outer surface; the interface layer of every region meets its compaction
layer through the end-stop contact of the vehicle deck.

:func:`impactor_model` writes the case deck (into ``deck_dir``, or a temporary folder), reads it back and
compiles it with :func:`pedcert.solve.compile_deck`, exactly what ``pedcert solve`` does with it, so the
command's result and a later ``pedcert solve`` of the written deck are the same bit for bit.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pedcert.fe.model import FEModel
from pedcert.vehicles.export import RUN_DEFAULTS, run_mesh
from pedcert.vehicles.impactor import ImpactorCase, impactor_cases
from pedcert.vehicles.impactor_deck import (
    IMPACTOR_PID,
    cylinder_mesh,  # noqa: F401 (re-exported)
    frame_angle,
    frame_rotation_deck,
    write_case_deck,
    write_vehicle_include,
)
from pedcert.vehicles.mesh import VehicleMesh

#: Run length (ms): loading to maximum deflection takes 10-20 ms at 11.11 m/s; the unloading
#: that the thesis's "until the impactor returned" adds after contact is lost carries no force.
T_END_DEFAULT = 40.0


@dataclass(frozen=True)
class ImpactorModel:
    """The compiled case deck and what is needed to read its results back."""

    model: FEModel
    case: ImpactorCase
    mesh: VehicleMesh
    rotation: np.ndarray  # Q: model frame = Q @ vehicle frame (the deck's ROTATE)
    body: int  # rigid-body index of the impactor
    deck: Path | None = None  # the case deck (None when it was written to a temporary folder)
    report: object = None  # pedcert.solve.CompileReport


def impactor_model(
    shape: str,
    case_id: int,
    element_size: float | None = None,
    t_end: float = T_END_DEFAULT,
    threads: int = 1,
    mesh: VehicleMesh | None = None,
    hexa_form: int = RUN_DEFAULTS["foam_form"],
    deck_dir: Path | None = None,
    write_vehicle: bool = True,
    sliver_tie: bool = RUN_DEFAULTS["sliver_tie"],
) -> ImpactorModel:
    """Kernel model of table-5 case ``case_id`` on ``shape``: the written case deck, read and compiled.

    ``mesh``: the vehicle mesh as the run uses it (default: :func:`pedcert.vehicles.export.run_mesh`, the
    single-layer foam). ``hexa_form``: foam element (1 one-point + FB stiffness hourglass, the runs'
    default; 2 selective-reduced). ``deck_dir``: where the vehicle include and the case deck are written
    (kept); None: a temporary folder. ``write_vehicle`` False reuses the include already in ``deck_dir``.
    ``sliver_tie`` False leaves the sliver columns' nodes free instead of tying them to the body.
    """
    from pedcert.deck import read_deck
    from pedcert.solve import compile_deck

    mesh = mesh or run_mesh(shape, element_size)
    case = impactor_cases(shape, ids=[case_id])[0]
    with tempfile.TemporaryDirectory(prefix="pedcert-impactor-") as tmp:
        folder = Path(deck_dir) if deck_dir is not None else Path(tmp)
        if write_vehicle or deck_dir is None:
            write_vehicle_include(mesh, folder, foam_form=hexa_form, sliver_tie=sliver_tie)
        cd = write_case_deck(case, mesh, folder, t_end)
        model, rep = compile_deck(read_deck(cd.path), threads=threads)
    body = next(b for b, pids in enumerate(rep.body_parts) if IMPACTOR_PID in pids)
    return ImpactorModel(model, case, mesh, cd.rotation, body, cd.path if deck_dir is not None else None, rep)


def impactor_channels(channels: dict, time: np.ndarray, body: int, rotation: np.ndarray):
    """(x_cog (n, 3), a_cog (n, 3)) of rigid body ``body`` in the vehicle frame from recorded channels."""
    p = f"rigid_{body}_"
    xm = np.column_stack([channels[p + k] for k in ("x", "y", "z")])
    vm = np.column_stack([channels[p + k] for k in ("vx", "vy", "vz")])
    am = np.gradient(vm, time, axis=0)  # CoG acceleration from the recorded velocity
    qt = np.asarray(rotation).T
    return xm @ qt.T, am @ qt.T


def run_impactor(im: ImpactorModel):
    """Run the model; returns (history, t, x_cog (n, 3), a_cog (n, 3)) in the vehicle frame."""
    from pedcert.fe.simulate import run_model

    hist = run_model(im.model)
    x, a = impactor_channels(hist.channels, hist.time, im.body, im.rotation)
    return hist, hist.time, x, a


__all__ = [
    "T_END_DEFAULT",
    "ImpactorModel",
    "frame_angle",
    "frame_rotation_deck",
    "impactor_channels",
    "impactor_model",
    "run_impactor",
]
