"""The shipped reference deck stays in sync with the builder, reads back through the deck reader, and passes
the posture check."""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.data import reference_file
from pedcert.deck import read_deck
from pedcert.pedestrian.builder import build_am50, place_in_vehicle
from pedcert.pedestrian.deck_export import (
    FLESH_CURVE_BASE,
    FLESH_PART_BASE,
    JOINT_CURVE_BASE,
    SKIN_PART_BASE,
    contact_part_id,
    reference_deck_text,
)
from pedcert.pedestrian.landmarks import deck_landmarks
from pedcert.pedestrian.posture import measure_posture, posture_passed
from pedcert.results.case import SENSOR_NAMES

DECK = ("reference_pedestrian_am50.k",)


@pytest.fixture(scope="module")
def model():
    return place_in_vehicle(build_am50())


@pytest.fixture(scope="module")
def deck():
    return read_deck(reference_file(*DECK))


def test_shipped_deck_is_the_builder_output():
    """Regenerate with `pedcert pedestrian export -o reference_data/reference_pedestrian_am50.k`."""
    shipped = reference_file(*DECK).read_text(encoding="latin-1")
    assert shipped == reference_deck_text(), "reference deck out of date: re-export it from the builder"


def test_deck_parts_carry_the_model_mass_properties(model, deck):
    """Rigid parts: *PART_INERTIA = segment minus the skin-node flesh masses; rigid + flesh (as the kernel
    lumps it: half of each hexahedron's mass on its skin nodes) = the de Leva segment, total 77 kg."""
    from pedcert.deck.inspect import hexa_volume_centroid

    flesh = [s for s in model.segments.values() if s.has_flesh]
    assert len(deck.parts) == len(model.segments) + 2 * len(flesh)  # rigid, flesh, skin
    total = 0.0
    for seg in model.segments.values():
        part = deck.parts[seg.part_id]
        assert part.title == seg.name
        ii = part.inertia
        mass, cog, inertia = seg.rigid_properties()
        assert ii["tm"] == pytest.approx(mass, rel=1e-5)
        assert [ii["xc"], ii["yc"], ii["zc"]] == pytest.approx(cog, abs=1e-3)
        tensor = np.array(
            [
                [ii["ixx"], ii["ixy"], ii["ixz"]],
                [ii["ixy"], ii["iyy"], ii["iyz"]],
                [ii["ixz"], ii["iyz"], ii["izz"]],
            ]
        )
        assert tensor == pytest.approx(inertia, rel=1e-5, abs=1e-3 * np.abs(inertia).max())
        bone = seg.bone_nodes if seg.has_flesh else seg.nodes
        rows = deck.node_rows(deck.shell_nodes[deck.shell_pid == seg.part_id].ravel())
        assert len(rows) == 4 * len(seg.quads)
        assert deck.node_xyz[rows] == pytest.approx(bone[seg.quads.ravel()], abs=1e-3)
        seg_mass = ii["tm"]
        if seg.has_flesh:
            sel = deck.solid_pid == FLESH_PART_BASE + seg.part_id
            x = deck.node_xyz[deck.node_rows(deck.solid_nodes[sel].ravel())].reshape(-1, 8, 3)
            # the skin face (nodes 5-8) is the segment's contact surface
            assert x[:, 4:].reshape(-1, 3) == pytest.approx(seg.nodes[seg.quads.ravel()], abs=1e-3)
            vol, _ = hexa_volume_centroid(x)
            rho = deck.materials[deck.parts[FLESH_PART_BASE + seg.part_id].mid]["ro"]
            seg_mass += 0.5 * rho * vol.sum()
        assert seg_mass == pytest.approx(seg.mass, rel=1e-5)
        total += seg_mass
    assert total == pytest.approx(77.0, abs=1e-3)


def test_deck_sensors_sets_joints_and_curves(model, deck):
    sensors = deck_landmarks(deck)
    assert set(SENSOR_NAMES) <= set(sensors) and {"HEr", "HEl"} <= set(sensors)
    for name, sensor in model.sensors.items():
        assert sensors[name] == pytest.approx(sensor.position, abs=1e-3)
    sets = deck.part_sets_by_title()
    for name, segs in model.part_sets.items():
        assert sorted(sets[name].ids.tolist()) == sorted(contact_part_id(model.segments[s]) for s in segs)
    # CONTACT: the load case's pedestrian contact side, the skin (null shells on the flesh's outer nodes)
    assert sorted(sets["CONTACT"].ids.tolist()) == sorted(contact_part_id(s) for s in model.segments.values())
    for seg in model.segments.values():
        if seg.has_flesh:
            rows = deck.node_rows(deck.shell_nodes[deck.shell_pid == SKIN_PART_BASE + seg.part_id].ravel())
            assert deck.node_xyz[rows] == pytest.approx(seg.nodes[seg.quads.ravel()], abs=1e-3)
            assert deck.materials[deck.parts[SKIN_PART_BASE + seg.part_id].mid].keyword.startswith("MAT_NULL")
    assert len(deck.joints) == len(deck.joint_stiffness) == len(model.joints)
    for k, j in enumerate(model.joints, start=1):
        c = deck.curves[JOINT_CURVE_BASE + 10 * k + 1]  # e1 (flexion) moment curve
        assert np.interp(0.0, c.x, c.y) == pytest.approx(-j.preload[0], rel=1e-6, abs=1e-9)
        assert (c.y[-1] - c.y[0]) / (c.x[-1] - c.x[0]) == pytest.approx(j.stiffness[0], rel=1e-6)
    for seg in model.segments.values():
        if not seg.has_flesh:
            continue
        law = model.flesh[seg.surface]
        c = deck.curves[FLESH_CURVE_BASE + seg.part_id]  # MPa in the table, GPa in the deck
        assert c.x.tolist() == list(law.strain) and c.y * 1e3 == pytest.approx(law.stress, rel=1e-9)


def test_posture_check_reads_the_deck(deck):
    lines = measure_posture(deck_landmarks(deck))
    assert posture_passed(lines), [(ln.id, ln.value) for ln in lines if not ln.passed]


def test_cli_export_and_posture_of_the_deck(tmp_path):
    from typer.testing import CliRunner

    from pedcert.cli import app

    runner = CliRunner()
    out = tmp_path / "am50.k"
    assert runner.invoke(app, ["pedestrian", "export", "-o", str(out)]).exit_code == 0
    assert out.read_text(encoding="latin-1") == reference_file(*DECK).read_text(encoding="latin-1")
    res = runner.invoke(app, ["posture", str(out)])
    assert res.exit_code == 0, res.output


def test_load_case_contact_side_is_the_skin(model):
    """The load case's pedestrian contact side (loadcase.pedestrian_input part_ids) is the deck's CONTACT set:
    the skin parts and the feet, not the flesh solids (whose bone-side faces are exterior faces too) nor the
    bone shells."""
    from pedcert.loadcase.pedestrian_input import load_pedestrian

    ids = load_pedestrian().part_ids
    assert ids == sorted(contact_part_id(s) for s in model.segments.values())
    assert not {FLESH_PART_BASE + s.part_id for s in model.segments.values()} & set(ids)


def test_flesh_parts_are_deleted_when_inverted(deck, model):
    """Part set FLESH holds every flesh part and *CONTROL_SOLID PSFAIL names it, so the compiled model
    deletes an inverted flesh solid (Part.erode) instead of stopping; rigid and skin parts do not erode."""
    from pedcert.pedestrian.deck_export import FLESH_SET_ID
    from pedcert.solve import compile_deck

    flesh = {FLESH_PART_BASE + s.part_id for s in model.segments.values() if s.has_flesh}
    assert set(int(p) for p in deck.psets[FLESH_SET_ID].ids) == flesh and len(flesh) == 13
    (solid,) = [r for r in deck.setup if r.keyword.startswith("CONTROL_SOLID")]
    assert int(solid["psfail"]) == FLESH_SET_ID
    own = read_deck(reference_file(*DECK))  # not the shared fixture: a termination is added
    own.add("CONTROL_TERMINATION", endtim=1.0)
    compiled, rep = compile_deck(own)
    table = next(s for s in compiled.stages if type(s).__name__ == "MaterialTable")
    assert {rep.part_ids[k] for k, p in enumerate(table.parts) if p.erode} == flesh


def test_load_case_takes_the_decks_control_solid_and_names_its_errors(tmp_path):
    """pedcert run takes the deck's one *CONTROL_SOLID (its PSFAIL parts go to the master's joined set);
    a second one, or a PSFAIL set the deck does not define, is an error naming the file and line."""
    from pedcert.deck import DeckError
    from pedcert.loadcase.pedestrian_input import load_pedestrian
    from pedcert.pedestrian.deck_export import FLESH_SET_ID

    ped = load_pedestrian()
    assert ped.control_solid is not None and int(ped.control_solid["psfail"]) == FLESH_SET_ID
    assert len(ped.psfail_parts) == 13
    assert not [r for r in ped.deck.setup if r.keyword == "CONTROL_SOLID"]
    text = reference_file(*DECK).read_text(encoding="latin-1")
    two = tmp_path / "two.k"
    two.write_text(
        text.replace("*END", f"*CONTROL_SOLID\n{0:10d}{0:10d}{4:10d}{1:10d}{FLESH_SET_ID:10d}\n*END")
    )
    with pytest.raises(DeckError, match=r"two\.k:\d+: \*CONTROL_SOLID: a second \*CONTROL_SOLID"):
        load_pedestrian(two)
    card = f"{0:10d}{0:10d}{4:10d}{1:10d}{FLESH_SET_ID:10d}"
    assert text.count(card) == 1
    bad = tmp_path / "bad.k"
    bad.write_text(text.replace(card, f"{0:10d}{0:10d}{4:10d}{1:10d}{77:10d}"))
    with pytest.raises(DeckError, match=r"bad\.k:\d+: \*CONTROL_SOLID: PSFAIL: part set 77 is not defined"):
        load_pedestrian(bad)
