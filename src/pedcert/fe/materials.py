"""Materials and parts: the kernel's material table and part sections.

Units mm-ms-kg: density kg/mm^3, moduli and stresses GPa, strain rates 1/ms. Material kinds mirror
the kernel's ``material_type`` codes (0 null, 1 elastic, 2 plastic, 3 foam, 4 rigid, 5 Fu Chang
foam); each dataclass fills one row of ``material_param (nm, 10)``; yield curves and foam loading
curves go to ``material_curve_ptr/x/y`` (CSR), the Fu Chang foam's table rows to
``material_table_ptr/rate/npt``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

N_PARAM = 10  # columns of material_param, see solver_core/include/pedcert/material.hpp


@dataclass(frozen=True)
class Null:
    """Mass without stiffness (like *MAT_NULL without an equation of state)."""

    rho: float
    code = 0

    def row(self) -> np.ndarray:
        r = np.zeros(N_PARAM)
        r[0] = self.rho
        return r


@dataclass(frozen=True)
class Elastic:
    """Isotropic linear elastic (hypoelastic, Jaumann rate in solids)."""

    rho: float
    E: float
    nu: float
    code = 1

    def row(self) -> np.ndarray:
        r = np.zeros(N_PARAM)
        r[:3] = (self.rho, self.E, self.nu)
        return r


@dataclass(frozen=True)
class Plastic:
    """Isotropic elastic-plastic, piecewise-linear hardening (like *MAT_PIECEWISE_LINEAR_PLASTICITY).

    curve: (eps_p, sigma_y) points, eps_p from 0 strictly increasing; beyond the last point
    the last slope continues; a single point is perfectly plastic.
    """

    rho: float
    E: float
    nu: float
    curve: tuple[tuple[float, float], ...]
    code = 2

    def row(self) -> np.ndarray:
        r = np.zeros(N_PARAM)
        r[:3] = (self.rho, self.E, self.nu)
        return r


@dataclass(frozen=True)
class Foam:
    """Low-density foam, *MAT_LOW_DENSITY_FOAM as the kernel honours it (solver_core/.../foam.hpp).

    Loading: nominal compressive stress piecewise linear in nominal strain, segment j from knot
    ``strain[j]`` (``strain[0] = 0``) with slope ``slope[j]`` (GPa); the last slope continues. Tension:
    the first slope up to the cut-off ``tc`` (GPa). Unloading below the largest loading energy Wmax:
    stress times HU + (1 - HU) (W / Wmax)^SHAPE, LS-DYNA's HU and SHAPE; a full unload dissipates
    :attr:`dissipated_fraction` = (1 - HU) SHAPE / (SHAPE + 1) of the loading energy.

    :meth:`b6` builds the thesis table B-6 reading (three slopes, a full unload dissipates AB);
    :meth:`from_curve` a deck's N-point loading curve.
    """

    rho: float
    strain: tuple[float, ...]
    slope: tuple[float, ...]
    hu: float = 1.0
    shape: float = 1.0
    tc: float = 1.0e20  # LS-DYNA's default TC: no cut-off
    code = 3

    @classmethod
    def b6(cls, rho: float, T1: float, T2: float, T3: float, E1: float, E2: float, AB: float) -> Foam:
        """Table B-6: slope T1 to E1, T2 to E2, T3 beyond; AB dissipated on a full unload, i.e.
        HU = 0, SHAPE = AB / (1 - AB) (then (1 - HU) SHAPE / (SHAPE + 1) = AB)."""
        return cls(rho=rho, strain=(0.0, E1, E2), slope=(T1, T2, T3), hu=0.0, shape=AB / (1.0 - AB))

    @classmethod
    def from_curve(cls, rho: float, x, y, **kw) -> Foam:
        """A loading curve's points (nominal strain from 0, nominal stress GPa): the slopes of its
        segments; beyond the last point the last slope continues (so that point only sets it)."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        t = np.diff(y) / np.diff(x)
        return cls(rho=rho, strain=tuple(x[:-1].tolist()), slope=tuple(t.tolist()), **kw)

    @property
    def dissipated_fraction(self) -> float:
        return (1.0 - self.hu) * self.shape / (self.shape + 1.0)

    def row(self) -> np.ndarray:
        r = np.zeros(N_PARAM)
        r[0] = self.rho
        r[3:6] = (self.hu, self.shape, self.tc)
        return r

    def kernel_curve(self) -> tuple[tuple[float, float], ...]:
        """(knot strain, slope after it) rows for ``material_curve_x/y``."""
        return tuple(zip(self.strain, self.slope, strict=True))

    def stress(self, strain: np.ndarray) -> np.ndarray:
        """Loading-curve nominal compressive stress (GPa) at nominal compressive strain."""
        e = np.asarray(strain, dtype=float)
        x, t = np.asarray(self.strain), np.asarray(self.slope)
        s = np.concatenate([[0.0], np.cumsum(t[:-1] * np.diff(x))])  # knot stresses
        j = np.clip(np.searchsorted(x, e, side="left") - 1, 0, len(x) - 1)
        return s[j] + t[j] * (e - x[j])


@dataclass(frozen=True)
class FuChang:
    """Fu Chang foam, *MAT_FU_CHANG_FOAM (MAT_083) in its tabulated form (solver_core/.../fu_chang.hpp).

    ``table``: ((strain rate 1/ms, ((strain, nominal stress GPa), ...)), ...), rates increasing, each
    loading curve from (0, 0); ``unloading``: the one unloading curve (TBID < 0: the table's
    lowest-rate curve) or ``None`` (unloading along the lowest-rate loading curve). Loading at a rate
    between two rows interpolates linearly, or ``log_log`` (ln stress linear in ln rate). Below the
    largest strain reached in a principal direction the stress is the unloading curve scaled to meet
    the loading stress there. ``e``: tension modulus, ``tc`` tension cut-off; ``rflag``, ``sflag``,
    ``sraf``: the strain rate measure and its filter (LS-DYNA's fields); ``kcon`` > 0 replaces the
    curves' slopes in the stable step's floor and the hourglass stiffness.
    """

    rho: float
    e: float
    table: tuple[tuple[float, tuple[tuple[float, float], ...]], ...]
    unloading: tuple[tuple[float, float], ...] | None = None
    log_log: bool = False
    tc: float = 1.0e20
    rflag: int = 0
    sflag: int = 0
    sraf: int = 0
    kcon: float = 0.0
    code = 5

    def row(self) -> np.ndarray:
        r = np.zeros(N_PARAM)
        r[0], r[1] = self.rho, self.e
        r[3] = len(self.unloading) if self.unloading else 0
        r[4] = float(self.log_log)
        r[5] = self.tc
        r[6:10] = (self.rflag, self.sflag, self.sraf, self.kcon)
        return r

    def kernel_curve(self) -> tuple[tuple[float, float], ...]:
        """The unloading curve's points, then each table row's, for ``material_curve_x/y``."""
        pts = list(self.unloading or ())
        for _, c in self.table:
            pts.extend(c)
        return tuple(pts)

    def loading(self, strain, rate: float) -> np.ndarray:
        """Loading nominal stress (GPa) at compressive nominal strain and a strain rate (1/ms), the
        kernel's interpolation (fu_chang.hpp) in numpy."""
        e = np.asarray(strain, float)
        rates = np.array([r for r, _ in self.table])
        curves = [_polyline(c, e) for _, c in self.table]
        if len(rates) == 1 or rate <= rates[0]:
            return curves[0]
        if rate >= rates[-1]:
            return curves[-1]
        k = int(np.searchsorted(rates, rate, side="left")) - 1
        s0, s1 = curves[k], curves[k + 1]
        if self.log_log:
            t = np.log(rate / rates[k]) / np.log(rates[k + 1] / rates[k])
            with np.errstate(divide="ignore"):
                return np.where((s0 > 0) & (s1 > 0), s0 ** (1 - t) * s1**t, 0.0)
        t = (rate - rates[k]) / (rates[k + 1] - rates[k])
        return (1 - t) * s0 + t * s1

    def unloading_stress(self, strain, strain_max: float, stress_max: float) -> np.ndarray:
        """Stress below the largest strain ``strain_max`` (where the loading stress was ``stress_max``)."""
        if not self.unloading:
            return self.loading(strain, 0.0)
        return _polyline(self.unloading, strain) * stress_max / _polyline(self.unloading, strain_max)


def _polyline(points, e) -> np.ndarray:
    """A curve's value (beyond its last point its last slope continues)."""
    x, y = np.asarray(points, float).T
    e = np.asarray(e, float)
    j = np.clip(np.searchsorted(x, e, side="left") - 1, 0, len(x) - 2)
    return y[j] + (y[j + 1] - y[j]) / (x[j + 1] - x[j]) * (e - x[j])


@dataclass(frozen=True)
class Rigid:
    """Rigid material: the element stages skip such parts; the rigid stage owns their mass."""

    rho: float
    code = 4

    def row(self) -> np.ndarray:
        r = np.zeros(N_PARAM)
        r[0] = self.rho
        return r


Material = Null | Elastic | Plastic | Foam | FuChang | Rigid


@dataclass(frozen=True)
class Part:
    """A part: one material (row in the table) and its section data.

    hexa_form: 1 one-point + Flanagan–Belytschko hourglass, 2 selective-reduced 2x2x2.
    shell_nip: Gauss points through the shell thickness (1..5; 1 has no bending stiffness).
    erode: a solid whose volume or Jacobian turns non-positive is deleted (its force zero, its nodal mass
    kept; channels ``hexa_eroded`` and ``hexa_eroded_mass``) instead of stopping the run as unstable
    (LS-DYNA *CONTROL_SOLID PSFAIL).
    """

    material: int
    hourglass_coef: float = 0.1
    shell_nip: int = 2
    hexa_form: int = 1
    erode: bool = False


@dataclass
class MaterialTable:
    """Stage block for the kernel's ``material_*`` and ``part_*`` fields."""

    materials: list[Material] = field(default_factory=list)
    parts: list[Part] = field(default_factory=list)

    def fields(self, model) -> dict[str, np.ndarray]:
        nm = len(self.materials)
        for k, p in enumerate(self.parts):
            if not 0 <= p.material < nm:
                raise ValueError(f"part {k}: material {p.material} is not in the table of {nm} materials")
        ptr, xs, ys = [0], [], []
        tptr, rates, npts = [0], [], []
        for m in self.materials:
            if isinstance(m, Plastic | Foam | FuChang):
                for x, y in m.curve if isinstance(m, Plastic) else m.kernel_curve():
                    xs.append(x)
                    ys.append(y)
            if isinstance(m, FuChang):
                for r, c in m.table:
                    rates.append(r)
                    npts.append(len(c))
            ptr.append(len(xs))
            tptr.append(len(rates))
        table = {}
        if rates:
            table = {
                "material_table_ptr": np.array(tptr, dtype=np.int64),
                "material_table_rate": np.array(rates, dtype=np.float64),
                "material_table_npt": np.array(npts, dtype=np.int64),
            }
        return {
            "material_type": np.array([m.code for m in self.materials], dtype=np.int64),
            "material_param": np.array([m.row() for m in self.materials], dtype=np.float64).reshape(
                nm, N_PARAM
            ),
            "material_curve_ptr": np.array(ptr, dtype=np.int64),
            "material_curve_x": np.array(xs, dtype=np.float64),
            "material_curve_y": np.array(ys, dtype=np.float64),
            **table,
            "part_material": np.array([p.material for p in self.parts], dtype=np.int64),
            "part_hourglass_coef": np.array([p.hourglass_coef for p in self.parts], dtype=np.float64),
            "part_shell_nip": np.array([p.shell_nip for p in self.parts], dtype=np.int64),
            "part_hexa_form": np.array([p.hexa_form for p in self.parts], dtype=np.int64),
            "part_erode": np.array([int(p.erode) for p in self.parts], dtype=np.int64),
        }
