"""The same FCR40 history whichever code paths glibc's libm and numpy pick for this CPU (issue 20 item 15).

glibc selects FMA/AVX2 or SSE2 versions of sin, cos, atan2, exp, log and pow by the CPU at load time, and
numpy dispatches its loops by CPU features; the two versions differ in the last bit. Before the kernel
had its own elementary functions (pedcert/elementary.hpp, sym3.hpp), switching the FMA paths off changed
this history by 1.1e-16. A subprocess with the FMA/AVX2 paths of both switched off
(GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX,-FMA4, NPY_DISABLE_CPU_FEATURES=X86_V3: what an x86-64
CPU without AVX2 and FMA would run) must give the in-process history bit for bit: decks, compiled model
and kernel. That is the closest this machine comes to running on another CPU.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from tests.regression.fcr40_history import run_history

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = """
import sys
import numpy as np
sys.path.insert(0, {root!r})
from tests.regression.fcr40_history import run_history
np.savez({out!r}, **run_history(threads=1))
"""


def test_fcr40_history_is_the_same_without_the_fma_and_avx2_paths_of_libm_and_numpy(tmp_path):
    out = tmp_path / "portable.npz"
    env = {
        **os.environ,
        "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX,-FMA4",
        "NPY_DISABLE_CPU_FEATURES": "X86_V3",
        "OMP_NUM_THREADS": "1",
    }
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT.format(root=str(ROOT), out=str(out))],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    here = run_history(threads=1)
    with np.load(out, allow_pickle=False) as there:
        assert str(there["status"]) == "finished"
        for key in here:
            assert np.array_equal(here[key], there[key]), f"{key} differs between the libm/numpy code paths"
