"""A generic vehicle as kernel stage blocks: the compiled vehicle deck (DESIGN.md §9, one road).

:func:`vehicle_blocks` writes the vehicle deck of :func:`pedcert.vehicles.export.vehicle_deck` with the
run options, compiles it with :func:`pedcert.solve.compile_deck` (the compiler of ``pedcert solve``) and
hands the compiled blocks to a load case with its node rows and parts offset. So the vehicle of a run is
the deck a user can solve or export, keyword for keyword (tests/unit/test_vehicle_one_road.py).

What the deck holds (module docstring of :mod:`pedcert.vehicles.export`): Belytschko-Tsay interface
shells, elastic-plastic with linear hardening; foam hexahedra (form 1 one-point + FB stiffness
hourglass, or 2 selective-reduced); ONE rigid body (compaction layers, skeleton, windshield, roof) with
the table B-1 total, x translation only; per region an end-stop contact interface -> compaction layer;
optional initial speed in +x.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from pedcert.deck import Deck
from pedcert.fe.contact import ContactBlock, Interface, Surface
from pedcert.fe.hexas import HexaBlock
from pedcert.fe.materials import MaterialTable
from pedcert.fe.model import FEModel
from pedcert.fe.rigid import RigidBodies, RigidBody
from pedcert.fe.shells import ShellBlock
from pedcert.vehicles.export import RUN_DEFAULTS, part_id, vehicle_deck
from pedcert.vehicles.mesh import VehicleMesh
from pedcert.vehicles.mesh_ops import collapse_foam_layers, sliver_columns  # noqa: F401 (re-exported)
from pedcert.vehicles.tables import load_b1

#: Degrees of freedom of the vehicle body held fixed: x translation only (DESIGN.md §3); the deck's
#: *MAT_RIGID CMO = 1, CON1 = 5, CON2 = 7 of the skeleton.
VEHICLE_FIXED = ("y", "z", "rx", "ry", "rz")


@dataclass
class VehicleBlocks:
    """What a vehicle contributes to a load-case model; node rows are offset by ``offset``.

    materials/parts are appended to the case's MaterialTable starting at ``part_base``;
    ``outer`` maps region -> outer contact surface of that region (interface shells, or the
    rigid windshield/roof shells for "windshield" and "roof").
    """

    nodes: np.ndarray  # (n, 3) mm, vehicle frame
    velocity: np.ndarray  # (n, 3) mm/ms
    shells: ShellBlock
    hexas: HexaBlock
    body: RigidBody
    end_stops: list[Interface]
    outer: dict[str, Surface]
    mass_total: float  # kg, table B-1
    mass_deformable: float  # kg
    n_shell_deformable: int
    n_shell_rigid: int
    n_hexa: int
    deck: Deck | None = None  # the vehicle deck that was compiled (no setup keywords)
    contact_ids: tuple[int, ...] = ()  # deck ids of the end-stop contacts (their kernel names are C<id>)


def compile_vehicle(deck: Deck) -> tuple[FEModel, object]:
    """The vehicle deck compiled on its own (a *CONTROL_TERMINATION is added to a copy's setup)."""
    import copy

    from pedcert.solve import compile_deck

    d = copy.copy(deck)
    d.setup = list(deck.setup)
    d.add("CONTROL_TERMINATION", endtim=1.0)
    return compile_deck(d)


def _stage(model: FEModel, cls):
    found = [s for s in model.stages if isinstance(s, cls)]
    return found[0] if found else None


def _shift(s: Surface, offset: int, part_base: int) -> Surface:
    part = np.where(s.part >= 0, s.part + part_base, -1)
    return Surface(s.segments + offset, s.thickness, part, s.k_penalty)


def vehicle_blocks(
    mesh: VehicleMesh,
    speed: float,
    table: MaterialTable,
    *,
    offset: int = 0,
    end_stop_vdc: float = RUN_DEFAULTS["end_stop_vdc"],
    foam_form: int = 2,
    end_stop_strain: float | None = None,
    sliver_ratio: float | None = None,
) -> VehicleBlocks:
    """The compiled vehicle deck of ``mesh`` with these run options, as blocks for a load case.

    Appends the vehicle's materials and parts to ``table`` (one material row per part, as the compiler
    makes them); node rows are ``offset`` + mesh rows, ``speed`` mm/ms in +x.
    """
    deck = vehicle_deck(
        mesh,
        speed=speed,
        foam_form=foam_form,
        sliver_ratio=sliver_ratio,
        end_stop_strain=end_stop_strain,
        end_stop_vdc=end_stop_vdc,
    )
    model, rep = compile_vehicle(deck)
    vt = _stage(model, MaterialTable)
    sb, hb = _stage(model, ShellBlock), _stage(model, HexaBlock)
    bodies, contacts = _stage(model, RigidBodies), _stage(model, ContactBlock)
    if model.point_mass is not None or len(bodies.bodies) != 1:
        raise ValueError(f"{mesh.shape}: the vehicle deck must compile to one rigid body and no point masses")
    mat_base, part_base = len(table.materials), len(table.parts)
    table.materials.extend(vt.materials)
    table.parts.extend(replace(p, material=p.material + mat_base) for p in vt.parts)
    shells = ShellBlock(np.asarray(sb.elem_node) + offset, np.asarray(sb.elem_part) + part_base, sb.thickness)
    hexas = HexaBlock(np.asarray(hb.elem_node) + offset, np.asarray(hb.elem_part) + part_base)
    b = bodies.bodies[0]
    body = replace(b, nodes=tuple(int(i) + offset for i in b.nodes))
    end_stops = [
        replace(it, side_a=_shift(it.side_a, offset, part_base), side_b=_shift(it.side_b, offset, part_base))
        for it in contacts.interfaces
    ]
    n = len(mesh.nodes)
    velocity = np.zeros((n, 3)) if model.velocity is None else np.asarray(model.velocity, float)
    # Outer surfaces by region: shells are in the deck in mesh order, so mesh shell k is kernel shell k.
    row = {pid: k for k, pid in enumerate(rep.part_ids)}
    outer: dict[str, Surface] = {}
    thick = np.asarray(sb.thickness, float)
    for i in mesh.surfaces["outer"]:
        sel = np.flatnonzero(mesh.shell_part == i)
        outer[mesh.parts[i].region] = Surface(
            mesh.shells[sel] + offset, thick[sel], row[part_id(mesh, i)] + part_base
        )
    rigid_rows = {row[pid] for pid in rep.body_parts[0]}
    shell_rigid = np.isin(np.asarray(sb.elem_part), list(rigid_rows))
    total = float(load_b1()[mesh.shape].m)
    return VehicleBlocks(
        nodes=np.asarray(model.nodes, float),  # as the deck holds them (16-wide *NODE fields)
        velocity=velocity,
        shells=shells,
        hexas=hexas,
        body=body,
        end_stops=end_stops,
        outer=outer,
        mass_total=total,
        mass_deformable=total - _rigid_element_mass(model, rep, rigid_rows),
        n_shell_deformable=int((~shell_rigid).sum()),
        n_shell_rigid=int(shell_rigid.sum()),
        n_hexa=len(hb.elem_node),
        deck=deck,
        contact_ids=tuple(rep.contact_ids),
    )


def _rigid_element_mass(model: FEModel, rep, rigid_rows: set[int]) -> float:
    """Mass (kg) of the rigid elements alone (the body's mass less the element mass at its nodes)."""
    from pedcert.fe.rigid import shell_moments

    sb, vt = _stage(model, ShellBlock), _stage(model, MaterialTable)
    part = np.asarray(sb.elem_part)
    sel = np.isin(part, list(rigid_rows))
    rho = np.array([vt.materials[vt.parts[p].material].rho for p in part[sel]])
    m, _, _ = shell_moments(
        np.asarray(model.nodes, float), np.asarray(sb.elem_node)[sel], np.asarray(sb.thickness)[sel], rho
    )
    return float(m)
