"""Closed-form verification cases of the deformable-body stages (shells, hexahedra, materials).

Each case builds a tiny model, runs it and returns `Figure`s (measured vs closed form). The
tolerances are set once, here, with their reason; the tests and `pedcert demo` share them.
Material data: steel-like E = 210 GPa, rho = 7.85e-6 kg/mm^3 (textbook values, not thesis data).
"""

from __future__ import annotations

import numpy as np

from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Elastic, Foam, MaterialTable, Part, Plastic
from pedcert.fe.model import Control, FEModel
from pedcert.fe.shells import ShellBlock, plate_mesh
from pedcert.fe.simulate import KernelHistory, run_model
from pedcert.verification.figure import Figure

# Tolerances (relative), one place, with the reason.
TOL_WAVE = 0.02  # issue 2: wave speed within 2 % (lumped-mass dispersion at 50 elements/half-wave ~1e-4)
TOL_BEAM = 0.05  # issue 2: cantilever tip deflection within 5 %
TOL_PATCH = 1e-9  # constant-strain patch: exact up to round-off (1e-15 per step, ~1e3 steps)
TOL_DRIFT = 0.01  # issue 2: elastic vibration energy drift < 1 % over 10 periods
TOL_HARDENING = 0.01  # plastic flow stress on the curve within 1 % (elastic part ~ sigma/E, quasi-static)
TOL_FOAM_CURVE = 0.03  # issue 2: foam loading curve within 3 %
TOL_FOAM_AB = 0.05  # issue 2: dissipated fraction within 5 %
TOL_ADDED_MASS = 1e-12  # closed form for a uniform mesh, round-off only

STEEL = Elastic(rho=7.85e-6, E=210.0, nu=0.3)


def _crossings(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Times where y changes sign (linear interpolation)."""
    s = np.sign(y)
    i = np.nonzero(s[:-1] * s[1:] < 0)[0]
    return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])


def _bar_model(kind: str, threads: int, periods: float) -> tuple[FEModel, float, float]:
    """Free-free bar (100 x 2 x 2 mm hexahedra, or a 100 x 2 mm strip of 1 mm shells), 50
    elements long, started in its first longitudinal mode v = V0 cos(pi x / L)."""
    length, n = 100.0, 50
    if kind == "hexa":
        nodes, elems = brick_mesh(n, 1, 1, length, 2.0, 2.0)
        block = HexaBlock(elems, np.zeros(len(elems), dtype=np.int64))
    else:
        nodes, elems = plate_mesh(n, 1, length, 2.0)
        block = ShellBlock(elems, np.zeros(len(elems), dtype=np.int64), 1.0)
    v = np.zeros_like(nodes)
    v[:, 0] = np.cos(np.pi * nodes[:, 0] / length)
    c = np.sqrt(STEEL.E / STEEL.rho)
    period = 2.0 * length / c
    model = FEModel(
        nodes=nodes,
        velocity=v,
        control=Control(t_end=periods * period, dt_out=period / 100, dt_max=1.0, threads=threads),
        history_nodes=[0],
        stages=[MaterialTable([STEEL], [Part(0)]), block],
    )
    return model, c, length


def bar_waves(threads: int = 1) -> list[Figure]:
    """Longitudinal waves in a free-free bar: the first mode has period T = 2 L / c with the bar
    velocity c = sqrt(E / rho) = 5172.2 m/s (nu = 0.3, lateral faces free, wavelength 2L >> width).
    Measured c = 2 L / T from the zero crossings of the end velocity over 10 periods; the same
    run gives the energy drift max|E_tot - E_tot(0)| / E_tot(0) (no damping: should be ~0)."""
    figs = []
    for kind in ("hexa", "shell"):
        model, c, length = _bar_model(kind, threads, 10.0)
        h = run_model(model)
        tc = _crossings(h.time, h.node_v[:, 0, 0])
        c_meas = 2.0 * length / (2.0 * np.mean(np.diff(tc)))
        name = "hex bar" if kind == "hexa" else "shell strip"
        figs.append(Figure(f"{name} first longitudinal mode", "wave speed c [m/s]", c_meas, c, TOL_WAVE))
        et = h.channels["energy_total"]
        drift = float(np.max(np.abs(et - et[0])) / et[0])
        figs.append(
            Figure(
                f"{name} first longitudinal mode", "1 + energy drift, 10 periods", 1 + drift, 1.0, TOL_DRIFT
            )
        )
    return figs


def cantilever_model(threads: int = 1, n: int = 20) -> tuple[FEModel, float, float]:
    """Shell cantilever 100 x 10 x 2 mm (n x 1 BT elements, nu = 0), clamped at x = 0, under
    its own weight. Returns the model, the static tip deflection q L^4 / (8 E I) and the first
    bending period 2 pi / (1.875^2 sqrt(E I / (m L^4)))."""
    length, width, t = 100.0, 10.0, 2.0
    mat = Elastic(rho=7.85e-6, E=210.0, nu=0.0)  # nu = 0: plate and beam theory coincide
    g = 9.81e-3
    nodes, elems = plate_mesh(n, 1, length, width)
    clamp = nodes[:, 0] == 0.0
    fixed = np.repeat(clamp[:, None], 3, axis=1)
    q = mat.rho * t * width * g  # kN/mm
    inertia = width * t**3 / 12.0
    deflection = q * length**4 / (8.0 * mat.E * inertia)
    period = 2 * np.pi / (1.8751**2 * np.sqrt(mat.E * inertia / (mat.rho * t * width * length**4)))
    model = FEModel(
        nodes=nodes,
        fixed=fixed,
        control=Control(
            t_end=12 * period, dt_out=period / 50, dt_max=1.0, gravity=(0, 0, -g), threads=threads
        ),
        history_nodes=[int(np.argmax(nodes[:, 0]))],
        stages=[MaterialTable([mat], [Part(0)]), ShellBlock(elems, np.zeros(len(elems), dtype=np.int64), t)],
    )
    return model, deflection, period


def shell_cantilever(threads: int = 1) -> list[Figure]:
    """Cantilever under self-weight q = rho t b g: static tip deflection q L^4 / (8 E I)
    (Euler–Bernoulli; L/t = 50 so shear deflection < 0.1 %). The load is applied suddenly
    and the undamped response oscillates about the static solution, so the static value is
    the time mean over whole periods (first to last upward mean-crossing)."""
    model, deflection, _ = cantilever_model(threads)
    model.fixed_rot = np.repeat((model.nodes[:, 0] == 0.0)[:, None], 3, axis=1)
    h = run_model(model)
    w = -h.node_x[:, 0, 2]
    mean = float(np.mean(w))
    for _ in range(3):  # mean over whole periods
        s = np.sign(w - mean)
        up = np.nonzero((s[:-1] < 0) & (s[1:] >= 0))[0]
        a, b = up[0], up[-1]
        mean = float(np.trapezoid(w[a : b + 1], h.time[a : b + 1]) / (h.time[b] - h.time[a]))
    return [Figure("shell cantilever, self-weight", "tip deflection [mm]", mean, deflection, TOL_BEAM)]


def shell_hourglass_share(threads: int = 1) -> list[Figure]:
    """Bending and twisting: a 100 x 10 x 2 mm cantilever of 20 x 2 BT shells (nu = 0.3) with a
    10 g mass at one tip corner, under gravity for 40 ms. The eccentric load excites the
    in-plane, w and bending hourglass modes; their energy must stay a small share of the
    internal energy (we ask < 1 %, ten times stricter than the thesis' 10 %-of-total criterion).
    Energy balance: E_kin + E_int + E_hg = W_ext (central differences: O(dt^2), ask 1e-6)."""
    mat = Elastic(rho=7.85e-6, E=210.0, nu=0.3)
    nodes, elems = plate_mesh(20, 2, 100.0, 10.0)
    clamp = np.repeat((nodes[:, 0] == 0.0)[:, None], 3, axis=1)
    corner = int(np.nonzero((nodes[:, 0] == 100.0) & (nodes[:, 1] == 0.0))[0][0])
    pm = np.zeros(len(nodes))
    pm[corner] = 0.01
    model = FEModel(
        nodes=nodes,
        fixed=clamp,
        point_mass=pm,
        control=Control(t_end=40.0, dt_out=0.1, gravity=(0, 0, -9.81e-3), threads=threads),
        stages=[
            MaterialTable([mat], [Part(0)]),
            ShellBlock(elems, np.zeros(len(elems), dtype=np.int64), 2.0),
        ],
    )
    model.fixed_rot = clamp
    h = run_model(model)
    ch = h.channels
    share = float(np.max(np.abs(ch["energy_hourglass"])) / np.max(ch["energy_internal"]))
    balance = float(ch["energy_total"][-1] / ch["energy_external_work"][-1])
    return [
        Figure("shell cantilever, eccentric tip mass", "1 + E_hourglass/E_internal", 1 + share, 1.0, 0.01),
        Figure("shell cantilever, eccentric tip mass", "energy balance E_tot/W_ext", balance, 1.0, 1e-6),
    ]


def _heavy_patch(
    nodes: np.ndarray, boundary: np.ndarray, vel_grad: np.ndarray, steps_time: float, stages, threads
):
    """Boundary nodes carry 1e15 kg so they move with the prescribed linear velocity field."""
    pm = np.where(boundary, 1e15, 0.0)
    v = nodes @ vel_grad.T
    model = FEModel(
        nodes=nodes,
        velocity=v,
        point_mass=pm,
        control=Control(t_end=steps_time, dt_out=steps_time, dt_max=1.0, threads=threads),
        history_nodes=[int(i) for i in np.nonzero(~boundary)[0]],
        stages=stages,
    )
    h = run_model(model)
    exact = v[~boundary]
    err = np.max(np.abs(h.node_v[-1] - exact)) / np.max(np.abs(exact))
    return h, float(err)


def patch_tests(threads: int = 1) -> list[Figure]:
    """Constant-strain patch tests on irregular meshes: boundary nodes follow a linear velocity
    field v = L x (any L); in a homogeneous deformation every element carries the same stress and,
    with the exact mean gradient (FB 1981: sum over the elements at an interior node of dV/dx = 0)
    and hourglass vectors orthogonal to linear fields, the interior nodes feel no force: they keep
    v = L x0 exactly. Reported: 1 + max|v - L x0| / max|L x0| over the interior nodes. Hexahedra:
    round-off (~4e-15). BT shells: the element frame follows side 1-2 and the stored stress is
    co-rotated with the relative in-plane spin to first order, so the residual is O((w dt)^2)
    (~1e-11 here), still far inside TOL_PATCH."""
    rng = np.random.default_rng(20260101)
    L3 = np.array([[1e-3, 2e-4, 0.0], [-1e-4, 5e-4, 3e-4], [2e-4, 0.0, -8e-4]])
    figs = []
    nodes, elems = brick_mesh(3, 3, 3, 30.0, 30.0, 30.0)
    boundary = np.any((nodes == 0.0) | (nodes == 30.0), axis=1)
    nodes = nodes + np.where(boundary[:, None], 0.0, rng.uniform(-3.0, 3.0, nodes.shape))
    for form in (1, 2):
        stages = [
            MaterialTable([STEEL], [Part(0, hexa_form=form)]),
            HexaBlock(elems, np.zeros(27, dtype=np.int64)),
        ]
        _, err = _heavy_patch(nodes, boundary, L3, 0.05, stages, threads)
        figs.append(
            Figure(
                f"hex patch test (irregular, form {form})",
                "1 + interior velocity error",
                1 + err,
                1.0,
                TOL_PATCH,
            )
        )
    snodes, selems = plate_mesh(3, 3, 30.0, 30.0)
    sb = np.any((snodes[:, :2] == 0.0) | (snodes[:, :2] == 30.0), axis=1)
    jitter = rng.uniform(-3.0, 3.0, snodes.shape)
    jitter[:, 2] = 0.0
    snodes = snodes + np.where(sb[:, None], 0.0, jitter)
    L2 = np.array([[1e-3, 2e-4, 0.0], [-3e-4, -6e-4, 0.0], [0.0, 0.0, 0.0]])
    stages = [MaterialTable([STEEL], [Part(0)]), ShellBlock(selems, np.zeros(9, dtype=np.int64), 1.0)]
    _, err = _heavy_patch(snodes, sb, L2, 0.05, stages, threads)
    figs.append(
        Figure(
            "shell membrane patch test (irregular)", "1 + interior velocity error", 1 + err, 1.0, TOL_PATCH
        )
    )
    return figs


def _homogeneous_stretch(kind: str, mat, threads: int, rate: np.ndarray, t_end: float) -> KernelHistory:
    """One 10 mm element whose nodes all carry 1e15 kg and start on the linear velocity field
    v = D x: the element deforms homogeneously at the constant rate D (the element forces
    change the node velocities by < 1e-12), and the force each node needs is M a."""
    if kind == "hexa":
        nodes, elems = brick_mesh(1, 1, 1, 10.0, 10.0, 10.0)
        block = HexaBlock(elems, np.zeros(1, dtype=np.int64))
    else:
        nodes, elems = plate_mesh(1, 1, 10.0, 10.0)
        block = ShellBlock(elems, np.zeros(1, dtype=np.int64), 1.0)
    model = FEModel(
        nodes=nodes,
        velocity=nodes @ rate.T,
        point_mass=np.full(len(nodes), 1e15),
        control=Control(t_end=t_end, dt_out=t_end / 200, dt_max=1.0, threads=threads),
        history_nodes=list(range(len(nodes))),
        stages=[MaterialTable([mat], [Part(0, shell_nip=3)]), block],
    )
    return run_model(model)


def _face_stress(h: KernelHistory, axis: int, area: np.ndarray) -> np.ndarray:
    """Normal stress on the face x_axis = max: sum of the node forces M a over that face / area."""
    x = h.node_x
    on_face = x[0, :, axis] == np.max(x[0, :, axis])
    force = np.sum(h.node_mass[on_face][None, :] * h.node_a[:, on_face, axis], axis=1)
    return -force / area


def plastic_hardening(threads: int = 1) -> list[Figure]:
    """J2 plasticity with the piecewise-linear curve sigma_y(eps_p) = (0.25, 0.30, 0.35) GPa at
    eps_p = (0, 0.05, 0.20), E = 210 GPa, nu = 0.3, reported at 15 % log strain.

    Hexahedron (3D radial return): nodes on v = r diag(-1/2, -1/2, 1) x0, an axisymmetric
    strain path. The deviator stays axisymmetric, so the von Mises stress is q = sigma_zz -
    sigma_xx and, with log strains, eps_p = (2/3)(eps_zz - eps_xx) - q / (3 G) (the pressure, which
    builds up because v = D x0 is not isochoric in log strain, drops out); closed form
    q = sigma_y(eps_p).
    Shell (plane-stress return): in-plane D = r diag(1, -1/2), thickness free. The in-plane
    stresses give q; eps_p is rebuilt from the samples by integrating the plastic rate
    D - C_ps^{-1} dsigma/dt (von Mises equivalent, plastic incompressibility for the zz part)."""
    mat = Plastic(rho=7.85e-6, E=210.0, nu=0.3, curve=((0.0, 0.25), (0.05, 0.30), (0.20, 0.35)))
    E, nu = mat.E, mat.nu
    G = E / (2 * (1 + nu))
    r, t_end = 0.1, 2.0  # 1/ms: 20 % strain in 2 ms
    curve = ([0.0, 0.05, 0.20], [0.25, 0.30, 0.35])
    figs = []
    h = _homogeneous_stretch("hexa", mat, threads, np.diag([-0.5 * r, -0.5 * r, r]), t_end)
    xm, ym, zm = (np.max(h.node_x[:, :, k], axis=1) for k in range(3))
    q = _face_stress(h, 2, xm * ym) - _face_stress(h, 0, ym * zm)
    eps = np.log(zm / 10.0)
    k = int(np.argmin(np.abs(eps - 0.15)))
    ep = 2.0 / 3.0 * (eps[k] - np.log(xm[k] / 10.0)) - q[k] / (3 * G)
    figs.append(
        Figure(
            "plastic flow, hexahedron (3D return)",
            f"q at eps_p={ep:.3f} [GPa]",
            float(q[k]),
            float(np.interp(ep, *curve)),
            TOL_HARDENING,
        )
    )
    h = _homogeneous_stretch("shell", mat, threads, np.diag([r, -0.5 * r, 0.0]), t_end)
    xm, ym = (np.max(h.node_x[:, :, k], axis=1) for k in range(2))
    sxx, syy = _face_stress(h, 0, ym * 1.0), _face_stress(h, 1, xm * 1.0)  # thickness stays 1 mm
    q = np.sqrt(sxx**2 - sxx * syy + syy**2)
    exx, eyy = np.log(xm / 10.0), np.log(ym / 10.0)
    pxx = np.diff(exx) - (np.diff(sxx) - nu * np.diff(syy)) / E
    pyy = np.diff(eyy) - (np.diff(syy) - nu * np.diff(sxx)) / E
    dep = np.sqrt(2.0 / 3.0 * (pxx**2 + pyy**2 + (pxx + pyy) ** 2))
    ep_hist = np.concatenate([[0.0], np.cumsum(dep)])
    k = int(np.argmin(np.abs(exx - 0.15)))
    figs.append(
        Figure(
            "plastic flow, shell (plane stress)",
            f"q at eps_p={ep_hist[k]:.3f} [GPa]",
            float(q[k]),
            float(np.interp(ep_hist[k], *curve)),
            TOL_HARDENING,
        )
    )
    return figs


def b6_foam(region: str) -> Foam:
    """The foam of one GV region from thesis table B-6 (reference_data/gv/table_b6_materials.csv)."""
    from pedcert.vehicles.tables import load_b6

    m = load_b6()[region]
    return Foam.b6(rho=m.RO, T1=m.T1, T2=m.T2, T3=m.T3, E1=m.E1, E2=m.E2, AB=m.AB)


def foam_cycle(mat: Foam, form: int, strain_max: float, threads: int = 1) -> tuple[KernelHistory, dict]:
    """One 10 mm foam cube on a fixed base (symmetry planes x = 0, y = 0), its top face carried
    by heavy masses launched downwards at v0 and pulled back by an upward g, so the top moves
    z = -v0 t + g t^2 / 2: compression to strain_max at t = v0 / g, back to 0 at 2 v0 / g."""
    size, t_half = 10.0, 2.0
    v0 = strain_max * size * 2.0 / t_half
    g = v0 / t_half
    nodes, elems = brick_mesh(1, 1, 1, size, size, size)
    top = nodes[:, 2] == size
    fixed = np.column_stack([nodes[:, 0] == 0.0, nodes[:, 1] == 0.0, nodes[:, 2] == 0.0])
    vel = np.zeros_like(nodes)
    vel[top, 2] = -v0
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        fixed=fixed,
        # Masses 1e6 times the largest foam force over g: the path deviates by ~1e-6 and the
        # force, measured as M (a - g), keeps ~1e-10 relative precision even for the bonnet's 1 kPa.
        point_mass=np.where(top, 1e6 * float(mat.stress(strain_max)) * size**2 / (4 * g), 0.0),
        # dt_max resolves the steep start of the unload in time; the CFL step alone is stable but coarse.
        # The law alone: no bulk viscosity (its rate-dependent pressure is verified on its own).
        control=Control(
            t_end=2 * t_half,
            dt_out=0.01,
            dt_max=2e-3,
            gravity=(0.0, 0.0, g),
            threads=threads,
            bulk_q1=0.0,
            bulk_q2=0.0,
        ),
        history_nodes=list(range(8)),
        stages=[
            MaterialTable([mat], [Part(0, hexa_form=form)]),
            HexaBlock(elems, np.zeros(1, dtype=np.int64)),
        ],
    )
    h = run_model(model)
    force = np.sum(h.node_mass[top][None, :] * (h.node_a[:, top, 2] - g), axis=1)  # foam force on the top
    strain = (size - np.mean(h.node_x[:, top, 2], axis=1)) / size
    return h, {"stress": force / size**2, "strain": strain, "force": force}


def foam_figures(mat: Foam, label: str, strain_max: float, threads: int = 1) -> list[Figure]:
    figs = []
    for form in (1, 2):
        h, r = foam_cycle(mat, form, strain_max, threads)
        e, sig = r["strain"], r["stress"]
        kmax = int(np.argmax(e))
        load = slice(0, kmax + 1)
        sel = e[load] > 0.05 * strain_max
        exact = mat.stress(e[load][sel])
        k = int(np.argmax(np.abs(sig[load][sel] / exact - 1)))  # worst sample of the loading branch
        figs.append(
            Figure(
                f"{label}, form {form}",
                f"worst stress, e={e[load][sel][k]:.3f} [GPa]",
                float(sig[load][sel][k]),
                float(exact[k]),
                TOL_FOAM_CURVE,
            )
        )
        eint = h.channels["energy_internal"]
        figs.append(
            Figure(
                f"{label}, form {form}",
                "dissipated energy fraction",
                float(eint[-1] / eint.max()),
                mat.dissipated_fraction,
                TOL_FOAM_AB,
            )
        )
    return figs


def foam_b6_bumper(threads: int = 1) -> list[Figure]:
    """Table B-6 bumper foam compressed to 90 % and released. Closed form (foam.hpp): loading
    nominal stress = T1 e (e <= E1), T1 E1 + T2 (e - E1) (e <= E2), + T3 (e - E2) beyond, i.e.
    19.0 kPa at 30 %, 61.6 kPa at 85 %; a full unload returns (1 - AB) of the loading energy,
    so E_int at the end over E_int at maximum compression = AB = 0.95. One-point (form 1) and
    selective-reduced (form 2) hexahedra."""
    return foam_figures(b6_foam("bumper"), "B-6 bumper foam 90 % cycle", 0.9, threads)


def foam_nonlinear_curve(threads: int = 1) -> list[Figure]:
    """*MAT_LOW_DENSITY_FOAM with a 12-point loading curve (a seat-foam-like shape: stiff start, soft
    plateau, compaction; test data, not thesis data), HU = 0.2, SHAPE = 3, compressed to 85 % and
    released. Closed form (foam.hpp): loading nominal stress = the curve's value; a full unload
    dissipates (1 - HU) SHAPE / (SHAPE + 1) = 0.6 of the loading energy."""
    x = [0.0, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
    y = [0.0, 4e-6, 6e-6, 6.5e-6, 7e-6, 7.6e-6, 8.5e-6, 1.0e-5, 1.4e-5, 2.4e-5, 5.5e-5, 1.8e-4]
    foam = Foam.from_curve(4.0e-8, x, y, hu=0.2, shape=3.0)
    return foam_figures(foam, "12-point foam, HU 0.2 SHAPE 3, 85 % cycle", 0.85, threads)


def foam_block_compression(threads: int = 1, strain_end: float = 0.8, t_end: float = 40.0) -> list[Figure]:
    """A 30 mm cube of 3 x 3 x 3 B-6 bumper-foam hexahedra on a fixed base, crushed to 80 % by
    a 1e5 kg top plate that gravity accelerates from rest over 40 ms (quasi-static: the block's
    inertial stress rho L a ~ 3e-8 GPa against ~2e-5 GPa). With no lateral expansion the block
    deforms uniformly, so the top force over the initial area must follow the uniaxial loading
    curve (foam.hpp); compared at every sample above 5 % strain, worst sample reported."""
    size = 30.0
    g = 2 * strain_end * size / t_end**2
    nodes, elems = brick_mesh(3, 3, 3, size, size, size)
    top = nodes[:, 2] == size
    fixed = np.column_stack([nodes[:, 0] == 0.0, nodes[:, 1] == 0.0, nodes[:, 2] == 0.0])
    figs = []
    for form in (1, 2):
        model = FEModel(
            nodes=nodes,
            fixed=fixed,
            point_mass=np.where(top, 1e5, 0.0),
            control=Control(  # the law alone, no bulk viscosity (see foam_cycle)
                t_end=t_end,
                dt_out=t_end / 100,
                dt_max=1.0,
                gravity=(0, 0, -g),
                threads=threads,
                bulk_q1=0.0,
                bulk_q2=0.0,
            ),
            history_nodes=[int(i) for i in np.nonzero(top)[0]],
            stages=[
                MaterialTable([b6_foam("bumper")], [Part(0, hexa_form=form)]),
                HexaBlock(elems, np.zeros(len(elems), dtype=np.int64)),
            ],
        )
        h = run_model(model)
        if not h.ok:  # an unstable run fails the case whatever its last samples show
            figs.append(Figure(f"B-6 foam block 3x3x3, form {form}", "run finished (1 = yes)", 0.0, 1.0, 0.0))
            continue
        force = np.sum(h.node_mass[top][None, :] * (h.node_a[:, :, 2] + g), axis=1)  # foam on the plate
        e = (size - np.mean(h.node_x[:, :, 2], axis=1)) / size
        sel = e > 0.05
        sig, exact = force[sel] / size**2, b6_foam("bumper").stress(e[sel])
        k = int(np.argmax(np.abs(sig / exact - 1)))
        figs.append(
            Figure(
                f"B-6 foam block 3x3x3, form {form}",
                f"worst stress, e={e[sel][k]:.3f} [GPa]",
                float(sig[k]),
                float(exact[k]),
                TOL_FOAM_CURVE,
            )
        )
    return figs


def mass_scaling(threads: int = 1) -> list[Figure]:
    """Selective mass scaling (like DT2MS) on uniform meshes of 2 mm elements, nu = 0.3.
    CFL step of one element: dt_e = h / c, c = sqrt(3K / rho) = sqrt(E / ((1 - 2 nu) rho)) for
    hexahedra, c = sqrt(E / ((1 - nu) rho)) for shells (material.cpp says why these moduli).
    Elements below the target get their mass scaled by (target / (tssfac dt_e))^2, so the added
    mass is M (r^2 - 1) with r = target / (tssfac dt_e), and the run steps at the target.
    The scaled mass is real mass to the equations: kinetic energy 0.5 M r^2 v^2, and a scaled part
    in free fall under g still falls z0 - g t^2 / 2 with E_kin = W_ext (inertia and weight agree)."""
    E, nu, rho, hsz, tss, target = STEEL.E, STEEL.nu, STEEL.rho, 2.0, 0.9, 5e-4
    figs = []
    for kind in ("hexa", "shell"):
        if kind == "hexa":
            nodes, elems = brick_mesh(10, 2, 2, 20.0, 4.0, 4.0)
            block = HexaBlock(elems, np.zeros(len(elems), dtype=np.int64))
            mass, c = rho * 20.0 * 4.0 * 4.0, np.sqrt(E / ((1 - 2 * nu) * rho))
        else:
            nodes, elems = plate_mesh(10, 2, 20.0, 4.0)
            block = ShellBlock(elems, np.zeros(len(elems), dtype=np.int64), 1.0)
            mass, c = rho * 20.0 * 4.0 * 1.0, np.sqrt(E / ((1 - nu) * rho))
        r = target / (tss * hsz / c)
        model = FEModel(
            nodes=nodes,
            velocity=np.tile([0.0, 0.0, 1.0], (len(nodes), 1)),
            control=Control(t_end=0.05, tssfac=tss, dt_mass_scale=target, dt_max=1.0, threads=threads),
            stages=[MaterialTable([STEEL], [Part(0)]), block],
        )
        h = run_model(model)
        fall = run_model(
            FEModel(
                nodes=nodes,
                control=Control(
                    t_end=10.0,
                    tssfac=tss,
                    dt_mass_scale=target,
                    dt_max=1.0,
                    gravity=(0, 0, -9.81e-3),
                    threads=threads,
                ),
                history_nodes=[0],
                stages=[MaterialTable([STEEL], [Part(0)]), block],
            )
        )
        t_fall = float(fall.time[-1])
        figs.append(
            Figure(
                f"mass scaling, {kind} mesh, free fall",
                "fall after 10 ms [mm]",
                float(fall.node_x[0, 0, 2] - fall.node_x[-1, 0, 2]),
                0.5 * 9.81e-3 * t_fall**2,
                1e-9,
            )
        )
        figs.append(
            Figure(
                f"mass scaling, {kind} mesh, free fall",
                "energy balance E_kin / W_ext",
                float(fall.channels["energy_kinetic"][-1]),
                float(fall.channels["energy_external_work"][-1]),
                1e-6,
            )
        )
        figs.append(
            Figure(
                f"mass scaling, {kind} mesh",
                "added mass [kg]",
                float(h.channels["added_mass"][-1]),
                mass * (r * r - 1),
                TOL_ADDED_MASS,
            )
        )
        figs.append(
            Figure(
                f"mass scaling, {kind} mesh",
                "time step [ms]",
                float(h.channels["timestep"][-1]),
                target,
                TOL_ADDED_MASS,
            )
        )
        figs.append(
            Figure(
                f"mass scaling, {kind} mesh",
                "kinetic energy incl. added mass [J]",
                float(h.channels["energy_kinetic"][-1]),
                0.5 * mass * r * r * 1.0,
                1e-12,
            )
        )
    return figs


CASES = [
    bar_waves,
    shell_cantilever,
    shell_hourglass_share,
    patch_tests,
    plastic_hardening,
    foam_b6_bumper,
    foam_nonlinear_curve,
    foam_block_compression,
    mass_scaling,
]
