"""The AMOS-WD06-like hexapod as numbers: joint order, joint windows, and every parameter of the
model, physics rates included. Nothing here imports pybullet.

The robot of the paper (Methods, "Walking machine platform"; Fig. 1A-C): a front and a rear body
segment joined by a backbone joint, six identical legs R1, R2, R3 (right, front to hind) and
L1, L2, L3, each with three joints driven by standard servomotors:

- TC (thoraco-coxal), about the vertical axis: forward (+) / backward (-);
- CTr (coxa-trochanteral), about the body's long axis: elevation (+) / depression (-);
- FTi (femur-tibia), parallel to CTr: extension (+, foot outward) / flexion (-).

Joint zero (the model's zero, spec §5): the leg points straight sideways, the femur is horizontal
and the tibia perpendicular to it (straight down). The backbone is positive when the front segment
bends up. Dimensions and masses are plausible for a ~40 cm, 3 kg walker [D]; inertias are computed
from the primitive shapes (robots/urdf.py), never guessed.

Commands (one control tick): 19 joint targets in radians, in the order :data:`JOINT_NAMES`:
R1, R2, R3, L1, L2, L3 × (TC, CTr, FTi), then the backbone. :data:`JOINT_WINDOWS` are the
windows (degrees) onto which a motor command m ∈ [-1, 1] maps linearly for this model: they are
the windows with which the open-loop tripod walks forward (tests/robots/test_robot.py).

The defaults are the values the project runs (graphs/amos_wd06_closed_loop.yaml, the main job, the
experiments); each one that was measured says why next to it.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from cpgflow.blocks.motor import JOINTS as LEG_JOINTS
from cpgflow.blocks.motor import LEGS

JOINT_NAMES = tuple(f"{leg}_{j}" for leg in LEGS for j in LEG_JOINTS) + ("BJ",)  # the URDF's names
N_JOINTS = len(JOINT_NAMES)  # 19

#: leg position along the body: front (1), middle (2), hind (3)
POSITION = {"1": "front", "2": "middle", "3": "hind"}

#: Joint windows in degrees (m = -1 -> first value, m = +1 -> second), decided by this model
#: (spec §5 [D]). TC: backward..forward; CTr: down (stance)..up (swing); FTi: flexed..extended.
#: The TC windows are shifted forward for the front legs and backward for the hind legs (as on
#: AMOS II), keeping 14 cm leg spacing free of foot collisions.
#:
#: FTi is held at the neutral 10° [D]. Six stiff legs on flat ground are statically
#: indeterminate: a few mm of foot height decide which legs carry the body. With a full 0..20°
#: window (1 cm of foot height, out of step with CTr: the FTi neurons put the foot lowest at
#: lift-off) stance legs hovered half the time and the foot contacts read 3 of 6 feet off on level
#: floor ("rough terrain"); with a 10° window (AMOS II's width) still 2.7. Held, a stance leg is
#: on the ground 75-90 % of its stance (`cpgflow experiment gaits`).
# fmt: off
JOINT_WINDOWS: dict[str, dict[str, tuple[float, float]]] = {
    "front":  {"TC": (-5.0, 35.0),  "CTr": (-25.0, 10.0), "FTi": (10.0, 10.0)},
    "middle": {"TC": (-20.0, 20.0), "CTr": (-25.0, 10.0), "FTi": (10.0, 10.0)},
    "hind":   {"TC": (-35.0, 5.0),  "CTr": (-25.0, 10.0), "FTi": (10.0, 10.0)},
}
# fmt: on


def map_commands(m: np.ndarray, windows: dict = JOINT_WINDOWS) -> np.ndarray:
    """Motor commands m ∈ [-1, 1] (18, command order) -> 18 leg joint targets in radians."""
    lo, hi = window_arrays(windows)
    m = np.clip(np.asarray(m, dtype=float), -1.0, 1.0)
    return lo + (m + 1.0) * 0.5 * (hi - lo)


def window_arrays(windows: dict = JOINT_WINDOWS) -> tuple[np.ndarray, np.ndarray]:
    """The windows as two arrays (radians, 18 leg joints in command order)."""
    lo, hi = [], []
    for leg in LEGS:
        w = windows[POSITION[leg[1]]]
        for j in LEG_JOINTS:
            lo.append(w[j][0])
            hi.append(w[j][1])
    return np.radians(lo), np.radians(hi)


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Segment(_Model):
    """A body segment: a box (length along x, width along y, height along z) and its mass."""

    length: float = Field(gt=0, description="m")
    width: float = Field(gt=0, description="m")
    height: float = Field(gt=0, description="m")
    mass: float = Field(gt=0, description="kg")


class Leg(_Model):
    """One leg (all six are identical): coxa, femur, tibia as cylinders, a sphere foot."""

    coxa_length: float = Field(0.04, gt=0, description="TC to CTr axis, m")
    coxa_radius: float = Field(0.015, gt=0)
    coxa_mass: float = Field(0.07, gt=0, description="kg, carries the CTr servo")
    femur_length: float = Field(0.08, gt=0, description="CTr to FTi axis, m")
    femur_radius: float = Field(0.012, gt=0)
    femur_mass: float = Field(0.09, gt=0, description="kg, carries the FTi servo")
    tibia_length: float = Field(0.11, gt=0, description="FTi axis to foot centre, m")
    tibia_radius: float = Field(0.008, gt=0)
    tibia_mass: float = Field(0.04, gt=0)
    foot_radius: float = Field(0.015, gt=0, description="sphere foot, m")
    foot_mass: float = Field(0.01, gt=0)
    foot_friction: float = Field(1.0, ge=0, description="lateral friction of the rubber foot")
    friction_anchor: bool = Field(
        True,
        description="anchor the feet's static friction (pybullet's positional friction "
        "correction): without it a standing robot creeps, 0.5 cm/s at 20 solver iterations and "
        "1.6 mm/s at 50, because the solver never quite cancels the tangential velocity of a "
        "loaded foot",
    )


class Servo(_Model):
    """A position-controlled servomotor: torque and speed limits, controller gains."""

    force: float = Field(gt=0, description="maximum torque, N·m")
    velocity: float = Field(gt=0, description="maximum speed, rad/s")
    kp: float = Field(0.3, gt=0, description="pybullet positionGain (0.3: a time constant of about 14 ms)")
    kd: float = Field(1.0, ge=0, description="pybullet velocityGain")


class Physics(_Model):
    """The simulation's rates and solver. One control tick is ``steps_per_tick`` physics steps of
    ``time_step`` s: 9 × 1/243 s = 1/27 s, the controller's tick (graphs/amos_wd06.yaml, [G]), so
    the controller's time constants in ticks mean the seconds its files say."""

    time_step: float = Field(
        1 / 27 / 9,
        gt=0,
        description="physics step, s [D]: 243 Hz, 9 per control tick. Written "
        "1/27/9, one ulp below 1/243, so that 9 steps make exactly the controller's 1/27 s; every "
        "shipped closed-loop result ran with this value",
    )
    steps_per_tick: int = Field(9, ge=1, description="physics steps per control tick [D]: 27 Hz control")
    solver_iterations: int = Field(
        20,
        ge=1,
        description="pybullet numSolverIterations [D]. Measured on flat ground "
        "(benchmarks/bench_closed_loop.py, `cpgflow experiment gaits`): 50 iterations cost 40 % "
        "more time for the same gaits (real-time factor 16 instead of 22); at 10 the controller's "
        "share of the time passes 15 % (15.4 %, the physics being cheaper) and the two closest "
        "gaits, p = 8 and p = 9, drift apart in speed (25 % instead of 16 %; 4 % at 50)",
    )
    gravity: float = Field(9.81, ge=0, description="m/s^2")

    @property
    def control_dt(self) -> float:
        """Seconds per control tick."""
        return self.time_step * self.steps_per_tick


class HexapodParams(_Model):
    """Every number of the model. Defaults: ~41 cm long, 3.0 kg, standing body height ~0.15 m."""

    front: Segment = Segment(length=0.12, width=0.10, height=0.05, mass=0.45)
    rear: Segment = Segment(length=0.22, width=0.10, height=0.05, mass=1.30)
    backbone_gap: float = Field(0.01, ge=0, description="rear face to backbone axis to front face, m")
    leg: Leg = Leg()
    #: x of the TC axes: front legs relative to the front segment centre, middle and hind legs
    #: relative to the rear segment centre (the base)
    front_leg_x: float = 0.03
    middle_leg_x: float = 0.05
    hind_leg_x: float = -0.09
    leg_servo: Servo = Field(
        Servo(force=2.5, velocity=6.5, kp=0.1),
        description="the 18 leg servos [D]: position gain 0.1, a time constant of about 40 ms "
        "instead of the stiffer 0.3's 14 ms: compliant legs share the load, and the closed-loop "
        "tetrapod walks 40 % faster (`cpgflow experiment gaits`)",
    )
    backbone_servo: Servo = Field(
        Servo(force=5.0, velocity=3.0, kp=0.02),
        description="the backbone servo, held at its target [D]: position gain 0.02, compliant as a "
        "held servo is (the front segment gives by about a degree under the load of a stride, "
        "±0.7-1.3°, where 0.3 held it within ±0.2°). With the stiff 0.3 the body bridged the "
        "foot of the parcours' 4° incline on its front and hind legs, the middle legs hung 3-4 mm "
        "above the ground, and the contact detectors read rough ground there in every seed "
        "(6 seeds: 13 such episodes; with 0.02 none)",
    )
    #: joint limits, degrees (the URDF limits; targets are clipped to them)
    tc_limit: tuple[float, float] = (-60.0, 60.0)
    ctr_limit: tuple[float, float] = (-70.0, 80.0)
    fti_limit: tuple[float, float] = (-90.0, 70.0)
    backbone_limit: tuple[float, float] = (-45.0, 45.0)
    #: the neutral standing pose, degrees (TC, CTr, FTi for every leg; backbone 0)
    neutral: tuple[float, float, float] = (0.0, -25.0, 10.0)
    physics: Physics = Physics()

    @property
    def total_mass(self) -> float:
        lg = self.leg
        return (
            self.front.mass
            + self.rear.mass
            + 6 * (lg.coxa_mass + lg.femur_mass + lg.tibia_mass + lg.foot_mass)
        )

    @property
    def length(self) -> float:
        """Body length, rear face to front face."""
        return self.rear.length + 2 * self.backbone_gap + self.front.length

    def stand_height(self) -> float:
        """Height of the base (rear segment centre) above flat ground in the neutral pose."""
        lg = self.leg
        _, c, f = (math.radians(a) for a in self.neutral)
        return lg.femur_length * -math.sin(c) + lg.tibia_length * math.cos(c + f) + lg.foot_radius

    def neutral_pose(self) -> np.ndarray:
        """The 19 joint targets (radians) of the neutral standing pose."""
        return np.array([*np.radians(self.neutral).tolist() * 6, 0.0])

    def limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper joint limits (radians) in command order."""
        lo = [self.tc_limit[0], self.ctr_limit[0], self.fti_limit[0]] * 6 + [self.backbone_limit[0]]
        hi = [self.tc_limit[1], self.ctr_limit[1], self.fti_limit[1]] * 6 + [self.backbone_limit[1]]
        return np.radians(lo), np.radians(hi)
