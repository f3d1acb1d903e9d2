"""The non-finite guard: a NaN or ±inf in a block's state or output, named at its first occurrence.

A NaN spreads through every state it reaches and stays there (a filter or a hysteresis neuron
is NaN for good, a detector off, a gait latched), so a run that produced one must say so. The
simulator checks cheaply, once per chunk: the states and held outputs at the chunk's end, the
recorded probes of the chunk, the graph inputs before the run, and every tick the states of a
block with a resource (the robot's sensor channels, read at the interface). When a check fails,
it replays the chunk from the checkpoint taken at its start with a generated checking variant of
the loop, which tests every float output and state each tick and stops after the first bad one.
A value that nothing keeps (an intermediate that a comparison discards before any state, held
output or probe sees it) leaves no trace and is not reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import Location, RunError

POLICIES = ("raise", "warn", "ignore")


class NonFiniteError(RunError):
    """A non-finite value in a block's state or output (or a graph input): names the block, the
    port or state, the batch instance and the tick of the first occurrence."""

    def __init__(self, message: str, where: Location | None = None, hit: Hit | None = None):
        super().__init__(message, where)
        self.hit = hit
        for name in ("block", "port", "state", "instance", "tick", "value", "kind"):
            setattr(self, name, getattr(hit, name, None))


class NonFiniteWarning(RuntimeWarning):
    """``nonfinite="warn"``: the first non-finite value of a run, reported once; the run goes on."""


@dataclass
class Hit:
    """The first non-finite value: where (block and port or state, or graph input) and when."""

    kind: str  # "output", "state" or "input"
    block: str | None  # None for a graph input
    port: str | None  # the output port (for a state: the port that shows it, if any)
    state: str | None  # the state variable, for kind == "state"
    tick: int
    instance: int
    value: float
    index: tuple[int, ...] = ()  # the element of a shaped port


def is_finite(v: Any) -> bool:
    """Whether every element of a value held by the loop (a float, an array) is finite."""
    if isinstance(v, float):
        return math.isfinite(v)
    return bool(np.isfinite(v).all())


def first_bad(v: Any, batched: bool, batch: int) -> tuple[int, float, tuple[int, ...]]:
    """(instance, value, element index) of the first non-finite element of ``v``."""
    arr = np.asarray(v, dtype=float)
    if batched and arr.ndim >= 1 and arr.shape[0] == batch:
        per = ~np.isfinite(arr.reshape(batch, -1)).all(axis=1)
        inst = int(np.argmax(per))
        arr = arr[inst]
    else:
        inst = 0
    bad = ~np.isfinite(arr)
    idx = tuple(int(i) for i in np.unravel_index(int(np.argmax(bad)), arr.shape)) if arr.ndim else ()
    return inst, float(arr[idx] if idx else arr), idx


def first_bad_tick(arr: np.ndarray) -> int | None:
    """The first row (tick) of a (ticks, ...) float array holding a non-finite value, or None."""
    if arr.dtype.kind != "f":
        return None
    rows = ~np.isfinite(arr.reshape(len(arr), -1)).all(axis=1) if arr.ndim > 1 else ~np.isfinite(arr)
    return int(np.argmax(rows)) if rows.any() else None
