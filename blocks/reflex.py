"""The self-protective upside-down reflex (spec §5, [D])."""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, Field, field_validator

from cpgflow.runtime import Block, In, Out, register


@register
class UpsideDownReflex(Block):
    """Upside-down reflex: a protective posture replaces the motor commands while UD is active.

    Active while UD > threshold; when UD clears, the CPG path drives the legs again at once.

    The posture is given in command space ([−1, 1], mapped by the JointMapping like any
    command): per joint type TC, CTr, FTi for every leg, or 18 values (legs R1..L3 × TC, CTr,
    FTi). Default: TC centred, CTr raised, FTi flexed — legs folded toward the body. The period
    selector keeps the current period meanwhile, so the gait resumes unchanged.
    """

    class Params(BaseModel):
        threshold: float = Field(0.5, description="UD above this means upside-down (0.5: UD is 0/1) [D]")
        posture: list[float] = Field(
            [0.0, 1.0, -1.0],
            description="held commands: [TC, CTr, FTi] for "
            "every leg, or 18 values; default legs folded in [D]",
        )

        @field_validator("posture")
        @classmethod
        def _len(cls, v):
            if len(v) not in (3, 18):
                raise ValueError(f"posture needs 3 values (TC, CTr, FTi) or 18, got {len(v)}")
            return v

    inputs = (
        In("m", shape=(18,), range=(-1.0, 1.0), doc="motor commands from the CPG path"),
        In("UD", doc="upside-down detector signal"),
    )
    outputs = (Out("m", shape=(18,), range=(-1.0, 1.0), doc="motor commands, posture while upside-down"),)

    def configure(self):
        self._posture = np.resize(np.asarray(self.posture, dtype=float), 18)

    def output(self, m, UD):
        # UD[..., None] lines a per-instance flag up with the 18 commands of that instance
        return self.m.where(self.m.asarray(UD)[..., None] > self.threshold, self._posture, m)
