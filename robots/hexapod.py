"""The AMOS-WD06-like hexapod: URDF generated from a parameter set, pybullet physics, servo joints.

The robot of the paper (Methods, "Walking machine platform"; Fig. 1A-C): a front and a rear body
segment joined by a backbone joint, six identical legs R1, R2, R3 (right, front to hind) and
L1, L2, L3, each with three joints driven by standard servomotors:

- TC (thoraco-coxal), about the vertical axis: forward (+) / backward (-);
- CTr (coxa-trochanteral), about the body's long axis: elevation (+) / depression (-);
- FTi (femur-tibia), parallel to CTr: extension (+, foot outward) / flexion (-).

Joint zero (the model's zero, spec §5): the leg points straight sideways, the femur is horizontal
and the tibia perpendicular to it (straight down). The backbone is positive when the front segment
bends up. Dimensions and masses are plausible for a ~40 cm, 3 kg walker [D]; inertias are computed
from the primitive shapes, never guessed.

Commands (one control tick): 19 joint targets in radians, in the order :data:`JOINT_NAMES`:
R1, R2, R3, L1, L2, L3 × (TC, CTr, FTi), then the backbone. :data:`JOINT_WINDOWS` are the
windows (degrees) onto which a motor command m ∈ [-1, 1] maps linearly for this model: they are
the windows with which the open-loop tripod walks forward (tests/test_robot.py).
"""
from __future__ import annotations

import math
import os
import sys
import tempfile
import time
from typing import Iterator

import numpy as np
import pybullet
from pydantic import BaseModel, ConfigDict, Field

from cpgflow.runtime.errors import RunError

LEGS = ("R1", "R2", "R3", "L1", "L2", "L3")
LEG_JOINTS = ("TC", "CTr", "FTi")
JOINT_NAMES = tuple(f"{leg}_{j}" for leg in LEGS for j in LEG_JOINTS) + ("BJ",)
N_JOINTS = len(JOINT_NAMES)  # 19

#: leg position along the body: front (1), middle (2), hind (3)
POSITION = {"1": "front", "2": "middle", "3": "hind"}

#: Joint windows in degrees (m = -1 -> first value, m = +1 -> second), decided by this model
#: (spec §5 [D]). TC: backward..forward; CTr: down (stance)..up (swing); FTi: flexed..extended.
#: The TC windows are shifted forward for the front legs and backward for the hind legs (as on
#: AMOS II), keeping 14 cm leg spacing free of foot collisions.
JOINT_WINDOWS: dict[str, dict[str, tuple[float, float]]] = {
    "front":  {"TC": (-5.0, 35.0),  "CTr": (-25.0, 10.0), "FTi": (0.0, 20.0)},
    "middle": {"TC": (-20.0, 20.0), "CTr": (-25.0, 10.0), "FTi": (0.0, 20.0)},
    "hind":   {"TC": (-35.0, 5.0),  "CTr": (-25.0, 10.0), "FTi": (0.0, 20.0)},
}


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
    #: pybullet's positional friction correction on the feet: without it a standing robot creeps
    #: (0.5 cm/s at 20 solver iterations, 1.6 mm/s at 50) because the solver never quite
    #: cancels the tangential velocity of a loaded foot
    friction_anchor: bool = Field(True, description="anchor the feet's static friction")


class Servo(_Model):
    """A position-controlled servomotor: torque and speed limits, controller gains."""

    force: float = Field(gt=0, description="maximum torque, N·m")
    velocity: float = Field(gt=0, description="maximum speed, rad/s")
    kp: float = Field(0.3, gt=0, description="pybullet positionGain")
    kd: float = Field(1.0, ge=0, description="pybullet velocityGain")


class Physics(_Model):
    time_step: float = Field(1 / 240, gt=0, description="physics step, s")
    steps_per_tick: int = Field(8, ge=1, description="physics steps per control tick")
    solver_iterations: int = Field(50, ge=1)
    gravity: float = Field(9.81, ge=0, description="m/s^2")

    @property
    def control_dt(self) -> float:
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
    leg_servo: Servo = Servo(force=2.5, velocity=6.5)
    backbone_servo: Servo = Servo(force=5.0, velocity=3.0)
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
        return (self.front.mass + self.rear.mass
                + 6 * (lg.coxa_mass + lg.femur_mass + lg.tibia_mass + lg.foot_mass))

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


# ----- URDF ------------------------------------------------------------------------------------

def _box_inertia(m: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    return m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12


def _cyl_inertia(m: float, r: float, h: float) -> tuple[float, float, float]:
    """About the centre, cylinder axis along z."""
    side = m * (3 * r * r + h * h) / 12
    return side, side, m * r * r / 2


def _v(xs) -> str:
    return " ".join(f"{x:.6g}" for x in xs)


def _link(name: str, mass: float, inertia: tuple[float, float, float], geometry: str,
          xyz=(0, 0, 0), rpy=(0, 0, 0), collide: bool = True) -> str:
    origin = f'<origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>'
    ixx, iyy, izz = inertia
    col = f"<collision>{origin}<geometry>{geometry}</geometry></collision>" if collide else ""
    return (f'<link name="{name}"><inertial>{origin}<mass value="{mass:.6g}"/>'
            f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>'
            f"</inertial><visual>{origin}<geometry>{geometry}</geometry></visual>{col}</link>")


def _joint(name: str, kind: str, parent: str, child: str, xyz, axis=(0, 0, 1),
           limit: tuple[float, float] | None = None, servo: Servo | None = None) -> str:
    lim = ""
    if limit is not None and servo is not None:
        lo, hi = np.radians(limit)
        lim = (f'<limit lower="{lo:.6g}" upper="{hi:.6g}" effort="{servo.force:.6g}" '
               f'velocity="{servo.velocity:.6g}"/>')
    ax = f'<axis xyz="{_v(axis)}"/>' if kind != "fixed" else ""
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{_v(xyz)}" rpy="0 0 0"/>{ax}{lim}</joint>')


def _leg_urdf(p: HexapodParams, leg: str, parent: str, mount: tuple[float, float, float]) -> Iterator[str]:
    lg, s = p.leg, (1.0 if leg[0] == "L" else -1.0)   # s: +1 left (+y), -1 right
    along_y = (math.pi / 2, 0, 0)                      # cylinder axis z -> y
    yield _link(f"{leg}_coxa", lg.coxa_mass, _cyl_inertia(lg.coxa_mass, lg.coxa_radius, lg.coxa_length),
                f'<cylinder radius="{lg.coxa_radius}" length="{lg.coxa_length}"/>',
                (0, s * lg.coxa_length / 2, 0), along_y)
    yield _link(f"{leg}_femur", lg.femur_mass, _cyl_inertia(lg.femur_mass, lg.femur_radius, lg.femur_length),
                f'<cylinder radius="{lg.femur_radius}" length="{lg.femur_length}"/>',
                (0, s * lg.femur_length / 2, 0), along_y)
    yield _link(f"{leg}_tibia", lg.tibia_mass, _cyl_inertia(lg.tibia_mass, lg.tibia_radius, lg.tibia_length),
                f'<cylinder radius="{lg.tibia_radius}" length="{lg.tibia_length}"/>',
                (0, 0, -lg.tibia_length / 2))
    r = lg.foot_radius
    yield _link(f"{leg}_foot", lg.foot_mass, (0.4 * lg.foot_mass * r * r,) * 3, f'<sphere radius="{r}"/>')
    # axes give the paper's signs on both sides: TC + forward, CTr + up, FTi + outward
    yield _joint(f"{leg}_TC", "revolute", parent, f"{leg}_coxa", mount, (0, 0, -s), p.tc_limit, p.leg_servo)
    yield _joint(f"{leg}_CTr", "revolute", f"{leg}_coxa", f"{leg}_femur", (0, s * lg.coxa_length, 0),
                 (s, 0, 0), p.ctr_limit, p.leg_servo)
    yield _joint(f"{leg}_FTi", "revolute", f"{leg}_femur", f"{leg}_tibia", (0, s * lg.femur_length, 0),
                 (s, 0, 0), p.fti_limit, p.leg_servo)
    yield _joint(f"{leg}_foot_joint", "fixed", f"{leg}_tibia", f"{leg}_foot", (0, 0, -lg.tibia_length))


def urdf(p: HexapodParams) -> str:
    """The URDF of the model: base = rear segment, backbone joint (pitch) to the front segment."""
    def box(name: str, seg: Segment, xyz=(0, 0, 0)) -> str:
        return _link(name, seg.mass,
                     _box_inertia(seg.mass, seg.length, seg.width, seg.height),
                     f'<box size="{_v((seg.length, seg.width, seg.height))}"/>', xyz)

    # the front segment's link frame sits on the backbone axis, its box ahead of it
    front_centre = p.backbone_gap + p.front.length / 2
    parts = [box("rear", p.rear), box("front", p.front, (front_centre, 0, 0)),
             # axis -y: a positive angle lifts the front segment
             _joint("BJ", "revolute", "rear", "front", (p.rear.length / 2 + p.backbone_gap, 0, 0),
                    (0, -1, 0), p.backbone_limit, p.backbone_servo)]
    for leg in LEGS:
        side = 1.0 if leg[0] == "L" else -1.0
        if leg[1] == "1":
            parent, x, seg = "front", front_centre + p.front_leg_x, p.front
        else:
            parent, x, seg = "rear", (p.middle_leg_x if leg[1] == "2" else p.hind_leg_x), p.rear
        parts += _leg_urdf(p, leg, parent, (x, side * seg.width / 2, 0))
    return '<?xml version="1.0"?>\n<robot name="amos_wd06">' + "".join(parts) + "</robot>\n"


# ----- the simulation --------------------------------------------------------------------------

#: collision group of the robot's links: rays are cast with a mask that excludes it, so the IR and
#: LDR sensors never see the robot's own legs
ROBOT_GROUP = 0x4
RAY_MASK = 0xFFFF & ~ROBOT_GROUP


class Hexapod:
    """One robot in one pybullet world (its own physics client, DIRECT unless ``gui``).

    ``step(targets)`` is one control tick: exactly one ``setJointMotorControlArray`` call, then
    ``steps_per_tick`` physics steps; the sensors (:class:`cpgflow.robots.sensors.Sensors`) then
    read the state. Deterministic: the same world, parameters, seed and command sequence give
    bit-identical states and sensor values.
    """

    def __init__(self, world=None, params: HexapodParams | None = None, sensors=None,
                 seed: int = 0, gui: bool = False):
        from . import worlds as _worlds
        from .sensors import SensorParams, Sensors

        self.params = p = params or HexapodParams()
        self.world = _worlds.resolve(world)
        self.gui = gui
        if gui and sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            # pybullet would end the whole process ("cannot connect to X server")
            raise RunError("the pybullet window (--gui) needs a display, and DISPLAY is not set; run without --gui")
        self.cid = cid = pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)
        pybullet.setPhysicsEngineParameter(fixedTimeStep=p.physics.time_step, numSubSteps=0,
                                           numSolverIterations=p.physics.solver_iterations,
                                           deterministicOverlappingPairs=1, physicsClientId=cid)
        pybullet.setGravity(0, 0, -p.physics.gravity, physicsClientId=cid)
        self.env = _worlds.build(cid, self.world)
        self.robot = self._load()
        self.lower, self.upper = p.limits()
        self.tick = 0
        self.targets = p.neutral_pose()
        self.sensors = Sensors(self, sensors or SensorParams(), seed=seed)
        self.reading = self.sensors.read()

    def _load(self) -> int:
        p, cid = self.params, self.cid
        x, y = self.world.start.position
        z = self.env.height_at(x, y) + p.stand_height() + 0.005
        orn = pybullet.getQuaternionFromEuler([0, 0, math.radians(self.world.start.yaw_deg)])
        fd, path = tempfile.mkstemp(suffix=".urdf", prefix="amos_wd06_")
        try:
            with os.fdopen(fd, "w") as fh:
                fh.write(urdf(p))
            robot = pybullet.loadURDF(path, [x, y, z], orn, flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
                                      physicsClientId=cid)
        finally:
            os.unlink(path)
        info = [pybullet.getJointInfo(robot, i, physicsClientId=cid)
                for i in range(pybullet.getNumJoints(robot, physicsClientId=cid))]
        joint = {j[1].decode(): j[0] for j in info}
        #: link index by URDF link name ("rear" is the base, -1)
        self.link = {"rear": -1, **{j[12].decode(): j[0] for j in info}}
        self.joint_index = [joint[n] for n in JOINT_NAMES]
        self.foot_links = [self.link[f"{leg}_foot"] for leg in LEGS]
        pybullet.changeDynamics(robot, -1, activationState=pybullet.ACTIVATION_STATE_DISABLE_SLEEPING,
                                physicsClientId=cid)
        for link in self.link.values():
            pybullet.setCollisionFilterGroupMask(robot, link, ROBOT_GROUP, 0xFFFF, physicsClientId=cid)
        for link in self.foot_links:
            pybullet.changeDynamics(robot, link, lateralFriction=p.leg.foot_friction,
                                    frictionAnchor=int(p.leg.friction_anchor), physicsClientId=cid)
        servos = [p.leg_servo] * 18 + [p.backbone_servo]
        for j, q, servo in zip(self.joint_index, p.neutral_pose(), servos):
            pybullet.resetJointState(robot, j, q, physicsClientId=cid)
            # the servo speed limit is the motor's velocity clamp: setJointMotorControlArray cannot
            # set it but keeps it. (changeDynamics' maxJointVelocity is one clamp for the whole
            # body, base included, not a per-joint limit.) This also replaces the default motors.
            pybullet.setJointMotorControl2(robot, j, pybullet.POSITION_CONTROL, targetPosition=q,
                                           force=servo.force, maxVelocity=servo.velocity,
                                           positionGain=servo.kp, velocityGain=servo.kd,
                                           physicsClientId=cid)
        self._forces = [s.force for s in servos]
        self._kp = [s.kp for s in servos]
        self._kd = [s.kd for s in servos]
        return robot

    # ----- control -----------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time at the end of the last tick, s."""
        return self.tick * self.params.physics.control_dt

    def _command(self, targets: np.ndarray) -> None:
        pybullet.setJointMotorControlArray(self.robot, self.joint_index, pybullet.POSITION_CONTROL,
                                           targetPositions=targets.tolist(), forces=self._forces,
                                           positionGains=self._kp, velocityGains=self._kd,
                                           physicsClientId=self.cid)

    def step(self, targets) -> dict[str, np.ndarray | float]:
        """One control tick with the 19 joint targets (radians, command order, clipped to the
        joint limits); returns the sensor readings after the tick."""
        t = np.asarray(targets, dtype=float)
        if t.shape != (N_JOINTS,):
            raise ValueError(f"expected {N_JOINTS} joint targets ({', '.join(JOINT_NAMES)}), "
                             f"got shape {t.shape}")
        self.targets = np.clip(t, self.lower, self.upper)
        self.env.update(self, self.time)
        self._command(self.targets)
        for _ in range(self.params.physics.steps_per_tick):
            pybullet.stepSimulation(physicsClientId=self.cid)
        self.tick += 1
        self.reading = self.sensors.read()
        if self.gui:
            self._pace()
        return self.reading

    def _pace(self) -> None:
        """With a window, hold the simulation to real time (headless runs go as fast as they can)."""
        now = time.perf_counter()
        if self.tick == 1:
            self._wall0 = now - self.params.physics.control_dt
        ahead = self._wall0 + self.time - now
        if ahead > 0:
            time.sleep(ahead)

    # ----- state -------------------------------------------------------------------------------
    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Position (m) and orientation quaternion (x, y, z, w) of the rear segment (the base)."""
        pos, orn = pybullet.getBasePositionAndOrientation(self.robot, physicsClientId=self.cid)
        return np.array(pos), np.array(orn)

    def pose(self) -> np.ndarray:
        """x, y, z (m) of the base in the world and its heading (yaw, rad): for recordings."""
        pos, orn = pybullet.getBasePositionAndOrientation(self.robot, physicsClientId=self.cid)
        return np.array([*pos, pybullet.getEulerFromQuaternion(orn)[2]])

    def feet(self) -> np.ndarray:
        """(6, 3): x, y, z (m) of the foot centres R1..L3 in the world: for recordings."""
        links = pybullet.getLinkStates(self.robot, self.foot_links, physicsClientId=self.cid)
        return np.array([s[0] for s in links])

    def joint_states(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions (rad), velocities (rad/s) and applied motor torques (N·m), command order."""
        s = pybullet.getJointStates(self.robot, self.joint_index, physicsClientId=self.cid)
        return (np.array([x[0] for x in s]), np.array([x[1] for x in s]), np.array([x[3] for x in s]))

    def close(self) -> None:
        if self.cid is not None:
            pybullet.disconnect(physicsClientId=self.cid)
            self.cid = None

    def __enter__(self) -> "Hexapod":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
