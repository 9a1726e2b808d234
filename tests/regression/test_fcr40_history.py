"""Speed-only kernel changes keep the FCR40 history bit for bit (issue 17).

The reference was written by ``bench/make_fcr40_reference.py`` with the kernel before the change, on the
CPU named in the file. Equality is exact (``np.array_equal``, digests of the whole final state): no
tolerance. A model change regenerates the reference in the same commit.
"""

from __future__ import annotations

import numpy as np
import pytest

from pedcert.data import reference_file  # noqa: F401  (import check: the package is installed)
from tests.regression.fcr40_history import cpu_model, run_history

REFERENCE = __import__("pathlib").Path(__file__).parents[1] / "data" / "fcr40_history.npz"


@pytest.fixture(scope="module")
def reference():
    with np.load(REFERENCE, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


@pytest.mark.parametrize("threads", [1, 2])
def test_fcr40_history_is_bit_identical_to_the_reference(reference, threads):
    now = run_history(threads=threads)
    where = f"reference made on {reference['cpu']}, this CPU {cpu_model()}"
    assert str(now["status"]) == "finished"
    assert list(now["channel_names"]) == list(reference["channel_names"]), where
    assert int(now["steps"]) == int(reference["steps"]), where
    for key in ("time", "channels", "sensor_x"):
        a, b = now[key], reference[key]
        if not np.array_equal(a, b):
            diff = np.nanmax(np.abs(a - b)) if a.shape == b.shape else f"shape {a.shape} vs {b.shape}"
            pytest.fail(f"{key} differs from the reference (largest difference {diff}; {where})")
    for key in ("final_node_x_sha256", "final_node_v_sha256"):
        assert str(now[key]) == str(reference[key]), f"{key}: {where}"
