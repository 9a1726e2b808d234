"""Small decks for the `pedcert solve` tests, built with the Deck builder API (the writer's input)."""

from __future__ import annotations

import numpy as np

from pedcert.deck import Deck
from pedcert.fe.hexas import brick_mesh

STEEL = {"ro": 7.85e-6, "e": 210.0, "pr": 0.3}  # kg/mm^3, GPa (textbook steel)


def bar_on_plate(v0: float = 10.0, t_end: float = 0.15, dt_out: float = 0.005) -> Deck:
    """An elastic steel bar (10 x 10 x 40 mm, 1 x 1 x 4 hexahedra) moving down at v0 mm/ms onto a
    fixed rigid block (30 x 30 x 30 mm, contact on its top face) 0.5 mm below it; SOFT=2 contact,
    no friction."""
    d = Deck(title="elastic bar on a rigid plate")
    bn, be = brick_mesh(1, 1, 4, 10.0, 10.0, 40.0)
    bn = bn + np.array([0.0, 0.0, 0.5])
    # One block element; its contact side is a *SET_SEGMENT of the top face only (the kernel's
    # search catches a bar node just past the block's top edge with its side faces, see the
    # solve report), and no block node lies under the bar.
    pn, pe = brick_mesh(1, 1, 1, 30.0, 30.0, 30.0)
    pn = pn + np.array([-10.0, -10.0, -30.0])
    nb = len(bn)
    d.add_nodes(np.arange(1, nb + len(pn) + 1), np.vstack([bn, pn]))
    d.add_solids(np.arange(1, len(be) + 1), 1, be + 1)
    d.add_solids(np.arange(101, 101 + len(pe)), 2, pe + 1 + nb)
    d.add("SECTION_SOLID", secid=1, elform=1)
    d.add("MAT_ELASTIC", mid=1, **STEEL)
    d.add("MAT_RIGID", mid=2, **STEEL, cmo=1.0, con1=7, con2=7)
    d.add_part(1, "bar", secid=1, mid=1)
    d.add_part(2, "plate", secid=1, mid=2)
    top = pe[0, 4:] + 1 + nb  # nodes 5-8 of the block: its top face, counter-clockwise from +z
    d.add_segment_set(9, [top], title="PLATE_TOP")
    d.add(
        "CONTACT_AUTOMATIC_SURFACE_TO_SURFACE_ID",
        title="BAR_PLATE",
        cid=7,
        ssid=1,
        msid=9,
        sstyp=3,
        mstyp=0,
        soft=2,
    )
    d.add("INITIAL_VELOCITY_GENERATION", id=1, styp=2, vz=-v0)
    d.add("CONTROL_TERMINATION", endtim=t_end)
    d.add("CONTROL_TIMESTEP", tssfac=0.9)
    d.add_history_node(nb, "TOP")  # a top corner node
    d.add_history_node(1, "BOTTOM")
    for db in ("NODOUT", "RCFORC", "GLSTAT", "MATSUM"):
        d.add(f"DATABASE_{db}", dt=dt_out)
    return d


def cube_on_wall(v0: float = 2.0, g: float = 0.05, t_end: float = 2.0, dt_out: float = 0.02) -> Deck:
    """A rigid steel cube (10 mm, 2 x 2 x 2 hexahedra) 1 mm above a *RIGIDWALL_PLANAR at z = 0 (a
    penalty wall: *CONTROL_CONTACT RWPNAL = -0.1), falling at v0 mm/ms under *LOAD_BODY_Z = g mm/ms^2
    (constant curve)."""
    d = Deck(title="rigid cube on a rigid wall")
    n, e = brick_mesh(2, 2, 2, 10.0, 10.0, 10.0)
    n = n + np.array([-5.0, -5.0, 1.0])
    d.add_nodes(np.arange(1, len(n) + 1), n)
    d.add_solids(np.arange(1, len(e) + 1), 1, e + 1)
    d.add("SECTION_SOLID", secid=1, elform=1)
    d.add("MAT_RIGID", mid=1, **STEEL)
    d.add_part(1, "cube", secid=1, mid=1)
    d.add("INITIAL_VELOCITY_RIGID_BODY", pid=1, vz=-v0)
    d.add_curve(5, [0.0, 10.0], [g, g])
    d.add("LOAD_BODY_Z", lcid=5)
    d.add(
        "RIGIDWALL_PLANAR_ID", rwid=3, title="GROUND", nsid=0, xt=0.0, yt=0.0, zt=0.0, xh=0.0, yh=0.0, zh=1.0
    )
    d.add("CONTROL_CONTACT", rwpnal=-0.1)  # a penalty wall on every node, rigid ones too (as the kernel's)
    d.add("CONTROL_TERMINATION", endtim=t_end)
    d.add_history_node(1, "CORNER")
    for db in ("NODOUT", "GLSTAT", "MATSUM"):
        d.add(f"DATABASE_{db}", dt=dt_out)
    return d


def pendulum(theta0: float = 0.1, g: float = 1.0, t_end: float = 25.0) -> Deck:
    """A rigid arm (*PART_INERTIA: TM = 0.1 kg, I = 1 kg mm^2 about its CoG, CoG 10 mm from the
    pivot) on a *CONSTRAINED_JOINT_REVOLUTE about x to a fixed rigid base, released at theta0 from
    the vertical under *LOAD_BODY_Z = g. Pivot nodes join the bodies as *CONSTRAINED_EXTRA_NODES."""
    d = Deck(title="rigid pendulum on a revolute joint")
    s, c = np.sin(theta0), np.cos(theta0)
    cog = np.array([0.0, 10.0 * s, -10.0 * c])
    cube, conn = brick_mesh(1, 1, 1, 2.0, 2.0, 2.0)
    base = cube + np.array([-1.0, -1.0, 4.0])
    arm = cube - 1.0 + cog
    pivots = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    d.add_nodes(np.arange(1, 21), np.vstack([base, arm, pivots]))
    d.add_solids([1], 1, conn + 1)
    d.add_solids([2], 2, conn + 9)
    d.add("SECTION_SOLID", secid=1, elform=1)
    d.add("MAT_RIGID", mid=1, **STEEL, cmo=1.0, con1=7, con2=7)
    d.add("MAT_RIGID", mid=2, **STEEL)
    d.add_part(1, "base", secid=1, mid=1)
    inertia = {"xc": cog[0], "yc": cog[1], "zc": cog[2], "tm": 0.1, "ixx": 1.0, "iyy": 1.0, "izz": 1.0}
    d.add_part(2, "arm", secid=1, mid=2, inertia=inertia)
    d.add_node_set(1, [17, 19])
    d.add("CONSTRAINED_EXTRA_NODES_SET", pid=1, nsid=1)
    d.add("CONSTRAINED_EXTRA_NODES_NODE", pid=2, nid=18)
    d.add("CONSTRAINED_EXTRA_NODES_NODE", pid=2, nid=20)
    d.add("CONSTRAINED_JOINT_REVOLUTE_ID", jid=1, title="HINGE", n1=17, n2=18, n3=19, n4=20)
    d.add_curve(5, [0.0, 100.0], [g, g])
    d.add("LOAD_BODY_Z", lcid=5)
    d.add("CONTROL_TERMINATION", endtim=t_end)
    d.add("DATABASE_MATSUM", dt=0.05)
    return d


def two_cubes(single: bool, v0: float = 2.0, t_end: float = 3.0) -> Deck:
    """Two free rigid steel cubes (10 mm, 1 hexahedron each), face to face 1 mm apart along x, the
    first moving at v0 mm/ms into the second; *CONTACT_AUTOMATIC_SINGLE_SURFACE over both (single)
    or a *CONTACT_AUTOMATIC_SURFACE_TO_SURFACE between them."""
    d = Deck(title="two rigid cubes")
    n, e = brick_mesh(1, 1, 1, 10.0, 10.0, 10.0)
    d.add_nodes(np.arange(1, 17), np.vstack([n, n + np.array([11.0, 0.0, 0.0])]))
    d.add_solids([1], 1, e + 1)
    d.add_solids([2], 2, e + 9)
    d.add("SECTION_SOLID", secid=1, elform=1)
    d.add("MAT_RIGID", mid=1, **STEEL)
    d.add_part(1, "a", secid=1, mid=1)
    d.add_part(2, "b", secid=1, mid=1)
    if single:
        d.add_part_set(1, [1, 2], title="BOTH")
        d.add("CONTACT_AUTOMATIC_SINGLE_SURFACE_ID", cid=1, ssid=1, sstyp=2, soft=2)
    else:
        d.add("CONTACT_AUTOMATIC_SURFACE_TO_SURFACE_ID", cid=1, ssid=1, msid=2, sstyp=3, mstyp=3, soft=2)
    d.add("INITIAL_VELOCITY_RIGID_BODY", pid=1, vx=v0)
    d.add("CONTROL_TERMINATION", endtim=t_end)
    d.add("DATABASE_MATSUM", dt=0.01)
    return d
