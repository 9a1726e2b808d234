"""Write tests/data/fcr40_history.npz: the short FCR40 history that speed-only kernel changes must keep.

    python bench/make_fcr40_reference.py      # with the kernel BEFORE the change; commit the file

See tests/regression/fcr40_history.py.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.regression.fcr40_history import cpu_model, run_history  # noqa: E402


def main() -> None:
    h = run_history(threads=1)
    out = ROOT / "tests" / "data" / "fcr40_history.npz"
    np.savez_compressed(out, cpu=np.array(cpu_model()), **h)
    print(f"wrote {out}: {int(h['steps'])} steps, {len(h['channel_names'])} channels, CPU {cpu_model()}")


if __name__ == "__main__":
    main()
