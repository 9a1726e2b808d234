"""Parametric builder of the open reference pedestrian AM50 in posture 3 (thesis 4.2.2, table C-3).

Every number comes from reference_data/ (de Leva 1996 segment parameters, the builder TOML, the joint and
contact tables), each with its source or marked as an assumption there. The builder works in the
pedestrian frame (x anterior, y left, z up, ground z = 0, AC above the origin); :func:`place_in_vehicle`
moves the model into the vehicle frame of DESIGN.md §2.

What is solved rather than given:
* a leg-length scale (common to thigh and shank) that puts AC at its C-3 height with both soles flat;
* the right (rear) knee angle G that puts the right ankle at the same height as the left one;
* a trunk-length scale (common to de Leva's three trunk subsegments) that puts HC at its C-3 height;
* joint preloads: the static gravity moment each joint carries in the built posture
  (pedcert.pedestrian.statics), so the model is in equilibrium at t = 0 without pre-simulation.
"""

from __future__ import annotations

import math

import numpy as np

from pedcert.pedestrian.anthropometry import (
    DE_LEVA_STATURE,
    SegmentParameters,
    load_builder_parameters,
    load_de_leva,
    load_joints,
    load_soft_tissue,
)
from pedcert.pedestrian.model import Joint, PedestrianModel, Segment, Sensor
from pedcert.pedestrian.statics import standing_statics
from pedcert.pedestrian.surface import BoxShape, CapsuleShape

SOURCES = (
    "Geometry and posture: Klug C. (2018) PhD thesis TU Graz, 4.2.2 and appendix C, table C-3 (posture 3)",
    "Segment masses, CoG, inertia: de Leva P. (1996) J Biomech 29(9):1223-1230, table 4 (male)",
    "Joints, flesh, surfaces: reference_data/pedestrian/*.csv, *.toml (a source or an assumption per row)",
)

_UP = np.array([0.0, 0.0, 1.0])
_ANT = np.array([1.0, 0.0, 0.0])
_LEFT = np.array([0.0, 1.0, 0.0])

#: Segment order = part id order.
SEGMENT_NAMES = (
    "head",
    "neck",
    "thorax",
    "abdomen",
    "pelvis",
    "upper_arm_r",
    "upper_arm_l",
    "forearm_r",
    "forearm_l",
    "thigh_r",
    "thigh_l",
    "shank_r",
    "shank_l",
    "foot_r",
    "foot_l",
)
PART_SETS = {
    "HEAD": ("head",),
    "ARMS": ("upper_arm_r", "upper_arm_l", "forearm_r", "forearm_l"),
    "LEGS": ("thigh_r", "thigh_l", "shank_r", "shank_l", "foot_r", "foot_l"),
    "STRUCK_LEG": ("thigh_r", "shank_r", "foot_r"),
}
#: Sensor -> segment it rides on (appendix C-1; C7 is the lowest vertebra of the neck segment).
SENSOR_SEGMENTS = {
    "HC": "head",
    "C1": "neck",
    "C7": "neck",
    "T8": "thorax",
    "T12": "abdomen",
    "ACr": "pelvis",
    "ACl": "pelvis",
    "AC": "pelvis",
    "Fr": "thigh_r",
    "Fl": "thigh_l",
    "KR": "thigh_r",
    "KL": "thigh_l",
    "MR": "shank_r",
    "ML": "shank_l",
    "HMr": "upper_arm_r",
    "HMl": "upper_arm_l",
    "SCr": "thorax",
    "SCl": "thorax",
    "USr": "forearm_r",
    "USl": "forearm_l",
}


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    if n == 0.0:
        raise ValueError("zero-length direction")
    return v / n


def _segment_axes(long_axis: np.ndarray) -> np.ndarray:
    """Columns: antero-posterior, medio-lateral, longitudinal unit vectors of a segment."""
    e3 = _unit(long_axis)
    ref = _ANT if abs(e3 @ _ANT) < 0.9 else _UP
    e1 = _unit(ref - (ref @ e3) * e3)
    e2 = np.cross(e3, e1)
    return np.column_stack([e1, e2, e3])


def _de_leva_inertia(p: SegmentParameters, mass: float, length: float, long_axis: np.ndarray) -> np.ndarray:
    """Inertia tensor about the CoG from de Leva's radii: I_i = m (r_i L)^2 about AP, ML, long axes."""
    r = _segment_axes(long_axis)
    d = mass * (np.array([p.r_sag, p.r_trans, p.r_long]) * length) ** 2
    return r @ np.diag(d) @ r.T


def _shift(inertia: np.ndarray, mass: float, offset: np.ndarray) -> np.ndarray:
    """Parallel-axis theorem: inertia about a point displaced by ``offset`` from the CoG."""
    return inertia + mass * ((offset @ offset) * np.eye(3) - np.outer(offset, offset))


def _combine(parts: list[tuple[float, np.ndarray, np.ndarray]]) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, cog, inertia about cog) of rigidly joined parts."""
    m = sum(p[0] for p in parts)
    c = sum(p[0] * p[1] for p in parts) / m
    inertia = sum(_shift(p[2], p[0], p[1] - c) for p in parts)
    return m, c, inertia


def _leg_geometry(par: dict, thigh: float, shank: float) -> dict[str, float]:
    """Solve the leg-length scale and the rear knee angle for flat soles at the C-3 AC height.

    Left (front) leg: thigh tilted forward by tl = L - 90, shank by sl = tl - (180 - H).
    Right (rear) leg: thigh tilted back by tr = 90 - K, shank back by sr, G = 180 - (sr - tr).
    Both ankle centres lie at the sole + ankle height.
    """
    post, legs = par["posture"], par["legs"]
    drop = post["ac_height"] - legs["sole"] - legs["ankle_height"]
    tl = math.radians(post["left_upper_leg"] - 90.0)
    sl = tl - math.radians(180.0 - post["left_knee"])
    scale = drop / (thigh * math.cos(tl) + shank * math.cos(sl))
    lt, ls = scale * thigh, scale * shank
    tr = math.radians(90.0 - post["right_upper_leg"])
    c = (drop - lt * math.cos(tr)) / ls
    if not -1.0 <= c <= 1.0:
        raise ValueError("posture parameters: the rear leg cannot reach the ground with flat soles")
    sr = math.acos(c)
    return {
        "scale": scale,
        "lt": lt,
        "ls": ls,
        "tl": tl,
        "sl": sl,
        "tr": tr,
        "sr": sr,
        "right_knee": 180.0 - math.degrees(sr - tr),
    }


def _with_flesh(seg: Segment, tissue) -> Segment:
    """The segment with its flesh layer (pedcert.pedestrian.flesh): bone shell inset by the layer thickness,
    density from the mass share, rigid part = segment minus the skin point masses."""
    from pedcert.pedestrian.anthropometry import TISSUE_DENSITY_MAX
    from pedcert.pedestrian.flesh import (
        check_layer,
        hexa_volumes,
        point_mass_properties,
        rigid_remainder,
        skin_masses,
    )

    if tissue.thickness == 0.0:
        return seg
    where = f"segment {seg.name} (soft-tissue row '{tissue.surface}')"
    try:
        bone, bone_quads = seg.shape.mesh(inset=tissue.thickness)
    except ValueError as e:
        raise ValueError(f"{where}: {e}") from None
    if not np.array_equal(bone_quads, seg.quads):
        raise ValueError(f"{where}: the bone shell does not share the skin's quads")
    check_layer(bone, seg.nodes, seg.quads, where)
    volume = float(hexa_volumes(np.concatenate([bone, seg.nodes])[seg.hexas]).sum())
    from pedcert.pedestrian.deck_export import _sig

    density = float(_sig(tissue.mass_share * seg.mass / volume, 7))  # as the deck holds it
    if density > TISSUE_DENSITY_MAX:
        raise ValueError(
            f"{where}: derived flesh density {density:.3g} kg/mm^3 exceeds soft tissue "
            f"({TISSUE_DENSITY_MAX:g}); "
            "lower mass_share or thicken the layer"
        )
    ms = skin_masses(bone, seg.nodes, seg.quads, density)
    rm, rc, ri = rigid_remainder(seg.mass, seg.cog, seg.inertia, point_mass_properties(seg.nodes, ms), where)
    seg.bone_nodes, seg.flesh_density = bone, density
    seg.rigid_mass, seg.rigid_cog, seg.rigid_inertia = rm, rc, ri
    return seg


def build_am50(par: dict | None = None) -> PedestrianModel:
    """The open reference pedestrian AM50 in posture 3, in the pedestrian frame.

    ``par``: the builder parameters (default: reference_data/pedestrian/am50_builder.toml as read by
    :func:`load_builder_parameters`); a study's arm posture changes its [posture] arm angles
    (pedcert.pedestrian.arm_postures)."""
    par = load_builder_parameters() if par is None else par
    dl = load_de_leva()
    joints_tab = load_joints()
    laws = load_soft_tissue()
    body, post, legs, trunk, arms, surf = (
        par[k] for k in ("body", "posture", "legs", "trunk", "arms", "surface")
    )
    stature, mass = body["stature"], body["mass"]
    k = stature / DE_LEVA_STATURE  # de Leva lengths at this stature

    pts: dict[str, np.ndarray] = {}
    seg: dict[str, tuple[float, np.ndarray, np.ndarray]] = {}  # name -> mass, cog, inertia
    shell: dict[str, CapsuleShape | BoxShape] = {}

    # --- legs ------------------------------------------------------------------------------------
    lg = _leg_geometry(par, k * dl["thigh"].length_mm, k * dl["shank"].length_mm)
    ac = np.array([0.0, 0.0, post["ac_height"]])
    half = 0.5 * legs["hip_spacing"]
    foot_len = k * dl["foot"].length_mm
    for side, sgn in (("r", -1.0), ("l", 1.0)):
        hip = ac + sgn * half * _LEFT
        if side == "l":
            t_dir = np.array([math.sin(lg["tl"]), 0.0, -math.cos(lg["tl"])])
            s_dir = np.array([math.sin(lg["sl"]), 0.0, -math.cos(lg["sl"])])
        else:
            t_dir = np.array([-math.sin(lg["tr"]), 0.0, -math.cos(lg["tr"])])
            s_dir = np.array([-math.sin(lg["sr"]), 0.0, -math.cos(lg["sr"])])
        knee = hip + lg["lt"] * t_dir
        ankle = knee + lg["ls"] * s_dir
        heel = np.array([ankle[0] - legs["heel_behind_ankle"], ankle[1], 0.0])
        toe = heel + foot_len * _ANT
        F = side.upper() if side == "r" else "L"
        pts[f"AC{side}"], pts[f"F{side}"], pts[f"M{F}"], pts[f"HE{side}"] = hip, knee, ankle, heel
        ant_perp = _unit(_ANT - (_ANT @ t_dir) * t_dir)
        pts[f"K{F}"] = knee + legs["patella_ahead_of_knee"] * ant_perp
        p = dl["thigh"]
        m = p.mass * mass
        seg[f"thigh_{side}"] = (m, hip + p.com * (knee - hip), _de_leva_inertia(p, m, lg["lt"], hip - knee))
        p = dl["shank"]
        m = p.mass * mass
        seg[f"shank_{side}"] = (
            m,
            knee + p.com * (ankle - knee),
            _de_leva_inertia(p, m, lg["ls"], knee - ankle),
        )
        p = dl["foot"]
        m = p.mass * mass
        foot_cog = heel + p.com * (toe - heel) + 0.5 * (legs["sole"] + legs["ankle_height"]) * _UP
        seg[f"foot_{side}"] = (m, foot_cog, _de_leva_inertia(p, m, foot_len, toe - heel))
        s = surf["thigh"]
        shell[f"thigh_{side}"] = CapsuleShape(hip, knee, s["rx"], s["ry"], s["rz"], _ANT)
        s = surf["shank"]
        shell[f"shank_{side}"] = CapsuleShape(knee, ankle, s["rx"], s["ry"], s["rz"], _ANT)
        s = surf["foot"]
        # the shoe: a box from heel to toe, sole on the ground (flat, so the ground reaction can sit anywhere
        # under the foot), half width ry, height 2 rz
        shell[f"foot_{side}"] = BoxShape(
            0.5 * (heel + toe) + s["rz"] * _UP,
            np.vstack([_ANT, _LEFT, _UP]),
            (0.5 * foot_len, s["ry"], s["rz"]),
        )
    pts["AC"] = 0.5 * (pts["ACr"] + pts["ACl"])

    # --- spine and head --------------------------------------------------------------------------
    hc = np.array([post["hc_ahead_of_ac"], 0.0, post["hc_height"]])
    upper_neck = hc - np.array([trunk["hc_ahead_of_upper_neck"], 0.0, trunk["hc_above_upper_neck"]])
    dx = upper_neck[0] - trunk["lower_neck_x"]
    lower_neck = np.array(
        [trunk["lower_neck_x"], 0.0, upper_neck[2] - math.sqrt(trunk["neck_length"] ** 2 - dx**2)]
    )
    supr_z = lower_neck[2] - trunk["lower_neck_above_supr"]
    kt = (supr_z - ac[2]) / (k * dl["trunk"].length_mm)
    lumbar = np.array([trunk["lumbar_joint_x"], 0.0, ac[2] + kt * k * dl["lower_trunk"].length_mm])
    thoracic = np.array([trunk["thoracic_joint_x"], 0.0, lumbar[2] + kt * k * dl["middle_trunk"].length_mm])
    supr = np.array([trunk["lower_neck_x"], 0.0, supr_z])
    pts.update(
        HC=hc, upper_neck=upper_neck, lower_neck=lower_neck, lumbar_joint=lumbar, thoracic_joint=thoracic
    )
    pts["C1"] = upper_neck - trunk["c1_below_upper_neck"] * _UP
    pts["C7"] = lower_neck + trunk["c7_above_lower_neck"] * _UP
    pts["T12"] = lumbar + trunk["t12_fraction"] * (thoracic - lumbar)
    pts["T8"] = thoracic + trunk["t8_fraction"] * (lower_neck - thoracic)

    for name, row, top, bottom, ahead in (
        ("pelvis", "lower_trunk", lumbar, ac, trunk["pelvis_cog_ahead"]),
        ("abdomen", "middle_trunk", thoracic, lumbar, trunk["abdomen_cog_ahead"]),
        ("thorax", "upper_trunk", supr, thoracic, trunk["thorax_cog_ahead"]),
    ):
        p = dl[row]
        m = p.mass * mass
        length = float(np.linalg.norm(top - bottom))
        seg[name] = (
            m,
            top + p.com * (bottom - top) + ahead * _ANT,
            _de_leva_inertia(p, m, length, top - bottom),
        )

    p = dl["head"]
    m_head = body["head_share_of_head_neck"] * p.mass * mass
    m_neck = p.mass * mass - m_head
    # HC is by definition the head CoG (table C-1); de Leva's radii of the head+neck segment, head mass only
    seg["head"] = (m_head, hc.copy(), _de_leva_inertia(p, m_head, k * p.length_mm, upper_neck - lower_neck))
    neck_len = float(np.linalg.norm(upper_neck - lower_neck))
    rn = surf["neck"]["rx"]
    # assumption: neck as a uniform solid cylinder of the neck surface radius
    r_axes = _segment_axes(upper_neck - lower_neck)
    i_neck = m_neck * np.array([(3 * rn**2 + neck_len**2) / 12, (3 * rn**2 + neck_len**2) / 12, rn**2 / 2])
    seg["neck"] = (m_neck, 0.5 * (upper_neck + lower_neck), r_axes @ np.diag(i_neck) @ r_axes.T)

    s = surf["head"]
    shell["head"] = CapsuleShape(hc, hc, s["rx"], s["ry"], s["rz"], _ANT)
    s = surf["neck"]
    shell["neck"] = CapsuleShape(lower_neck, upper_neck, s["rx"], s["ry"], s["rz"], _ANT)
    s = surf["thorax"]
    off = trunk["thorax_cog_ahead"] * _ANT
    shell["thorax"] = CapsuleShape(
        thoracic + off, lower_neck - s["rz"] * _UP + off, s["rx"], s["ry"], s["rz"], _ANT
    )
    s = surf["abdomen"]
    off = trunk["abdomen_cog_ahead"] * _ANT
    shell["abdomen"] = CapsuleShape(lumbar + off, thoracic + off, s["rx"], s["ry"], s["rz"], _ANT)
    s = surf["pelvis"]
    off = trunk["pelvis_cog_ahead"] * _ANT
    shell["pelvis"] = CapsuleShape(ac - s["rz"] * _UP + off, lumbar + off, s["rx"], s["ry"], s["rz"], _ANT)

    # --- arms ------------------------------------------------------------------------------------
    for side, sgn in (("r", -1.0), ("l", 1.0)):
        sc = np.array(
            [
                arms["shoulder_x"],
                sgn * arms["shoulder_half_width"],
                lower_neck[2] - arms["shoulder_below_lower_neck"],
            ]
        )
        ty = math.radians(post[f"{'right' if side == 'r' else 'left'}_upper_arm_y"])
        tx = math.radians(post[f"{'right' if side == 'r' else 'left'}_upper_arm_x"])
        # elbow-to-shoulder direction: sagittal angle ty from anterior, frontal angle tx from lateral
        v = _unit(np.array([1.0 / math.tan(ty), sgn * 1.0 / math.tan(tx), 1.0]))
        lua = k * dl["upper_arm"].length_mm
        hm = sc - lua * v
        bend = math.radians(180.0 - post[f"{'right' if side == 'r' else 'left'}_elbow"])
        plane = _unit(_ANT - (_ANT @ v) * v)  # elbow flexes forward, in the plane of the arm and anterior
        w = math.cos(bend) * (-v) + math.sin(bend) * plane
        lfa, lh = k * dl["forearm"].length_mm, k * dl["hand"].length_mm
        wrist = hm + lfa * w
        pts[f"SC{side}"], pts[f"HM{side}"], pts[f"US{side}"] = sc, hm, wrist  # US at the wrist (assumption)
        p = dl["upper_arm"]
        m = p.mass * mass
        seg[f"upper_arm_{side}"] = (m, sc + p.com * (hm - sc), _de_leva_inertia(p, m, lua, sc - hm))
        pf, ph = dl["forearm"], dl["hand"]
        mf, mh = pf.mass * mass, ph.mass * mass
        seg[f"forearm_{side}"] = _combine(
            [
                (mf, hm + pf.com * (wrist - hm), _de_leva_inertia(pf, mf, lfa, hm - wrist)),
                (mh, wrist + ph.com * lh * w, _de_leva_inertia(ph, mh, lh, -w)),
            ]
        )
        s = surf["upper_arm"]
        shell[f"upper_arm_{side}"] = CapsuleShape(sc, hm, s["rx"], s["ry"], s["rz"], _ANT)
        s = surf["forearm"]
        shell[f"forearm_{side}"] = CapsuleShape(hm, wrist + lh * w, s["rx"], s["ry"], s["rz"], _ANT)

    # --- assemble --------------------------------------------------------------------------------
    segments = {}
    for pid, name in enumerate(SEGMENT_NAMES, start=1):
        m, c, inertia = seg[name]
        nodes, quads = shell[name].mesh()
        surface = name.rsplit("_", 1)[0] if name.endswith(("_r", "_l")) else name
        if surface not in laws:
            raise ValueError(f"soft-tissue table has no row for surface '{surface}'")
        segments[name] = _with_flesh(
            Segment(name, pid, m, c, inertia, nodes, quads, surface, "de Leva 1996 table 4", shell[name]),
            laws[surface],
        )
    joints = []
    for jp in joints_tab:
        for body_name in (jp.parent, jp.child):
            if body_name not in segments:
                raise ValueError(f"joint table: joint '{jp.name}' names unknown segment '{body_name}'")
        if jp.at not in pts:
            raise ValueError(f"joint table: joint '{jp.name}' sits at unknown point '{jp.at}'")
        (rx, ry, rz), (kx, ky, kz) = jp.rom, jp.stiffness
        joints.append(
            Joint(
                jp.name,
                jp.parent,
                jp.child,
                pts[jp.at].copy(),
                JOINT_AXES.copy(),
                (ky, kx, kz),
                jp.damping,
                jp.friction,
                (ry, rx, (-rz[1], -rz[0])),  # e3 points down: a torsion range about +z flips
                "spherical",
                jp.source,
            )
        )
    sensors = {n: Sensor(n, s, pts[n].copy()) for n, s in SENSOR_SEGMENTS.items()}
    landmark_names = (*SENSOR_SEGMENTS, "HEr", "HEl")
    notes = {
        "leg_scale": lg["scale"],
        "trunk_scale": kt,
        "right_knee_solved_deg": lg["right_knee"],
        "thigh_length_mm": lg["lt"],
        "shank_length_mm": lg["ls"],
        "joint_stop_stiffness": par["joints"]["stop_stiffness"],
    }
    model = PedestrianModel(
        segments=segments,
        joints=joints,
        sensors=sensors,
        landmarks={n: pts[n].copy() for n in landmark_names},
        part_sets=dict(PART_SETS),
        flesh=laws,
        frame="pedestrian",
        notes=notes,
        sources=SOURCES,
    )
    statics = standing_statics(model)
    for j in model.joints:
        j.preload = tuple(float(v) for v in j.axes @ statics.joint_moments[j.name])
    return model


def without_flesh(model: PedestrianModel) -> PedestrianModel:
    """The model with rigid segments only (each a rigid body of its whole de Leva mass, the skin its rigid
    contact shell): for checks of the joints and preloads that the flesh does not enter, at a fraction of
    the cost (the flesh hexahedra dominate a step)."""
    import dataclasses

    segments = {
        n: dataclasses.replace(s, bone_nodes=None, flesh_density=0.0, rigid_mass=None, rigid_cog=None,
                               rigid_inertia=None)
        for n, s in model.segments.items()
    }  # fmt: skip
    return dataclasses.replace(model, segments=segments, joints=list(model.joints))


#: Joint axes in the pedestrian frame (rows): flexion about +y (left), lateral bending about +x (anterior),
#: torsion about e1 x e2 = -z. The joint table's kx, ky, kz and ranges are about +x, +y, +z.
JOINT_AXES = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])

#: Pedestrian frame -> vehicle frame (DESIGN.md §2): anterior -> -y, left -> +x, up -> +z.
PEDESTRIAN_TO_VEHICLE = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def place_in_vehicle(
    model: PedestrianModel, x_ac: float = 0.0, min_x: float | None = None
) -> PedestrianModel:
    """The model in the vehicle frame: faces -y, right side to -x (the vehicle), HC on y = 0.

    Along x, either AC lies at ``x_ac`` or, if ``min_x`` is given, the shell point nearest the vehicle
    (smallest x over all segment shells) lies at ``min_x`` (e.g. the setup's initial gap).
    """
    if model.frame != "pedestrian":
        raise ValueError(f"place_in_vehicle expects a model in the pedestrian frame, got '{model.frame}'")
    r = PEDESTRIAN_TO_VEHICLE
    hc = r @ model.landmarks["HC"]
    if min_x is None:
        tx = x_ac - (r @ model.landmarks["AC"])[0]
    else:
        tx = min_x - min(float((s.nodes @ r.T)[:, 0].min()) for s in model.segments.values())
    t = np.array([tx, -hc[1], 0.0])

    def pt(p: np.ndarray) -> np.ndarray:
        return r @ p + t

    segments = {
        n: Segment(
            s.name,
            s.part_id,
            s.mass,
            pt(s.cog),
            r @ s.inertia @ r.T,
            s.nodes @ r.T + t,
            s.quads.copy(),
            s.surface,
            s.source,
            None if s.shape is None else s.shape.moved(r, t),
            None if s.bone_nodes is None else s.bone_nodes @ r.T + t,
            s.flesh_density,
            s.rigid_mass,
            None if s.rigid_cog is None else pt(s.rigid_cog),
            None if s.rigid_inertia is None else r @ s.rigid_inertia @ r.T,
        )
        for n, s in model.segments.items()
    }
    joints = [
        Joint(
            j.name,
            j.parent,
            j.child,
            pt(j.position),
            j.axes @ r.T,
            j.stiffness,
            j.damping,
            j.friction,
            j.rom,
            j.kind,
            j.source,
            j.preload,
        )
        for j in model.joints
    ]
    sensors = {n: Sensor(s.name, s.segment, pt(s.position)) for n, s in model.sensors.items()}
    return PedestrianModel(
        segments=segments,
        joints=joints,
        sensors=sensors,
        landmarks={n: pt(p) for n, p in model.landmarks.items()},
        part_sets=dict(model.part_sets),
        flesh=dict(model.flesh),
        frame="vehicle",
        notes=dict(model.notes),
        sources=model.sources,
    )
