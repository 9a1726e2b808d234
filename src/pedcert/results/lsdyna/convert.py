"""LS-DYNA run directories -> a pedcert ResultSet (``pedcert check --from lsdyna``).

For each load case: read nodout + rcforc (+ glstat, matsum, sleout) from ASCII files or a
binout, pick the mapped entities, convert the deck's units to mm/ms/kg, check that the
magnitudes are plausible and the files share one time base, put every signal on the 0.1 ms
grid (thesis 4.1.5), express sensor x in the moving vehicle frame, and record where each
number came from (file names, SHA-256, resampling, dropped states). Time stays solver time
(``time_base = "raw"``); the checks find C from the forces and shift.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from pedcert.results.case import CaseResult, ResultSet
from pedcert.results.errors import ResultsInputError
from pedcert.results.lsdyna.mapping import Mapping, case_in_name, case_names, load_mapping
from pedcert.units import acc_to_g

#: Output interval of the harmonised outputs, ms (thesis 4.1.5: "every 0.1 ms").
GRID_MS = 0.1
#: pedcert choices, not published values: a sample within this share of the interval of a grid
#: point is taken as that grid point (LS-DYNA writes at the first step past the output time).
SNAP_SHARE = 0.02
#: A standing pedestrian's head centre lies between 0.3 m and 3 m above the ground.
HEAD_Z_RANGE_MM = (300.0, 3000.0)
#: Initial vehicle speed may differ from the case speed by this share before it is an error.
SPEED_TOLERANCE = 0.10
#: End times of the files of one run may differ by this factor (a dropped state) at most.
END_TIME_RATIO = 1.5
#: Mapping files found next to the results without --map; lsdyna_mapping.toml is the name
#: `pedcert run` writes into its deck folder.
MAP_NAMES = ("pedcert-map.toml", "pedcert_map.toml", "map.toml", "lsdyna_mapping.toml")
ASCII_NAMES = ("nodout", "rcforc", "glstat", "matsum", "sleout")


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


# --- locating runs ------------------------------------------------------------------------


def _is_run_dir(p: Path) -> bool:
    return p.is_dir() and ((p / "nodout").is_file() or any(p.glob("binout*")))


def _find_map(path: Path) -> Path:
    base = path if path.is_dir() else path.parent
    for name in MAP_NAMES:
        if (base / name).is_file():
            return base / name
    raise ResultsInputError(
        path, "no mapping file: pass --map MAP.toml (`pedcert map template` writes a commented example)"
    )


def locate_runs(path: Path, mapping: Mapping, case: str | None) -> list[tuple[str, Path]]:
    """(load case, run directory) pairs for a run directory or a folder of run directories."""
    names = case_names()
    if case is not None and case not in names:
        raise ResultsInputError(None, f"--case {case}: expected one of {', '.join(names)}")
    if path.is_file():
        path = path.parent
    if _is_run_dir(path):
        name = case or mapping.case or case_in_name(path.name)
        if name is None:
            raise ResultsInputError(
                path,
                "cannot tell which load case this run is: pass --case, set `case` in the mapping, "
                "or name the directory after the case (e.g. FCR40)",
            )
        return [(name, path)]
    if not path.is_dir():
        raise ResultsInputError(path, "does not exist")
    runs: dict[str, Path] = {}
    if mapping.cases:
        for name, sub in mapping.cases.items():
            run = path / sub
            if not _is_run_dir(run):
                raise ResultsInputError(
                    mapping.path,
                    f"[cases] {name} = {sub!r}: {run} is not a run directory (no nodout or binout)",
                )
            runs[name] = run
    else:
        for sub in sorted(p for p in path.iterdir() if _is_run_dir(p)):
            name = case_in_name(sub.name)
            if name is None:
                continue
            if name in runs:
                raise ResultsInputError(
                    path, f"two run directories for {name}: {runs[name].name} and {sub.name}"
                )
            runs[name] = sub
    if case is not None:
        if case not in runs:
            raise ResultsInputError(path, f"no run directory for load case {case}")
        runs = {case: runs[case]}
    if not runs:
        raise ResultsInputError(
            path,
            "no run directory found: expected nodout/binout here, or subdirectories named after the "
            "load cases (FCR30 ... SUV50) or listed in the mapping's [cases]",
        )
    return [(n, runs[n]) for n in names if n in runs]


def _read_run(run: Path, mapping: Mapping) -> tuple[dict[str, object], str]:
    from pedcert.results.lsdyna.binout import binout_files, read_binout
    from pedcert.results.lsdyna.glstat import read_glstat
    from pedcert.results.lsdyna.matsum import read_matsum
    from pedcert.results.lsdyna.nodout import read_nodout
    from pedcert.results.lsdyna.rcforc import read_rcforc
    from pedcert.results.lsdyna.sleout import read_sleout

    ascii_ok = (run / "nodout").is_file() and (run / "rcforc").is_file()
    use_binout = mapping.source == "binout" or (
        mapping.source == "auto" and not ascii_ok and bool(binout_files(run))
    )
    if use_binout:
        data = read_binout(run)
        kind = "binout"
    else:
        readers = {
            "nodout": read_nodout,
            "rcforc": read_rcforc,
            "glstat": read_glstat,
            "matsum": read_matsum,
            "sleout": read_sleout,
        }
        data = {name: fn(run / name) for name, fn in readers.items() if (run / name).is_file()}
        kind = "ascii"
    for need in ("nodout", "rcforc"):
        if need not in data:
            where = "binout" if use_binout else need
            raise ResultsInputError(run / where, f"missing: the run has no {need} output ({kind})")
    return data, kind


# --- resampling and checks ----------------------------------------------------------------


def _grid(t_start: float, t_end: float) -> np.ndarray:
    k0 = int(np.ceil(t_start / GRID_MS - SNAP_SHARE))
    k1 = int(np.floor(t_end / GRID_MS + SNAP_SHARE))
    return np.round(np.arange(k0, k1 + 1) * GRID_MS, 10)


def _on_grid(t: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """values (ns, ...) at times t -> (len(grid), ...): the sample at a grid point where one
    lies within SNAP_SHARE of the interval, else linear interpolation."""
    idx = np.clip(np.searchsorted(t, grid), 1, len(t) - 1) if len(t) > 1 else np.zeros(len(grid), int)
    near = np.where(np.abs(t[idx - 1] - grid) < np.abs(t[idx] - grid), idx - 1, idx) if len(t) > 1 else idx
    snapped = np.abs(t[near] - grid) <= SNAP_SHARE * GRID_MS
    flat = values.reshape(len(t), -1)
    out = np.empty((len(grid), flat.shape[1]))
    out[snapped] = flat[near[snapped]]
    if (~snapped).any():
        for c in range(flat.shape[1]):
            out[~snapped, c] = np.interp(grid[~snapped], t, flat[:, c])
    return out.reshape((len(grid), *values.shape[1:]))


def _resample_note(name: str, t: np.ndarray, grid: np.ndarray) -> str:
    dt = float(np.median(np.diff(t))) if len(t) > 1 else float("nan")
    idx = np.clip(np.searchsorted(t, grid), 0, len(t) - 1)
    off = np.minimum(np.abs(t[idx] - grid), np.abs(t[np.maximum(idx - 1, 0)] - grid))
    if np.all(off <= SNAP_SHARE * GRID_MS):
        return (
            f"{name}: output every {dt:.4g} ms, samples taken at the {GRID_MS} ms grid "
            f"(max offset {off.max():.2g} ms)"
        )
    return f"{name}: output every {dt:.4g} ms, linearly interpolated to the {GRID_MS} ms grid"


def _check_time_bases(times: dict[str, np.ndarray], files: dict[str, Path]) -> None:
    for name, t in times.items():
        if len(t) > 1 and np.any(np.diff(t) <= 0):
            k = int(np.flatnonzero(np.diff(t) <= 0)[0])
            raise ResultsInputError(files[name], f"time does not increase after state {k + 1} (t={t[k]:g})")
    ends = {n: float(t[-1]) for n, t in times.items()}
    lo, hi = min(ends, key=ends.get), max(ends, key=ends.get)
    if ends[lo] <= 0 or ends[hi] / ends[lo] > END_TIME_RATIO:
        raise ResultsInputError(
            files[lo],
            f"inconsistent time bases between files: {hi} ends at {ends[hi]:g} ms but {lo} at "
            f"{ends[lo]:g} ms (units? a file from another run?)",
        )


def _flag_error(data, ids, what: str):
    """A mapped channel read as NaN: name the file, line and field."""
    for f in data.flags:
        if f.entity is None or int(f.entity) in ids:
            raise ResultsInputError(data.path, f"{what}: {f.describe()}")
    raise ResultsInputError(data.path, f"{what}: a mapped value is not a number")


def _sensor_series(nod, mapping: Mapping, name: str, map_path: Path):
    sm = mapping.sensors[name]
    rows = []
    for nid in sm.nodes:
        hit = np.flatnonzero(nod.ids == nid)
        if hit.size == 0:
            shown = ", ".join(str(i) for i in nod.ids[:8]) + (" ..." if nod.ids.size > 8 else "")
            raise ResultsInputError(
                nod.path,
                f"node {nid} (sensor {name} in {map_path.name}) is not in nodout; it has {nod.ids.size} "
                f"node(s): {shown}",
            )
        rows.append(int(hit[0]))
    w = np.asarray(sm.weights)[None, :, None] / sum(sm.weights)
    out = {attr: (getattr(nod, attr)[:, rows, :] * w).sum(axis=1) for attr in ("coor", "disp", "vel", "acc")}
    if any(np.isnan(v).any() for v in out.values()):
        _flag_error(nod, set(sm.nodes), f"sensor {name}")
    return out


def _force_series(rc, mapping: Mapping, group: str, map_path: Path) -> np.ndarray:
    fg = mapping.forces[group]
    vecs = []
    for term in fg.terms:
        try:
            k = rc.index(term.interface, term.side)
        except KeyError:
            have = ", ".join(f"{i} {s}" for i, s in zip(rc.ids, rc.sides, strict=True))
            raise ResultsInputError(
                rc.path,
                f"contact {term.interface} {term.side} side (force group {group} in {map_path.name}) is "
                f"not in rcforc; it has: {have}",
            ) from None
        vecs.append(term.sign * rc.force[:, k, :])
    vecs = np.stack(vecs)
    if np.isnan(vecs).any():
        _flag_error(rc, {t.interface for t in fg.terms}, f"force group {group}")
    if fg.combine == "vector":
        return np.linalg.norm(vecs.sum(axis=0), axis=1)
    return np.linalg.norm(vecs, axis=2).sum(axis=0)


def _check_head_height(nod, hc_z0_mm: float, mapping: Mapping) -> None:
    lo, hi = HEAD_Z_RANGE_MM
    if lo <= hc_z0_mm <= hi:
        return
    units = mapping.units.name
    if lo <= hc_z0_mm * 1e3 <= hi:
        guess = (
            'looks like metres: set units = "m-s-kg" in the mapping'
            if units != "m-s-kg"
            else "looks like metres"
        )
    elif lo <= hc_z0_mm * 1e-3 <= hi:
        guess = "looks like the data are in mm although the mapping says m-s-kg"
    else:
        guess = "wrong node for HC, or z is not up from the ground?"
    raise ResultsInputError(
        nod.path,
        f"head centre HC starts at z = {hc_z0_mm:g} mm (read as {units}); a standing pedestrian's head lies "
        f"between {lo:g} and {hi:g} mm: {guess}",
    )


def _check_speed(path: Path, vx0: float, case: str, units: str) -> None:
    from pedcert.loadcase.cases import all_cases

    expected = next(c.speed for c in all_cases() if c.name == case)
    ratio = abs(vx0) / expected
    if abs(ratio - 1.0) <= SPEED_TOLERANCE:
        return
    hint = "units?" if (ratio > 100 or ratio < 0.01) else "wrong case, or wrong vehicle node?"
    raise ResultsInputError(
        path,
        f"vehicle x velocity at the start is {vx0:g} m/s (read as {units}), but {case} runs at "
        f"{expected:.4g} m/s: {hint}",
    )


# --- one case -----------------------------------------------------------------------------


def read_case(run: Path, mapping: Mapping, case: str) -> CaseResult:
    """One load case from one run directory."""
    data, kind = _read_run(run, mapping)
    u = mapping.units
    nod, rc = data["nodout"], data["rcforc"]
    gl, ms, sl = data.get("glstat"), data.get("matsum"), data.get("sleout")
    notes = [n for d in data.values() for n in d.notes]

    files = {name: d.path for name, d in data.items()}
    times = {name: np.asarray(d.time, dtype=float) * u.time for name, d in data.items()}
    sensors_raw = {name: _sensor_series(nod, mapping, name, mapping.path) for name in mapping.sensors}
    forces_raw = {g: _force_series(rc, mapping, g, mapping.path) * u.force for g in mapping.forces}

    # vehicle reference: x displacement (mm) and x velocity (m/s) in file time
    if mapping.vehicle_node is not None:
        if not np.any(nod.ids == mapping.vehicle_node):
            raise ResultsInputError(
                nod.path,
                f"node {mapping.vehicle_node} ([vehicle] node in {mapping.path.name}) is not in nodout",
            )
        k = nod.index(mapping.vehicle_node)
        veh_t = times["nodout"]
        veh_dx = nod.disp[:, k, 0] * u.length
        veh_vx = nod.vel[:, k, 0] * u.velocity
        veh_src = "nodout"
    else:
        if ms is None:
            raise ResultsInputError(
                run / "matsum", "missing: [vehicle] part needs matsum (x-rbv of the part)"
            )
        try:
            k = ms.index(mapping.vehicle_part)
        except KeyError:
            raise ResultsInputError(
                ms.path,
                f"part {mapping.vehicle_part} ([vehicle] part in {mapping.path.name}) is not in matsum",
            ) from None
        veh_t = times["matsum"]
        veh_vx = ms.channels["x_rbvelocity"][:, k] * u.velocity
        # displacement as the trapezoidal integral of the rigid-body velocity (exact for constant
        # or linearly varying velocity between samples)
        veh_dx = np.concatenate([[0.0], np.cumsum(0.5 * (veh_vx[1:] + veh_vx[:-1]) * np.diff(veh_t))])
        veh_src = "matsum"
    if np.isnan(veh_dx).any() or np.isnan(veh_vx).any():
        _flag_error(
            nod if veh_src == "nodout" else ms, {mapping.vehicle_node or mapping.vehicle_part}, "vehicle"
        )

    # plausibility from magnitudes, before anything is resampled
    _check_head_height(nod, float(sensors_raw["HC"]["coor"][0, 2] * u.length), mapping)
    _check_speed(files[veh_src], float(veh_vx[0]), case, u.name)
    _check_time_bases(times, files)

    grid = _grid(max(float(t[0]) for t in times.values()), min(float(t[-1]) for t in times.values()))
    if grid.size < 2:
        raise ResultsInputError(run, "the files share less than two samples of the 0.1 ms grid")
    notes += [_resample_note(name, t, grid) for name, t in times.items()]

    t_nod = times["nodout"]
    veh_dx_g = _on_grid(veh_t, veh_dx, grid)
    veh_vx_g = _on_grid(veh_t, veh_vx, grid)
    sensors, head = {}, {}
    for name, s in sensors_raw.items():
        pos = _on_grid(t_nod, s["coor"] * u.length, grid)
        pos[:, 0] -= veh_dx_g  # moving vehicle frame: sensor x minus vehicle x displacement
        sensors[name] = pos
    hc = sensors_raw["HC"]
    acc = _on_grid(t_nod, hc["acc"] * u.acceleration, grid)
    vel = _on_grid(t_nod, hc["vel"] * u.velocity, grid)
    head["acc_res"] = acc_to_g(np.linalg.norm(acc, axis=1))
    head["acc_z"] = acc_to_g(acc[:, 2])
    head["vel_res"] = np.linalg.norm(vel, axis=1)
    rel = vel.copy()
    rel[:, 0] -= veh_vx_g
    head["vel_rel_res"] = np.linalg.norm(rel, axis=1)
    forces = {g: _on_grid(times["rcforc"], f, grid) for g, f in forces_raw.items()}

    energy: dict[str, np.ndarray] = {}
    added_mass = timestep = None
    if gl is not None:
        for ours, theirs in (
            ("kinetic", "kinetic_energy"),
            ("internal", "internal_energy"),
            ("hourglass", "hourglass_energy"),
            ("contact", "sliding_interface_energy"),
            ("external_work", "external_work"),
            ("total", "total_energy"),
        ):
            if theirs in gl.channels:
                energy[ours] = _on_grid(times["glstat"], gl.channels[theirs] * u.energy, grid)
            else:
                notes.append(f"glstat: no {theirs.replace('_', ' ')}")
        if "time_step" in gl.channels:
            timestep = _on_grid(times["glstat"], gl.channels["time_step"] * u.time, grid)
        if mapping.added_mass == "glstat":
            if "added_mass" in gl.channels:
                added_mass = _on_grid(times["glstat"], gl.channels["added_mass"] * u.mass, grid)
            else:
                notes.append("glstat: no added mass line (no mass scaling written); added mass not available")
    else:
        notes.append("no glstat: energies, time step and added mass not available")
    if mapping.contact_energy == "sleout":
        if sl is None:
            raise ResultsInputError(run / "sleout", 'missing: [energy] contact = "sleout" needs sleout')
        energy["contact"] = _on_grid(times["sleout"], sl.totals["total_energy"] * u.energy, grid)
    if mapping.hbm_parts:
        if ms is None:
            raise ResultsInputError(run / "matsum", "missing: [energy] hbm_parts needs matsum")
        cols = []
        for pid in mapping.hbm_parts:
            try:
                cols.append(ms.index(pid))
            except KeyError:
                raise ResultsInputError(
                    ms.path, f"part {pid} ([energy] hbm_parts in {mapping.path.name}) is not in matsum"
                ) from None
        for ours, theirs in (
            ("kinetic", "kinetic_energy"),
            ("internal", "internal_energy"),
            ("hourglass", "hourglass_energy"),
        ):
            if theirs in ms.channels:
                energy[f"hbm_{ours}"] = _on_grid(
                    times["matsum"], ms.channels[theirs][:, cols].sum(axis=1) * u.energy, grid
                )
        if mapping.added_mass == "matsum":
            if "mass" not in ms.channels:
                raise ResultsInputError(ms.path, 'no +mass column: [added_mass] source = "matsum" needs it')
            added_mass = _on_grid(times["matsum"], ms.channels["mass"][:, cols].sum(axis=1) * u.mass, grid)

    if mapping.model_mass_kg is None:
        notes.append("no [added_mass] model_mass_kg in the mapping: the added-mass share cannot be formed")

    provenance = {
        "solver": "LS-DYNA",
        "format": kind,
        "run_dir": str(run),
        "units": u.name,
        "mapping": str(mapping.path),
        "mapping_sha256": sha256(mapping.path),
        "vehicle_reference": f"{veh_src} {'node' if veh_src == 'nodout' else 'part'} "
        f"{mapping.vehicle_node or mapping.vehicle_part}",
    }
    used = sorted({p for p in files.values() if p is not None})
    for p in used:
        provenance[f"file:{p.name}"] = sha256(p)
    provenance["notes"] = "; ".join(notes)
    overflow = [f"{d.path.name} {f.describe()}" for d in data.values() for f in d.flags]
    if overflow:
        provenance["overflow_unmapped"] = "; ".join(overflow[:20]) + (" ..." if len(overflow) > 20 else "")

    result = CaseResult(
        case=case,
        time_ms=grid,
        sensors=sensors,
        forces=forces,
        head=head,
        energy=energy,
        added_mass_kg=added_mass,
        timestep_ms=timestep,
        vehicle_x_mm=veh_dx_g,
        vehicle_vx=veh_vx_g,
        model_mass_kg=mapping.model_mass_kg,
        provenance=provenance,
        time_base="raw",
        source_interval_ms={name: float(np.median(np.diff(t))) for name, t in times.items() if len(t) > 1},
    )
    return result


def read_lsdyna_results(path: Path, map_file: Path | None, case: str | None) -> ResultSet:
    """LS-DYNA results (a run directory, or a folder of run directories) as a ResultSet.

    Raises ResultsInputError (file + what is wrong) on any input the checks cannot trust.
    """
    path = Path(path)
    if not path.exists():
        raise ResultsInputError(path, "does not exist")
    map_path = Path(map_file) if map_file is not None else _find_map(path)
    mapping = load_mapping(map_path)
    runs = locate_runs(path, mapping, case)
    rs = ResultSet(
        meta={
            "producer": "LS-DYNA",
            "reader": "pedcert.results.lsdyna",
            "source": str(path),
            "mapping": str(map_path),
            "mapping_sha256": sha256(map_path),
            "units": mapping.units.name,
        }
    )
    for name, run in runs:
        cr = read_case(run, mapping, name)
        rs.cases[name] = cr
        # the set's metadata is what a dossier lists: every source file with its SHA-256, and the notes
        for key, value in cr.provenance.items():
            if key.startswith("file:"):
                rs.meta[f"{name} {key[5:]} sha256"] = value
        rs.meta[f"{name} format"] = f"{cr.provenance['format']} in {run}"
        if cr.provenance.get("notes"):
            rs.meta[f"{name} notes"] = cr.provenance["notes"]
    return rs
