"""A short FCR40 run of the bundled reference pedestrian, reduced to what a bit-identity check needs.

Speed-only changes of the kernel (issue 17) must keep every history bit for bit. The reference
(``tests/data/fcr40_history.npz``) is written by ``python bench/make_fcr40_reference.py`` with the kernel
*before* such a change; ``tests/regression/test_fcr40_history.py`` compares the current kernel with it.
A change of the model (pedestrian, vehicle, decks, step) changes the history on purpose: then the
reference is regenerated in the same commit and the commit says why.
"""

from __future__ import annotations

import hashlib
import tempfile
from pathlib import Path

import numpy as np

from pedcert.provenance import cpu_model  # noqa: F401  (re-exported for the test and the writer)

CASE = "FCR40"
T_END_MS = 1.5  # 300 steps at 0.005 ms: every stage runs (the bumper meets the legs at about 0.6 ms)


def digest(a: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(a, dtype=np.float64).tobytes()).hexdigest()


def run_history(threads: int = 1) -> dict[str, np.ndarray]:
    """Run FCR40 to T_END_MS; the arrays compared bit for bit, plus digests of the full final state."""
    from pedcert.fe.simulate import run_model
    from pedcert.loadcase.assemble import assemble_case, prepare_decks
    from pedcert.loadcase.cases import select_cases
    from pedcert.loadcase.runner import DEFAULT_SETTINGS

    s = {**DEFAULT_SETTINGS, "t_end": T_END_MS}
    case = select_cases(CASE)[0]
    with tempfile.TemporaryDirectory() as tmp:
        master = prepare_decks([case], Path(tmp), s)[CASE].master
        cm = assemble_case(master, case, s, threads=threads)
        h = run_model(cm.model)
    names = sorted(h.channels)
    return {
        "status": np.array(h.status),
        "steps": np.array(h.steps),
        "time": h.time,
        "channel_names": np.array(names),
        "channels": np.array([h.channels[k] for k in names]),
        "sensor_x": h.sensor_x,
        "final_node_x_sha256": np.array(digest(h.final_node_x)),
        "final_node_v_sha256": np.array(digest(h.final_node_v)),
    }
