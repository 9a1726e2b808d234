"""Assemble the TB 024 load cases (DESIGN.md §2-§3, §9; issue 8 "Setup", issue 11).

Two steps, so that ``pedcert run`` and ``pedcert solve`` share one road into the kernel:

1. :func:`prepare_decks` writes the case decks (:mod:`pedcert.loadcase.decks`): the pedestrian deck
   placed by translation (HC on y = 0, the setup's gap ahead of the vehicle's outer surface), the
   generic vehicle at the case speed, the protocol setup (ground, gravity, contacts, force
   transducers, mass scaling, termination, outputs).
2. :func:`assemble_case` reads one master deck back and compiles it with
   :func:`pedcert.solve.compile_deck`, then adds the run's only setting outside the deck: the early
   stop ``stop_margin`` ms after the head's first contact (HEAD_GV above the non-zero threshold).
   The end time is gap / speed + table 7 maximum HIT + ``margin_after_hit_max_ms``.

C comes from LEGS_BUMPER, H from HEAD_GV (thesis 2.4.2). Head-arm contact is off: the pedestrian
deck's own contacts are kept as they are, and pedcert adds only pedestrian-vehicle contacts, so H is
always the head-vehicle contact as long as the deck has no head-arm contact of its own.
"""

from __future__ import annotations

import csv
import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pedcert.data import reference_file
from pedcert.loadcase import decks as D
from pedcert.loadcase.cases import LoadCase, load_setup
from pedcert.loadcase.pedestrian_input import PedestrianInput, load_pedestrian

#: The lower-extremity-bumper group that defines C (thesis 2.4.2).
C_GROUP = "LEGS_BUMPER"
#: The head-vehicle group that defines H and terminates the run.
H_GROUP = "HEAD_GV"
ZONES = D.ZONES


def hit_table7() -> dict[str, dict[str, float]]:
    """Table 7 (reference, max, min HIT in ms) by case name, from reference_data/hit_table7.csv."""
    path = reference_file("hit_table7.csv")
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    out = {}
    for r in rows:
        try:
            out[r["case"]] = {k: float(r[k]) for k in ("hit_ref_ms", "hit_max_ms", "hit_min_ms")}
        except (KeyError, ValueError) as err:
            raise ValueError(f"{path}: bad row {r}: {err}") from None
    return out


def case_end_time(case: LoadCase, setup: dict) -> float:
    """gap / speed + table 7 maximum HIT + margin (ms): the end of a case without head contact."""
    term = setup["termination"]
    hit = hit_table7()
    if case.name not in hit:
        raise ValueError(f"{case.name}: not in table 7 (reference_data/hit_table7.csv)")
    gap = float(term["initial_gap_mm"])
    return gap / case.speed + hit[case.name]["hit_max_ms"] + float(term["margin_after_hit_max_ms"])


def vehicle_options(settings: dict, setup: dict) -> dict:
    """The vehicle-deck options of a run (element size, foam formulation, ties, end stops)."""
    return {
        "element_size": settings.get("element_size"),
        "foam_form": int(settings["foam_form"]),
        "foam_single_layer": bool(settings["foam_single_layer"]),
        "sliver_ratio": settings.get("sliver_ratio"),
        "end_stop_strain": settings.get("end_stop_strain"),
        "end_stop_vdc": float(setup["contact_pedestrian_vehicle"]["vdc_percent"]),
    }


def prepare_decks(
    cases: list[LoadCase],
    out_dir: Path,
    settings: dict,
    *,
    pedestrian: PedestrianInput | None = None,
    setup: dict | None = None,
    modify_vehicle=None,
) -> dict[str, D.CaseDeck]:
    """Write ``pedestrian.k``, ``vehicle_<SHAPE>.k`` and ``<CASE>.k`` for ``cases`` into ``out_dir``.

    ``modify_vehicle(deck)``: called on each vehicle deck before it is written (a study's vehicle
    factors, :mod:`pedcert.study.factors`), so that the written deck is the model that runs."""
    from pedcert.deck.writer import write_deck
    from pedcert.vehicles.geometry import build_geometry

    setup = setup or load_setup()
    gap = float(setup["termination"]["initial_gap_mm"])
    if not gap > 0:
        raise ValueError(f"setup: initial_gap_mm must be > 0, got {gap}")
    ped = pedestrian or load_pedestrian()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ped_path = write_deck(ped.deck, out_dir / "pedestrian.k")
    out: dict[str, D.CaseDeck] = {}
    vehicles: dict[str, tuple] = {}
    opts = vehicle_options(settings, setup)
    mapping = None
    for case in cases:
        if case.vehicle not in vehicles:
            mesh, vdeck = D.vehicle_model(case.vehicle, opts)
            if modify_vehicle is not None:
                modify_vehicle(vdeck)
            vpath = write_deck(vdeck, out_dir / f"vehicle_{case.vehicle}.k")
            D.check_ids(ped, vdeck, ped.path, vpath)
            zones = D.zone_parts(mesh, vdeck)
            # One mapping file serves every case: the vehicles share their skeleton and transducer ids.
            text = D.mapping_text(ped, vdeck, D.transducer_ids(ped, zones))
            if mapping is None:
                mapping = text
                (out_dir / "lsdyna_mapping.toml").write_text(mapping)
            elif text != mapping:
                raise ValueError(f"{vpath.name}: its ids differ from the other vehicles' (one mapping file)")
            surface = D.VehicleSurface.of(build_geometry(case.vehicle))
            vehicles[case.vehicle] = (vdeck, vpath, zones, surface)
        vdeck, vpath, zones, surface = vehicles[case.vehicle]
        placement = D.place(ped, surface, float(vdeck.node_xyz[:, 0].max()), gap)
        if not placement.gap_mm > 0:
            raise ValueError(
                f"{case.name}: the pedestrian penetrates the vehicle at t = 0 ({placement.gap_mm:.3f} mm)"
            )
        t_end = settings.get("t_end") or case_end_time(case, setup)
        text = D.master_deck_text(
            case, ped, vdeck, zones, placement, (vpath.name, ped_path.name), setup, settings, t_end
        )
        master = out_dir / f"{case.name}.k"
        master.write_text(text, encoding="latin-1")
        out[case.name] = D.CaseDeck(case, master, vpath, ped_path, placement, dict(settings))
    return out


@dataclass
class CaseModel:
    """An assembled load case and what the outputs need to interpret its history."""

    case: LoadCase
    model: object  # FEModel
    stop_channel: str
    settings: dict
    gap_mm: float  # measured on the compiled nodes: x travel of the vehicle surface to the pedestrian
    min_distance_mm: float  # smallest pedestrian-node to vehicle-node distance
    vehicle_body: int  # index of the vehicle rigid body
    vehicle_mass: float  # kg, table B-1
    sensor_index: dict[str, int]  # heading -> column of the history-node arrays
    force_channels: dict[str, str]  # force group name -> kernel channel
    pedestrian_rows: np.ndarray  # kernel node rows of the pedestrian
    pedestrian_body_mass: float  # kg, the pedestrian's rigid bodies
    vehicle_part_rows: tuple[int, ...] = ()  # kernel part rows of the vehicle (the others: pedestrian)
    part_ids: tuple[int, ...] = ()  # deck part id of each kernel part row
    counts: dict[str, int] = field(default_factory=dict)
    landmarks: dict[str, np.ndarray] = field(default_factory=dict)
    geometry: object = None  # the VehicleGeometry (for WAD)
    deck: Path | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def sensor_names(self) -> tuple[str, ...]:
        return tuple(self.sensor_index)

    def pedestrian_mass(self, node_mass: np.ndarray, node_mass_added: np.ndarray) -> float:
        """Rigid bodies plus the deformable nodes' own (unscaled) mass, kg."""
        rows = self.pedestrian_rows
        return self.pedestrian_body_mass + float(np.sum(node_mass[rows] - node_mass_added[rows]))


def assemble_case(
    master: Path,
    case: LoadCase,
    settings: dict,
    *,
    setup: dict | None = None,
    threshold: float = 0.0,
    threads: int = 1,
) -> CaseModel:
    """Read and compile the master deck of ``case``; add the run's early stop."""
    from scipy.spatial import cKDTree

    from pedcert.deck import read_deck
    from pedcert.fe.rigid import RigidBodies
    from pedcert.pedestrian.landmarks import deck_landmarks
    from pedcert.solve import compile_deck, contact_headings
    from pedcert.vehicles.geometry import build_geometry
    from pedcert.vehicles.tables import load_b1

    setup = setup or load_setup()
    deck = read_deck(master)
    model, rep = compile_deck(deck, threads=threads)
    term = setup["termination"]
    model.control = dataclasses.replace(
        model.control,
        stop_threshold=float(threshold),
        stop_margin=float(term["margin_after_head_contact_ms"]),
    )

    titles = contact_headings(deck)
    force_channels = {
        titles[cid]: f"force_{name}"
        for cid, name in zip(rep.transducer_ids, rep.transducer_names, strict=True)
    }
    for g in (C_GROUP, H_GROUP):
        if g not in force_channels:
            raise ValueError(f"{master}: no *CONTACT_FORCE_TRANSDUCER_PENALTY titled {g}")
    ped_nodes = deck.nsets[D.GROUND_ID].ids
    ped_rows = deck.node_rows(ped_nodes)
    ped_parts = {int(p) for p in deck.psets[D.PEDESTRIAN_SET].ids}
    veh_parts = {int(p) for p in deck.psets[D.VEHICLE_SET].ids}
    bodies = next((s for s in model.stages if isinstance(s, RigidBodies)), None)
    vehicle_body, ped_body_mass = -1, 0.0
    for b, pids in enumerate(rep.body_parts):
        if set(pids) <= veh_parts:
            vehicle_body = b
        elif set(pids) & (set(deck.parts) - veh_parts):
            ped_body_mass += float(bodies.bodies[b].mass)
    if vehicle_body < 0:
        raise ValueError(f"{master}: the vehicle has no rigid body")
    bodies.bodies[vehicle_body].record = True
    heads = {heading: nid for heading, nid in deck.sensors().items()}
    col = {nid: k for k, nid in enumerate(rep.history_ids)}
    sensor_index = {h: col[nid] for h, nid in heads.items() if nid in col}

    x = np.asarray(model.nodes, float)
    veh_rows = np.setdiff1d(np.arange(len(x)), ped_rows)
    elem_nodes = np.unique(np.concatenate([deck.shell_nodes.ravel(), deck.solid_nodes.ravel()]))
    ped_elem = np.intersect1d(deck.node_rows(elem_nodes), ped_rows)
    geo = build_geometry(case.vehicle)
    gap = D.travel_to_contact(D.VehicleSurface.of(geo), x[ped_elem])
    if not gap > 0.0:
        raise ValueError(f"{master}: the pedestrian penetrates the vehicle at t = 0 ({gap:.3f} mm)")
    dist, _ = cKDTree(x[veh_rows]).query(x[ped_rows])
    counts = {
        "nodes": len(x),
        "pedestrian_nodes": len(ped_rows),
        "shells": len(deck.shell_id),
        "solids": len(deck.solid_id),
        "rigid_bodies": len(rep.body_parts),
        "contacts": len(rep.contact_ids),
        "force_transducers": len(rep.transducer_ids),
        "pedestrian_parts": len(ped_parts),
    }
    landmarks = deck_landmarks(deck)
    return CaseModel(
        case=case,
        model=model,
        stop_channel=force_channels[H_GROUP],
        settings={
            **settings,
            "force_nonzero_threshold_kn": float(threshold),
            "stop_margin_ms": model.control.stop_margin,
            "t_end_ms": model.control.t_end,
            "initial_gap_mm": float(term["initial_gap_mm"]),
        },
        gap_mm=gap,
        min_distance_mm=float(dist.min()),
        vehicle_body=vehicle_body,
        vehicle_mass=float(load_b1()[case.vehicle].m),
        sensor_index=sensor_index,
        force_channels=force_channels,
        pedestrian_rows=ped_rows,
        pedestrian_body_mass=ped_body_mass,
        vehicle_part_rows=tuple(k for k, pid in enumerate(rep.part_ids) if pid in veh_parts),
        part_ids=tuple(int(p) for p in rep.part_ids),
        counts=counts,
        landmarks=landmarks,
        geometry=geo,
        deck=Path(master),
        notes=list(rep.notes),
    )
