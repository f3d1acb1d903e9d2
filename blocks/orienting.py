"""The orienting unit (spec §0 signal flow, §4 steering inputs, §6 preprocessed IR and LDR signals,
[D]): the front obstacle and light detections as the two VRNs' steering inputs."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

from cpgflow.runtime import Block, In, Out, register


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
        w_ir: float = Field(
            1.0,
            ge=0.0,
            description="gain of an obstacle detection [D] (1: a full detection reverses the opposite side)",
        )
        w_ldr: float = Field(1.0, ge=0.0, description="gain of the left-right light difference")
        ir_sides: list[Literal["L", "R"]] = Field(
            ["L", "R", "L", "R"],
            min_length=4,
            max_length=4,
            description="body side of IR1..IR4 [D] (AMOS-WD06: IR1, IR3 left; IR2, IR4 right)",
        )

    inputs = tuple(In(f"IR{i}", default=0.0, doc="front IR detection, ≤ 0 = none") for i in range(1, 5)) + (
        In("LDR1", default=0.0, doc="front-left light detection, ≤ 0 = none"),
        In("LDR2", default=0.0, doc="front-right light detection, ≤ 0 = none"),
    )
    outputs = (
        Out("u_L", range=(-1.0, 1.0), doc="steering input of the left VRN"),
        Out("u_R", range=(-1.0, 1.0), doc="steering input of the right VRN"),
    )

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
