"""The pedestrian model as kernel stage blocks (rigid bodies, joints, flesh), straight from the builder.

A second, direct formulation of the model next to the keyword deck (deck_export.py): the same numbers (the
``deck_*`` helpers of deck_export, so both hold the values the deck text holds) built into kernel blocks
without a deck, for the standing checks and as the reference the deck road must reproduce bit for bit
(tests/unit/test_pedestrian_one_road.py). Mapping as in deck_export.py: moment curve M(t) = -preload + k t
per Cardan angle (resisting; joint.hpp), the joint frame from the three coordinate nodes by LS-DYNA's
construction (pedcert.deck.coordinates.frame_rows), stop angles with LS-DYNA's meaning (0 = no stop;
pedcert.solve.compile.stop_angles), damping the slope of the linear damping curve.
Units: kN*mm = N*m, so stiffness (N*m/rad) and moments (N*m) carry over unchanged; damping
N*m*s/rad -> kN*mm*ms/rad (x 1000); ranges deg -> rad.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pedcert.pedestrian.model import PedestrianModel


@dataclass
class PedestrianBlocks:
    """The pedestrian's kernel data, node rows in the deck's node order (deck_export.py).

    ``nodes`` rows: landmarks (``names`` order: rows 0 .. len(names) - 1), per segment its bone shell nodes
    (``bone_rows[segment]``) then its skin nodes (``shell_rows[segment]``: the contact surface; for a segment
    without flesh the rigid shell is the contact surface and both name the same rows), then per joint its
    parent, child, axis and plane nodes (``joint_rows[k]``).
    ``materials``: per segment its *MAT_RIGID part, then (with flesh) its foam and its skin (null) part, in
    the deck's part order; ``shells``: the rigid bone shells (the element stages skip rigid parts) and the
    skin shells; ``hexas``: the flesh.
    """

    nodes: np.ndarray
    materials: object  # pedcert.fe.materials.MaterialTable
    shells: object  # pedcert.fe.shells.ShellBlock
    hexas: object  # pedcert.fe.hexas.HexaBlock (flesh)
    bodies: object  # pedcert.fe.rigid.RigidBodies
    joints: object  # pedcert.fe.joints.Joints
    names: tuple[str, ...]
    index: dict[str, int]  # body index by segment
    shell_rows: dict[str, np.ndarray]
    joint_rows: list[np.ndarray]
    bone_rows: dict[str, np.ndarray]
    flesh_parts: dict[str, int]  # segment -> part row of its flesh in ``materials``

    @property
    def stages(self) -> list:
        """The element and body stages of the pedestrian alone (materials, shells, hexas, bodies, joints)."""
        flesh = [self.hexas] if len(self.hexas.elem_part) else []  # an empty block is no valid hexa stage
        return [self.materials, self.shells, *flesh, self.bodies, self.joints]


def pedestrian_blocks(model: PedestrianModel, *, fixed_segments: tuple[str, ...] = ()) -> PedestrianBlocks:
    """Kernel blocks of the model; ``fixed_segments`` are clamped in all six DOFs."""
    from pedcert.deck.coordinates import frame_rows
    from pedcert.fe.curve import Curve
    from pedcert.fe.hexas import HexaBlock
    from pedcert.fe.joints import Joint, Joints
    from pedcert.fe.materials import MaterialTable, Null, Part, Rigid
    from pedcert.fe.rigid import DOFS, RigidBodies, RigidBody
    from pedcert.fe.shells import ShellBlock
    from pedcert.pedestrian import deck_export as dx
    from pedcert.solve.compile import curve_slope, stop_angles

    unknown = set(fixed_segments) - set(model.segments)
    if unknown:
        raise ValueError(f"fixed segment(s) {sorted(unknown)} not in the model")
    names = dx._landmark_names(model)
    pos = [model.sensors[n].position if n in model.sensors else model.landmarks[n] for n in names]
    blocks = [dx.deck_point(np.asarray(pos, float).reshape(-1, 3))]
    index = {name: b for b, name in enumerate(model.segments)}
    members: dict[str, list[int]] = {name: [] for name in model.segments}
    for row, n in enumerate(names):
        members[dx._landmark_segment(model, n)].append(row)
    start = len(names)
    shell_rows: dict[str, np.ndarray] = {}
    bone_rows: dict[str, np.ndarray] = {}
    for name, seg in model.segments.items():
        rows = start + np.arange(len(seg.nodes))
        bone_rows[name] = rows
        members[name].extend(int(r) for r in rows)
        if seg.has_flesh:
            blocks.append(dx.deck_point(seg.bone_nodes))
            start += len(seg.nodes)
            shell_rows[name] = start + np.arange(len(seg.nodes))  # skin: deformable, not a body member
        else:
            shell_rows[name] = rows
        blocks.append(dx.deck_point(seg.nodes))
        start += len(seg.nodes)
    joint_rows = []
    for j in model.joints:
        rows = start + np.arange(4)
        joint_rows.append(rows)
        for r, seg in zip(rows, (j.parent, j.child, j.parent, j.parent), strict=True):
            members[seg].append(int(r))
        blocks.append(dx.deck_joint_nodes(j))
        start += 4
    nodes = np.concatenate(blocks)

    table = MaterialTable()
    conn, part, thick, hconn, hpart = [], [], [], [], []
    flesh_parts: dict[str, int] = {}
    for name, seg in model.segments.items():
        k = len(table.parts)
        table.materials.append(Rigid(rho=dx.RIGID_DENSITY))
        table.parts.append(Part(material=k, shell_nip=2))
        conn.append(bone_rows[name][seg.quads])
        part.append(np.full(len(seg.quads), k, np.int64))
        thick.append(np.full(len(seg.quads), 1.0))
        if seg.has_flesh:
            f = len(table.parts)
            table.materials.append(dx.deck_foam(seg, model.flesh[seg.surface]))
            flesh_part = Part(
                material=f, hourglass_coef=dx.FLESH_HOURGLASS_QM, hexa_form=dx.FLESH_ELFORM, erode=True
            )
            table.parts.append(flesh_part)  # deck: PSFAIL, *HOURGLASS FLESH_HOURGLASS_ID
            flesh_parts[name] = f
            both = np.concatenate([bone_rows[name], shell_rows[name]])
            hconn.append(both[seg.hexas])
            hpart.append(np.full(len(seg.quads), f, np.int64))
            sk = len(table.parts)  # the skin: null shells on the skin nodes, the contact surface
            table.materials.append(Null(rho=dx.SKIN_DENSITY))
            table.parts.append(Part(material=sk, shell_nip=2))
            conn.append(shell_rows[name][seg.quads])
            part.append(np.full(len(seg.quads), sk, np.int64))
            thick.append(np.full(len(seg.quads), dx.SKIN_THICKNESS))
    # deck order: per segment its bone shells, then its skin shells
    shells = ShellBlock(np.concatenate(conn), np.concatenate(part), np.concatenate(thick))
    hexas = HexaBlock(
        np.concatenate(hconn) if hconn else np.zeros((0, 8), np.int64),
        np.concatenate(hpart) if hpart else np.zeros(0, np.int64),
    )

    bodies = RigidBodies()
    for name, seg in model.segments.items():
        mass, cog, inertia = dx.deck_mass_properties(seg)  # the rigid part
        bodies.add(
            RigidBody(
                nodes=tuple(sorted(members[name])),
                mass=mass,
                cog=tuple(cog.tolist()),
                inertia=inertia,
                fixed=DOFS if name in fixed_segments else (),
                record=True,
            )
        )
    stop = float(model.notes.get("joint_stop_stiffness", 0.0))
    joints = Joints()
    for j, rows in zip(model.joints, joint_rows, strict=True):
        x = nodes[rows]
        curves = []
        for axis in range(3):
            t, m = dx.deck_moment_curve(j, axis)
            curves.append(Curve(tuple(t.tolist()), tuple(m.tolist())))
        c = curve_slope(*dx.deck_damping_curve(j))
        stops = [stop_angles(lo, hi) for lo, hi in dx.deck_stop_angles(j)]
        joints.add(
            Joint(
                kind="spherical",
                body_a=index[j.parent],
                body_b=index[j.child],
                point=tuple(x[0].tolist()),
                frame=frame_rows(x[2] - x[0], x[3] - x[0], "X"),
                curves=tuple(curves),
                damping=(c,) * 3,
                friction=(float(j.friction),) * 3,
                stop_min=tuple(lo for lo, _ in stops),
                stop_max=tuple(hi for _, hi in stops),
                stop_stiffness=(stop,) * 3,
                record=True,
            )
        )
    return PedestrianBlocks(
        nodes, table, shells, hexas, bodies, joints, tuple(names), index, shell_rows, joint_rows, bone_rows,
        flesh_parts,
    )  # fmt: skip


def kernel_blocks(model: PedestrianModel, *, fixed_segments: tuple[str, ...] = ()):
    """(nodes (n, 3), RigidBodies, Joints, landmark names, body index by segment, contact rows by segment).

    Rows 0 .. len(names) - 1 of ``nodes`` are the sensor and heel points (in ``names`` order), then every
    segment's bone and skin nodes (the contact surface rows in ``shell_rows[segment]``, quads in the
    segment's own numbering + offset), then four nodes per joint (:class:`PedestrianBlocks`). The skin nodes
    are deformable: a model of these blocks alone needs the flesh too (:func:`pedestrian_blocks` ``stages``).
    ``fixed_segments`` are clamped in all six DOFs. See :func:`pedestrian_blocks` for the shells too.
    """
    b = pedestrian_blocks(model, fixed_segments=fixed_segments)
    return b.nodes, b.bodies, b.joints, b.names, b.index, b.shell_rows
