"""Delays: the model of "output from state" (after Drake's DiscreteTimeDelay)."""

from __future__ import annotations

from pydantic import BaseModel, Field

from cpgflow.runtime import Block, In, Out, State, register
from cpgflow.runtime.block import Shape


@register
class UnitDelay(Block):
    """y(t) = u(t−1); y(0) = initial. Breaks algebraic loops."""

    kind = "delay"

    class Params(BaseModel):
        initial: float = Field(0.0, description="output at tick 0")
        shape: Shape = Field(default_factory=list, description="per-instance shape; [] = scalar")

    def input_ports(self):
        return (In("u", shape=tuple(self.shape), doc="input"),)

    def output_ports(self):
        return (Out("y", shape=tuple(self.shape), state="x", doc="input one tick ago"),)

    def state_vars(self):
        return (State("x", init="initial", shape=tuple(self.shape)),)

    def update(self, u):
        return u
