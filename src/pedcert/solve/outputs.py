"""KernelHistory -> LS-DYNA ASCII ``nodout``, ``rcforc``, ``glstat``, ``matsum`` and ``solve.h5``.

The ASCII files are written with the writers of :mod:`pedcert.results.lsdyna` (the layout its
readers parse, so ``pedcert check --from lsdyna`` reads pedcert's outputs as it reads LS-DYNA's).
``solve.h5`` holds the same arrays at full precision plus every raw kernel channel.

What each file holds (units of the deck, mm-ms-kg):

* nodout: the history nodes, then the *CONSTRAINED_INTERPOLATION sensors under their dependent
  node ids; disp = x - x0. The ``time step`` column is the sample number (the kernel does not
  record cycle numbers per sample).
* rcforc: per contact, ``slave`` = the force on the SSID side, ``master`` = minus it (the
  kernel's penalty pairs are equal and opposite); then per *CONTACT_FORCE_TRANSDUCER_PENALTY the
  force the measured contacts put on its slave parts, ``master`` = minus it; mass column 0 (not
  recorded).
* glstat: kinetic, internal (springs and joints included, as the kernel sums them), hourglass,
  sliding interface (contact), system damping energy, external work (gravity and rigid walls),
  total energy, energy ratio = total / (initial total + external work), time step, added mass.
* matsum: per part internal and hourglass energy; rigid-body velocity for rigid parts (0 for
  deformable ones, as LS-DYNA prints); kinetic energy and momenta are not recorded per part by
  the kernel and are written as overflow fields (NaN), never as invented zeros; +mass is the
  added mass: 0 without mass scaling, NaN with it (not recorded per part).

A run that did not finish (unstable, error, interrupted by Ctrl-C) writes what it computed, marked
partial: the title line of every ASCII file reads ``pedcert solve PARTIAL (<status> at t = ...)``
and solve.h5 has ``status`` and ``partial = True``. Every file is written under a temporary name
and renamed when all are written (:mod:`pedcert.staging`); a write that fails or is interrupted
leaves none of them, and an earlier run's files are renamed ``*.stale``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pedcert.fe.model import FEModel
from pedcert.fe.simulate import KernelHistory
from pedcert.results.lsdyna.glstat import Glstat, write_glstat
from pedcert.results.lsdyna.matsum import Matsum, write_matsum
from pedcert.results.lsdyna.nodout import Nodout, write_nodout
from pedcert.results.lsdyna.rcforc import Rcforc, write_rcforc
from pedcert.solve.compile import CompileReport
from pedcert.staging import Staged, mark_stale

TITLE = "pedcert solve"
OUTPUT_NAMES = ("nodout", "rcforc", "glstat", "matsum", "solve.h5")


def title_of(h: KernelHistory) -> str:
    """The ASCII files' title: a partial history says so on line 1 of every file."""
    if h.status == "finished":
        return TITLE
    return f"{TITLE} PARTIAL ({h.status} at t = {h.end_time:.6g} ms)"


VERSION = "pedcert kernel"

_GLSTAT = (
    ("kinetic_energy", "energy_kinetic"),
    ("internal_energy", "energy_internal"),
    ("hourglass_energy", "energy_hourglass"),
    ("system_damping_energy", "energy_damping"),
    ("sliding_interface_energy", "energy_contact"),
    ("external_work", "energy_external_work"),
    ("total_energy", "energy_total"),
    ("time_step", "timestep"),
    ("added_mass", "added_mass"),
)


def build_nodout(h: KernelHistory, model: FEModel, rep: CompileReport) -> Nodout:
    x0n = np.asarray(model.nodes, float)
    parts_x, parts_v, parts_a, x0 = [h.node_x], [h.node_v], [h.node_a], [x0n[model.history_nodes]]
    if model.sensors:
        parts_x += [h.sensor_x]
        parts_v += [h.sensor_v]
        parts_a += [h.sensor_a]
        w0 = []
        for s in model.sensors:
            w = np.asarray(s.weights if s.weights is not None else np.ones(len(s.nodes)), float)
            w0.append((w[:, None] * x0n[list(s.nodes)]).sum(axis=0) / w.sum())
        x0.append(np.asarray(w0))
    ns = len(h.time)
    coor = np.concatenate([np.asarray(p).reshape(ns, -1, 3) for p in parts_x], axis=1)
    vel = np.concatenate([np.asarray(p).reshape(ns, -1, 3) for p in parts_v], axis=1)
    acc = np.concatenate([np.asarray(p).reshape(ns, -1, 3) for p in parts_a], axis=1)
    ref = np.concatenate([np.asarray(p).reshape(-1, 3) for p in x0], axis=0)
    ids = np.asarray(rep.history_ids + rep.sensor_ids, np.int64)
    legend = {}
    for s, nid in zip(model.sensors, rep.sensor_ids, strict=True):
        legend[int(nid)] = s.name
    return Nodout(
        ids=ids,
        time=np.asarray(h.time, float),
        cycle=np.arange(ns),
        disp=coor - ref[None],
        vel=vel,
        acc=acc,
        coor=coor,
        title=title_of(h),
        version=VERSION,
        legend=legend,
    )


def build_rcforc(h: KernelHistory, rep: CompileReport, headings: dict[int, str]) -> Rcforc:
    entries = [
        (cid, f"contact_{name}_") for cid, name in zip(rep.contact_ids, rep.contact_names, strict=True)
    ]
    entries += [
        (cid, f"force_{name}_") for cid, name in zip(rep.transducer_ids, rep.transducer_names, strict=True)
    ]
    ns, m = len(h.time), len(entries)
    force = np.zeros((ns, 2 * m, 3))
    ids, sides = [], []
    for k, (cid, prefix) in enumerate(entries):
        f = np.column_stack([h.channels[f"{prefix}{a}"] for a in ("fx", "fy", "fz")])
        force[:, 2 * k] = f
        force[:, 2 * k + 1] = -f
        ids += [cid, cid]
        sides += ["slave", "master"]
    return Rcforc(
        ids=np.asarray(ids, np.int64),
        sides=sides,
        time=np.asarray(h.time, float),
        force=force,
        mass=np.zeros((ns, 2 * m)),
        title=title_of(h),
        version=VERSION,
        legend={int(k): v for k, v in headings.items() if v},
    )


def build_glstat(h: KernelHistory, model: FEModel) -> Glstat:
    ch = {key: np.asarray(h.channels[src], float) for key, src in _GLSTAT if src in h.channels}
    total, work = ch.get("total_energy"), ch.get("external_work")
    if total is not None and work is not None:
        den = total[0] + work
        with np.errstate(divide="ignore", invalid="ignore"):
            ch["energy_ratio"] = np.where(den != 0, total / den, np.nan)
    ns = len(h.time)
    ch["number_of_nodes"] = np.full(ns, float(model.n_nodes))
    return Glstat(
        time=np.asarray(h.time, float), channels=ch, cycle=np.arange(ns), title=title_of(h), version=VERSION
    )


def build_matsum(h: KernelHistory, rep: CompileReport) -> Matsum:
    ns, npart = len(h.time), len(rep.part_ids)
    ch = {
        k: np.zeros((ns, npart))
        for k in (
            "internal_energy",
            "hourglass_energy",
            "x_rbvelocity",
            "y_rbvelocity",
            "z_rbvelocity",
            "mass",
        )
    }
    for k in ("kinetic_energy", "x_momentum", "y_momentum", "z_momentum"):
        ch[k] = np.full((ns, npart), np.nan)
    if rep.mass_scaling:
        ch["mass"][:] = np.nan
    body_of = {pid: b for b, pids in enumerate(rep.body_parts) for pid in pids}
    for row, pid in enumerate(rep.part_ids):
        for key, suffix in (("internal_energy", "internal"), ("hourglass_energy", "hourglass")):
            name = f"part_{row}_{suffix}"
            if name in h.channels:
                ch[key][:, row] = h.channels[name]
        if pid in body_of:
            for a in "xyz":
                ch[f"{a}_rbvelocity"][:, row] = h.channels[f"rigid_{body_of[pid]}_v{a}"]
    return Matsum(
        ids=np.asarray(rep.part_ids, np.int64),
        time=np.asarray(h.time, float),
        channels=ch,
        title=title_of(h),
        version=VERSION,
    )


def write_outputs(
    out_dir: Path,
    h: KernelHistory,
    model: FEModel,
    rep: CompileReport,
    headings: dict[int, str] | None = None,
) -> list[Path]:
    """Write the requested ASCII files (rep.outputs) and solve.h5; returns the paths written.

    All or nothing: on any exception (KeyboardInterrupt included) the temporary files are removed
    and the earlier files of these names are renamed ``*.stale``."""
    out_dir = Path(out_dir)
    try:
        with Staged() as staged:
            written = _write_staged(staged, out_dir, h, model, rep, headings)
            staged.commit()
    except BaseException:
        mark_stale(out_dir / n for n in OUTPUT_NAMES)
        raise
    mark_stale(out_dir / n for n in OUTPUT_NAMES if out_dir / n not in written)
    return written


def _write_staged(staged: Staged, out_dir: Path, h, model, rep, headings) -> list[Path]:
    import h5py

    data = {
        "nodout": build_nodout(h, model, rep),
        "rcforc": build_rcforc(h, rep, headings or {}),
        "glstat": build_glstat(h, model),
        "matsum": build_matsum(h, rep),
    }
    writers = {"nodout": write_nodout, "rcforc": write_rcforc, "glstat": write_glstat, "matsum": write_matsum}
    written = []
    for name in ("nodout", "rcforc", "glstat", "matsum"):
        if name in rep.outputs:
            if name == "nodout" and not len(data[name].ids):
                continue
            if name == "rcforc" and not rep.contact_ids:
                continue
            p = out_dir / name
            writers[name](staged.path(p), data[name])
            written.append(p)
    h5 = out_dir / "solve.h5"
    with h5py.File(staged.path(h5), "w") as f:
        f.attrs["status"] = h.status
        f.attrs["partial"] = h.status != "finished"
        f.attrs["message"] = h.message
        f.attrs["steps"] = h.steps
        f.attrs["end_time"] = h.end_time
        f.attrs["units"] = "mm ms kg kN GPa J"
        f.create_dataset("time", data=np.asarray(h.time, float))
        g = f.create_group("channels")
        for k in sorted(h.channels):
            g.create_dataset(k, data=np.asarray(h.channels[k], float))
        n = data["nodout"]
        g = f.create_group("nodout")
        for k in ("ids", "time", "cycle", "disp", "vel", "acc", "coor"):
            g.create_dataset(k, data=getattr(n, k))
        r = data["rcforc"]
        g = f.create_group("rcforc")
        g.create_dataset("ids", data=r.ids)
        g.create_dataset("sides", data=np.array(r.sides, dtype="S6"))
        for k in ("time", "force", "mass"):
            g.create_dataset(k, data=getattr(r, k))
        for name in ("glstat", "matsum"):
            obj = data[name]
            g = f.create_group(name)
            g.create_dataset("time", data=obj.time)
            if name == "matsum":
                g.create_dataset("ids", data=obj.ids)
            cg = g.create_group("channels")
            for k in sorted(obj.channels):
                cg.create_dataset(k, data=obj.channels[k])
    written.append(h5)
    return written
