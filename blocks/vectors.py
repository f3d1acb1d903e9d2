"""Vector plumbing: one component of a vector, the norm of some components, joining signals.

The robot delivers some channels as vectors (IM: pitch, roll; GR: three body rates) and takes its
19 joint targets as one vector, while the controller reads scalars and writes the 18 leg targets
and the backbone apart: ``graphs/sensor_interface.yaml`` and ``graphs/amos_wd06_closed_loop.yaml``
convert with these memoryless blocks (direct feedthrough).
"""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, Field, model_validator

from cpgflow.runtime import Block, In, Out, register
from cpgflow.runtime.block import MAX_ELEMENTS, MAX_PORTS


class _Vector(BaseModel):
    size: int = Field(ge=1, le=MAX_ELEMENTS, description="length of the input vector")


@register
class Pick(Block):
    """One component of a vector signal: y = x[index]."""

    class Params(_Vector):
        index: int = Field(ge=0, description="which component (0-based)")

        @model_validator(mode="after")
        def _inside(self):
            if self.index >= self.size:
                raise ValueError(f"index {self.index} is outside a vector of size {self.size}")
            return self

    def input_ports(self):
        return (In("x", shape=(self.size,), doc="vector signal"),)

    outputs = (Out("y", doc="the component"),)

    def output(self, x):
        return x[..., self.index]


@register
class Norm(Block):
    """Euclidean norm of some components of a vector: y = ‖x[indices]‖₂.

    E.g. the tilt rate √(roll rate² + pitch rate²) of a 3-axis gyro."""

    class Params(_Vector):
        indices: list[int] = Field(description="the components to include (0-based)", min_length=1)

        @model_validator(mode="after")
        def _inside(self):
            bad = [i for i in self.indices if not 0 <= i < self.size]
            if bad:
                raise ValueError(f"indices {bad} are outside a vector of size {self.size}")
            return self

    def input_ports(self):
        return (In("x", shape=(self.size,), doc="vector signal"),)

    outputs = (Out("y", range=(0.0, float("inf")), doc="norm of the chosen components"),)

    def configure(self):
        self._idx = list(self.indices)

    def output(self, x):
        c = x[..., self._idx]
        return self.m.sqrt(self.m.sum(c * c))


@register
class Concat(Block):
    """Join signals into one vector: in0, in1, … in order.

    ``sizes`` gives each input's length (``null``: a scalar)."""

    class Params(BaseModel):
        sizes: list[int | None] = Field(
            min_length=1,
            max_length=MAX_PORTS,
            description="length of each input vector; null for a scalar input",
        )

        @model_validator(mode="after")
        def _positive(self):
            if any(s is not None and s < 1 for s in self.sizes):
                raise ValueError(f"sizes must be >= 1 or null, got {self.sizes}")
            if sum(1 if s is None else s for s in self.sizes) > MAX_ELEMENTS:
                raise ValueError(f"the joined vector is longer than {MAX_ELEMENTS:,} (MAX_ELEMENTS)")
            return self

    def input_ports(self):
        return tuple(
            In(f"in{i}", shape=() if s is None else (s,), doc=f"part {i}") for i, s in enumerate(self.sizes)
        )

    def output_ports(self):
        n = sum(1 if s is None else s for s in self.sizes)
        return (Out("y", shape=(n,), doc="the parts joined, in input order"),)

    def configure(self):
        self._scalar = [s is None for s in self.sizes]

    def output(self, *xs):
        parts = [np.asarray(x)[..., None] if scalar else x for x, scalar in zip(xs, self._scalar)]
        return np.concatenate(parts, axis=-1)
