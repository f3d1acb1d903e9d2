"""Steering: the velocity regulating network of one body side (spec §4, [G]) and the orienting
unit that turns obstacle and light signals into the VRNs' steering inputs (spec §0, §4, [D])."""
from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

from cpgflow.runtime import Block, In, Out, State, register

W = 1.7246       # hidden weight magnitude [G]
B = -2.48285     # hidden bias [G]


@register
class VRN(Block):
    """Velocity regulating network of one body side: out ≈ 0.70·X·Y (spec §4).

    7 tanh neurons::

        X = tanh(1.75·n11)            Y = tanh(5·u)
        h2 = tanh( W·X + W·Y + B)     h3 = tanh(−W·X − W·Y + B)
        h4 = tanh( W·X − W·Y + B)     h5 = tanh(−W·X + W·Y + B)      W = 1.7246, B = −2.48285
        out = tanh(0.5·h2 + 0.5·h3 − 0.5·h4 − 0.5·h5)               ≈ 0.70·X·Y

    The output neuron is a tanh neuron like the other six (the spec's "7 tanh neurons"; it is
    what gives out(1, 1) ≈ 0.696). The product is approximate: within 0.13 of 0.70·X·Y over
    [−1, 1]², exact in sign and antisymmetric in each input. u = −1 walks forward, u = +1
    reverses the side, |u| < 1 slows it. Three ticks from inputs to out.
    """

    kind = "neuron"
    inputs = (In("n11", range=(-1.0, 1.0), doc="PSN n11 (the CTr path signal)"),
              In("u", default=-1.0, range=(-1.0, 1.0), doc="steering input of this side (−1 = forward)"))
    outputs = (Out("out", state="out", range=(-1.0, 1.0), doc="≈ 0.70·X·Y, drives this side's TC joints"),)
    states = tuple(State(n) for n in ("X", "Y", "h2", "h3", "h4", "h5", "out"))

    def update(self, n11, u, X, Y, h2, h3, h4, h5):
        t = self.m.tanh
        return (t(1.75 * n11), t(5.0 * u),
                t(W * X + W * Y + B), t(-W * X - W * Y + B),
                t(W * X - W * Y + B), t(-W * X + W * Y + B),
                t(0.5 * h2 + 0.5 * h3 - 0.5 * h4 - 0.5 * h5))


@register
class Orienting(Block):
    """Orienting unit: VRN steering inputs that turn toward light and away from obstacles.

    u_L, u_R ∈ [−1, 1] from the preprocessed IR1..IR4 and LDR1, LDR2 signals [D]::

        d_L = w_ir·IR(right side) + w_ldr·max(LDR1⁺ − LDR2⁺, 0)
        d_R = w_ir·IR(left side)  + w_ldr·max(LDR2⁺ − LDR1⁺, 0)
        u_side = clip(2·d_side − 1, −1, 1)

    where x⁺ = max(x, 0) and IR(side) sums IR_i⁺ over the IR sensors on that side. With nothing sensed both
    sides walk forward (u = −1); raising a side's u slows, stops (u = 0) and then reverses it,
    so the robot turns toward that side. An obstacle on the right therefore turns it left (away),
    light on the left turns it left (toward); an obstacle ahead on both sides backs it away.
    Inputs are preprocessed detections (e.g. MinimalRecurrentController outputs): values ≤ 0
    mean nothing sensed. LDR1 is front left, LDR2 front right.
    """

    class Params(BaseModel):
        w_ir: float = Field(1.0, ge=0.0, description="gain of an obstacle detection (1: a full detection "
                            "reverses the opposite side)")
        w_ldr: float = Field(1.0, ge=0.0, description="gain of the left-right light difference")
        ir_sides: list[Literal["L", "R"]] = Field(["L", "R", "L", "R"], min_length=4, max_length=4,
                                                  description="body side of IR1..IR4")

    inputs = (tuple(In(f"IR{i}", default=0.0, doc="front IR detection, ≤ 0 = none") for i in range(1, 5))
              + (In("LDR1", default=0.0, doc="front-left light detection, ≤ 0 = none"),
                 In("LDR2", default=0.0, doc="front-right light detection, ≤ 0 = none")))
    outputs = (Out("u_L", range=(-1.0, 1.0), doc="steering input of the left VRN"),
               Out("u_R", range=(-1.0, 1.0), doc="steering input of the right VRN"))

    def configure(self):
        self._left = [i for i, side in enumerate(self.ir_sides) if side == "L"]
        self._right = [i for i, side in enumerate(self.ir_sides) if side == "R"]

    def output(self, IR1, IR2, IR3, IR4, LDR1, LDR2):
        relu = lambda x: self.m.maximum(x, 0.0)  # noqa: E731
        ir = [relu(x) for x in (IR1, IR2, IR3, IR4)]
        ir_L = sum((ir[i] for i in self._left), 0.0)
        ir_R = sum((ir[i] for i in self._right), 0.0)
        light = relu(LDR1) - relu(LDR2)
        d_L = self.w_ir * ir_R + self.w_ldr * relu(light)
        d_R = self.w_ir * ir_L + self.w_ldr * relu(-light)
        return self.m.clip(2.0 * d_L - 1.0, -1.0, 1.0), self.m.clip(2.0 * d_R - 1.0, -1.0, 1.0)
