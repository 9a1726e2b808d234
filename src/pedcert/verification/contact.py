"""Closed-form verification cases of contact and rigid walls (appended to ``verification.CASES``).

The models are point masses carrying contact segments on fixed segment sets, so they need
no element stage: each point-mass node is an independent body, and the closed forms below
hold for each of them exactly, up to the time discretisation stated with each tolerance.

Segment-based penalty of a point mass m on an immovable segment (thesis eq. 6 with m2 = inf):
k = 0.5 f_s m / dt^2, so omega = sqrt(k/m) = sqrt(0.5 f_s)/dt, independent of m.
"""

from __future__ import annotations

import numpy as np

from pedcert.fe.contact import ContactBlock, Interface, Surface
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigidwall import RigidWall, RigidWallBlock
from pedcert.fe.simulate import run_model
from pedcert.verification.figure import Figure

G = 9.81e-3  # mm/ms^2 (DESIGN.md section 2)


def plane_grid(nx: int, ny: int, h: float, x0: float = 0.0, y0: float = 0.0, z: float = 0.0):
    """A flat (nx x ny)-segment grid of spacing h at height z, normal +z: (nodes, segments)."""
    xs, ys = x0 + h * np.arange(nx + 1), y0 + h * np.arange(ny + 1)
    nodes = np.array([[x, y, z] for y in ys for x in xs], dtype=np.float64)
    seg = []
    for j in range(ny):
        for i in range(nx):
            a = i + (nx + 1) * j
            seg.append([a, a + 1, a + nx + 2, a + nx + 1])
    return nodes, np.array(seg, dtype=np.int64)


def slider(centre, size: float, offset: int):
    """Four point-mass nodes forming one downward-facing quad (normal -z): (nodes, segment)."""
    cx, cy, cz = centre
    d = 0.5 * size
    nodes = np.array([[cx - d, cy - d, cz], [cx + d, cy - d, cz], [cx + d, cy + d, cz], [cx - d, cy + d, cz]])
    return nodes, np.array([[offset, offset + 3, offset + 2, offset + 1]], dtype=np.int64)


def ball_on_plane_model(
    *,
    vdc: float,
    sfs: float,
    v0: float = 1.0,
    mass: float = 0.25,
    dt: float = 1e-3,
    t_end: float = 1.0,
    threads: int = 1,
) -> FEModel:
    """A 10 mm slider quad (4 point masses) moving at -v0 in z onto a fixed 2x2 plane of 100 mm
    segments, placed so that no plane node lies under it (only the slider's nodes engage)."""
    pn, ps = plane_grid(2, 2, 100.0, -100.0, -100.0)
    bn, bs = slider((45.0, 45.0, 0.5), 10.0, len(pn))
    nodes = np.vstack([pn, bn])
    n = len(nodes)
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    vel = np.zeros((n, 3))
    vel[len(pn) :, 2] = -v0
    iface = Interface("BALL", Surface(bs), Surface(ps), vdc=vdc, sfs=sfs)
    return FEModel(
        nodes=nodes,
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, mass)],
        fixed=fixed,
        velocity=vel,
        control=Control(t_end=t_end, dt_out=dt, dt_max=dt, threads=threads),
        history_nodes=[len(pn)],
        stages=[ContactBlock([iface])],
    )


def oscillator(zeta: float, omega: float, v0: float) -> dict[str, float]:
    """Damped linear oscillator x'' + 2 zeta omega x' + omega^2 x = 0, x(0) = 0, x'(0) = v0:
    contact lasts pi/omega_d, leaves with e*v0, e = exp(-zeta pi / sqrt(1 - zeta^2)), and
    reaches x_max = v0/omega exp(-zeta/sqrt(1-zeta^2) atan(sqrt(1-zeta^2)/zeta))."""
    s = np.sqrt(1.0 - zeta * zeta)
    wd = omega * s
    phase = np.arctan2(s, zeta)
    return {
        "duration": np.pi / wd,
        "restitution": float(np.exp(-zeta * np.pi / s)),
        "x_max": v0 / omega * float(np.exp(-zeta / s * phase)),
    }


def clamped_oscillator(zeta: float, omega: float, v0: float) -> dict[str, float]:
    """The contact law of the kernel (no adhesion): x'' = -max(0, omega^2 x + 2 zeta omega x'),
    x(0) = 0, x'(0) = v0 (x the penetration). Integrated from this ODE (scipy solve_ivp, event
    on the force reaching zero): the contact ends when omega x = -2 zeta x', before the spring
    is unloaded, so it is shorter and more elastic than the linear oscillator's pi/omega_d and
    exp(-zeta pi/sqrt(1-zeta^2)). x_max is the linear one (the force is positive until then).
    Closed form for a check: release at omega_d t = pi - atan(2 zeta s/(1 - 2 zeta^2)), s = sqrt(1 - zeta^2),
    leaving with e = exp(-zeta omega t). At zeta = 0.2: duration 0.8897 pi/omega, restitution
    0.5717 (linear: 1.0206 pi/omega, 0.5266)."""
    from scipy.integrate import solve_ivp

    def rhs(_t, y):
        return [y[1], -(omega * omega * y[0] + 2.0 * zeta * omega * y[1])]

    def release(_t, y):
        return omega * y[0] + 2.0 * zeta * y[1]

    release.terminal, release.direction = True, -1.0
    sol = solve_ivp(
        rhs, (0.0, 2.0 * np.pi / omega), [0.0, v0], events=release, rtol=1e-11, atol=1e-14 * v0 / omega
    )
    t_end, (_x, v_end) = float(sol.t_events[0][0]), sol.y_events[0][0]
    return {
        "duration": t_end,
        "restitution": float(-v_end / v0),
        "x_max": oscillator(zeta, omega, v0)["x_max"],
    }


def ball_drop(threads: int = 1):
    """Point-mass slider dropped on a fixed plane, VDC = 20 %, f_s = 0.0025 (omega dt = 0.035).

    Expected: the clamped (no-adhesion) damped oscillator with omega = sqrt(0.5 f_s)/dt
    (clamped_oscillator): restitution 0.5717, contact time 0.0791 ms (force > 0), peak
    penetration 0.0214 mm at v0 = 1 m/s. Tolerance: the
    damping force jumps by c v at onset and release, which fall between steps: the impulse
    error is bounded by 2 zeta omega dt = 1.4 % of the momentum; contact time +-1.5 steps (1.9 %):
    one sample for where onset and release fall between samples, half a step because the
    damping term (and so the release condition k x = -c x') uses the velocity v^{n-1/2}.
    """

    zeta, sfs, dt, v0 = 0.2, 0.0025, 1e-3, 1.0
    h = run_model(ball_on_plane_model(vdc=100 * zeta, sfs=sfs, v0=v0, dt=dt, threads=threads))
    ref = clamped_oscillator(zeta, np.sqrt(0.5 * sfs) / dt, v0)
    force = h.channels["contact_BALL_force"]
    case = "ball drop on a fixed plane (eq. 6, VDC 20 %)"
    tol_imp = 2 * zeta * np.sqrt(0.5 * sfs)
    return [
        Figure(case, "restitution", h.node_v[-1, 0, 2] / v0, ref["restitution"], tol_imp),
        Figure(
            case,
            "contact time [ms]",
            np.count_nonzero(force) * dt,
            ref["duration"],
            1.5 * dt / ref["duration"],
        ),
        Figure(case, "peak penetration [mm]", h.channels["contact_BALL_pen_max"].max(), ref["x_max"], 0.02),
    ]


def incline_model(
    theta_deg: float,
    fs: float,
    fd: float,
    dc: float = 0.0,
    v0: float = 0.0,
    t_end: float = 30.0,
    threads: int = 1,
    wall: bool = False,
) -> FEModel:
    """Slider (4 point masses) resting on a horizontal fixed plane under gravity tilted by theta
    (equivalent to an incline of angle theta; down-slope is +x). With ``wall`` the plane is a
    rigid wall instead of a segment set."""
    th = np.radians(theta_deg)
    pn, ps = plane_grid(1, 1, 4000.0, -200.0, -2000.0)
    bn, bs = slider((0.0, 0.0, 0.0), 10.0, len(pn))
    nodes = np.vstack([pn, bn])
    n = len(nodes)
    fixed = np.zeros((n, 3), dtype=bool)
    fixed[: len(pn)] = True
    vel = np.zeros((n, 3))
    vel[len(pn) :, 0] = v0
    if wall:
        stage = RigidWallBlock(
            [RigidWall("GROUND", (0, 0, 0), (0, 0, 1), np.arange(len(pn), n), fs, fd, dc, vdc=20.0)]
        )
    else:
        stage = ContactBlock([Interface("SLOPE", Surface(bs), Surface(ps), fs=fs, fd=fd, dc=dc, vdc=20.0)])
    return FEModel(
        nodes=nodes,
        point_mass=np.r_[np.zeros(len(pn)), np.full(4, 0.25)],
        fixed=fixed,
        velocity=vel,
        control=Control(
            t_end=t_end,
            dt_out=0.5,
            dt_max=1e-3,
            gravity=(G * np.sin(th), 0.0, -G * np.cos(th)),
            threads=threads,
        ),
        history_nodes=[len(pn)],
        stages=[stage],
    )


def fitted_acceleration(h, t0: float = 5.0) -> float:
    """Least-squares a of x(t) = x0 + v0 t + a t^2/2 over t >= t0."""
    sel = h.time >= t0
    t, x = h.time[sel], h.node_x[sel, 0, 0]
    return 2.0 * np.polyfit(t, x, 2)[0]


def incline_slide(threads: int = 1):
    """Block on an incline, tan(theta) > mu: slides with a = g (sin theta - mu cos theta).

    theta = 30 deg, mu = 0.3: a = 2.356e-3 mm/ms^2; tolerance 2 % (issue 4). The segment set
    and the rigid wall give the same answer.
    """

    th, mu = np.radians(30.0), 0.3
    expected = G * (np.sin(th) - mu * np.cos(th))
    out = []
    for wall in (False, True):
        h = run_model(incline_model(30.0, mu, mu, threads=threads, wall=wall))
        name = "rigid wall" if wall else "segments"
        out.append(
            Figure(
                f"block sliding on a 30 deg incline ({name})",
                "a [mm/ms^2]",
                fitted_acceleration(h),
                expected,
                0.02,
            )
        )
    return out


def wall_drop(threads: int = 1):
    """Point masses dropped on a rigid wall, VDC = 20 %, f_s = 0.0025: the same clamped damped
    oscillator as the ball drop (restitution 0.5717, tolerance 2 zeta omega dt = 1.4 %)."""

    zeta, sfs, dt = 0.2, 0.0025, 1e-3
    model = FEModel(
        nodes=np.array([[0.0, 0.0, 0.5]]),
        point_mass=np.array([1.0]),
        velocity=np.array([[0.3, 0.0, -1.0]]),
        control=Control(t_end=1.0, dt_out=dt, dt_max=dt, threads=threads),
        history_nodes=[0],
        stages=[
            RigidWallBlock(
                [RigidWall("GROUND", (0, 0, 0), (0, 0, 1), np.array([0]), vdc=100 * zeta, sfs=sfs)]
            )
        ],
    )
    h = run_model(model)
    ref = clamped_oscillator(zeta, np.sqrt(0.5 * sfs) / dt, 1.0)
    return [
        Figure(
            "point mass on a rigid wall (VDC 20 %)",
            "restitution",
            h.node_v[-1, 0, 2],
            ref["restitution"],
            2 * zeta * np.sqrt(0.5 * sfs),
        )
    ]


CONTACT_CASES = [ball_drop, incline_slide, wall_drop]
