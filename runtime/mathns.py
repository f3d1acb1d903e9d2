"""The maths a block's ``output``/``update`` uses through ``self.m``, in the two execution modes.

``single`` (batch 1, no batch axis, plain scalars) and ``batched`` (numpy arrays with a leading
batch axis) must give bit-identical values. ``+ - * /`` are exact IEEE operations either way, but
``math.tanh`` and ``numpy.tanh`` differ in the last bit for a quarter of all inputs, which a chaotic
map amplifies within a few dozen ticks. So both modes call numpy's kernels for every transcendental
function; the single mode just skips array construction where it can.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

_TRANSCENDENTAL = ("tanh", "exp", "log", "sin", "cos", "arctan2", "sqrt", "power", "expm1", "log1p")


def _sigmoid(a):
    return 1.0 / (1.0 + np.exp(-a))


def _where_single(cond, a, b):
    if isinstance(cond, np.ndarray):
        return np.where(cond, a, b)
    return a if cond else b


# Clipping, min and max are exact (no rounding), so plain comparisons on scalars give the same
# values as numpy's kernels; calling numpy on a Python float costs ~5 µs, a comparison ~50 ns.
_SCALARS = (float, int, np.floating, np.integer)


def _clip_single(x, lo, hi):
    if isinstance(x, _SCALARS):
        return hi if x > hi else lo if x < lo else x
    return np.clip(x, lo, hi)


def _maximum_single(a, b):
    if isinstance(a, _SCALARS) and isinstance(b, _SCALARS):
        return a if a >= b else b
    return np.maximum(a, b)


def _minimum_single(a, b):
    if isinstance(a, _SCALARS) and isinstance(b, _SCALARS):
        return a if a <= b else b
    return np.minimum(a, b)


def _stack_single(xs):
    return np.array(xs) if all(isinstance(x, _SCALARS) for x in xs) else np.stack(xs, axis=-1)


_COMMON = dict(
    {name: getattr(np, name) for name in _TRANSCENDENTAL},
    sigmoid=_sigmoid,
    floor=np.floor,
    sign=np.sign,
    any=lambda a: np.any(a, axis=-1),
    all=lambda a: np.all(a, axis=-1),
    sum=lambda a: np.sum(a, axis=-1),
    zeros_like=np.zeros_like,
    asarray=np.asarray,
)

batched = SimpleNamespace(
    **_COMMON,
    where=np.where,
    abs=np.abs,
    clip=np.clip,
    maximum=np.maximum,
    minimum=np.minimum,
    stack=lambda xs: np.stack(xs, axis=-1),
    any_instance=lambda a: bool(np.any(a)),  # does any instance meet a per-instance condition?
    name="batched",
)

single = SimpleNamespace(
    **_COMMON,
    where=_where_single,
    abs=abs,
    clip=_clip_single,
    maximum=_maximum_single,
    minimum=_minimum_single,
    stack=_stack_single,
    any_instance=bool,
    name="single",
)
