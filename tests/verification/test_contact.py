"""Contact stage: closed-form checks with point masses carrying segments on fixed segment sets.

Every point-mass node is an independent body (no elements join them), so each closed form
holds per node. eq. 6 against an immovable segment: k = 0.5 f_s m / dt^2, omega = sqrt(0.5 f_s)/dt.
"""

import numpy as np
import pytest

from pedcert.fe.contact import ContactBlock, ForceGroup, Interface, Surface
from pedcert.fe.model import Control, FEModel
from pedcert.fe.simulate import run_model
from pedcert.verification.contact import (
    G,
    ball_drop,
    ball_on_plane_model,
    fitted_acceleration,
    incline_model,
    incline_slide,
    oscillator,
    plane_grid,
    slider,
)


def test_ball_drop_matches_damped_oscillator():
    """No-adhesion (clamped) damped oscillator: restitution 0.5717, contact time 0.0791 ms (the
    force reaches zero at omega_d t = pi - atan(2 zeta s/(1 - 2 zeta^2)), s = sqrt(1 - zeta^2)),
    peak penetration 0.0214 mm (VDC 20 %, f_s = 0.0025, v0 = 1 m/s); tolerances in ball_drop."""
    for fig in ball_drop():
        assert fig.passed, fig


@pytest.mark.parametrize("sfs", [0.0025, 0.1])
def test_undamped_impact_gains_no_energy(sfs):
    """VDC = 0: e = 1. Penalty contact that switches on between steps can gain at most about
    (omega dt)^2 = 0.5 f_s of the kinetic energy per impact; with VDC = 20 % it must lose energy,
    and kinetic + contact energy balances the initial kinetic energy (no external work) within
    the central-difference error of the kinetic energy from mean velocities, (omega dt)^2/4."""
    h = run_model(ball_on_plane_model(vdc=0.0, sfs=sfs))
    e = h.node_v[-1, 0, 2]
    assert abs(e - 1.0) <= 0.5 * sfs
    # At the deepest point all kinetic energy sits in the springs (0.5 k x_max^2), to the
    # sampling of the peak (one step, (omega dt)^2/2 of it).
    ek0 = h.channels["energy_kinetic"][0]
    assert h.channels["contact_elastic_energy"].max() == pytest.approx(ek0, rel=0.5 * 0.5 * sfs + 1e-3)
    assert h.channels["contact_BALL_elastic_energy"][-1] == 0.0
    h = run_model(ball_on_plane_model(vdc=20.0, sfs=sfs))
    ek0 = h.channels["energy_kinetic"][0]
    assert h.channels["energy_kinetic"][-1] < ek0 * 0.6
    np.testing.assert_allclose(h.channels["energy_total"], ek0, rtol=max(0.5 * sfs / 4, 1e-3))
    assert h.channels["energy_total"][-1] == pytest.approx(ek0, rel=1e-3)


def test_soft_stiffness_uses_reduced_segment_mass():
    """eq. 6 between two free bodies: a 1 kg slider (4 x 0.25 kg nodes) hits a free 3 kg plate
    (one segment, 4 x 0.75 kg nodes). The 4 slider nodes (equal tributary areas) share the
    plate-segment mass: m2 = 3/4 kg each, m* = 0.25*0.75/1.0 kg, k = 0.5 f_s m*/dt^2 per node,
    so K = 4k = 0.5 f_s M1 M2/(M1+M2)/dt^2 (eq. 6 for the two segments' masses, M1 = 1, M2 = 3);
    the plate's nodes lie outside the slider (one pass, full weight). Slider vs plate:
    omega^2 = K (1/1 + 1/3), peak force F = K v0/omega = 26.52 kN (VDC = 0). Tolerance 1 %: the
    peak falls between steps (O((omega dt)^2))."""
    sfs, dt, v0 = 0.0025, 1e-3, 1.0
    pn = np.array([[-50.0, -50, 0], [50, -50, 0], [50, 50, 0], [-50, 50, 0]])
    bn, bs = slider((0.0, 0.0, 0.1), 10.0, 4)
    vel = np.zeros((8, 3))
    vel[4:, 2] = -v0
    model = FEModel(
        nodes=np.vstack([pn, bn]),
        point_mass=np.r_[np.full(4, 0.75), np.full(4, 0.25)],
        velocity=vel,
        control=Control(t_end=0.5, dt_out=dt, dt_max=dt),
        stages=[ContactBlock([Interface("C", Surface(bs), Surface([[0, 1, 2, 3]]), sfs=sfs)])],
    )
    h = run_model(model)
    mstar = 0.25 * 0.75 / 1.0
    k = 0.5 * sfs * mstar / dt**2
    omega = np.sqrt(4 * k * (1.0 + 1.0 / 3.0))
    assert h.channels["contact_C_force"].max() == pytest.approx(4 * k * v0 / omega, rel=0.01)
    # Momentum: 1 kg * 1 m/s shared; the plate's total momentum after release.
    p = (model.point_mass[:, None] * h.final_node_v).sum(axis=0)
    np.testing.assert_allclose(p, [0.0, 0.0, -v0 * 1.0], atol=1e-12)


def test_incline_slides_with_coulomb_deceleration():
    """tan 30 deg > 0.3: a = g (sin - mu cos) within 2 % (segments and rigid wall)."""
    for fig in incline_slide():
        assert fig.passed, fig


@pytest.mark.parametrize(("theta", "fs", "fd", "dc"), [(15.0, 0.3, 0.3, 0.0), (21.8, 0.5, 0.3, 10.0)])
def test_incline_sticks_below_static_friction(theta, fs, fd, dc):
    """tan theta < FS: the block stays. Frictionless it would travel g sin(theta) t^2/2
    (> 1 mm in 30 ms); with friction it must move less than 1e-4 mm (elastic stick spring
    m g sin/k is ~1e-7 mm)."""
    h = run_model(incline_model(theta, fs, fd, dc))
    assert abs(h.node_x[-1, 0, 0] - h.node_x[0, 0, 0]) < 1e-4


def test_dynamic_friction_applies_when_sliding():
    """FS = 0.5, FD = 0.3, DC = 10 ms/mm, launched down a 21.8 deg slope at 1 m/s: mu -> FD
    (exp(-10) = 5e-5), so a = g (sin - 0.3 cos) = +9.1e-4 mm/ms^2 although tan theta = 0.4 < FS."""
    th = np.radians(21.8)
    h = run_model(incline_model(21.8, 0.5, 0.3, 10.0, v0=1.0))
    fd = 0.3 + 0.2 * np.exp(-10.0)
    assert fitted_acceleration(h) == pytest.approx(G * (np.sin(th) - fd * np.cos(th)), rel=0.02)


def test_friction_never_exceeds_mu_times_normal():
    """Oblique impacts of six sliders (one interface each) with friction and VDC 20 %: at every
    sample |F_t| <= mu max(F_n, 0) (plane normal z; damping may pull while separating, then
    friction is zero)."""
    mu = 0.3
    # One plane segment with its nodes far away: every pair is slider node on plane (normal z).
    pn, ps = plane_grid(1, 1, 80.0, -40.0, -40.0)
    nodes, segs, vel = [pn], [], []
    rng = np.random.default_rng(7)  # seeded: velocities of the sliders
    off = len(pn)
    for _ in range(6):
        bn, bs = slider((rng.uniform(-20, 20), rng.uniform(-20, 20), 0.3), 4.0, off)
        nodes.append(bn)
        segs.append(bs)
        v = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), -rng.uniform(0.5, 2.0)])
        vel.append(np.tile(v, (4, 1)))
        off += 4
    nodes = np.vstack(nodes)
    n = len(nodes)
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    model = FEModel(
        nodes=nodes,
        point_mass=np.r_[np.zeros(len(pn)), np.full(n - len(pn), 0.1)],
        fixed=fixed,
        velocity=np.vstack([np.zeros((len(pn), 3)), *vel]),
        control=Control(t_end=1.0, dt_out=1e-3, dt_max=1e-3, gravity=(0, 0, -G)),
        stages=[
            ContactBlock(
                [
                    Interface(f"C{k}", Surface(s), Surface(ps), fs=mu, fd=mu, vdc=20.0)
                    for k, s in enumerate(segs)
                ]
            )
        ],
    )
    h = run_model(model)
    for k in range(len(segs)):
        fz = h.channels[f"contact_C{k}_fz"]
        ft = np.hypot(h.channels[f"contact_C{k}_fx"], h.channels[f"contact_C{k}_fy"])
        assert fz.max() > 0 and ft.max() > 0
        assert np.all(ft <= mu * np.maximum(fz, 0.0) * (1 + 1e-9) + 1e-15)


def edge_model(t_end: float, speed: float = 5.0, threads: int = 1) -> FEModel:
    """A 1 mm slider (4 x 0.25 kg) moving diagonally at `speed` over a 60 x 60 grid of 2 mm segments."""
    pn, ps = plane_grid(60, 60, 2.0)
    bn, bs = slider((5.0, 5.0, 0.0), 1.0, len(pn))
    n = len(pn) + 4
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    vel = np.zeros((n, 3))
    vel[len(pn) :, :2] = speed * np.sqrt(0.5)
    return FEModel(
        nodes=np.vstack([pn, bn]),
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=t_end, dt_out=0.1, dt_max=1e-3, gravity=(0, 0, -G), threads=threads),
        history_nodes=[len(pn)],
        stages=[ContactBlock([Interface("C", Surface(bs), Surface(ps), vdc=20.0, margin=1.0)])],
    )


def test_sliding_across_segment_edges_does_not_snag():
    """A frictionless slider crosses ~35 segment edges in x and in y and passes over grid nodes
    (2 mm segments, diagonal path at 5 m/s, 20 ms) under gravity: its tangential speed stays
    5 m/s to 1e-9, it stays on the surface, and the weight is carried on average; the broad phase
    is rebuilt as it travels (search margin 1 mm, 70 mm per axis)."""
    h = run_model(edge_model(20.0))
    assert h.node_x[-1, 0, 0] > 70.0
    assert h.channels["contact_C_builds"][-1] >= 100 / 0.5 - 1  # 100 mm of travel, rebuild every 0.5 mm
    np.testing.assert_allclose(np.hypot(h.node_v[:, 0, 0], h.node_v[:, 0, 1]), 5.0, atol=1e-9)
    assert np.abs(h.node_x[:, 0, 2]).max() < 1e-3
    # Weight carried throughout after the first 1 ms: mean force = m g.
    late = h.time > 1.0
    assert h.channels["contact_C_fz"][late].mean() == pytest.approx(1.0 * G, rel=0.02)


def test_momentum_conserved_between_two_free_bodies():
    """Two free point-mass rafts (4 segments each) collide obliquely with friction and damping:
    contact forces are equal and opposite, so total momentum is conserved to round-off
    (issue: < 0.5 %); no energy is created."""
    an, aseg = plane_grid(2, 2, 5.0, 0.0, 0.0, 0.0)
    bn, bseg = plane_grid(2, 2, 5.0, 2.0, 3.0, 1.0)
    bseg = Surface(bseg + len(an)).flipped()
    nodes = np.vstack([an, bn])
    n = len(nodes)
    vel = np.zeros((n, 3))
    vel[: len(an)] = [0.2, 0.1, 0.5]
    vel[len(an) :] = [-0.3, 0.0, -0.5]
    mass = np.r_[np.full(len(an), 0.1), np.full(len(bn), 0.05)]
    model = FEModel(
        nodes=nodes,
        point_mass=mass,
        velocity=vel,
        control=Control(t_end=4.0, dt_out=0.01, dt_max=1e-3),
        stages=[ContactBlock([Interface("AB", Surface(aseg), bseg, fs=0.3, fd=0.2, dc=1.0, vdc=20.0)])],
    )
    h = run_model(model)
    assert h.channels["contact_AB_force"].max() > 0
    p0 = (mass[:, None] * vel).sum(axis=0)
    p1 = (mass[:, None] * h.final_node_v).sum(axis=0)
    np.testing.assert_allclose(p1, p0, rtol=0, atol=1e-12 * np.abs(p0).max())
    e = h.channels["energy_total"]
    assert e[-1] <= e[0] * (1 + 1e-3)


def test_threads_bitwise_identical():
    """1 and 2 threads: every channel and the final state bit for bit (3721 plane nodes in the
    second pass: large enough to run in parallel)."""
    a = run_model(edge_model(1.0, threads=1))
    b = run_model(edge_model(1.0, threads=2))
    for k in a.channels:
        np.testing.assert_array_equal(a.channels[k], b.channels[k])
    np.testing.assert_array_equal(a.final_node_x, b.final_node_x)


def test_shell_thickness_offsets_and_penetration_bound():
    """A 2 mm 'shell' slider resting on a 1 mm plane sits at (2 + 1)/2 = 1.5 mm above it.
    At 40 km/h (11.1 mm/ms) onto the plane the peak penetration is x_max of the oscillator
    (VDC 20 %, default f_s = 0.1): 0.0376 mm, below 4 % of the 1 mm thickness (check within 5 %)."""
    h = run_model(_offset_model(v0=0.0, t_end=5.0))
    np.testing.assert_allclose(h.node_x[-1, 0, 2], 1.5, atol=1e-5)
    h = run_model(_offset_model(v0=11.11, t_end=0.5, z0=1.6))
    ref = oscillator(0.2, np.sqrt(0.05) / 1e-3, 11.11)
    pen = h.channels["contact_C_pen_max"].max()
    assert pen == pytest.approx(ref["x_max"], rel=0.05)
    assert pen < 0.04 * 1.0


def _offset_model(v0, t_end, z0=1.5):
    pn, ps = plane_grid(2, 2, 50.0, -50.0, -50.0)
    bn, bs = slider((20.0, 20.0, z0), 10.0, len(pn))
    n = len(pn) + 4
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    vel = np.zeros((n, 3))
    vel[len(pn) :, 2] = -v0
    iface = Interface("C", Surface(bs, thickness=2.0), Surface(ps, thickness=1.0), vdc=20.0)
    return FEModel(
        nodes=np.vstack([pn, bn]),
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=t_end, dt_out=1e-3, dt_max=1e-3, gravity=(0, 0, -G)),
        history_nodes=[len(pn)],
        stages=[ContactBlock([iface])],
    )


def test_initial_penetration_is_reported():
    """The slider starts 0.4 mm inside the plane: 4 nodes, depth 0.4 mm, in the init channels;
    the contact energy at the first sample is then a visible share of the total."""
    pn, ps = plane_grid(2, 2, 50.0, -50.0, -50.0)
    bn, bs = slider((20.0, 20.0, -0.4), 10.0, len(pn))
    n = len(pn) + 4
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    model = FEModel(
        nodes=np.vstack([pn, bn]),
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25)],
        fixed=fixed,
        control=Control(t_end=0.2, dt_max=1e-3),
        stages=[ContactBlock([Interface("C", Surface(bs), Surface(ps), vdc=20.0)])],
    )
    h = run_model(model)
    assert h.channels["contact_C_init_pen_nodes"][0] == 4
    assert h.channels["contact_C_init_pen_max"][0] == pytest.approx(0.4, rel=1e-12)


def test_standard_penalty_option():
    """soft = 0 (eq. 4): k = f_si * k_penalty per segment; contact time pi sqrt(m/k) with
    m = 0.25 kg per node, k = 0.1 * 20 kN/mm: 1.111 ms (+-1.5 steps of 1e-3 ms); e = 1 within 1 %."""
    pn, ps = plane_grid(2, 2, 100.0, -100.0, -100.0)
    bn, bs = slider((45.0, 45.0, 0.5), 10.0, len(pn))
    n = len(pn) + 4
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    vel = np.zeros((n, 3))
    vel[len(pn) :, 2] = -1.0
    iface = Interface("C", Surface(bs, k_penalty=20.0), Surface(ps, k_penalty=20.0), soft=0)
    dt = 1e-3
    model = FEModel(
        nodes=np.vstack([pn, bn]),
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=2.0, dt_out=dt, dt_max=dt),
        history_nodes=[len(pn)],
        stages=[ContactBlock([iface])],
    )
    h = run_model(model)
    duration = np.pi * np.sqrt(0.25 / 2.0)
    assert np.count_nonzero(h.channels["contact_C_force"]) * dt == pytest.approx(duration, abs=1.5 * dt)
    assert h.node_v[-1, 0, 2] == pytest.approx(1.0, rel=1e-2)


def test_part_pair_exclusion_and_force_groups():
    """Two sliders (parts 1 and 2) fall on a plane of part 3. Excluding (2, 3) lets slider 2 fall
    through; groups report the force on each slider's nodes; group ALL equals the interface."""
    pn, ps = plane_grid(2, 2, 50.0, -50.0, -50.0)
    b1, s1 = slider((20.0, 20.0, 0.2), 10.0, len(pn))
    b2, s2 = slider((-20.0, -20.0, 0.2), 10.0, len(pn) + 4)
    n = len(pn) + 8
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    vel = np.zeros((n, 3))
    vel[len(pn) :, 2] = -1.0
    a = Surface(np.vstack([s1, s2]), part=np.array([1, 2]))
    iface = Interface("C", a, Surface(ps, part=3), vdc=20.0, exclude=((2, 3),))
    groups = [
        ForceGroup("ONE", (("C", a.subset([0])),)),
        ForceGroup("TWO", (("C", a.subset([1])),)),
        ForceGroup("ALL", (("C", a),)),
    ]
    model = FEModel(
        nodes=np.vstack([pn, b1, b2]),
        point_mass=np.r_[np.zeros(len(pn)), np.full(8, 0.25)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=1.0, dt_out=1e-3, dt_max=1e-3),
        history_nodes=[len(pn), len(pn) + 4],
        stages=[ContactBlock([iface], groups)],
    )
    h = run_model(model)
    assert h.node_v[-1, 0, 2] > 0  # bounced
    assert h.node_v[-1, 1, 2] == pytest.approx(-1.0)  # passed through
    assert h.channels["force_ONE"].max() > 0
    assert h.channels["force_TWO"].max() == 0
    np.testing.assert_array_equal(h.channels["force_ALL"], h.channels["contact_C_force"])


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (dict(soft=1), "soft must be 0"),
        (dict(vdc=120.0), "vdc is percent"),
        (dict(soft=0), "needs k_penalty"),
        (dict(sfs=-1.0), "sfs must be"),
    ],
)
def test_bad_interface_is_named(change, message):
    pn, ps = plane_grid(1, 1, 10.0)
    from dataclasses import replace

    iface = replace(Interface("BAD", Surface(ps), Surface(ps)), **change)
    model = FEModel(
        nodes=pn, point_mass=np.ones(4), control=Control(t_end=1.0), stages=[ContactBlock([iface])]
    )
    with pytest.raises(ValueError, match=message):
        model.compile()


def test_kernel_rejects_inconsistent_fields():
    """Kernel-side validation names the field: a group node that is not on side A."""
    from pedcert.fe.simulate import run_fields

    pn, ps = plane_grid(1, 1, 10.0)
    bn, bs = slider((5.0, 5.0, 1.0), 2.0, 4)
    model = FEModel(
        nodes=np.vstack([pn, bn]),
        point_mass=np.ones(8),
        control=Control(t_end=1.0),
        stages=[
            ContactBlock([Interface("C", Surface(bs), Surface(ps))], [ForceGroup("G", (("C", Surface(bs)),))])
        ],
    )
    f = model.compile()
    f["contact_group_node"] = np.array([0, 1, 2, 3], dtype=np.int64)
    with pytest.raises(ValueError, match="not on side A"):
        run_fields(f)
    f = model.compile()
    f["contact_interface_param"][0, 4] = 1.0
    with pytest.raises(ValueError, match="soft must be 0"):
        run_fields(f)
    f = model.compile()
    f["contact_interface_b_seg"] = f["contact_interface_a_seg"].copy()
    with pytest.raises(ValueError, match="on both sides"):
        run_fields(f)
    f = model.compile()
    del f["contact_interface_param"]
    with pytest.raises(ValueError, match="without 'contact_interface_param'"):
        run_fields(f)


def test_shell_segments_are_two_sided():
    """A slider rising at 1 m/s towards a 1 mm shell plane from below bounces back down (the
    shell acts on both sides, offset 0.5 mm); the contact channel sees it."""
    pn, ps = plane_grid(2, 2, 50.0, -50.0, -50.0)
    bn, bs = slider((20.0, 20.0, -1.0), 10.0, len(pn))
    n = len(pn) + 4
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    vel = np.zeros((n, 3))
    vel[len(pn) :, 2] = 1.0
    iface = Interface("C", Surface(Surface(bs).flipped().segments), Surface(ps, thickness=1.0), vdc=20.0)
    model = FEModel(
        nodes=np.vstack([pn, bn]),
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=2.0, dt_out=1e-2, dt_max=1e-3),
        history_nodes=[len(pn)],
        stages=[ContactBlock([iface])],
    )
    h = run_model(model)
    assert h.node_v[-1, 0, 2] < -0.4
    assert h.node_x[:, 0, 2].max() < -0.5 + 0.01  # offset 0.5 mm less a penalty penetration of ~2e-3 mm


def test_start_of_run_report():
    """initial_penetrations and the contact-energy share at the start (thesis 2.2.5 criterion).
    A slider (0.5 J kinetic) resting exactly on the plane: no penetration, share 0. Started
    1e-3 mm inside: 4 nodes at 1e-3 mm, and the springs hold 4 * 0.5 k g^2 with
    k = 0.5 * 0.1 * 0.25 kg / dt^2 (eq. 6) = 0.05 J at t = 0, a share of 9 %."""
    from pedcert.fe.contact_report import contact_energy_share_at_start, initial_penetrations

    def run(z0):
        pn, ps = plane_grid(2, 2, 50.0, -50.0, -50.0)
        bn, bs = slider((20.0, 20.0, z0), 10.0, len(pn))
        n = len(pn) + 4
        fixed = np.zeros((n, 3), dtype=bool)
        fixed[: len(pn)] = True
        vel = np.zeros((n, 3))
        vel[len(pn) :, 0] = 1.0  # 4 x 0.25 kg at 1 m/s: 0.5 J
        return run_model(
            FEModel(
                nodes=np.vstack([pn, bn]),
                point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25)],
                fixed=fixed,
                velocity=vel,
                control=Control(t_end=0.3, dt_out=0.1, dt_max=1e-3),
                stages=[ContactBlock([Interface("C", Surface(bs), Surface(ps), vdc=20.0)])],
            )
        )

    h = run(0.0)
    assert initial_penetrations(h)[0].nodes == 0
    assert contact_energy_share_at_start(h) == 0.0
    h = run(-1e-3)
    pen = initial_penetrations(h)[0]
    assert (pen.interface, pen.nodes) == ("C", 4)
    assert pen.max_depth == pytest.approx(1e-3)
    k = 0.5 * 0.1 * 0.25 / 1e-6
    stored = 4 * 0.5 * k * 1e-6
    assert h.channels["contact_elastic_energy"][0] == pytest.approx(stored)
    assert contact_energy_share_at_start(h) >= stored / (0.5 + stored) * 0.999


def test_friction_across_segment_edges_decelerates_at_mu_g():
    """The edge-crossing slider with FS = FD = 0.3: however the normal force is shared between
    segments and passes, its speed falls linearly at mu g = 2.943e-3 mm/ms^2 (within 0.5 %)."""
    from dataclasses import replace

    model = edge_model(20.0)
    iface = model.stages[0].interfaces[0]
    model.stages = [ContactBlock([replace(iface, fs=0.3, fd=0.3)])]
    h = run_model(model)
    sel = h.time > 1.0
    speed = np.hypot(h.node_v[sel, 0, 0], h.node_v[sel, 0, 1])
    assert -np.polyfit(h.time[sel], speed, 1)[0] == pytest.approx(0.3 * G, rel=5e-3)
