"""The 20 sensors of AMOS-WD06 (paper Fig. 1A, C), read once per control tick.

Channels by their paper names (``CHANNELS`` gives unit, shape and meaning):

- FC1..FC6: foot contact of R1, R2, R3, L1, L2, L3 [D order]: normal force on the foot, N;
- LDR1, LDR2: light-dependent resistors, front left / right: illuminance, lx (analytic model);
- IR1..IR4 front, IR5/IR6 middle legs (switched off, paper Fig. 1A), IR7 rear: range, m;
- GR: gyro, body angular velocity (roll, pitch, yaw rates in the base frame), rad/s;
- IM: inclinometer (pitch nose-up +, roll left-side-up +), rad;
- I: total motor current, A;  UD: upside-down detector, 0/1;  AW: auditory-wind detector, 0..1.

Costs per tick (pybullet notes): one ``getContactPoints`` for the whole robot, one
``rayTestBatch`` for every IR ray and every LDR-to-light occlusion ray, one ``getJointStates``,
the base pose and velocity, the front segment's pose. Noise is optional, Gaussian, per channel,
from a generator seeded by ``seed``: the same seed gives bit-identical readings.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet
from pydantic import BaseModel, ConfigDict, Field, field_validator

from .hexapod import LEGS, RAY_MASK


@dataclass(frozen=True)
class Channel:
    name: str
    unit: str
    shape: tuple[int, ...] = ()
    doc: str = ""


CHANNELS: tuple[Channel, ...] = (
    *(Channel(f"FC{k + 1}", "N", doc=f"foot contact {leg}: normal force on the foot")
      for k, leg in enumerate(LEGS)),
    Channel("LDR1", "lx", doc="light, front left"),
    Channel("LDR2", "lx", doc="light, front right"),
    Channel("IR1", "m", doc="range, front left"),
    Channel("IR2", "m", doc="range, front right"),
    Channel("IR3", "m", doc="range, at the left front leg, pointing forward-left"),
    Channel("IR4", "m", doc="range, at the right front leg, pointing forward-right"),
    Channel("IR5", "m", doc="range, left middle leg: switched off (reads max range)"),
    Channel("IR6", "m", doc="range, right middle leg: switched off (reads max range)"),
    Channel("IR7", "m", doc="range, rear"),
    Channel("GR", "rad/s", (3,), "gyro: roll, pitch, yaw rate of the base (rear segment)"),
    Channel("IM", "rad", (2,), "inclinometer: pitch (nose up +), roll (left side up +)"),
    Channel("I", "A", doc="total motor current of the 19 servos"),
    Channel("UD", "1", doc="upside-down detector: 1 when the body is turned over"),
    Channel("AW", "1", doc="auditory-wind detector: predator stimulus strength"),
)
CHANNEL_NAMES = tuple(c.name for c in CHANNELS)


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
    ir_max_range: float = Field(0.8, gt=0, description="m; the reading when nothing is seen")
    ldr_mounts: dict[str, Mount] = LDR_MOUNTS
    ldr_exponent: float = Field(2.0, ge=0, description="directional response cos(angle)^n")
    ldr_near: float = Field(0.05, gt=0, description="m; softens 1/d^2 at the lamp")
    #: motor current: I = idle + Σ_j (|τ_j| / torque_constant + |τ_j ω_j| / (efficiency · voltage))
    idle_current: float = Field(0.2, ge=0, description="A, electronics of the servos")
    torque_constant: float = Field(1.25, gt=0, description="N·m per A at the servo output")
    supply_voltage: float = Field(7.4, gt=0, description="V (the servo battery)")
    efficiency: float = Field(0.5, gt=0, le=1, description="electrical to mechanical power")
    ud_threshold: float = Field(-0.5, ge=-1, le=1,
                                description="UD = 1 when the body z axis' world z falls below this")
    aw_directivity: float = Field(0.5, ge=0, le=1, description="0: omnidirectional; 1: rear only")
    noise: dict[str, float] = Field(default_factory=dict,
                                    description="Gaussian noise std per channel, in its unit")

    @field_validator("noise")
    @classmethod
    def _known(cls, v: dict[str, float]) -> dict[str, float]:
        unknown = set(v) - set(CHANNEL_NAMES)
        if unknown:
            raise ValueError(f"no sensor channel {sorted(unknown)} (channels: {', '.join(CHANNEL_NAMES)})")
        if any(s < 0 for s in v.values()):
            raise ValueError("noise std must be >= 0")
        return v


def _rot(orn) -> np.ndarray:
    return np.array(pybullet.getMatrixFromQuaternion(orn)).reshape(3, 3)


class Sensors:
    """Reads the channels of one :class:`~cpgflow.robots.hexapod.Hexapod` after each tick."""

    def __init__(self, robot, params: SensorParams, seed: int = 0):
        self.robot, self.params = robot, params
        self.rng = np.random.default_rng(seed)
        self._foot = {link: k for k, link in enumerate(robot.foot_links)}
        self._front = robot.link["front"]
        self._ir = [n for n in ("IR1", "IR2", "IR3", "IR4", "IR5", "IR6", "IR7") if n in params.ir_enabled]
        self._mounts = [params.ir_mounts[n] for n in self._ir] + list(params.ldr_mounts.values())
        self._local_pos = np.array([m.xyz for m in self._mounts])
        self._local_dir = np.array([m.direction() for m in self._mounts])
        self._on_front = np.array([m.segment == "front" for m in self._mounts])
        self._lights = robot.env.lights
        self._light_pos = np.array([lt.position for lt in self._lights]).reshape(-1, 3)
        self._candela = np.array([lt.candela for lt in self._lights])
        self._noise = [(n, s) for n, s in params.noise.items() if s > 0]

    def read(self) -> dict[str, float | np.ndarray]:
        r, p, cid = self.robot, self.params, self.robot.cid
        out: dict[str, float | np.ndarray] = {}

        # foot contacts: one query, binned by foot link
        fc = [0.0] * 6
        for c in pybullet.getContactPoints(bodyA=r.robot, physicsClientId=cid):
            k = self._foot.get(c[3] if c[1] == r.robot else c[4])
            if k is not None:
                fc[k] += c[9]
        for k in range(6):
            out[f"FC{k + 1}"] = fc[k]

        # body pose and motion
        pos, orn = pybullet.getBasePositionAndOrientation(r.robot, physicsClientId=cid)
        _, omega = pybullet.getBaseVelocity(r.robot, physicsClientId=cid)
        R_base = _rot(orn)
        front = pybullet.getLinkState(r.robot, self._front, physicsClientId=cid)
        R_front = _rot(front[5])

        # rays: every enabled IR sensor, then each LDR to each light (occlusion)
        R = np.where(self._on_front[:, None, None], R_front, R_base)
        origin = np.where(self._on_front[:, None], front[4], pos) + np.einsum("kij,kj->ki", R, self._local_pos)
        heading = np.einsum("kij,kj->ki", R, self._local_dir)
        n_ir = len(self._ir)
        ldr_o, ldr_d = origin[n_ir:], heading[n_ir:]
        ray_from = [*origin[:n_ir]]
        ray_to = [*(origin[:n_ir] + p.ir_max_range * heading[:n_ir])]
        for o in ldr_o:
            ray_from += [o] * len(self._lights)
            ray_to += list(self._light_pos)
        hits = pybullet.rayTestBatch([v.tolist() for v in ray_from], [v.tolist() for v in ray_to],
                                     collisionFilterMask=RAY_MASK, physicsClientId=cid) if ray_from else []
        for name in ("IR1", "IR2", "IR3", "IR4", "IR5", "IR6", "IR7"):
            out[name] = p.ir_max_range
        for k, name in enumerate(self._ir):
            if hits[k][0] >= 0:
                out[name] = hits[k][2] * p.ir_max_range
        for k, name in enumerate(p.ldr_mounts):
            lux = r.env.world.ambient_light
            for j in range(len(self._lights)):
                if hits[n_ir + k * len(self._lights) + j][0] >= 0:
                    continue  # something stands between the sensor and the lamp
                v = self._light_pos[j] - ldr_o[k]
                d2 = float(v @ v)
                cos = float(v @ ldr_d[k]) / math.sqrt(d2)
                if cos > 0:
                    lux += self._candela[j] * cos ** p.ldr_exponent / (d2 + p.ldr_near ** 2)
            out[name] = lux

        out["GR"] = R_base.T @ np.asarray(omega)
        ex, ey, ez = R_base[:, 0], R_base[:, 1], R_base[:, 2]
        out["IM"] = np.array([math.atan2(ex[2], math.hypot(ex[0], ex[1])), math.atan2(ey[2], ez[2])])

        _, vel, tau = r.joint_states()
        out["I"] = p.idle_current + float(np.abs(tau).sum() / p.torque_constant
                                          + np.abs(tau * vel).sum() / (p.efficiency * p.supply_voltage))
        out["UD"] = 1.0 if ez[2] < p.ud_threshold else 0.0

        aw = 0.0
        rear = -ex[:2] / max(np.linalg.norm(ex[:2]), 1e-9)
        for pr, bearing in r.env.active_predators(r.time):
            cos = math.cos(bearing) * rear[0] + math.sin(bearing) * rear[1]
            aw = max(aw, pr.amplitude * (1 - p.aw_directivity * (1 - cos) / 2))
        out["AW"] = aw

        for name, std in self._noise:
            out[name] = out[name] + std * (self.rng.standard_normal(np.shape(out[name])) if np.ndim(out[name])
                                           else self.rng.standard_normal())
        return out


def as_vector(reading: dict[str, float | np.ndarray]) -> np.ndarray:
    """All channels in ``CHANNELS`` order as one flat vector (24 numbers)."""
    return np.concatenate([np.ravel(reading[c.name]) for c in CHANNELS]).astype(float)
