"""*MAT_FU_CHANG_FOAM (MAT_083) -> the kernel's Fu Chang foam (:class:`pedcert.fe.materials.FuChang`).

What is honoured (solver_core/include/pedcert/fu_chang.hpp has the law):

* TBID a *DEFINE_TABLE of nominal stress against nominal strain in compression, one curve per strain
  rate (VALUE, 1/ms in mm-ms-kg), or a *DEFINE_CURVE (one rate-independent loading curve).
  TBID < 0: the table's first (lowest-rate) curve is the one unloading curve, the other rows the
  loading curves (the thesis's GV form, appendix B: "one unloading curve and two equivalent loading
  curves"; LS-DYNA's negative TBID, see the schema's note). Between rates: linear, or ln stress linear
  in ln rate for *MAT_FU_CHANG_FOAM_LOG_LOG_INTERPOLATION.
* E the tension modulus up to TC (FAIL = 0); KCON the modulus of the stable step and hourglass floor.
* SFLAG, RFLAG, SRAF: the strain rate measure and its filter; RIULD (the unloading curve has no rate of
  its own in the kernel either way); EXPON (inactive without HU).

Everything else is refused with the record's file and line and the field's name.
"""

from __future__ import annotations

import numpy as np

from pedcert.deck import Deck, Record
from pedcert.fe.materials import FuChang


def fu_chang_foam(deck: Deck, mat: Record, rho: float) -> FuChang:
    from pedcert.solve.compile import _curve, err, require_default

    require_default(mat, {"fail": 0.0}, "FAIL = 1/2 (tensile stress reset / erosion) is not modelled")
    require_default(
        mat,
        {"damp": 0.0},
        "DAMP: the keyword manual gives only its range (0.05-0.50), not the damping law, so the kernel "
        "cannot reproduce it",
    )
    require_default(mat, {"bvflag": 0.0}, "the bulk viscosity is *CONTROL_BULK_VISCOSITY's, on every solid")
    require_default(
        mat, {"tflag": 0.0}, "TFLAG = 1, tension from the table's third quadrant, is not modelled"
    )
    require_default(mat, {"pvid": 0}, "a pressure-volumetric strain curve is not modelled")
    require_default(mat, {"ref": 0.0}, "reference geometry")
    require_default(
        mat,
        {"hu": 0.0, "shape": 0.0},
        "the damage-form unloading from HU and SHAPE is not modelled for MAT_083: give the unloading "
        "curve as the table's first curve with TBID < 0, or use *MAT_LOW_DENSITY_FOAM's HU/SHAPE",
    )
    analytic = (
        "d0",
        "n0",
        "n1",
        "n2",
        "n3",
        "c0",
        "c1",
        "c2",
        "c3",
        "c4",
        "c5",
        "aij",
        "sij",
        "minr",
        "maxr",
    )
    require_default(mat, dict.fromkeys(analytic, 0.0), "the analytic Fu Chang constants; only the table form")
    e = float(mat.get("e", 0.0))
    if not e > 0.0:
        raise err(mat, f"E={e} must be > 0 (the kernel's tension modulus)")
    opts = {}
    for name, allowed in (("sflag", (0, 1)), ("rflag", (0, 1, 2)), ("sraf", (0, 1)), ("riuld", (0, 1))):
        v = float(mat.get(name, 0.0))
        if v not in allowed:
            raise err(mat, f"{name.upper()}={v:g} is not supported; only {', '.join(map(str, allowed))}")
        opts[name] = int(v)
    tbid = int(mat["tbid"])
    tid = abs(tbid)
    if tid in deck.tables:
        rows = _table(deck, deck.tables[tid], mat, _curve, err)
    else:
        if tbid < 0:
            raise err(mat, f"TBID={tbid}: an unloading curve needs a *DEFINE_TABLE with at least 2 rows")
        rows = [(0.0, _points(_curve(deck, tid, mat, "TBID"), f"TBID curve {tid}", mat, err))]
    unloading = None
    if tbid < 0:
        if len(rows) < 2:
            raise err(
                mat, f"TBID={tbid}: table {tid} needs an unloading curve and at least one loading curve"
            )
        unloading, rows = rows[0][1], rows[1:]
    log_log = material_log_log(mat)
    if log_log and len(rows) > 1 and rows[0][0] <= 0.0:
        raise err(
            mat, f"_LOG_LOG_INTERPOLATION: table {tid}'s loading rates must be > 0 (first: {rows[0][0]:g})"
        )
    return FuChang(
        rho=rho,
        e=e,
        table=tuple(rows),
        unloading=unloading,
        log_log=log_log,
        tc=float(mat.get("tc", 1e20)),
        rflag=opts["rflag"],
        sflag=opts["sflag"],
        sraf=opts["sraf"],
        kcon=float(mat.get("kcon", 0.0)),
    )


def material_log_log(mat: Record) -> bool:
    return "LOG_LOG_INTERPOLATION" in mat.keyword.upper()


def _table(deck: Deck, t: Record, mat: Record, curve, err) -> list:
    sfa, offa = float(t.values.get("sfa", 1.0)), float(t.values.get("offa", 0.0))
    rows = []
    for r in t.rows:
        rate = sfa * (float(r["value"]) + offa)
        c = curve(deck, int(r["lcid"]), t, f"table {t.values['tbid']} LCID")
        rows.append((rate, _points(c, f"table {t.values['tbid']} curve {r['lcid']}", t, err)))
    rates = np.array([r for r, _ in rows])
    if np.any(rates < 0.0):
        raise err(t, f"table {t.values['tbid']}: strain rates (VALUE) must be >= 0, found {rates.min():g}")
    if np.any(np.diff(rates) <= 0.0):
        raise err(t, f"table {t.values['tbid']}: strain rates (VALUE) must increase, found {rates.tolist()}")
    return rows


def _points(c, what: str, rec, err) -> tuple:
    x, y = np.asarray(c.x, float), np.asarray(c.y, float)
    if len(x) < 2 or x[0] != 0.0 or y[0] != 0.0:
        raise err(rec, f"{what}: needs at least 2 points starting at (0, 0) (compression positive)")
    if np.any(np.diff(y) < 0.0):
        k = int(np.flatnonzero(np.diff(y) < 0.0)[0]) + 1
        raise err(rec, f"{what}: the stress must not fall (point {k + 1}: {y[k]:g} < {y[k - 1]:g})")
    if not y[1] > 0.0:
        raise err(rec, f"{what}: the first segment must rise")
    if x[-2] >= 1.0:
        raise err(rec, f"{what}: every segment must start below strain 1 (zero volume)")
    return tuple(zip(x.tolist(), y.tolist(), strict=True))
