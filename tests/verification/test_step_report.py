"""The step report's element steps and added masses against their closed forms.

A cube of side h of elastic material (E, nu, rho): the kernel's solid step is the face-normal length
V / A_max = h over the dilatational speed with the lumped-mass modulus 3K, c = sqrt(E / ((1 - 2 nu) rho)),
so dt = h / c. With a step target T above TSSFAC dt, mass scaling adds m ((T / (TSSFAC dt))^2 - 1).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Elastic, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.loadcase.steps import step_report

H, E, NU, RHO = 10.0, 0.2, 0.3, 1e-6  # mm, GPa, -, kg/mm^3


def _case(target: float):
    nodes, elems = brick_mesh(2, 1, 1, 2 * H, H, H)
    model = FEModel(
        nodes=nodes,
        control=Control(t_end=0.01, dt_out=0.01, dt_max=1.0, tssfac=0.9, dt_mass_scale=target),
        stages=[MaterialTable([Elastic(rho=RHO, E=E, nu=NU)], [Part(0)]), HexaBlock(elems, np.zeros(2, int))],
    )
    case = SimpleNamespace(name="CUBES")
    return SimpleNamespace(model=model, case=case, vehicle_part_rows=(0,), part_ids=(7001,))


def test_element_step_and_added_mass_match_the_closed_form():
    dt = H / np.sqrt(E / ((1 - 2 * NU) * RHO))
    target = 2.0 * 0.9 * dt  # twice the element's scaled step: mass x 4
    rep = step_report(_case(target))
    (p,) = rep.parts
    assert (p.part_id, p.side, p.kind, p.elements) == (7001, "vehicle", "hexa", 2)
    assert p.dt_min_ms == pytest.approx(dt, rel=1e-12)
    m = RHO * H**3
    assert p.mass_added_kg == pytest.approx(2 * m * (4.0 - 1.0), rel=1e-12)
    assert rep.added_mass_kg["vehicle"] == pytest.approx(6 * m, rel=1e-12)
    assert rep.dt_first_ms == pytest.approx(target, rel=1e-12)
    assert sum(rep.histogram["vehicle/hexa"]) == 2


def test_no_mass_is_added_below_the_target():
    rep = step_report(_case(0.0))
    assert rep.parts[0].mass_added_kg == 0.0
    assert rep.dt_first_ms == pytest.approx(0.9 * rep.parts[0].dt_min_ms, rel=1e-12)
