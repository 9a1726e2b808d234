"""Deletion of an inverted solid (Part.erode; LS-DYNA *CONTROL_SOLID PSFAIL).

A 10 mm soft cube (E = 1 kPa), bottom nodes fixed, the top face (1 g on each node, so the cube's
stiffness cannot stop it: 0.8 J against less than 1 mJ of strain energy) thrown down at 20 mm/ms: it
reaches the bottom at t = 10 / 20 = 0.5 ms, where the volume passes through zero. Without erosion the
run stops there as unstable. With it the element is deleted when its volume turns non-positive: the run
finishes, one element of mass rho a^3 = 1e-6 kg is reported deleted, and the top nodes then fly free,
so their velocity stays at the value it had at deletion (no force acts on them).
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")

from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Elastic, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.fe.simulate import run_model

A, V, RHO, E = 10.0, 20.0, 1.0e-9, 1.0e-6  # mm, mm/ms, kg/mm^3, GPa


def _run(erode: bool):
    nodes, elems = brick_mesh(1, 1, 1, A, A, A)
    top = nodes[:, 2] == A
    vel = np.zeros_like(nodes)
    vel[top, 2] = -V
    fixed = np.zeros((len(nodes), 3), bool)
    fixed[~top] = True
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        point_mass=np.where(top, 1.0e-3, 0.0),
        fixed=fixed,
        # mass scaling holds the step (as in the load cases), so the volume, not the step, collapses
        control=Control(t_end=1.0, dt_out=0.05, dt_max=0.001, dt_mass_scale=0.001),
        history_nodes=list(np.flatnonzero(top)),
        stages=[
            MaterialTable([Elastic(RHO, E, 0.3)], [Part(0, erode=erode)]),
            HexaBlock(elems, np.zeros(1, dtype=np.int64)),
        ],
    )
    return run_model(model)


def test_without_erosion_an_inverted_solid_stops_the_run():
    h = _run(False)
    assert h.status == "unstable" and "non-positive volume or Jacobian" in h.message
    assert h.time[-1] == pytest.approx(A / V, abs=0.01)
    assert "hexa_eroded" not in h.channels


def test_with_erosion_the_solid_is_deleted_and_its_nodes_fly_free():
    h = _run(True)
    assert h.ok, h.message
    eroded = h.channels["hexa_eroded"]
    assert eroded[-1] == 1.0 and eroded[h.time < A / V - 0.01].max() == 0.0
    assert h.channels["hexa_eroded_mass"][-1] == pytest.approx(RHO * A**3, rel=1e-9)
    assert h.channels["part_0_eroded_mass"][-1] == h.channels["hexa_eroded_mass"][-1]  # by part
    after = h.time > A / V + 0.05
    vz = h.node_v[after, :, 2]
    assert np.all(vz == vz[0])  # free flight: no force after the deletion
    assert vz[0] == pytest.approx(np.full(4, -V), rel=0.01)  # the soft cube barely slowed the top
