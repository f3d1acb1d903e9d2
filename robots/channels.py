"""The 20 sensor channels of AMOS-WD06 (paper Fig. 1A, C) and the parameters of their models.
Nothing here imports pybullet (robots/sensors.py reads the channels in a world).

Channels by their paper names (``CHANNELS`` gives unit, shape and meaning):

- FC1..FC6: foot contact of R1, R2, R3, L1, L2, L3 [D order]: normal force on the foot, N;
- LDR1, LDR2: light-dependent resistors, front left / right: illuminance, lx (analytic model);
- IR1..IR4 front, IR5/IR6 middle legs (switched off, paper Fig. 1A), IR7 rear: range, m;
- GR: gyro, body angular velocity (roll, pitch, yaw rates in the base frame), rad/s;
- IM: inclinometer (pitch nose-up +, roll left-side-up +), rad;
- I: total motor current, A;  UD: upside-down detector, 0/1;  AW: auditory-wind detector, 0..1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated

import numpy as np
from pydantic import AfterValidator, BaseModel, ConfigDict, Field

from .model import LEGS


@dataclass(frozen=True)
class Channel:
    """A sensor channel; ``range``: the bounds of every noise-free reading (robots/sensors.py
    computes none outside them; ``inf`` where physics sets no bound, an impact's force or a
    spin). Sensor noise (Gaussian) is not bounded."""

    name: str
    unit: str
    shape: tuple[int, ...] = ()
    doc: str = ""
    range: tuple[float, float] = (-math.inf, math.inf)


#: m; an IR sensor's reach, its reading when nothing is seen
IR_MAX_RANGE = 0.8
_IR = (0.0, IR_MAX_RANGE)  # a hit's fraction of the ray times its reach

CHANNELS: tuple[Channel, ...] = (
    *(
        Channel(f"FC{k + 1}", "N", doc=f"foot contact {leg}: normal force on the foot", range=(0.0, math.inf))
        for k, leg in enumerate(LEGS)
    ),
    Channel("LDR1", "lx", doc="light, front left", range=(0.0, math.inf)),
    Channel("LDR2", "lx", doc="light, front right", range=(0.0, math.inf)),
    Channel("IR1", "m", doc="range, front left", range=_IR),
    Channel("IR2", "m", doc="range, front right", range=_IR),
    Channel("IR3", "m", doc="range, at the left front leg, pointing forward-left", range=_IR),
    Channel("IR4", "m", doc="range, at the right front leg, pointing forward-right", range=_IR),
    Channel("IR5", "m", doc="range, left middle leg: switched off (reads max range)", range=_IR),
    Channel("IR6", "m", doc="range, right middle leg: switched off (reads max range)", range=_IR),
    Channel("IR7", "m", doc="range, rear", range=_IR),
    Channel("GR", "rad/s", (3,), "gyro: roll, pitch, yaw rate of the base (rear segment)"),
    # pitch is an angle from the horizontal (within ±π/2), roll one around the body axis
    Channel("IM", "rad", (2,), "inclinometer: pitch (nose up +), roll (left side up +)", (-math.pi, math.pi)),
    Channel("I", "A", doc="total motor current of the 19 servos", range=(0.0, math.inf)),
    Channel("UD", "1", doc="upside-down detector: 1 when the body is turned over", range=(0.0, 1.0)),
    Channel("AW", "1", doc="auditory-wind detector: predator stimulus strength", range=(0.0, 1.0)),
)
CHANNEL_NAMES = tuple(c.name for c in CHANNELS)
IR_NAMES = ("IR1", "IR2", "IR3", "IR4", "IR5", "IR6", "IR7")


def _known_channels(v: dict[str, float]) -> dict[str, float]:
    unknown = set(v) - set(CHANNEL_NAMES)
    if unknown:
        raise ValueError(f"no sensor channel {sorted(unknown)} (channels: {', '.join(CHANNEL_NAMES)})")
    if any(s < 0 for s in v.values()):
        raise ValueError("noise std must be >= 0")
    return v


#: Gaussian noise std per channel, in the channel's unit (validated: known channels, std >= 0)
Noise = Annotated[dict[str, float], AfterValidator(_known_channels)]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Mount(_Model):
    """A sensor on a body segment: position (m) in the segment's link frame, heading (yaw, deg,
    0 = forward, + to the left) and elevation (pitch, deg, + up)."""

    segment: str = Field(pattern="^(front|rear)$")
    xyz: tuple[float, float, float]
    yaw_deg: float = 0.0
    pitch_deg: float = 0.0

    def direction(self) -> np.ndarray:
        y, p = math.radians(self.yaw_deg), math.radians(self.pitch_deg)
        return np.array([math.cos(p) * math.cos(y), math.cos(p) * math.sin(y), math.sin(p)])


# the front segment's link frame is on the backbone axis; its front face is at x = 0.13 m
IR_MOUNTS = {
    "IR1": Mount(segment="front", xyz=(0.131, 0.03, 0.0), yaw_deg=10),
    "IR2": Mount(segment="front", xyz=(0.131, -0.03, 0.0), yaw_deg=-10),
    "IR3": Mount(segment="front", xyz=(0.131, 0.05, 0.0), yaw_deg=50),
    "IR4": Mount(segment="front", xyz=(0.131, -0.05, 0.0), yaw_deg=-50),
    "IR5": Mount(segment="rear", xyz=(0.05, 0.051, 0.0), yaw_deg=90),
    "IR6": Mount(segment="rear", xyz=(0.05, -0.051, 0.0), yaw_deg=-90),
    "IR7": Mount(segment="rear", xyz=(-0.111, 0.0, 0.0), yaw_deg=180),
}
LDR_MOUNTS = {
    "LDR1": Mount(segment="front", xyz=(0.12, 0.03, 0.026), yaw_deg=30, pitch_deg=10),
    "LDR2": Mount(segment="front", xyz=(0.12, -0.03, 0.026), yaw_deg=-30, pitch_deg=10),
}


class SensorParams(_Model):
    ir_mounts: dict[str, Mount] = IR_MOUNTS
    ir_enabled: tuple[str, ...] = ("IR1", "IR2", "IR3", "IR4", "IR7")
    ir_max_range: float = Field(IR_MAX_RANGE, gt=0, description="m; the reading when nothing is seen")
    ldr_mounts: dict[str, Mount] = LDR_MOUNTS
    ldr_exponent: float = Field(2.0, ge=0, description="directional response cos(angle)^n")
    ldr_near: float = Field(0.05, gt=0, description="m; softens 1/d^2 at the lamp")
    #: motor current: I = idle + Σ_j (|τ_j| / torque_constant + |τ_j ω_j| / (efficiency · voltage))
    idle_current: float = Field(0.2, ge=0, description="A, electronics of the servos")
    torque_constant: float = Field(1.25, gt=0, description="N·m per A at the servo output")
    supply_voltage: float = Field(7.4, gt=0, description="V (the servo battery)")
    efficiency: float = Field(0.5, gt=0, le=1, description="electrical to mechanical power")
    ud_threshold: float = Field(
        -0.5, ge=-1, le=1, description="UD = 1 when the body z axis' world z falls below this"
    )
    aw_directivity: float = Field(0.5, ge=0, le=1, description="0: omnidirectional; 1: rear only")
    noise: Noise = Field(default_factory=dict, description="Gaussian noise std per channel, in its unit")


def as_vector(reading: dict[str, float | np.ndarray]) -> np.ndarray:
    """All channels in ``CHANNELS`` order as one flat vector (23 numbers: GR has 3, IM 2)."""
    return np.concatenate([np.ravel(reading[c.name]) for c in CHANNELS]).astype(float)
