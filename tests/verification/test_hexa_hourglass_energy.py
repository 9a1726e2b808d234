"""Hourglass work of the one-point foam hexahedron never turns negative.

The stiffness-form hourglass force grows as dQ = k du (rate form). With a stiffness that follows the
foam's tangent, the work splits exactly into the stored energy and a term in dk:

    Q du = d(Q^2 / 2k) + Q^2 dk / (2 k^2)

so a stiffness that falls (a mode loaded while the foam is compacted and stiff, unloaded once it is
soft) with Q kept releases energy the mode never received: the GV impactor runs showed part hourglass
energies down to -110 J (issue 5). The kernel scales the stored forces with the stiffness when it
falls (Q <- Q k / k_old, as a total form Q = k u would), which dissipates that share of the stored
energy instead; while k rises dk >= 0. Either way the hourglass work stays >= Q^2 / 2k >= 0. (The old
kernel gave -8.6 mJ here.)

The case: a 10 mm foam cube, bottom fixed, its top nodes (1 g each) thrown down at 10 mm/ms so that
the foam compacts into its stiff third slope and rebounds, with an x-velocity of +-1 mm/ms by the
sign of y on the top nodes (the eta-zeta hourglass mode plus a shear). Closed-form bound: the
hourglass energy is >= 0 at every output and the run's energy balance holds.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pedcert._core", reason="the compiled kernel is not built")

from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Foam, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.fe.simulate import run_model

A = 10.0  # mm
# A foam of the table B-6 kind (GPa, strains): soft plateau, stiff compaction beyond 60 %.
FOAM = Foam.b6(rho=5.0e-8, T1=2.0e-3, T2=2.0e-4, T3=2.0e-2, E1=0.05, E2=0.6, AB=0.5)


def _run():
    nodes, elems = brick_mesh(1, 1, 1, A, A, A)
    top = nodes[:, 2] == A
    vel = np.zeros_like(nodes)
    vel[top, 2] = -10.0
    vel[top, 0] = np.sign(nodes[top, 1] - 0.5 * A)
    fixed = np.zeros((len(nodes), 3), bool)
    fixed[~top] = True
    model = FEModel(
        nodes=nodes,
        velocity=vel,
        point_mass=np.where(top, 1.0e-3, 0.0),
        fixed=fixed,
        control=Control(t_end=6.0, dt_out=0.01),
        history_nodes=list(np.flatnonzero(top)),
        stages=[
            MaterialTable([FOAM], [Part(0, hourglass_coef=0.1, hexa_form=1)]),
            HexaBlock(elems, np.zeros(1, dtype=np.int64)),
        ],
    )
    return run_model(model)


def test_foam_hourglass_work_stays_non_negative_through_compaction_and_rebound():
    h = _run()
    assert h.ok, h.message
    z = h.node_x[:, :, 2].mean(axis=1)
    strain = 1.0 - z / A
    # the case reaches the compaction slope and rebounds (else it does not test a falling tangent)
    assert strain.max() > FOAM.strain[2]
    assert h.node_v[-1, :, 2].mean() > 0.0
    e_hg = h.channels["energy_hourglass"]
    e0 = h.channels["energy_total"][0]
    assert e_hg.max() > 1e-4 * e0  # the mode is loaded
    assert e_hg.min() >= -1e-9 * e0, f"hourglass energy {e_hg.min():.3e} J (initial total {e0:.3e} J)"
    drift = np.abs(h.channels["energy_total"] - e0).max() / e0
    assert drift < 1e-3
