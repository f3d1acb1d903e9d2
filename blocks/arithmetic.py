"""Memoryless arithmetic: constants, gains, weighted sums, products (all direct feedthrough)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field, model_validator

from cpgflow.runtime import Block, In, Out, register
from cpgflow.runtime.block import PortCount, Shape


class _Shaped(BaseModel):
    shape: Shape = Field(default_factory=list, description="per-instance shape of the signal; [] = scalar")


@register
class Constant(Block):
    """A constant signal y = value."""

    class Params(_Shaped):
        value: float = Field(0.0, description="the output value")
        dtype: Literal["float64", "int64", "bool"] = Field("float64", description="output dtype")

    def output_ports(self):
        return (Out("y", self.dtype, tuple(self.shape), doc="the constant"),)

    def configure(self):
        import numpy as np

        v = np.full(tuple(self.shape), self.value, dtype=self.dtype)
        self._v = v.item() if not self.shape else v

    def output(self):
        # batched consumers broadcast a per-instance constant over the batch axis
        return self._v


@register
class Gain(Block):
    """y = k·u."""

    class Params(_Shaped):
        k: float = Field(1.0, description="gain")

    def input_ports(self):
        return (In("u", shape=tuple(self.shape), doc="input"),)

    def output_ports(self):
        return (Out("y", shape=tuple(self.shape), doc="k·u"),)

    def output(self, u):
        return self.k * u


@register
class Sum(Block):
    """y = Σ w_i·in_i over n inputs in0 … in{n-1} (weights default to 1)."""

    class Params(_Shaped):
        n: PortCount = Field(2, description="number of inputs")
        weights: list[float] | None = Field(None, description="one weight per input; default all 1")

        @model_validator(mode="after")
        def _len(self):
            if self.weights is not None and len(self.weights) != self.n:
                raise ValueError(f"weights has {len(self.weights)} entries for n = {self.n} inputs")
            return self

    def input_ports(self):
        return tuple(In(f"in{i}", shape=tuple(self.shape), doc=f"summand {i}") for i in range(self.n))

    def output_ports(self):
        return (Out("y", shape=tuple(self.shape), doc="weighted sum"),)

    def configure(self):
        if self.weights is None:
            self.output = self._plain_sum  # type: ignore[method-assign]  # the unweighted sum, bound once
        else:
            self._w = list(self.weights)

    def _plain_sum(self, *xs):
        y = xs[0]
        for x in xs[1:]:
            y = y + x
        return y

    def output(self, *xs):
        y = self._w[0] * xs[0]
        for w, x in zip(self._w[1:], xs[1:]):
            y = y + w * x
        return y


@register
class Product(Block):
    """y = Π in_i over n inputs."""

    class Params(_Shaped):
        n: PortCount = Field(2, description="number of inputs")

    def input_ports(self):
        return tuple(In(f"in{i}", shape=tuple(self.shape), doc=f"factor {i}") for i in range(self.n))

    def output_ports(self):
        return (Out("y", shape=tuple(self.shape), doc="product"),)

    def output(self, *xs):
        y = xs[0]
        for x in xs[1:]:
            y = y * x
        return y
