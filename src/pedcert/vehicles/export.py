"""A generic vehicle as an LS-DYNA keyword deck: THE vehicle model of every pedcert run (DESIGN.md §9).

``vehicle_deck(mesh, speed=, foam_form=, sliver_ratio=, sliver_tie=, end_stop_strain=, end_stop_vdc=)``
writes the vehicle with every run option as a standard keyword;
:func:`pedcert.vehicles.kernel_blocks.vehicle_blocks` and the impactor cases compile this deck
(:func:`pedcert.solve.compile_deck`), so a written deck solved later is the model that ran, bit for bit
(tests/unit/test_vehicle_one_road.py). The single-layer foam
(:func:`pedcert.vehicles.mesh_ops.collapse_foam_layers`) and the wall rows (``run_mesh(wall_rows=)``)
are mesh operations applied before.

Id bands (the deck is *INCLUDEd next to the reference pedestrian, whose ids are nodes and elements
10001-300022, parts 1-15, curves 1001-2146, sets 1-4, joints 1-14, and a load-case master deck, which
keeps parts/sets/curves/contacts 9000-9999 and nodes >= 9,000,000 for its own keywords):

=========================  ==============================================================
nodes                      5,000,001 .. 5,999,999 (``NODE_ID0`` + 1 + mesh row)
shells, then solids        5,000,001 .. 5,999,999 (``ELEM_ID0`` + 1 + ..., mesh order)
parts = sections           7001 .. 7099 (``PART_ID0`` + mesh part id)
materials                  7101 .. 7199 (``MAT_ID0`` + 1 + k, k in order of first use)
curves                     7201 .. 7299 (foam loading curves, ``CURVE_ID0`` + 1 + region)
hourglass                  7301 (``HOURGLASS_ID``)
part sets                  7401 .. 7499 (``PSET_*``); node sets 7501 (``NSET_SLIVER``)
contacts                   7601 .. 7699 (``CONTACT_ID0`` + 1 + k, the end stops)
=========================  ==============================================================

Run option -> keyword (what the kernel does with it, ``pedcert.solve`` honours each field):

* mesh parts: *PART (HGID = 7301 on every deformable part), *NODE, *ELEMENT_SHELL, *ELEMENT_SOLID.
* interface / wrapping shells: *SECTION_SHELL ELFORM 2 (Belytschko-Tsay), NIP 2, T1..T4 = TH;
  *MAT_PIECEWISE_LINEAR_PLASTICITY SIGY, ETAN (interface_materials.toml; hardening E ETAN/(E - ETAN)).
* ``foam_form`` 1 | 2: *SECTION_SOLID ELFORM 1 (one point) or 2 (selective-reduced) for every area; with 1,
  the areas of pedcert_assumptions.toml [foam] sri_areas (spoiler, bonnet leading edge) stay ELFORM 2
  (:func:`foam_elform`: there the one-point foam fails the hourglass criterion);
  *MAT_LOW_DENSITY_FOAM: table B-6 loading curve as *DEFINE_CURVE (nominal stress GPa / strain),
  E = T1, HU = 0, SHAPE = AB / (1 - AB): LS-DYNA's unloading stress factor 1 - (1 - HU)(1 - (W/Wmax)^SHAPE)
  is then (W/Wmax)^SHAPE, which dissipates AB of the loading energy on a full unload, the table B-6
  reading (``b6_unloading_shape``; before issue 21 the deck wrote HU = 1 - AB, SHAPE 1, which LS-DYNA
  reads as a different law).
* hourglass: *HOURGLASS IHQ = 4, QM = 0.1 on every deformable part. The kernel has one hourglass
  control, the Flanagan-Belytschko stiffness form of the one-point element (hexa: uniform-gradient B
  and the FB projection, k = QM G V B.B / 24; shells: stiffness form), which is LS-DYNA's IHQ = 4
  (IHQ 5 is the exact-volume variant); ``pedcert solve`` refuses any other IHQ. LS-DYNA's internal
  scaling of QM for IHQ 4 is not published in a form pedcert could check against the kernel's, so
  the same QM may give a different hourglass stiffness in LS-DYNA (a stated limitation).
* rigid layers (compaction, windshield, roof, skeleton): *MAT_RIGID, merged into the skeleton by
  *CONSTRAINED_RIGID_BODIES; the skeleton's material carries CMO = 1, CON1 = 5 (y, z held),
  CON2 = 7 (rotations held): x translation only. Skeleton density: table B-1 mass minus every other
  element, so the model weighs table B-1 (the foam and shell mass at body nodes goes to the body); RO is
  written to the 6 digits its 10-wide field holds, rounded down, and the grams left over are one
  *ELEMENT_MASS at a skeleton node (element id after the solids).
* ``sliver_ratio``: sliver foam columns (:func:`pedcert.vehicles.mesh_ops.sliver_columns`) are left
  out of *ELEMENT_SOLID; with ``sliver_tie`` (default) their nodes are *SET_NODE_LIST 7501, tied to
  the skeleton with *CONSTRAINED_EXTRA_NODES_SET; ``sliver_tie=False`` leaves those nodes free. The
  arc-length lateral grid has no column below the default 0.5 h, so the default deck has neither
  (the tied strip that the offset impactor cases 2 and 4 used to hit is gone).
* end stops: *CONTACT_AUTOMATIC_SURFACE_TO_SURFACE_ID per region, interface part (SSID) against
  compaction part (MSID), SOFT = 2, VDC = ``end_stop_vdc``; ``end_stop_strain``: MST (the compaction
  side's contact thickness) = 2 ((1 - strain) OF - TH/2), so the stop engages at that foam strain.
* ``speed`` (mm/ms, +x; 0: none written): *INITIAL_VELOCITY_GENERATION on part set GV_DEFORMABLE
  (7409) and *INITIAL_VELOCITY_RIGID_BODY on the skeleton.
* part sets: GV_OUTER 7401 (outer surface), GV_<REGION> 7402.. (spoiler, bumper, grill, bonnet_lead,
  bonnet, windshield = windshield + roof), GV_DEFORMABLE 7409, GV_OUTER_DEFORMABLE 7410, GV_FOAM 7411
  (the foam parts).
* ``psfail`` (default): *CONTROL_SOLID PSFAIL = GV_FOAM: an inverted foam solid is deleted instead of
  stopping the run (its mass stays at its nodes; the kernel reports the count and mass). A load-case
  master writes one *CONTROL_SOLID for the whole model instead (:mod:`pedcert.loadcase.decks`).

The thesis used *MAT_FU_CHANG_FOAM with an unloading curve that it does not publish; MAT_057
expresses the table B-6 parameters without inventing that curve (pedcert choice).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pedcert.deck import Deck
from pedcert.deck import write_deck as _write
from pedcert.vehicles.materials import FoamMaterial, PlasticMaterial, RigidMaterial, vehicle_materials
from pedcert.vehicles.mesh import VehicleMesh, build_mesh, resolve_wall_rows, shell_areas
from pedcert.vehicles.mesh_ops import collapse_foam_layers, sliver_columns
from pedcert.vehicles.tables import REGIONS, load_assumptions, load_b6

#: Id bands (module docstring). Node and element ids: base + 1 + row; the others: base + 1 + index.
NODE_ID0 = 5_000_000
ELEM_ID0 = 5_000_000
NODE_ID_MAX = 5_999_999
PART_ID0 = 7000
MAT_ID0 = 7100
CURVE_ID0 = 7200
HOURGLASS_ID = 7301
PSET_OUTER = 7401
PSET_REGION0 = 7402  # GV_<REGION>, in the order of REGIONS, then windshield
PSET_DEFORMABLE = 7409
PSET_OUTER_DEFORMABLE = 7410
PSET_FOAM = 7411
NSET_SLIVER = 7501
CONTACT_ID0 = 7600
#: The band every small id (parts, sections, materials, curves, sets, contacts, hourglass) lies in.
ID_BAND = (7001, 7999)

#: The kernel's hourglass control as LS-DYNA spells it (module docstring).
HOURGLASS_IHQ = 4
HOURGLASS_QM = 0.1
#: Gauss points through the interface shells (LS-DYNA's default NIP = 2).
SHELL_NIP = 2
#: Rigid-material constraints of the vehicle body: CMO = 1 (global), CON1 = 5 (y and z translation
#: held), CON2 = 7 (all rotations held) -> x translation only (DESIGN.md §3).
VEHICLE_CMO, VEHICLE_CON1, VEHICLE_CON2 = 1.0, 5, 7

#: The vehicle of ``pedcert run`` (pedcert.loadcase.runner.DEFAULT_SETTINGS; a test keeps them equal) and
#: of ``pedcert gv export`` / ``gv impactor``: single-layer foam, one-point foam elements, sliver columns
#: below 0.5 h tied to the body, end stops at the compaction layer, end-stop damping 20 % (the
#: pedestrian-vehicle VDC of tb024_v1_setup.toml).
RUN_DEFAULTS = {
    "foam_single_layer": True,
    "foam_form": 1,
    "sliver_ratio": 0.5,
    "sliver_tie": True,
    "end_stop_strain": None,
    "end_stop_vdc": 20.0,
}


def foam_elform(region: str, foam_form: int) -> int:
    """*SECTION_SOLID ELFORM of an area's foam: 2 for every area with ``foam_form`` 2; with 1, 2 for the
    areas of pedcert_assumptions.toml [foam] sri_areas and 1 elsewhere."""
    if foam_form == 2 or region in load_assumptions()["foam"]["sri_areas"]:
        return 2
    return 1


def _rho_fitting_below(rho: float) -> float:
    """The largest density <= ``rho`` whose text fits the 10-wide RO field of *MAT_RIGID."""
    from pedcert.deck.writer import portable

    r = portable(rho, 10)
    step = abs(r - rho) or 0.0
    k = 1
    while r > rho:
        r = portable(rho - k * step, 10)
        k += 1
    return r


def b6_unloading_shape(ab: float) -> float:
    """SHAPE (with HU = 0) of the foam that dissipates ``ab`` of its loading energy on a full unload.
    AB goes through 1 - round(1 - AB, 12), the value the decks before issue 21 carried as HU = 1 - AB,
    so the kernel's exponent AB / (1 - AB) is the one it ran with, bit for bit."""
    a = 1.0 - round(1.0 - float(ab), 12)
    return a / (1.0 - a)


def part_id(mesh: VehicleMesh, index: int) -> int:
    """Deck part id of mesh part ``index``."""
    return PART_ID0 + int(mesh.parts[index].pid)


def node_ids(n: int) -> np.ndarray:
    return NODE_ID0 + 1 + np.arange(n, dtype=np.int64)


def skeleton_pid(mesh: VehicleMesh) -> int:
    return part_id(mesh, mesh.part_index("skeleton"))


def end_stop_thickness(mesh: VehicleMesh, a: int, b: int, strain: float) -> float:
    """MST (mm) of the end stop of interface part ``a`` against compaction part ``b`` that engages at
    nominal foam strain ``strain``: the offsets TH/2 + MST/2 add up to (1 - strain) OF."""
    reg = mesh.parts[b].region
    depth = load_b6()[reg].offset(mesh.shape)
    t_c = 2.0 * ((1.0 - strain) * depth - 0.5 * mesh.parts[a].thickness)
    if not 0.0 < strain < 1.0 or t_c <= 0.0:
        raise ValueError(f"end_stop_strain {strain}: no room for the stop in {reg}")
    return float(t_c)


def vehicle_deck(
    mesh: VehicleMesh,
    *,
    speed: float = 0.0,
    foam_form: int = RUN_DEFAULTS["foam_form"],
    sliver_ratio: float | None = RUN_DEFAULTS["sliver_ratio"],
    sliver_tie: bool = RUN_DEFAULTS["sliver_tie"],
    end_stop_strain: float | None = RUN_DEFAULTS["end_stop_strain"],
    end_stop_vdc: float = RUN_DEFAULTS["end_stop_vdc"],
    psfail: bool = True,
) -> Deck:
    """The keyword model of ``mesh`` with these run options (module docstring); ``speed`` mm/ms in +x.
    ``psfail``: write *CONTROL_SOLID PSFAIL on GV_FOAM (a load-case master, which joins it with the
    pedestrian's set in its own single *CONTROL_SOLID, passes False)."""
    if foam_form not in (1, 2):
        raise ValueError(f"foam_form must be 1 or 2, got {foam_form}")
    n, ns = len(mesh.nodes), len(mesh.shells)
    if n > NODE_ID_MAX - NODE_ID0 or ns + len(mesh.hexes) > NODE_ID_MAX - ELEM_ID0:
        raise ValueError(f"{mesh.shape}: {n} nodes do not fit the vehicle id band (element size too small)")
    if max(p.pid for p in mesh.parts) > 99:
        raise ValueError(f"{mesh.shape}: more than 99 parts do not fit the vehicle id band")
    sliver = np.zeros(len(mesh.hexes), bool) if sliver_ratio is None else sliver_columns(mesh, sliver_ratio)
    keep = ~sliver
    # The mass budget (skeleton density) counts the elements the deck has: without the slivers.
    kept = mesh if not sliver.any() else _without_hexes(mesh, keep)
    mats = vehicle_materials(mesh.shape, kept)
    sri = ", ".join(a for a in REGIONS if foam_elform(a, foam_form) == 2) or "none"
    opts = f"foam ELFORM {foam_form} (2 in: {sri}), sliver ratio {sliver_ratio}, "
    opts += f"end-stop strain {end_stop_strain}"
    deck = Deck(
        title=f"pedcert generic vehicle {mesh.shape} (Klug 2018 appendix B), h = {mesh.element_size:g} mm, "
        f"{opts}, speed {speed:g} mm/ms"
    )
    deck.add_nodes(node_ids(n), mesh.nodes)
    deck.add_shells(
        ELEM_ID0 + 1 + np.arange(ns),
        PART_ID0 + np.array([mesh.parts[p].pid for p in mesh.shell_part]),
        mesh.shells + NODE_ID0 + 1,
    )
    hx = mesh.hexes[keep]
    deck.add_solids(
        ELEM_ID0 + 1 + ns + np.arange(len(hx)),
        PART_ID0 + np.array([mesh.parts[p].pid for p in mesh.hexa_part[keep]], dtype=np.int64),
        hx + NODE_ID0 + 1,
    )
    mids: dict[str, int] = {}
    for p in mesh.parts:
        mids.setdefault(p.material, MAT_ID0 + 1 + len(mids))
    deck.add(
        "HOURGLASS_TITLE",
        title="kernel FB stiffness form",
        hgid=HOURGLASS_ID,
        ihq=HOURGLASS_IHQ,
        qm=HOURGLASS_QM,
    )
    for i, p in enumerate(mesh.parts):
        pid = part_id(mesh, i)
        if p.kind == "shell":
            t = p.thickness
            deck.add(
                "SECTION_SHELL_TITLE",
                title=p.name,
                secid=pid,
                elform=2,
                nip=SHELL_NIP,
                t1=t,
                t2=t,
                t3=t,
                t4=t,
            )
        else:
            deck.add("SECTION_SOLID_TITLE", title=p.name, secid=pid, elform=foam_elform(p.region, foam_form))
        deck.add_part(pid, p.name, secid=pid, mid=mids[p.material], hgid=0 if p.rigid else HOURGLASS_ID)

    skel = skeleton_pid(mesh)
    for key, mid in mids.items():
        mat = mats[key]
        if isinstance(mat, FoamMaterial):
            lcid = CURVE_ID0 + 1 + REGIONS.index(mat.region)
            deck.add_curve(
                lcid, mat.curve[:, 0], mat.curve[:, 1], title=f"{key} nominal stress (GPa) vs strain"
            )
            deck.add(
                "MAT_LOW_DENSITY_FOAM_TITLE",
                title=key,
                mid=mid,
                ro=mat.rho,
                e=mat.E,
                lcid=lcid,
                hu=0.0,
                shape=b6_unloading_shape(mat.energy_absorption),
            )
        elif isinstance(mat, PlasticMaterial):
            deck.add(
                "MAT_PIECEWISE_LINEAR_PLASTICITY_TITLE",
                title=f"{key} {mat.name} (table B-6 id {mat.mid})",
                mid=mid,
                ro=mat.rho,
                e=mat.E,
                pr=mat.nu,
                sigy=mat.yield_stress,
                etan=mat.etan,
            )
        elif isinstance(mat, RigidMaterial):
            con = (
                {"cmo": VEHICLE_CMO, "con1": VEHICLE_CON1, "con2": VEHICLE_CON2} if key == "skeleton" else {}
            )
            rho = _rho_fitting_below(mat.rho) if key == "skeleton" else mat.rho
            deck.add("MAT_RIGID_TITLE", title=key, mid=mid, ro=rho, e=mat.E, pr=mat.nu, **con)
            if key == "skeleton" and rho < mat.rho:
                # The 10-wide RO field holds 6 digits; the rest of table B-1's mass (grams) is an
                # *ELEMENT_MASS at a skeleton node (16-wide), so the deck still weighs table B-1.
                k = kept.part_index("skeleton")
                area = shell_areas(kept.nodes, kept.shells)[kept.shell_part == k].sum()
                node = int(kept.shells[np.flatnonzero(kept.shell_part == k)[0], 0])
                residual = (mat.rho - rho) * area * kept.parts[k].thickness
                deck.add_masses([ELEM_ID0 + 1 + ns + len(hx)], NODE_ID0 + 1 + node, residual)
    if mesh.parts[mesh.part_index("skeleton")].material != "skeleton":
        raise ValueError(f"{mesh.shape}: the skeleton part must carry the skeleton material")
    # One rigid body: every rigid part merged into the skeleton (the lead part: its constraints count).
    for i in mesh.rigid_bodies["vehicle"]:
        if part_id(mesh, i) != skel:
            deck.add("CONSTRAINED_RIGID_BODIES", pidl=skel, pidc=part_id(mesh, i))
    if sliver.any() and sliver_tie:
        tied = np.unique(mesh.hexes[sliver])
        deck.add_node_set(NSET_SLIVER, NODE_ID0 + 1 + tied, title="GV sliver foam columns (tied to the body)")
        deck.add("CONSTRAINED_EXTRA_NODES_SET", pid=skel, nsid=NSET_SLIVER)
    for k, (name, a, b) in enumerate(mesh.contacts):
        if len(a) != 1 or len(b) != 1:
            raise ValueError(f"{mesh.shape}: end stop {name} must join one part to one part")
        extra = (
            {} if end_stop_strain is None else {"mst": end_stop_thickness(mesh, a[0], b[0], end_stop_strain)}
        )
        deck.add(
            "CONTACT_AUTOMATIC_SURFACE_TO_SURFACE_ID",
            title=name,
            cid=CONTACT_ID0 + 1 + k,
            ssid=part_id(mesh, a[0]),
            msid=part_id(mesh, b[0]),
            sstyp=3,
            mstyp=3,
            vdc=float(end_stop_vdc),
            soft=2,
            **extra,
        )
    outer = mesh.surfaces["outer"]
    deck.add_part_set(PSET_OUTER, [part_id(mesh, i) for i in outer], title="GV_OUTER")
    for k, reg in enumerate([*REGIONS, "windshield"]):
        pids = [
            part_id(mesh, i)
            for i, p in enumerate(mesh.parts)
            if (p.region == reg and not p.rigid)
            or (reg == "windshield" and p.region in ("windshield", "roof"))
        ]
        deck.add_part_set(PSET_REGION0 + k, sorted(set(pids)), title=f"GV_{reg.upper()}")
    deformable = [part_id(mesh, i) for i, p in enumerate(mesh.parts) if not p.rigid]
    deck.add_part_set(PSET_DEFORMABLE, deformable, title="GV_DEFORMABLE")
    deck.add_part_set(
        PSET_OUTER_DEFORMABLE,
        [part_id(mesh, i) for i in outer if not mesh.parts[i].rigid],
        title="GV_OUTER_DEFORMABLE",
    )
    foam = [part_id(mesh, i) for i, p in enumerate(mesh.parts) if p.kind == "hexa" and not p.rigid]
    deck.add_part_set(PSET_FOAM, foam, title="GV_FOAM")
    if psfail:
        deck.add("CONTROL_SOLID", psfail=PSET_FOAM)
    if speed != 0.0:
        deck.add("INITIAL_VELOCITY_GENERATION", id=PSET_DEFORMABLE, styp=1, vx=float(speed))
        deck.add("INITIAL_VELOCITY_RIGID_BODY", pid=skel, vx=float(speed))
    return deck


def _without_hexes(mesh: VehicleMesh, keep: np.ndarray) -> VehicleMesh:
    from dataclasses import replace

    return replace(mesh, hexes=mesh.hexes[keep], hexa_part=mesh.hexa_part[keep])


def run_mesh(
    shape: str,
    element_size: float | None = None,
    foam_single_layer: bool = True,
    wall_rows: bool | None = None,
) -> VehicleMesh:
    """The mesh a run uses: built, then (default) one foam hexahedron through the depth.
    ``wall_rows``: see :func:`pedcert.vehicles.mesh.build_mesh` (None: the assumptions' default)."""
    rows = resolve_wall_rows(wall_rows)
    mesh = build_mesh(shape, element_size, wall_rows=rows)
    return collapse_foam_layers(mesh, merge_walls=not rows) if foam_single_layer else mesh


def write_deck(
    shape: str,
    path: Path,
    element_size: float | None = None,
    *,
    speed: float = 0.0,
    foam_single_layer: bool = RUN_DEFAULTS["foam_single_layer"],
    wall_rows: bool | None = None,
    **options,
) -> str:
    """Build `shape` with the run options (``RUN_DEFAULTS`` unless given), write it to `path`; returns a
    one-line summary."""
    mesh = run_mesh(shape, element_size, foam_single_layer, wall_rows)
    deck = vehicle_deck(mesh, speed=speed, **options)
    _write(deck, path)
    from pedcert.deck.inspect import inspect_deck

    info = inspect_deck(deck)
    return (
        f"{path}: {mesh.shape} generic vehicle, {len(deck.node_id)} nodes, {len(deck.shell_id)} shells, "
        f"{len(deck.solid_id)} solids, {len(deck.parts)} parts, mass {info['total_mass_kg']:.1f} kg "
        "(table B-1)"
    )
