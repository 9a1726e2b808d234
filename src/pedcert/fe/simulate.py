"""The one road into the kernel: compiled fields in, one C++ run, a history out."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pedcert.fe.model import FEModel


@dataclass(frozen=True)
class KernelHistory:
    """What one kernel run recorded, in mm-ms-kg.

    time: (ns,) ms. channels: name -> (ns,). node_*: (ns, nh, 3) for the history nodes,
    sensor_*: (ns, nsensor, 3) in sensor order. final_node_x/v: (n, 3) at the end.
    """

    status: str  # "finished", "unstable", "error", "interrupted" (SIGINT during the run)
    message: str
    steps: int
    end_time: float
    time: np.ndarray
    channels: dict[str, np.ndarray]
    node_x: np.ndarray
    node_v: np.ndarray
    node_a: np.ndarray
    sensor_x: np.ndarray
    sensor_v: np.ndarray
    sensor_a: np.ndarray
    sensor_names: tuple[str, ...]
    final_node_x: np.ndarray
    final_node_v: np.ndarray
    node_mass: np.ndarray
    node_mass_added: np.ndarray

    @property
    def ok(self) -> bool:
        return self.status == "finished"


def run_fields(
    fields: dict[str, np.ndarray],
    *,
    sensor_names: tuple[str, ...] = (),
    stop_channel: str = "",
    progress: Callable[[float, int], bool | None] | None = None,
) -> KernelHistory:
    """Run already-compiled fields. Raises ValueError for bad model input."""
    from pedcert import _core  # the compiled kernel is imported only here

    raw = _core.run(fields, stop_channel, progress)
    return KernelHistory(sensor_names=tuple(sensor_names), **raw)


def run_model(
    model: FEModel,
    *,
    stop_channel: str = "",
    progress: Callable[[float, int], bool | None] | None = None,
) -> KernelHistory:
    """Compile an FEModel and run it."""
    return run_fields(
        model.compile(),
        sensor_names=tuple(s.name for s in model.sensors),
        stop_channel=stop_channel,
        progress=progress,
    )


def inspect_model(model: FEModel) -> dict:
    """Sizes, masses and the first stable step of a model, without running it."""
    from pedcert import _core

    return dict(_core.inspect(model.compile()))


def kernel_build_info() -> dict:
    from pedcert import _core

    return {"version": _core.__version__, **dict(_core.build_info())}
