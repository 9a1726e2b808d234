"""The reference pedestrian as an LS-DYNA keyword deck, through pedcert's deck writer (pedcert.deck).

Mapping (mm, ms, kg; kN, GPa, kN*mm = N*m):
* one rigid part per segment (*PART_INERTIA: mass, CoG, global inertia tensor; *MAT_RIGID; shells of the
  contact surface, *SECTION_SHELL 1 mm);
* sensors and heel points: nodes attached to their segment with *CONSTRAINED_EXTRA_NODES_NODE, listed in
  *DATABASE_HISTORY_NODE_ID with the table C-1 names as headings;
* joints: two coincident nodes (one on each part) in *CONSTRAINED_JOINT_SPHERICAL_ID and a
  *CONSTRAINED_JOINT_STIFFNESS_GENERALIZED_TITLE with moment-rotation curves M(phi) = -preload + k phi
  (rad -> kN*mm; the preload holds the built posture under gravity), linear damping curves (rad/ms -> kN*mm),
  friction moments, stops at the range of motion with the stop stiffness (NSA, PSA written as magnitudes;
  0 = no stop, as in LS-DYNA);
* joint axes: a *DEFINE_COORDINATE_NODES_TITLE per joint (CIDA = CIDB = its id): N1 = the parent-side joint
  node, N2 = N1 + ARM e1 (flexion axis), N3 = N1 + ARM e2 (lateral bending axis), DIR = X, both extra
  nodes on the parent; so PHI, THETA, PSI are flexion, lateral bending, torsion (model.Joint.axes);
* soft flesh (issue 7): per segment with a flesh layer a deformable part (id FLESH_PART_BASE + part id) of
  hexahedra between the rigid bone shells and the skin (*SECTION_SOLID ELFORM 1 with *HOURGLASS IHQ 4,
  QM 0.1, *MAT_LOW_DENSITY_FOAM with
  the soft-tissue table's loading curve, nominal stress GPa vs strain, *DEFINE_CURVE FLESH_CURVE_BASE + part
  id; HU from the table, E = the curve's first slope). The rigid part's *PART_INERTIA is the de Leva segment
  minus the flesh's skin-node masses (pedcert.pedestrian.flesh). The contact surface is a skin part
  (id SKIN_PART_BASE + part id) of *MAT_NULL shells on the flesh's outer nodes: a part set of the flesh
  solids would hold their bone-side faces too (inward-facing solid faces behind the skin);
* part sets HEAD, ARMS, LEGS, STRUCK_LEG as *SET_PART_LIST_TITLE: the parts that touch the vehicle (the skin
  part of a segment with flesh, else its rigid part); CONTACT: all of those (the load case's pedestrian
  contact side, pedcert.loadcase.pedestrian_input).

Node order (kept by :mod:`pedcert.pedestrian.kernel_blocks`, row for row): landmarks, then each segment's
bone shell nodes and skin nodes, then per joint its four nodes (parent, child, axis, plane).

The numbers are rounded for the standard field widths by the ``deck_*`` helpers below; the direct kernel
blocks use the same helpers, so the deck read back and compiled gives the same kernel fields bit for bit
(tests/unit/test_pedestrian_one_road.py).
"""

from __future__ import annotations

import numpy as np

from pedcert.deck.writer import portable
from pedcert.pedestrian.model import PedestrianModel

NODE_BASE = 10000  # bone shell nodes / shells of part p: p * NODE_BASE + 1 ...
SKIN_OFFSET = 5000  # skin nodes / flesh solids of part p: p * NODE_BASE + SKIN_OFFSET + 1 ...
FLESH_PART_BASE = 100  # flesh part (and its foam material) of segment part p: FLESH_PART_BASE + p
FLESH_CURVE_BASE = 1000  # the flesh loading curve of segment part p: FLESH_CURVE_BASE + p
SKIN_SHELL_OFFSET = 2000  # skin shells of part p: p * NODE_BASE + SKIN_SHELL_OFFSET + 1 ...
SKIN_PART_BASE = 200  # skin (*MAT_NULL shells on the flesh's outer nodes, the contact surface): 200 + p
SKIN_THICKNESS = 0.1  # mm, skin shell thickness (contact offset t/2 = 0.05 mm); assumption
SKIN_DENSITY = 1.0e-9  # kg/mm^3; assumption: a massless carrier (0.1 g over the body)
SKIN_MID = 2  # the one *MAT_NULL
CONTACT_SET_ID = 5  # part set CONTACT: the skin parts and the rigid parts without flesh
FLESH_SET_ID = 6  # part set FLESH: the flesh parts, *CONTROL_SOLID PSFAIL (inverted flesh is deleted)
# One-point hexahedra with the kernel's Flanagan-Belytschko stiffness hourglass (form 1; issue 17: the
# fully integrated form 2 cost 8 foam updates per element, about 3/4 of a load-case step). Form 2 was
# chosen when a one-point flesh corner crushed to zero volume in FCR40 at 9.3 ms; with the hourglass
# stiffness that follows the foam's loading slope (ece3471) and PSFAIL as the guard the twelve cases
# run through (README "Running the twelve load cases", flesh table in reference_data/pedestrian).
FLESH_ELFORM = 1
FLESH_HOURGLASS_ID = 3  # *HOURGLASS IHQ 4 (stiffness form), QM 0.1: the kernel's form, written so LS-DYNA
FLESH_HOURGLASS_IHQ = 4  # runs the flesh with the same control (LS-DYNA's default for ELFORM 1 is IHQ 1,
FLESH_HOURGLASS_QM = 0.1  # viscous); QM 0.1 is LS-DYNA's default coefficient
JOINT_NODE_BASE = 200000  # joint j: nodes 200000 + 10 j + 1 (parent), + 2 (child), + 3, + 4 (axes)
LANDMARK_NODE_BASE = 300000
JOINT_CURVE_BASE = 2000
PART_SET_IDS = {"HEAD": 1, "ARMS": 2, "LEGS": 3, "STRUCK_LEG": 4}
RIGID_DENSITY = (
    1.0e-6  # kg/mm^3; assumption: water, for the rigid shells' nominal mass (overridden by inertia)
)
RIGID_MODULUS = 0.01  # GPa; assumption, used by LS-DYNA only for the contact stiffness of SOFT = 0
ROTATION_SPAN = np.pi  # rad, abscissa range of the joint moment curves
RATE_SPAN = 1.0  # rad/ms, abscissa range of the joint damping curves
COORD_ARM = 100.0  # mm, joint node to the coordinate nodes N2 (on e1) and N3 (on e2); assumption


ROUND_OFF_INERTIA = 1e-9  # relative to the largest entry: below it an inertia entry is round-off


def _sig(x, digits: int = 7):
    """Round to ``digits`` significant digits so values fit the standard 10/16/20-wide fields."""
    a = np.asarray(x, dtype=float)
    with np.errstate(divide="ignore"):
        mag = np.where(a == 0.0, 0, np.floor(np.log10(np.abs(np.where(a == 0.0, 1.0, a)))))
    scale = 10.0 ** (digits - 1 - mag)
    out = np.round(a * scale) / scale
    return out if out.ndim else float(out)


def _landmark_names(model: PedestrianModel) -> list[str]:
    names = list(model.sensors)
    names += [n for n in model.landmarks if n not in model.sensors]
    return names


def _landmark_segment(model: PedestrianModel, name: str) -> str:
    if name in model.sensors:
        return model.sensors[name].segment
    if name in ("HEr", "HEl"):
        return "foot_r" if name == "HEr" else "foot_l"
    raise ValueError(f"landmark '{name}' rides on no known segment")


def header_comment(model: PedestrianModel) -> list[str]:
    """'$' lines for the deck header: what the deck is and where its numbers come from."""
    lines = [
        "pedcert open reference pedestrian AM50, harmonised posture 3 (Klug 2018, 4.2.2, table C-3)",
        f"frame: {model.frame} (DESIGN.md section 2: faces -y, right side to -x, HC on y = 0, ground z = 0)",
        "units: mm, ms, kg; kN, GPa, kN*mm (= N*m)",
        f"mass {model.total_mass:.4f} kg; {len(model.segments)} rigid parts, "
        f"{sum(s.has_flesh for s in model.segments.values())} flesh parts, {len(model.joints)} joints",
        *model.sources,
        "solved by the builder: " + ", ".join(f"{k} = {v:.4f}" for k, v in model.notes.items()),
        "joint axes: *DEFINE_COORDINATE_NODES per joint (CIDA = CIDB): phi = flexion about the pedestrian's",
        "left, theta = lateral bending about anterior, psi = torsion downward (vehicle frame: +x, -y, -z)",
        f"flesh: part {FLESH_PART_BASE} + part id, *MAT_LOW_DENSITY_FOAM curve {FLESH_CURVE_BASE} + part id "
        "(reference_data/pedestrian/soft_tissue_am50.csv); *PART_INERTIA = segment - skin-node flesh mass",
        "generated by pedcert.pedestrian.deck_export from reference_data/; do not edit by hand",
    ]
    return ["$ " + ln for ln in lines]


# ------------------------------------------------------------ the deck's numbers (shared with kernel_blocks)
def deck_point(p) -> np.ndarray:
    """A position as the deck holds it (mm, 3 decimals: 16-wide *NODE fields). + 0.0 turns -0.0 into 0.0:
    the sign of a coordinate that rounds to zero is that of its round-off, which may differ by CPU."""
    return np.round(np.asarray(p, float), 3) + 0.0


def deck_mass_properties(seg) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass kg, CoG mm, symmetric inertia kg*mm^2 from the upper triangle) of the segment's rigid part as
    *PART_INERTIA holds them."""
    mass, cog, inertia = seg.rigid_properties()
    # Products of inertia of round-off size (1e-13 kg mm^2 against moments of 1e2-1e5) are zero: their
    # last digits followed numpy's CPU-dispatched loops, so the deck built on an Intel and an AMD CPU
    # differed there (issue 20 item 15). The real ones (arms) are 8e-4 of the largest moment or more;
    # round-off is 1e-17.
    inertia = np.where(np.abs(inertia) < ROUND_OFF_INERTIA * np.abs(inertia).max(), 0.0, inertia)
    i = portable(_sig(inertia, 6), 10)  # the 10-wide *PART_INERTIA fields
    ixx, ixy, ixz, iyy, iyz, izz = (
        float(i[a, b]) for a, b in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))
    )
    tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    return portable(_sig(mass, 6), 10), portable(deck_point(cog), 10), tensor


def deck_foam_curve(tissue) -> tuple[np.ndarray, np.ndarray]:
    """(nominal strain, nominal stress GPa) of the flesh loading curve as the deck holds it."""
    return _sig(np.asarray(tissue.strain, float), 7), _sig(np.asarray(tissue.stress, float) * 1.0e-3, 7)


def deck_foam(seg, tissue):
    """The kernel Foam the compiler makes of the deck's *MAT_LOW_DENSITY_FOAM (pedcert.solve.compile
    low_density_foam(): the 4-point curve's three slopes; HU = 0, SHAPE = AB / (1 - AB) with the soft
    tissue's AB = 1 - hu, so that a full unload dissipates AB as LS-DYNA reads the card)."""
    from pedcert.fe.materials import Foam

    x, y = deck_foam_curve(tissue)
    ab = 1.0 - float(tissue.hu)
    # RO and SHAPE as the 10-wide *MAT_LOW_DENSITY_FOAM fields hold them
    return Foam.from_curve(portable(seg.flesh_density, 10), x, y, hu=0.0, shape=portable(ab / (1.0 - ab), 10))


def contact_part_id(seg) -> int:
    """The part whose surface touches the vehicle: the skin part, or the rigid part of a segment without."""
    return SKIN_PART_BASE + seg.part_id if seg.has_flesh else seg.part_id


def deck_moment_curve(j, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """(rotation rad, moment kN*mm) of the joint's moment curve about ``axis``: M = -preload + k phi."""
    phi = np.array([-ROTATION_SPAN, 0.0, ROTATION_SPAN])
    return _sig(phi, 7), _sig(-j.preload[axis] + j.stiffness[axis] * phi, 7)


def deck_damping_curve(j) -> tuple[np.ndarray, np.ndarray]:
    """(rate rad/ms, moment kN*mm) of the linear damping curve (N*m*s/rad -> kN*mm*ms/rad: x 1000)."""
    rate = np.array([-RATE_SPAN, 0.0, RATE_SPAN])
    return rate, _sig(j.damping * 1000.0 * rate, 7)


def deck_stop_angles(j) -> list[tuple[float, float]]:
    """(NSA, PSA) degrees per axis, as magnitudes (LS-DYNA: 0 = no stop).

    The range of motion is relative to the built posture; LS-DYNA's stops lie on the negative and the
    positive side of it, so a range must hold 0 (min <= 0 <= max; a bound of 0 means no stop there).
    """
    out = []
    for axis, (lo, hi) in enumerate(j.rom):
        if lo > 0.0 or hi < 0.0:
            raise ValueError(
                f"joint {j.name}: range of motion [{lo}, {hi}] deg about axis {axis + 1} excludes the built "
                "posture (0); LS-DYNA's stop angles cannot express it"
            )
        out.append((abs(float(lo)), abs(float(hi))))
    return out


def joint_node_ids(k: int) -> tuple[int, int, int, int]:
    """Node ids of joint k (1-based): parent-side, child-side, axis node, plane node."""
    b = JOINT_NODE_BASE + 10 * k
    return b + 1, b + 2, b + 3, b + 4


def deck_joint_nodes(j) -> np.ndarray:
    """(4, 3) mm: joint point (parent and child side), N2 on e1, N3 on e2 (the coordinate nodes)."""
    p = np.asarray(j.position, float)
    e = np.asarray(j.axes, float)
    return deck_point(np.array([p, p, p + COORD_ARM * e[0], p + COORD_ARM * e[1]]))


def pedestrian_deck(model: PedestrianModel):
    """A pedcert.deck.Deck holding the model (see the module docstring for the mapping)."""
    from pedcert.deck import Deck

    d = Deck(title="pedcert reference pedestrian AM50, posture 3")
    stop = float(model.notes.get("joint_stop_stiffness", 0.0))
    d.add("SECTION_SHELL", secid=1, t1=1.0, t2=1.0, t3=1.0, t4=1.0)
    d.add("MAT_RIGID", mid=1, ro=RIGID_DENSITY, e=RIGID_MODULUS, pr=0.3)
    d.add("SECTION_SOLID", secid=2, elform=FLESH_ELFORM)
    hg = {"hgid": FLESH_HOURGLASS_ID, "ihq": FLESH_HOURGLASS_IHQ, "qm": FLESH_HOURGLASS_QM}
    d.add("HOURGLASS_TITLE", title="flesh", **hg)
    t = SKIN_THICKNESS
    d.add("SECTION_SHELL", secid=3, t1=t, t2=t, t3=t, t4=t)
    d.add("MAT_NULL", mid=SKIN_MID, ro=SKIN_DENSITY)
    names = _landmark_names(model)
    for k, name in enumerate(names, start=1):
        pos = model.sensors[name].position if name in model.sensors else model.landmarks[name]
        d.add_nodes([LANDMARK_NODE_BASE + k], deck_point([pos]))
    for seg in model.segments.values():
        pid, n = seg.part_id, len(seg.nodes)
        if max(n, len(seg.quads)) > SKIN_SHELL_OFFSET:
            raise ValueError(f"segment {seg.name}: {n} shell nodes overflow the deck's id blocks")
        if seg.has_flesh:
            d.add_nodes(pid * NODE_BASE + 1 + np.arange(n), deck_point(seg.bone_nodes))
            d.add_nodes(pid * NODE_BASE + SKIN_OFFSET + 1 + np.arange(n), deck_point(seg.nodes))
        else:
            d.add_nodes(pid * NODE_BASE + 1 + np.arange(n), deck_point(seg.nodes))
    for k, j in enumerate(model.joints, start=1):
        d.add_nodes(joint_node_ids(k), deck_joint_nodes(j))
    for seg in model.segments.values():
        pid = seg.part_id
        d.add_shells(pid * NODE_BASE + 1 + np.arange(len(seg.quads)), pid, pid * NODE_BASE + 1 + seg.quads)
        tm, c, i = deck_mass_properties(seg)
        inertia = {
            "xc": c[0], "yc": c[1], "zc": c[2], "tm": tm, "ircs": 0, "nodeid": 0,
            "ixx": i[0, 0], "ixy": i[0, 1], "ixz": i[0, 2], "iyy": i[1, 1], "iyz": i[1, 2], "izz": i[2, 2],
        }  # fmt: skip
        d.add_part(pid, seg.name, secid=1, mid=1, inertia=inertia)
        if not seg.has_flesh:
            continue
        tissue = model.flesh[seg.surface]
        fid, n = FLESH_PART_BASE + pid, len(seg.nodes)
        ids = np.concatenate(
            [pid * NODE_BASE + 1 + np.arange(n), pid * NODE_BASE + SKIN_OFFSET + 1 + np.arange(n)]
        )
        d.add_solids(pid * NODE_BASE + SKIN_OFFSET + 1 + np.arange(len(seg.quads)), fid, ids[seg.hexas])
        x, y = deck_foam_curve(tissue)
        d.add_curve(
            FLESH_CURVE_BASE + pid,
            x,
            y,
            title=f"flesh {seg.surface} {tissue.thickness:g} mm, nominal stress GPa vs strain (part {fid})",
        )
        foam = deck_foam(seg, tissue)
        d.add(
            "MAT_LOW_DENSITY_FOAM_TITLE",
            title=f"flesh {seg.surface}",
            mid=fid,
            ro=foam.rho,
            e=portable(_sig(foam.slope[0], 7), 10),
            lcid=FLESH_CURVE_BASE + pid,
            hu=foam.hu,
            shape=foam.shape,
        )
        d.add_part(fid, f"{seg.name} flesh", secid=2, mid=fid, hgid=FLESH_HOURGLASS_ID)
        sid = SKIN_PART_BASE + pid
        skin_ids = pid * NODE_BASE + SKIN_OFFSET + 1 + seg.quads
        d.add_shells(pid * NODE_BASE + SKIN_SHELL_OFFSET + 1 + np.arange(len(seg.quads)), sid, skin_ids)
        d.add_part(sid, f"{seg.name} skin", secid=3, mid=SKIN_MID)
    for k, j in enumerate(model.joints, start=1):
        na, nb, n2, n3 = joint_node_ids(k)
        pa, pb = model.segments[j.parent].part_id, model.segments[j.child].part_id
        for pid, nid in ((pa, na), (pb, nb), (pa, n2), (pa, n3)):
            d.add("CONSTRAINED_EXTRA_NODES_NODE", pid=pid, nid=nid)
        d.add("DEFINE_COORDINATE_NODES", title=f"{j.name} axes", cid=k, n1=na, n2=n2, n3=n3, flag=0, dir="X")
        d.add("CONSTRAINED_JOINT_SPHERICAL_ID", title=j.name, jid=k, n1=na, n2=nb)
        ids = {}
        stops = deck_stop_angles(j)
        for axis, tag in enumerate(("ph", "t", "ps")):
            lc = JOINT_CURVE_BASE + 10 * k + 1 + axis
            d.add_curve(lc, *deck_moment_curve(j, axis), title=f"{j.name} moment {tag}")
            dlc = lc + 3
            d.add_curve(dlc, *deck_damping_curve(j), title=f"{j.name} damping {tag}")
            ids[f"lcid{tag}"], ids[f"dlcid{tag}"] = lc, dlc
            ids[f"es{tag}"], ids[f"fm{tag}"] = stop, j.friction
            ids[f"nsa{tag}"], ids[f"psa{tag}"] = stops[axis]
        d.add(
            "CONSTRAINED_JOINT_STIFFNESS_GENERALIZED",
            title=j.name,
            jsid=k,
            pida=pa,
            pidb=pb,
            cida=k,
            cidb=k,
            jid=k,
            **ids,
        )
    for k, name in enumerate(names, start=1):
        d.add(
            "CONSTRAINED_EXTRA_NODES_NODE",
            pid=model.segments[_landmark_segment(model, name)].part_id,
            nid=LANDMARK_NODE_BASE + k,
        )
        d.add_history_node(LANDMARK_NODE_BASE + k, name)
    for name, segs in model.part_sets.items():
        d.add_part_set(PART_SET_IDS[name], [contact_part_id(model.segments[s]) for s in segs], title=name)
    d.add_part_set(CONTACT_SET_ID, [contact_part_id(s) for s in model.segments.values()], title="CONTACT")
    flesh = [FLESH_PART_BASE + s.part_id for s in model.segments.values() if s.has_flesh]
    if flesh:
        # Contact friction can drag a skin node over its flesh until the solid inverts (FCR50, 4.6 ms
        # after the head impact): delete it and go on, as HBM decks do, instead of losing the case.
        d.add_part_set(FLESH_SET_ID, flesh, title="FLESH")
        d.add("CONTROL_SOLID", psfail=FLESH_SET_ID)
    return d


def pedestrian_deck_text(model: PedestrianModel) -> str:
    """Keyword text of the model: the deck writer's output with the header comment after *KEYWORD."""
    from pedcert.deck.writer import deck_text

    text = deck_text(pedestrian_deck(model))
    first, rest = text.split("\n", 1)
    return "\n".join([first, *header_comment(model), rest])


def reference_deck_text() -> str:
    """The shipped reference deck: the AM50 built from reference_data/, placed in the vehicle frame."""
    from pedcert.pedestrian.builder import build_am50, place_in_vehicle

    return pedestrian_deck_text(place_in_vehicle(build_am50()))
