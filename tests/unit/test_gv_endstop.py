"""The end stop of the generic vehicles: interface layer against compaction layer (thesis appendix B).

The compaction layer "works as an end stop, as a contact with the interface layer is defined"
(Klug 2018, appendix B). The interface layer's nodes are also in the impactor contact, which
exposed a kernel broad-phase problem (the per-node "position at last build" was shared by all
interfaces; fixed on main by a per-interface x_build); a broad-phase margin over the foam depth worked
around it and is gone now that the impactor runs the vehicle deck (no margin field in LS-DYNA's contact).
"""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.fe.contact import ContactBlock, Interface, Surface
from pedcert.fe.materials import Elastic, MaterialTable, Part, Rigid
from pedcert.fe.model import Control, FEModel
from pedcert.fe.shells import ShellBlock, plate_mesh


def _plate_onto_floor(with_other_interface: bool, end_stop_margin_mm: float = 0.0) -> float:
    """Lowest plate z (mm) at 16 ms: a free steel plate (100 x 100 x 1 mm) at -5 mm/ms, a held
    rigid floor 60 mm below. Free flight would put it at -80 mm; the floor (at -60, offsets
    0.5 + 0.5 mm) must keep it above -61 mm."""
    xp, qp = plate_mesh(4, 4, 100.0, 100.0)
    xf, qf = plate_mesh(4, 4, 200.0, 200.0)
    xf = xf - np.array([50.0, 50.0, 60.0])
    xo = xf + np.array([1000.0, 0.0, 0.0])  # a second held surface, far away
    nodes = np.vstack([xp, xf, xo])
    n1, n2 = len(xp), len(xp) + len(xf)
    fixed = np.zeros((len(nodes), 3), bool)
    fixed[n1:] = True
    vel = np.zeros((len(nodes), 3))
    vel[:n1, 2] = -5.0
    table = MaterialTable(
        materials=[Elastic(7.85e-6, 210.0, 0.3), Rigid(7.85e-6)], parts=[Part(0), Part(1), Part(1)]
    )
    parts = np.r_[np.zeros(len(qp)), np.ones(len(qf)), 2 * np.ones(len(qf))].astype(np.int64)
    shells = ShellBlock(np.vstack([qp, qf + n1, qf + n2]), parts, 1.0)
    plate, floor, far = Surface(qp, 1.0, 0), Surface(qf + n1, 1.0, 1), Surface(qf + n2, 1.0, 2)
    cb = ContactBlock()
    cb.interfaces.append(Interface("end_stop", plate, floor, margin=end_stop_margin_mm))
    if with_other_interface:
        # small margin: rebuilds after every 1 mm of plate motion
        cb.interfaces.append(Interface("other", plate, far, margin=2.0))
    from pedcert.fe.simulate import run_model

    m = FEModel(
        nodes=nodes,
        control=Control(t_end=16.0, dt_out=0.5),
        fixed=fixed,
        velocity=vel,
        stages=[table, shells, cb],
    )
    h = run_model(m)
    assert h.ok, h.message
    return float(h.final_node_x[:n1, 2].min())


def test_plate_stops_on_floor_with_one_interface():
    """Control case: the end stop alone holds (the plate rebounds, z > -61 mm)."""
    assert _plate_onto_floor(False) > -61.0


def test_plate_stops_on_floor_with_a_second_interface_on_its_nodes():
    """The same plate with a second interface on its nodes: it must still stop on the floor.

    Regression of the shared per-node x_build (found on the GV end stop; fixed on main by the
    per-interface x_build)."""
    assert _plate_onto_floor(True) > -61.0


def test_margin_covering_the_stroke_keeps_the_end_stop():
    """The workaround used for the vehicles: a margin over the whole 60 mm gap."""
    assert _plate_onto_floor(True, end_stop_margin_mm=60.0 + 25.0) > -61.0


@pytest.mark.slow
def test_rds_bonnet_end_stop_holds():
    """RDS case 7 (h = 40 mm, the vehicle deck of the runs): the bonnet interface stops on the compaction
    layer 64 mm deep (table B-6 OF_RDS), so the impactor's deflection stays within OF plus the two contact
    offsets and a little shell penetration (measured with the old margin: 64.3 mm; without it, before the
    kernel's per-interface x_build, 88.8 mm)."""
    from pedcert.vehicles.assembly import impactor_model, run_impactor
    from pedcert.vehicles.export import CONTACT_ID0

    im = impactor_model("RDS", 7, element_size=40.0, t_end=12.0)
    hist, _t, x, _a = run_impactor(im)
    assert hist.ok, hist.message
    d = (x - x[0]) @ im.case.direction
    k = [name for name, _, _ in im.mesh.contacts].index("end_stop_bonnet")
    assert hist.channels[f"contact_C{CONTACT_ID0 + 1 + k}_force"].max() > 1.0
    assert d.max() < 64.0 + 5.0
