"""`pedcert gv`: the four generic vehicles (list, show, export, impactor)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from pedcert.commands._io import write_or_exit
from pedcert.commands._options import OptionError, finite_in, threads_ok, writable_dir

app = typer.Typer(help="Generic vehicles FCR, MPV, RDS, SUV (thesis appendix B).", no_args_is_help=True)

EXIT_BAD_INPUT, EXIT_CASE_FAILED = 2, 3

#: gv export and gv impactor: the wrapping walls' rows (pedcert.vehicles.mesh.resolve_wall_rows).
WallRowsOption = Annotated[
    bool | None,
    typer.Option(
        "--wall-rows/--one-row-walls",
        help="Wrapping walls in ceil(OF/h) rows (so they can buckle) or one row (default: assumptions).",
    ),
]


def _shape(name: str) -> str:
    from pedcert.vehicles import SHAPES

    shape = name.strip().upper()
    if shape not in SHAPES:
        typer.echo(f"error: unknown vehicle '{name}'; expected one of {', '.join(SHAPES)}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    return shape


def _checked(check, *args):
    """Run an option check; its OptionError is one line and exit 2."""
    try:
        return check(*args)
    except OptionError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None


def _plot_format(plot: Path | None) -> None:
    """The figure format from the suffix, refused before the geometry is built."""
    if plot is None:
        return
    from matplotlib.figure import Figure

    known = Figure().canvas.get_supported_filetypes()
    fmt = plot.suffix.lower().lstrip(".")
    if fmt not in known:
        typer.echo(
            f"error: --plot {plot}: format '{fmt}' is not supported "
            f"(expected one of {', '.join(sorted(known))})",
            err=True,
        )
        raise typer.Exit(EXIT_BAD_INPUT)


def _element_size(value: float | None) -> float | None:
    if value is not None and not 2.0 <= value <= 200.0:
        typer.echo(f"error: --element-size {value} mm outside [2, 200] mm", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    return value


@app.command("list")
def list_() -> None:
    """The generic vehicles with their table B-1 main dimensions."""
    from pedcert.vehicles.tables import load_b1

    b1 = load_b1()
    typer.echo(
        f"{'name':5s} {'mass kg':>8s} {'bleh':>7s} {'LBRH':>7s} {'UBRH':>7s} {'LSRH':>7s} "
        f"{'bmplead':>8s} {'bonnet':>7s} {'width':>7s}   (table B-1, mm)"
    )
    for s, d in b1.items():
        typer.echo(
            f"{s:5s} {d.m:8.1f} {d.bleh:7.2f} {d.LBRH:7.2f} {d.UBRH:7.2f} {d.LSRH:7.2f} "
            f"{d.bmplead:8.2f} {d.A4Bx:7.1f} {d.width:8.3f}"
        )


@app.command("show")
def show(
    name: Annotated[str, typer.Argument(help="FCR, MPV, RDS or SUV.")],
    plot: Annotated[
        Path | None, typer.Option("--plot", help="Write a figure (PNG) of geometry and mesh.")
    ] = None,
    element_size: Annotated[
        float | None, typer.Option("--element-size", help="Mesh edge length, mm.")
    ] = None,
) -> None:
    """Key dimensions measured on the built geometry next to table B-1, mesh and mass summary."""
    from pedcert.vehicles.geometry import KEY_DEFINITIONS, build_geometry, compare_with_b1, foremost_x
    from pedcert.vehicles.materials import mass_budget, part_masses, stable_dt_estimates, vehicle_materials
    from pedcert.vehicles.mesh import build_mesh, mesh_quality
    from pedcert.vehicles.tables import load_b1

    shape = _shape(name)
    h = _element_size(element_size)
    _plot_format(plot)
    geo = build_geometry(shape)
    rows = compare_with_b1(geo, load_b1()[shape])
    typer.echo(f"{shape}: key dimensions, built geometry against table B-1 (mm)")
    typer.echo(f"  {'':8s} {'measured':>9s} {'table B-1':>9s} {'diff':>8s}   definition")
    for k, m, r, d in rows:
        typer.echo(f"  {k:8s} {m:9.2f} {r:9.2f} {d:+8.2f}   {KEY_DEFINITIONS[k]}")
    typer.echo(f"  foremost point of the contour: x = {foremost_x(geo):+.2f} mm (axis convention: 0)")
    mesh = build_mesh(shape, h, geo)
    q = mesh_quality(mesh)
    typer.echo(
        f"mesh h = {mesh.element_size:g} mm: {len(mesh.nodes)} nodes, {len(mesh.shells)} shells, "
        f"{len(mesh.hexes)} hexahedra, {len(mesh.parts)} parts; min hex Jacobian ratio "
        f"{q['hex_min_jacobian_ratio']:.3f}"
    )
    mats = vehicle_materials(shape, mesh)
    mb = mass_budget(mesh, mats)
    typer.echo(
        f"mass: table B-1 {mb['total_b1']:.1f} kg = deformable {mb['deformable']:.2f} + rigid layers "
        f"{mb['modelled'] - mb['deformable']:.2f} + skeleton {mb['skeleton']:.2f}"
    )
    masses = part_masses(mesh, mats)
    dts = stable_dt_estimates(mesh, mats)
    typer.echo(
        f"  {'pid':>3s} {'part':24s} {'kind':5s} {'material':18s} {'t mm':>6s} {'elements':>8s} "
        f"{'mass kg':>9s} {'dt est. us':>10s}"
    )
    for i, p in enumerate(mesh.parts):
        n = int((mesh.shell_part == i).sum() if p.kind == "shell" else (mesh.hexa_part == i).sum())
        mass = mb["skeleton"] if p.name == "skeleton" else masses[i]
        dt = f"{1000 * dts[p.name]:10.2f}" if p.name in dts else f"{'rigid':>10s}"
        typer.echo(
            f"  {p.pid:3d} {p.name:24s} {p.kind:5s} {p.material:18s} {p.thickness:6.2f} {n:8d} "
            f"{mass:9.3f} {dt}"
        )
    if plot is not None:
        from pedcert.vehicles.impactor import impactor_cases
        from pedcert.vehicles.plot import geometry_figure, save

        fig = geometry_figure(geo, rows, mesh, impactor_cases(shape, geo))
        write_or_exit(plot, lambda: save(fig, plot))
        typer.echo(f"figure: {plot}")


@app.command("export")
def export(
    name: Annotated[str, typer.Argument(help="FCR, MPV, RDS or SUV.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Keyword deck to write (.k).")],
    element_size: Annotated[
        float | None, typer.Option("--element-size", help="Mesh edge length, mm.")
    ] = None,
    speed: Annotated[
        float, typer.Option("--speed", help="Initial speed in +x, km/h (0: no *INITIAL_VELOCITY written).")
    ] = 0.0,
    foam_form: Annotated[int, typer.Option("--foam-form", help="Foam *SECTION_SOLID ELFORM, 1 or 2.")] = 1,
    sliver_ratio: Annotated[
        float,
        typer.Option("--sliver-ratio", help="Tie foam columns narrower than this x h to the body (0: off)."),
    ] = 0.5,
    layered: Annotated[
        bool,
        typer.Option("--layered", help="Keep the layered foam (default: one hexahedron through the depth)."),
    ] = False,
    free_slivers: Annotated[
        bool, typer.Option("--free-slivers", help="Sliver columns' nodes free (not tied to the body).")
    ] = False,
    wall_rows: WallRowsOption = None,
) -> None:
    """Write the vehicle as an LS-DYNA keyword deck: the model pedcert runs.

    Defaults are the run options of `pedcert run` and `gv impactor`: single-layer foam, foam ELFORM 1 with
    *HOURGLASS IHQ 4 (the kernel's FB stiffness form), sliver ratio 0.5 (*CONSTRAINED_EXTRA_NODES_SET), end
    stops at the compaction layer (SOFT 2, VDC 20), x-translation-only body (*MAT_RIGID CMO 1, CON1 5,
    CON2 7), table B-1 mass; ids 7001-7999, nodes and elements from 5,000,001 (README, generic vehicles).
    """
    shape = _shape(name)
    h = _element_size(element_size)
    if foam_form not in (1, 2):
        typer.echo(f"error: --foam-form {foam_form}: expected 1 or 2", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    _checked(finite_in, sliver_ratio, "--sliver-ratio", 0.0, 1.0)
    # TB 024 drives 30-50 km/h; a negative, non-finite or absurd speed writes a deck nobody can read.
    _checked(finite_in, speed, "--speed", 0.0, 200.0, "km/h")
    from pedcert.units import kph_to_mm_per_ms
    from pedcert.vehicles.export import write_deck

    summary = write_or_exit(
        output,
        lambda: write_deck(
            shape,
            output,
            h,
            speed=kph_to_mm_per_ms(speed),
            foam_single_layer=not layered,
            foam_form=foam_form,
            sliver_ratio=sliver_ratio or None,
            sliver_tie=not free_slivers,
            wall_rows=wall_rows,
        ),
    )
    typer.echo(summary)


@app.command("impactor")
def impactor(
    name: Annotated[str, typer.Argument(help="FCR, MPV, RDS or SUV.")],
    cases: Annotated[str, typer.Option("--cases", help="Table 5 cases, e.g. 1-8, 3 or 1,3,5.")] = "1-8",
    out: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path("gv_impactor"),
    element_size: Annotated[
        float | None, typer.Option("--element-size", help="Mesh edge length, mm.")
    ] = None,
    t_end: Annotated[float, typer.Option("--t-end", help="Simulated time per case, ms.")] = 40.0,
    sri: Annotated[
        bool, typer.Option("--sri", help="Selective-reduced foam hexahedra (thesis; ~4x slower).")
    ] = False,
    threads: Annotated[int, typer.Option("--threads", help="Kernel threads.")] = 1,
    write_decks: Annotated[
        Path | None,
        typer.Option(
            "--write-decks",
            help="Keep the decks that run: <NAME>_vehicle.k and <NAME>_case<k>.k (pedcert solve them).",
        ),
    ] = None,
    free_slivers: Annotated[
        bool,
        typer.Option(
            "--free-slivers", help="Sliver columns' nodes free (default: tied to the body, as in runs)."
        ),
    ] = False,
    wall_rows: WallRowsOption = None,
) -> None:
    """The rigid-cylinder load cases of table 5: set-up, run, force-deflection CSV and plot.

    Each case runs as a keyword deck (vehicle include + impactor, see README): written, read back and
    compiled as `pedcert solve` does, so `pedcert solve DIR/<NAME>_case<k>.k` gives the same result.
    Per case: <NAME>_case<k>_history.csv (the run's deflection and force), _fd.csv (loading and unloading
    on the 2.5 mm grid, unfiltered and CFC-filtered) and _fd.png; per vehicle <NAME>_impactor_fd.png
    and _summary.csv (`gv curves DIR` rebuilds the curves from the histories).
    Curve checks (thesis 2.5.2 shape): `drop kN` is the largest fall of the loading force before its peak
    (0: monotonic rise), `CFC kN` the same of the CFC-filtered force (assumptions [impactor]
    force_filter_cfc), `unl-ld kN` the largest amount unloading lies above loading (<= 0: below)."""
    from pedcert.vehicles.impactor import impactor_cases, missing_kernel_capabilities

    shape = _shape(name)
    h = _element_size(element_size)
    ids = _parse_cases(cases)
    from pedcert.vehicles.impactor_deck import DT_OUT

    # At least ten output samples (the force-deflection checks need a loading curve), at most 1 s.
    _checked(finite_in, t_end, "--t-end", 10 * DT_OUT, 1000.0, "ms")
    _checked(threads_ok, threads)
    _checked(writable_dir, out, "--out")
    if write_decks is not None:
        _checked(writable_dir, write_decks, "--write-decks")
    typer.echo(f"{shape}: impactor cases (table 5), positions on the built geometry")
    typer.echo(
        f"  {'id':>2s} {'region':12s} {'angle':>7s} {'direction (x, z)':>18s} "
        f"{'contact point (x, y, z) mm':>28s} {'initial CoG (x, y, z) mm':>28s}"
    )
    for c in impactor_cases(shape, ids=ids):
        typer.echo(
            f"  {c.id:2d} {c.region:12s} {c.angle_deg:7.2f} ({c.direction[0]:+.3f}, {c.direction[2]:+.3f})"
            f"   ({c.contact_point[0]:7.1f}, {c.contact_point[1]:6.1f}, {c.contact_point[2]:6.1f})"
            f"   ({c.cog0[0]:7.1f}, {c.cog0[1]:6.1f}, {c.cog0[2]:6.1f})"
        )
    missing = missing_kernel_capabilities()
    if missing:
        typer.echo(
            "error: cannot run the impactor cases: the kernel path lacks "
            + "; ".join(missing)
            + ". No results were written.",
            err=True,
        )
        raise typer.Exit(EXIT_CASE_FAILED)
    _run_impactor_cases(
        shape, ids, out, h, t_end, 2 if sri else 1, threads, write_decks, not free_slivers, wall_rows
    )


@app.command("curves")
def curves(
    folder: Annotated[
        Path, typer.Argument(help="Output folder of gv impactor (its <NAME>_case<k>_history.csv files).")
    ],
    cfc: Annotated[
        float | None,
        typer.Option(
            "--cfc", help="CFC class of the filtered force, Hz (default: assumptions force_filter_cfc)."
        ),
    ] = None,
) -> None:
    """Rebuild the force-deflection curves from the run histories, without the kernel.

    Per case <NAME>_case<k>_fd.csv (loading / unloading on the 2.5 mm grid, unfiltered and CFC-filtered)
    and _fd.png, per vehicle <NAME>_impactor_fd.png; the history files are rewritten with the filtered
    force of this class (reference_data/gv/README.md, "Curves for a reviewer")."""
    from pedcert.vehicles.fd_review import regenerate
    from pedcert.vehicles.tables import load_thesis_medians

    _checked(finite_in, cfc, "--cfc", 1.0, 10000.0, "Hz")
    if not folder.is_dir():
        typer.echo(f"error: {folder}: not a folder (give the --out folder of gv impactor)", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        done = regenerate(folder, cfc)
    except ValueError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except OSError as err:  # a history file unreadable or an output not writable
        typer.echo(f"error: {err.filename or folder}: {err.strerror or err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    medians = load_thesis_medians()
    typer.echo(
        f"  {'shape':5s} {'id':>2s} {'region':12s} {'max defl mm':>11s} {'thesis mm':>9s} {'peak F kN':>9s} "
        f"{'peak CFC kN':>11s} {'grid pts':>9s}"
    )
    for c in done:
        fd = c.fd
        med = medians.median_max_deflection(c.shape, c.case_id)
        peak_f = "" if fd.force_filtered is None else f"{fd.force_filtered[: fd.i_max + 1].max():.2f}"
        typer.echo(
            f"  {c.shape:5s} {c.case_id:2d} {c.region:12s} {fd.max_deflection:11.1f} "
            f"{'-' if med is None else f'{med[0]:g}':>9s} {fd.peak_force:9.2f} {peak_f:>11s} "
            f"{len(fd.loading):4d}/{len(fd.unloading):<4d}"
        )
    typer.echo(f"{len(done)} case(s): curves and figures rewritten in {folder}")


def _run_impactor_cases(
    shape,
    ids,
    out: Path,
    h,
    t_end: float,
    hexa_form: int,
    threads: int,
    decks: Path | None = None,
    sliver_tie: bool = True,
    wall_rows: bool | None = None,
) -> None:
    import time

    from pedcert.deck import DeckError
    from pedcert.vehicles.assembly import impactor_model, run_impactor
    from pedcert.vehicles.export import run_mesh
    from pedcert.vehicles.fd_review import CaseCurves, write_overview
    from pedcert.vehicles.impactor import write_case_results
    from pedcert.vehicles.mesh import resolve_wall_rows

    wall_rows = resolve_wall_rows(wall_rows)
    mesh = run_mesh(shape, h, wall_rows=wall_rows)
    for folder in (out, decks):
        if folder is None:
            continue
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            typer.echo(f"error: cannot create {folder}: {err}", err=True)
            raise typer.Exit(EXIT_BAD_INPUT) from None
    typer.echo(
        f"mesh h = {mesh.element_size:g} mm (single-layer foam), foam hexa form {hexa_form}, "
        f"sliver columns {'tied to the body' if sliver_tie else 'free'}, "
        f"wrapping walls {'in rows' if wall_rows else 'one row'}, "
        f"t_end {t_end:g} ms -> {out}" + (f"; decks in {decks}" if decks is not None else "")
    )
    typer.echo(
        f"  {'id':>2s} {'status':9s} {'steps':>7s} {'wall s':>7s} {'max defl mm':>11s} {'peak F kN':>9s} "
        f"{'W load J':>8s} {'dissip.':>7s} {'E_hg/E_0':>8s} {'drop kN':>7s} {'CFC kN':>6s} {'unl-ld kN':>9s}"
    )
    results, failed = [], 0
    summary = [
        f"# {shape} impactor cases (thesis table 5), h = {mesh.element_size:g} mm, hexa form {hexa_form}",
        "case,status,max_deflection_mm,peak_force_kN,loading_work_J,dissipated_fraction,hourglass_fraction,"
        "loading_drop_kN,unloading_excess_kN,deleted_solids,deleted_mass_g,loading_drop_cfc_kN",
    ]
    for cid in ids:
        try:
            im = impactor_model(
                shape,
                cid,
                t_end=t_end,
                threads=threads,
                mesh=mesh,
                hexa_form=hexa_form,
                deck_dir=decks,
                write_vehicle=cid == ids[0],
                sliver_tie=sliver_tie,
            )
        except (DeckError, OSError) as err:
            typer.echo(f"error: case {cid}: {err}", err=True)
            raise typer.Exit(EXIT_BAD_INPUT) from None
        t0 = time.time()
        try:
            hist, t, x, a = run_impactor(im)
        except ValueError as err:  # a kernel without a needed stage, or bad model input
            typer.echo(f"error: case {cid}: the kernel rejected the model: {err}", err=True)
            raise typer.Exit(EXIT_CASE_FAILED) from None
        wall = time.time() - t0
        if not hist.ok:
            failed += 1
            typer.echo(f"  {cid:2d} {hist.status:9s} {hist.steps:7d} {wall:7.1f}   {hist.message}")
            summary.append(f"{cid},{hist.status},,,,,,,,,,")
            continue
        fd = write_case_results(im.case, t, x, a, out)
        e0 = float(hist.channels["energy_total"][0]) or float("nan")
        hg = float(hist.channels["energy_hourglass"].max()) / e0
        # thesis 2.2.5 quality criterion: hourglass energy below 10 % of the total energy
        flag = "" if hg < 0.10 else "  hourglass > 10 %: fails the quality criterion"
        neg = _negative_hourglass(hist.channels, im.report.part_ids, e0)
        if neg:
            flag += f"  negative part hourglass energy ({neg}): energy released, see README"
        n_del, m_del = _deleted_solids(hist.channels)
        if n_del:
            flag += f"  {n_del} inverted foam solid(s) deleted ({m_del:.1f} g, *CONTROL_SOLID PSFAIL)"
        typer.echo(
            f"  {cid:2d} {hist.status:9s} {hist.steps:7d} {wall:7.1f} {fd.max_deflection:11.1f} "
            f"{fd.peak_force:9.2f} {fd.work_loading:8.1f} {fd.dissipated_fraction:7.3f} {hg:8.3f} "
            f"{fd.loading_drop:7.2f} {fd.loading_drop_filtered:6.2f} {fd.unloading_excess:9.2f}{flag}"
        )
        summary.append(
            f"{cid},{hist.status},{fd.max_deflection:.2f},{fd.peak_force:.3f},{fd.work_loading:.2f},"
            f"{fd.dissipated_fraction:.4f},{hg:.4f},{fd.loading_drop:.3f},{fd.unloading_excess:.3f},"
            f"{n_del},{m_del:.3f},{fd.loading_drop_filtered:.3f}"
        )
        results.append(CaseCurves(shape, cid, im.case.region, fd))
    (out / f"{shape}_impactor_summary.csv").write_text("\n".join(summary) + "\n")
    if results:
        write_overview(shape, results, out)
    if failed:
        typer.echo(f"error: {failed} case(s) did not finish", err=True)
        raise typer.Exit(EXIT_CASE_FAILED)


def _negative_hourglass(channels: dict, part_ids, e0: float, floor: float = 0.01) -> str:
    """Parts whose hourglass energy fell below -floor * E0 at some time, as 'pid: min J, ...'.

    A stiffness-form hourglass stores non-negative energy; a negative part total is energy the
    control released (a rate form whose stiffness falls with the foam's tangent did, until the kernel
    scaled the stored forces with a falling stiffness; the check stays as a guard)."""
    low = []
    for k, pid in enumerate(part_ids):
        ch = channels.get(f"part_{k}_hourglass")
        if ch is not None and float(ch.min()) < -floor * e0:
            low.append(f"{pid}: {float(ch.min()):.1f} J")
    return ", ".join(low)


def _deleted_solids(channels: dict) -> tuple[int, float]:
    """(count, mass g) of the solids the run deleted (kernel channels hexa_eroded, hexa_eroded_mass)."""
    if "hexa_eroded" not in channels:
        return 0, 0.0
    return int(channels["hexa_eroded"][-1]), 1e3 * float(channels["hexa_eroded_mass"][-1])


def _parse_cases(spec: str) -> list[int]:
    ids: list[int] = []
    try:
        for token in spec.split(","):
            token = token.strip()
            if "-" in token:
                a, b = (int(v) for v in token.split("-", 1))
                ids.extend(range(a, b + 1))
            else:
                ids.append(int(token))
    except ValueError:
        typer.echo(f"error: --cases '{spec}': expected numbers 1-8 such as 1-8, 3 or 1,3,5", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    bad = [i for i in ids if not 1 <= i <= 8]
    if bad or not ids:
        typer.echo(f"error: --cases '{spec}': table 5 has cases 1 to 8", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    return sorted(set(ids))
