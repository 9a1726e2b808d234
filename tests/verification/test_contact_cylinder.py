"""A rigid cylinder pressed into an elastic block (plane strain): Hertz line contact.

Hertz (Johnson, Contact Mechanics, 1985, section 4.2): a rigid cylinder of radius R pressed
with P' per unit length into an elastic half-space, E* = E/(1 - nu^2), has the contact
half-width a = sqrt(4 P' R / (pi E*)) and the elliptical pressure p(x) = p0 sqrt(1 - x^2/a^2),
p0 = 2 P'/(pi a). In 2D the indentation depends on how the body is supported (Johnson 4.2),
so the check is on a and p0 as functions of the measured load: a from the second moment of
the measured line loads (for the ellipse, int x^2 p / int p = a^2/4) and p0 from the peak
line load. The block (40 x 20 mm, 0.5 mm hexahedra, E = 10 MPa, nu = 0.3) is wide and deep
compared with a (4-7 mm), so the half-space estimate holds to a few percent; samples where a
spans fewer than 8 elements are not resolved by the mesh and are not checked. Tolerance 10 %
(issue 4).

The stiffness scale is f_s = 1 (SFS = 10 with SLSFAC = 0.1): with the default f_s = 0.1 the
penalty layer of this soft, finely meshed block takes a third of the indentation and widens
the contact by ~28 % (measured: a = 7.9 mm against 6.2 mm at P' = 6.6 N/mm), which the
helper report states.
"""

import numpy as np
import pytest

from pedcert.fe.contact import ContactBlock, ForceGroup, Interface, Surface
from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Elastic, MaterialTable, Part
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigid import RigidBodies, RigidBody
from pedcert.fe.simulate import run_model

W, H, ELEM, R, E, NU = 40.0, 20.0, 0.5, 50.0, 0.01, 0.3


def cylinder_model(sfs: float, t_end: float = 4.0, speed: float = 0.25):
    """Block [-20, 20] x [0, 1] x [0, 20] (y fixed: plane strain; bottom fixed), rigid 100 kg
    cylinder arc (+-0.3 rad, 0.25 mm facets) moving down at `speed`; one force group per
    x column of top nodes."""
    nx, nz = int(W / ELEM), int(H / ELEM)
    bn, be = brick_mesh(nx, 1, nz, W, 1.0, H)
    bn[:, 0] -= W / 2
    faces = Surface.from_hexa_faces(be, bn, part=0)
    top = faces.subset(np.isclose(bn[faces.segments].mean(axis=1)[:, 2], H))
    th = np.linspace(-0.3, 0.3, 241)
    z0 = H + R + 0.01
    cn = np.vstack(
        [np.column_stack([R * np.sin(th), np.full_like(th, y), z0 - R * np.cos(th)]) for y in (-0.5, 1.5)]
    )
    off, m = len(bn), len(th)
    cyl = Surface(np.array([[off + i, off + m + i, off + m + i + 1, off + i + 1] for i in range(m - 1)]))
    nodes = np.vstack([bn, cn])
    fixed = np.zeros((len(nodes), 3), dtype=bool)
    fixed[:off, 1] = True
    fixed[:off][np.isclose(bn[:, 2], 0.0)] = True
    body = RigidBody(
        nodes=tuple(range(off, len(nodes))),
        mass=100.0,
        cog=(0.0, 0.5, z0),
        inertia=np.diag([1e5, 1e5, 1e5]),
        velocity=(0.0, 0.0, -speed),
        fixed=("x", "y", "rx", "ry", "rz"),
    )
    topn = np.nonzero(np.isclose(bn[:, 2], H))[0]
    xs = np.unique(bn[topn, 0])
    groups = [ForceGroup(f"X{k}", (("CYL", topn[np.isclose(bn[topn, 0], x)]),)) for k, x in enumerate(xs)]
    model = FEModel(
        nodes=nodes,
        fixed=fixed,
        control=Control(t_end=t_end, dt_out=0.5, dt_max=1e-2),
        stages=[
            MaterialTable([Elastic(rho=1e-6, E=E, nu=NU)], [Part(0)]),
            HexaBlock(be, np.zeros(len(be), dtype=np.int64)),
            RigidBodies([body]),
            ContactBlock([Interface("CYL", top, cyl, vdc=20.0, sfs=sfs)], groups),
        ],
    )
    return model, xs


def hertz_figures(h, xs):
    """(time, P', a measured, a Hertz, p0 measured, p0 Hertz) per sample with load."""
    es = E / (1 - NU * NU)
    out = []
    for i, t in enumerate(h.time):
        line = np.array([h.channels[f"force_X{k}"][i] for k in range(len(xs))])  # kN per column, 1 mm deep
        p = line.sum()
        if p <= 1e-4:
            continue
        a_meas = 2.0 * np.sqrt((xs**2 * line).sum() / p)
        a_hz = np.sqrt(4 * p * R / (np.pi * es))
        out.append((t, p, a_meas, a_hz, line.max() / ELEM, 2 * p / (np.pi * a_hz)))
    return out


def test_cylinder_on_block_matches_hertz_line_contact():
    model, xs = cylinder_model(sfs=1.0)
    h = run_model(model)
    assert h.status == "finished", h.message
    figs = hertz_figures(h, xs)
    assert len(figs) >= 4 and figs[-1][1] > 5e-3  # loaded to > 5 N/mm
    resolved = [f for f in figs if f[3] >= 8 * ELEM]  # a spans >= 8 elements
    assert len(resolved) >= 3
    for t, p, a_meas, a_hz, p0_meas, p0_hz in resolved:
        assert a_meas == pytest.approx(a_hz, rel=0.10), (t, p)
        assert p0_meas == pytest.approx(p0_hz, rel=0.10), (t, p)
    # The column groups cover every side-A node: their magnitudes add up to the interface's
    # vertical resultant up to the columns' small x components (faceted cylinder): < 1 %.
    columns = sum(h.channels[f"force_X{k}"][-1] for k in range(len(xs)))
    np.testing.assert_allclose(-h.channels["contact_CYL_fz"][-1], columns, rtol=1e-2)  # pushed down: -z
