"""Discrete-time neurons with the published two-phase update: output(t) = state(t),
state(t+1) = f(w·x(t) + b). No direct feedthrough, so a neuron breaks any feedback loop."""

from __future__ import annotations

from pydantic import BaseModel, Field

from cpgflow.runtime import Block, In, Out, State, register


class _NeuronParams(BaseModel):
    w: float = Field(1.0, description="input weight")
    b: float = Field(0.0, description="bias")
    y0: float = Field(0.0, description="initial activity")


@register
class TanhNeuron(Block):
    """y(t+1) = tanh(w·x(t) + b)."""

    kind = "neuron"
    Params = _NeuronParams
    inputs = (In("x", doc="net input"),)
    outputs = (Out("y", state="y", range=(-1.0, 1.0), doc="activity"),)
    states = (State("y", init="y0"),)

    def update(self, x):
        return self.m.tanh(self.w * x + self.b)


@register
class SigmoidNeuron(Block):
    """y(t+1) = σ(w·x(t) + b), σ(a) = 1/(1 + e^(−a))."""

    kind = "neuron"
    Params = _NeuronParams
    inputs = (In("x", doc="net input"),)
    outputs = (Out("y", state="y", range=(0.0, 1.0), doc="activity"),)
    states = (State("y", init="y0"),)

    def update(self, x):
        return 1.0 / (1.0 + self.m.exp(-(self.w * x + self.b)))
