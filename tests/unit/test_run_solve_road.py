"""One road (DESIGN.md §9, issue 11): ``pedcert solve`` of a case deck written by ``pedcert run``
reproduces the run's case bit for bit.

FCR40 on a coarse 60 mm vehicle mesh for 1.5 ms (leg-bumper contact has begun, C = 0.7 ms): the
run's harmonised outputs (force groups, vehicle-frame sensors) equal the same quantities formed from
``solve``'s raw outputs of the written master deck (``solve.h5``: the transducer channels, the
history nodes, the vehicle body), array for array, bytes equal.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest

from pedcert.deck import read_deck
from pedcert.loadcase.assemble import assemble_case, prepare_decks
from pedcert.loadcase.campaign import CaseJob
from pedcert.loadcase.cases import select_cases
from pedcert.loadcase.runner import DEFAULT_SETTINGS, run_case
from pedcert.results.hdf5 import read_results_h5
from pedcert.solve import solve_deck

SETTINGS = {**DEFAULT_SETTINGS, "t_end": 1.5, "element_size": 60.0, "progress": False}


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")
    tmp = tmp_path_factory.mktemp("road")
    case = select_cases("FCR40")[0]
    cd = prepare_decks([case], tmp / "decks", SETTINGS)["FCR40"]
    o = run_case(CaseJob("FCR40", tmp / "run", settings=SETTINGS, master=cd.master))
    r = solve_deck(cd.master, tmp / "solve")
    assert r.ok, r.message
    cm = assemble_case(cd.master, case, SETTINGS)
    return read_results_h5(o.result_file)["FCR40"], tmp / "solve" / "solve.h5", cm


def test_solve_of_the_case_deck_gives_the_run_bit_for_bit(both):
    cr, h5, cm = both
    with h5py.File(h5) as f:
        ch = f["channels"]
        t = f["time"][:]
        n = len(t)
        assert len(cr.time_ms) == n  # same samples (the run was not stopped early: no head contact)
        for group, channel in cm.force_channels.items():
            if group in cr.forces:
                assert np.array_equal(cr.forces[group], ch[channel][:]), group
        vx = ch[f"rigid_{cm.vehicle_body}_x"][:]
        disp = vx - vx[0]
        coor = f["nodout/coor"][:]
        for name, k in cm.sensor_index.items():
            xs = np.array(coor[:, k, :])
            xs[:, 0] -= disp
            assert np.array_equal(cr.sensors[name], xs), name
        assert np.array_equal(cr.energy["total"], ch["energy_total"][:])
    assert cr.forces["LEGS_BUMPER"].max() > 0.0  # the comparison covers contact, not just free flight


def test_the_case_deck_stands_alone(both, tmp_path):
    """The master reads with only its folder: includes by relative name, nothing else needed."""
    _, _, cm = both
    deck = read_deck(cm.deck)
    assert len(deck.files) == 3 and all(Path(p).parent == cm.deck.parent for p in deck.files)


def test_case_is_bit_identical_for_one_and_two_kernel_threads(tmp_path):
    """DESIGN.md §9: the same case deck gives the same history for any thread count."""
    pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")
    case = select_cases("FCR40")[0]
    cd = prepare_decks([case], tmp_path / "decks", SETTINGS)["FCR40"]
    runs = []
    for threads in (1, 2):
        o = run_case(
            CaseJob(
                "FCR40", tmp_path / f"t{threads}", settings={**SETTINGS, "threads": threads}, master=cd.master
            )
        )
        runs.append(read_results_h5(o.result_file)["FCR40"])
    a, b = runs
    assert a.forces["LEGS_BUMPER"].max() > 0.0
    for group in ("forces", "sensors", "energy", "head"):
        for k, arr in getattr(a, group).items():
            assert np.array_equal(arr, getattr(b, group)[k]), f"{group}/{k}"


def test_solved_case_deck_checks_like_an_lsdyna_run(both, tmp_path):
    """The deck folder's mapping file lets `pedcert check --from lsdyna` read the ASCII outputs of the
    solved case deck (as it would LS-DYNA's): C is the run's C (0.1 ms samples, printed digits)."""
    import shutil

    from pedcert.results.lsdyna.mapping import load_mapping
    from pedcert.results.readers import read_results

    cr, h5, cm = both
    run_dir = tmp_path / "FCR40"
    shutil.copytree(h5.parent, run_dir)
    mapping = load_mapping(cm.deck.parent / "lsdyna_mapping.toml")
    assert set(mapping.forces) >= {"HBM_GV", "HEAD_GV", "LEGS_BUMPER"} and "HC" in mapping.sensors
    rs = read_results(tmp_path, fmt="lsdyna", map_file=mapping.path)
    got = rs.cases["FCR40"]
    assert got.forces["LEGS_BUMPER"].max() == pytest.approx(cr.forces["LEGS_BUMPER"].max(), rel=1e-4)
