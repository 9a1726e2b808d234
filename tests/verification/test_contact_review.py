"""Contact review fixes (issue 4, review R1): each test failed on the kernel before its fix.

Point masses carrying segments on fixed segment sets, as in test_contact.py: each closed form
holds per node. eq. 6 against an immovable segment: k = 0.5 f_s m / dt^2, omega = sqrt(0.5 f_s)/dt.
"""

import numpy as np
import pytest

from pedcert.fe.contact import ContactBlock, Interface, Surface
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigid import RigidBodies, RigidBody
from pedcert.fe.simulate import run_model
from pedcert.verification.contact import (
    G,
    ball_on_plane_model,
    clamped_oscillator,
    plane_grid,
    slider,
    wall_drop,
)


def _shared_slider_model(second: bool) -> FEModel:
    """A 1 kg slider quad (4 x 0.25 kg) sliding at 5 m/s over a fixed floor of 2 mm segments
    (interface C, margin 1 mm); optionally a second interface D on the same slider nodes against
    a far-away quad moving at 50 m/s (margin 0.2 mm, so D rebuilds every few steps)."""
    pn, ps = plane_grid(30, 30, 2.0)
    bn, bs = slider((5.0, 5.0, 0.0), 1.0, len(pn))
    fn = np.array([[0, 0, 500.0], [10, 0, 500.0], [10, 10, 500.0], [0, 10, 500.0]])
    fs = np.array([[0, 1, 2, 3]]) + len(pn) + 4
    nodes = np.vstack([pn, bn, fn])
    n = len(nodes)
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    vel = np.zeros((n, 3))
    vel[len(pn) : len(pn) + 4, :2] = 5.0 * np.sqrt(0.5)
    vel[len(pn) + 4 :, 1] = 50.0
    ifs = [Interface("C", Surface(bs), Surface(ps), vdc=20.0, margin=1.0)]
    if second:
        ifs.append(Interface("D", Surface(bs), Surface(fs), margin=0.2))
    return FEModel(
        nodes=nodes,
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25), np.full(4, 1.0)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=5.0, dt_out=0.1, dt_max=1e-3, gravity=(0, 0, -G)),
        history_nodes=[len(pn)],
        stages=[ContactBlock(ifs)],
    )


def test_shared_nodes_do_not_stale_the_other_interfaces_broad_phase():
    """A slider resting on a floor carries its weight: F_z = m g = 1 kg x 9.81e-3 mm/ms^2 =
    9.81e-3 kN at every sample once settled, and penetrates by g/omega^2 = 2e-7 mm. It travels
    25 mm in 5 ms, so C must rebuild every 0.5 mm: >= 25 mm / 0.5 mm = 50 builds (plus the
    initial one). A second interface on the same slider nodes must change none of this (before
    the fix its rebuilds overwrote C's build positions, C never rebuilt and the slider fell
    through the floor at ~1 ms, z_min -1.77 mm)."""
    for second in (False, True):
        h = run_model(_shared_slider_model(second))
        assert h.status == "finished", h.message
        fz = h.channels["contact_C_fz"][h.time > 0.5]
        np.testing.assert_allclose(fz, 1.0 * G, rtol=0.05)
        assert h.node_x[:, 0, 2].min() > -1e-3
        assert h.channels["contact_C_builds"][-1] >= 50


def test_damping_never_pulls_and_matches_the_clamped_oscillator():
    """No adhesion: the total normal force F = max(0, k x + c x') >= 0 at every sample (before
    the fix, VDC 20 % pulled with 25 % of the peak force while separating). The motion is then
    the clamped oscillator x'' = -max(0, omega^2 x + 2 zeta omega x'), omega = sqrt(0.5 f_s)/dt:
    ODE-integrated, restitution 0.5717 and contact time 0.0791 ms at zeta = 0.2, f_s = 0.0025
    (closed form: release at omega_d t = pi - atan(2 zeta s/(1-2 zeta^2)), e = exp(-zeta omega t)).
    Tolerances: restitution 2 zeta omega dt (the damping force jumps at onset and release between
    steps), contact time 1.5 steps (one sample for onset/release between samples, half a step for
    the damping velocity v^{n-1/2} in the release condition). Same law for the rigid wall."""
    zeta, dt = 0.2, 1e-3
    for sfs in (0.0025, 0.1):
        h = run_model(ball_on_plane_model(vdc=100 * zeta, sfs=sfs))
        fz = h.channels["contact_BALL_fz"]
        assert fz.min() >= 0.0
        assert fz.max() > 0.0
    omega = np.sqrt(0.5 * 0.0025) / dt
    ref = clamped_oscillator(zeta, omega, 1.0)
    s = np.sqrt(1 - zeta**2)
    t_rel = (np.pi - np.arctan(2 * zeta * s / (1 - 2 * zeta**2))) / (omega * s)
    assert ref["duration"] == pytest.approx(t_rel, rel=1e-8)
    assert ref["restitution"] == pytest.approx(np.exp(-zeta * omega * t_rel), rel=1e-8)
    h = run_model(ball_on_plane_model(vdc=100 * zeta, sfs=0.0025))
    assert h.node_v[-1, 0, 2] == pytest.approx(ref["restitution"], rel=2 * zeta * omega * dt)
    assert np.count_nonzero(h.channels["contact_BALL_force"]) * dt == pytest.approx(
        ref["duration"], abs=1.5 * dt
    )
    wall = wall_drop()[0]
    assert wall.passed, wall
    assert wall.expected == pytest.approx(ref["restitution"], rel=1e-9)


def _plate_drop(h_plane: float, shift: float, sfs: float = 0.0025, v0: float = 1.0, dt: float = 1e-3):
    """A rigid 20 mm square plate (1 kg, 4 x 4 segments of 5 mm, facing -z) dropping at v0 onto
    a fixed plane of h_plane segments whose nodes are offset by shift from the plate's."""
    n_side = round(200.0 / h_plane)
    x0 = -h_plane * n_side / 2 + shift
    pn, ps = plane_grid(n_side, n_side, h_plane, x0, x0)
    sn, ss = plane_grid(4, 4, 5.0, -10.0, -10.0, 0.05)
    n = len(pn) + len(sn)
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    body = RigidBody(
        nodes=tuple(range(len(pn), n)),
        mass=1.0,
        cog=(0.0, 0.0, 0.05),
        inertia=np.diag([100.0, 100.0, 200.0]),
        velocity=(0.0, 0.0, -v0),
    )
    iface = Interface("C", Surface(ss + len(pn)).flipped(), Surface(ps), sfs=sfs)
    return FEModel(
        nodes=np.vstack([pn, sn]),
        fixed=fixed,
        control=Control(t_end=0.4, dt_out=dt, dt_max=dt),
        history_nodes=[len(pn)],
        stages=[RigidBodies([body]), ContactBlock([iface])],
    )


@pytest.mark.parametrize(("h_plane", "shift"), [(200.0, 0.0), (5.0, 2.5), (2.5, 1.25), (1.0, 0.37)])
def test_total_interface_stiffness_is_eq6_for_any_mesh_ratio(h_plane, shift):
    """eq. 6 for the whole interface: a rigid plate of M = 1 kg on a fixed plane (m2 = inf) has
    K = 0.5 f_s M/dt^2, omega = sqrt(0.5 f_s)/dt = 35.36 /ms at f_s = 0.0025, dt = 1e-3 ms: peak
    force M v0 omega = 35.36 kN and contact time pi/omega = 0.0889 ms at v0 = 1 m/s (VDC 0),
    whatever the plane mesh: one 200 mm segment (only the plate's nodes engage: one pass), the
    plate's own 5 mm mesh offset by half a segment (both passes), 2x finer (2.5 mm), 5x finer
    (1 mm). Before the fix the matching mesh gave 1.40x the peak (both passes at full weight)
    and the finer meshes more (each plane node took the whole plate-segment mass). Tolerances:
    peak 1 % (it falls between steps, O((omega dt)^2)); contact time 1.5 steps."""
    dt, sfs, v0 = 1e-3, 0.0025, 1.0
    h = run_model(_plate_drop(h_plane, shift, sfs=sfs, v0=v0, dt=dt))
    assert h.status == "finished", h.message
    omega = np.sqrt(0.5 * sfs) / dt
    f = h.channels["contact_C_force"]
    assert f.max() == pytest.approx(1.0 * v0 * omega, rel=0.01)
    assert np.count_nonzero(f) * dt == pytest.approx(np.pi / omega, abs=1.5 * dt)


@pytest.mark.parametrize("sfs", [0.1, 1.0, 2.0])
def test_coarse_segment_on_a_10x_finer_mesh_stays_stable(sfs):
    """A 10 mm, 1 kg point-mass slider quad dropped at 1 m/s on a fixed 1 mm grid (100 plane
    nodes under one slider segment). Stability of the central difference needs omega dt < 2
    for the slider's nodes: with eq. 6 summed to K = 0.5 f_s M/dt^2 over the interface,
    omega dt = sqrt(0.5 f_s) <= 1 for f_s <= 2. Before the fix every plane node took the whole
    segment mass (omega dt = sqrt(0.5 f_s N)): KE x82 at f_s 0.1 and "unstable". Expected: the
    run finishes and the kinetic energy never exceeds its initial value by more than the
    penalty switching bound 0.5 f_s (test_contact.test_undamped_impact_gains_no_energy) plus
    the work of gravity over 2 ms (< 1e-4 of KE0)."""
    hgrid, dt = 1.0, 1e-3
    pn, ps = plane_grid(40, 40, hgrid, -20.0 + 0.37 * hgrid, -20.0 + 0.37 * hgrid)
    bn, bs = slider((0.0, 0.0, 0.2), 10.0, len(pn))
    n = len(pn) + 4
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    vel = np.zeros((n, 3))
    vel[len(pn) :, 2] = -1.0
    model = FEModel(
        nodes=np.vstack([pn, bn]),
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=2.0, dt_out=0.01, dt_max=dt, gravity=(0, 0, -G)),
        history_nodes=[len(pn)],
        stages=[ContactBlock([Interface("C", Surface(bs), Surface(ps), vdc=20.0, sfs=sfs)])],
    )
    h = run_model(model)
    assert h.status == "finished", h.message
    ke = h.channels["energy_kinetic"]
    assert ke.max() <= ke[0] * (1.0 + 0.5 * sfs + 1e-4)
    assert h.channels["contact_C_force"].max() > 0.0
