"""Private compiled kernel. Use pedcert.fe.simulate instead."""

from collections.abc import Callable

import numpy as np

__version__: str

def run(
    fields: dict[str, np.ndarray],
    stop_channel: str = "",
    progress: Callable[[float, int], bool | None] | None = None,
) -> dict: ...
def inspect(fields: dict[str, np.ndarray]) -> dict: ...
def build_info() -> dict: ...
def _elementary(name: str, x: np.ndarray, y: np.ndarray | None = None) -> np.ndarray: ...
def _sym3_eigen(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...
