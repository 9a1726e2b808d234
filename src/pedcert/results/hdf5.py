"""``results.h5``: pedcert's result file (issue 8, "Outputs"; DESIGN.md §4).

Layout, one group per case::

    /                              attrs: format = "pedcert-results", format_version = 1, and the
                                   set's metadata (pedcert version, kernel build, deck path and
                                   SHA-256, rule set, settings, start/end time, host)
    /cases/<CASE>/time_ms          (n,) ms, t = 0 at C
    /cases/<CASE>/sensors/<NAME>   (n, 3) mm, vehicle frame
    /cases/<CASE>/forces/<GROUP>   (n,) kN, resultant
    /cases/<CASE>/head/<SIGNAL>    (n,) acc_res, acc_z in g; vel_res, vel_rel_res in m/s
    /cases/<CASE>/energy/<NAME>    (n,) J
    /cases/<CASE>/added_mass_kg    (n,) kg, whole model
    /cases/<CASE>/hbm_added_mass_kg (n,) kg, the HBM's parts only (optional)
    /cases/<CASE>/added_mass_rel   (n,) fraction, the producer's relative added mass (optional)
    /cases/<CASE>/deleted_mass_kg  (n,) kg, the HBM's solids deleted so far (PSFAIL; optional)
    /cases/<CASE>/timestep_ms      (n,) ms
    /cases/<CASE>/vehicle/x_mm     (n,) mm;  /cases/<CASE>/vehicle/vx (n,) m/s
    /cases/<CASE>/landmarks/<NAME> (3,) mm, initial posture points (optional)
    /cases/<CASE>                  attrs: c_ms, h_ms, hit_ms, hivel_ms (the HIVel in m/s; the
                                   name is issue 8's), wad_mm, status, message, and the
                                   additions model_mass_kg, time_base; provenance.<key> attrs;
                                   source_interval_ms.<file> (ms, before resampling)

An attribute whose value is unknown (None) is omitted.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from pedcert.results.case import CaseResult, ResultSet

FORMAT = "pedcert-results"
FORMAT_VERSION = 1
_FLOAT_ATTRS = {"c_ms": "c_ms", "h_ms": "h_ms", "hit_ms": "hit_ms", "hivel": "hivel_ms", "wad_mm": "wad_mm",
                "model_mass_kg": "model_mass_kg"}  # fmt: skip
_SERIES = tuple(
    (a, a) for a in ("added_mass_kg", "hbm_added_mass_kg", "added_mass_rel", "deleted_mass_kg", "timestep_ms")
)
_DICTS = ("sensors", "forces", "head", "energy", "landmarks")


def write_results(rs: ResultSet, path: str | Path) -> Path:
    """Write ``rs`` to ``path`` in the layout above (overwrites)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with h5py.File(path, "w") as fh:
        fh.attrs["format"] = FORMAT
        fh.attrs["format_version"] = FORMAT_VERSION
        for k, v in rs.meta.items():
            fh.attrs[k] = str(v)
        from pedcert.provenance import current

        for k, v in current().items():  # the producer: who wrote this file
            fh.attrs.setdefault(f"written_by.{k}", v)
        cases = fh.create_group("cases")
        for name, cr in rs.cases.items():
            g = cases.create_group(name)
            g.create_dataset("time_ms", data=np.asarray(cr.time_ms, dtype=float))
            for d in _DICTS:
                items = getattr(cr, d)
                if items:
                    sub = g.create_group(d)
                    for k, v in items.items():
                        sub.create_dataset(k, data=np.asarray(v, dtype=float))
            for attr, ds in _SERIES:
                if getattr(cr, attr) is not None:
                    g.create_dataset(ds, data=np.asarray(getattr(cr, attr), dtype=float))
            if cr.vehicle_x_mm is not None or cr.vehicle_vx is not None:
                veh = g.create_group("vehicle")
                if cr.vehicle_x_mm is not None:
                    veh.create_dataset("x_mm", data=np.asarray(cr.vehicle_x_mm, dtype=float))
                if cr.vehicle_vx is not None:
                    veh.create_dataset("vx", data=np.asarray(cr.vehicle_vx, dtype=float))
            for field, attr in _FLOAT_ATTRS.items():
                v = getattr(cr, field)
                if v is not None:
                    g.attrs[attr] = float(v)
            g.attrs["status"] = cr.status
            g.attrs["message"] = cr.message
            g.attrs["time_base"] = cr.time_base
            for k, v in cr.provenance.items():
                g.attrs[f"provenance.{k}"] = str(v)
            for k, v in cr.source_interval_ms.items():
                g.attrs[f"source_interval_ms.{k}"] = float(v)
    return path


def _str(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def _number(v, what: str) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{what} = {_str(v)[:40]!r} is not a number") from None


def _array(g, key: str, where: str) -> np.ndarray:
    """Dataset ``key`` of group ``g`` as float64; ValueError naming file and dataset otherwise."""
    try:
        obj = g[key]
    except (KeyError, OSError):  # the name exists but points nowhere
        kind = type(g.get(key, getlink=True)).__name__
        raise ValueError(
            f"{where}/{key}: a link to nothing ({kind}); expected a dataset of numbers"
        ) from None
    if not isinstance(obj, h5py.Dataset):
        raise ValueError(f"{where}/{key}: expected a dataset of numbers, found a group")
    try:
        return np.asarray(obj[()], dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{where}/{key}: expected numbers, found dtype {obj.dtype}") from None


def read_results_h5(path: str | Path, case: str | None = None) -> ResultSet:
    """Read a ``results.h5``; ValueError naming the file and the dataset on a malformed file."""
    path = Path(path)
    try:
        fh = h5py.File(path, "r")
    except OSError as err:
        raise ValueError(f"{path}: not a readable HDF5 file ({err})") from None
    with fh:
        if _str(fh.attrs.get("format", "")) != FORMAT:
            raise ValueError(
                f"{path}: root attribute format = '{FORMAT}' missing; not a pedcert results file"
            )
        if "cases" not in fh:
            raise ValueError(f"{path}: group /cases missing")
        meta = {k: _str(v) for k, v in fh.attrs.items() if k not in ("format", "format_version")}
        rs = ResultSet(meta=meta)
        names = list(fh["cases"])
        if case is not None:
            if case not in names:
                raise ValueError(f"{path}: case '{case}' not in the file (cases: {', '.join(names)})")
            names = [case]
        for name in names:
            g = fh["cases"][name]
            where = f"{path}:/cases/{name}"
            if "time_ms" not in g:
                raise ValueError(f"{where}/time_ms missing")
            cr = CaseResult(case=name, time_ms=_array(g, "time_ms", where))
            for d in _DICTS:
                if d in g:
                    if not isinstance(g[d], h5py.Group):
                        raise ValueError(f"{where}/{d}: expected a group of datasets, found a dataset")
                    setattr(cr, d, {k: _array(g[d], k, f"{where}/{d}") for k in g[d]})
            for ds, _ in _SERIES:
                if ds in g:
                    setattr(cr, ds, _array(g, ds, where))
            if "vehicle" in g:
                if "x_mm" in g["vehicle"]:
                    cr.vehicle_x_mm = _array(g["vehicle"], "x_mm", f"{where}/vehicle")
                if "vx" in g["vehicle"]:
                    cr.vehicle_vx = _array(g["vehicle"], "vx", f"{where}/vehicle")
            for field, attr in _FLOAT_ATTRS.items():
                if attr in g.attrs:
                    try:
                        setattr(cr, field, float(g.attrs[attr]))
                    except (TypeError, ValueError):
                        raise ValueError(
                            f"{where}: attribute {attr} = {g.attrs[attr]!r} is not a number"
                        ) from None
            if "hivel" in g.attrs and cr.hivel is None:
                cr.hivel = _number(g.attrs["hivel"], f"{where}: attribute hivel")
            cr.status = _str(g.attrs.get("status", "ok"))
            cr.message = _str(g.attrs.get("message", ""))
            cr.time_base = _str(g.attrs.get("time_base", "c"))
            if cr.time_base not in ("c", "raw"):
                raise ValueError(f"{where}: attribute time_base = '{cr.time_base}', expected 'c' or 'raw'")
            cr.provenance = {k[11:]: _str(v) for k, v in g.attrs.items() if k.startswith("provenance.")}
            cr.source_interval_ms = {
                k[19:]: _number(v, f"{where}: attribute {k}")
                for k, v in g.attrs.items()
                if k.startswith("source_interval_ms.")
            }
            rs.cases[name] = cr
    return rs
