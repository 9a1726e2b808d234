"""Determinism: 1 and 2 threads give bit-identical histories (element buffers + CSR gather)."""

import numpy as np

from pedcert.fe.hexas import HexaBlock, brick_mesh
from pedcert.fe.materials import Elastic, Foam, MaterialTable, Part, Plastic
from pedcert.fe.model import Control, FEModel
from pedcert.fe.shells import ShellBlock, plate_mesh
from pedcert.fe.simulate import run_model


def mixed_model(threads: int) -> FEModel:
    """Foam block (SRI) under a plastic shell plate and an elastic one-point block, all hit
    by a plate moving at 10 m/s: every element kind, material and the mass scaling active."""
    hn, he = brick_mesh(6, 6, 3, 60.0, 60.0, 30.0)
    sn, se = plate_mesh(8, 8, 60.0, 60.0)
    sn[:, 2] = 30.0
    sn_off = len(hn)
    nodes = np.vstack([hn, sn])
    vel = np.zeros_like(nodes)
    vel[sn_off:, 2] = -10.0
    vel[sn_off:, 0] = 2.0
    vel[:sn_off, 2] = -5.0 * hn[:, 2] / 30.0  # crush the block
    vel[sn_off:, 1] = 1.0 * np.sin(sn[:, 0] / 10.0)  # and bend/shear the plate
    fixed = np.zeros(nodes.shape, dtype=bool)
    fixed[: len(hn)][hn[:, 2] == 0.0] = True
    part = np.where(np.arange(len(he)) % 2 == 0, 0, 1)
    mats = [
        Foam.b6(rho=7e-8, T1=6.337e-05, T2=7.743e-05, T3=5.127e-04, E1=0.2999, E2=0.8497, AB=0.95),
        Elastic(rho=1e-6, E=1.0, nu=0.3),
        Plastic(rho=7.85e-6, E=210.0, nu=0.3, curve=((0.0, 0.2), (0.1, 0.3))),
    ]
    return FEModel(
        nodes=nodes,
        velocity=vel,
        fixed=fixed,
        control=Control(
            t_end=0.3, dt_out=0.05, dt_mass_scale=2e-3, threads=threads, gravity=(0, 0, -9.81e-3)
        ),
        history_nodes=list(range(0, len(nodes), 7)),
        stages=[
            MaterialTable(mats, [Part(0, hexa_form=2), Part(1), Part(2, shell_nip=3)]),
            HexaBlock(he, part),
            ShellBlock(se + sn_off, np.full(len(se), 2), 1.5),
        ],
    )


def test_one_and_two_threads_bitwise_equal():
    a = run_model(mixed_model(1))
    b = run_model(mixed_model(2))
    assert a.status == b.status == "finished"
    assert a.steps == b.steps
    np.testing.assert_array_equal(a.final_node_x, b.final_node_x)
    np.testing.assert_array_equal(a.node_v, b.node_v)
    for name in a.channels:
        np.testing.assert_array_equal(a.channels[name], b.channels[name], err_msg=name)
    assert a.channels["added_mass"][-1] > 0.0
    for k in range(3):
        assert a.channels[f"part_{k}_internal"][-1] > 0.0
