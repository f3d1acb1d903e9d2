"""The simulated hexapod: one robot (robots/model.py, its URDF from robots/urdf.py) in one world
(robots/env.py), its own pybullet client, servo joints, the 20 sensors (robots/sensors.py).

:class:`Hexapod` is also the robot's scripting API: experiments place it, turn it over and back,
push it, ask whether it touches an obstacle, and watch every tick with an observer, without
calling pybullet themselves. Its whole state can be saved and restored, also into another
client of the same robot and world (:meth:`Hexapod.save_state`).
"""

from __future__ import annotations

import itertools
import math
import os
import sys
import tempfile
import time
from collections import OrderedDict
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pybullet

from cpgflow.runtime.errors import RunError

from . import worlds as _worlds
from .channels import SensorParams
from .env import Env, EnvState
from .model import JOINT_NAMES, LEGS, N_JOINTS, HexapodParams
from .sensors import ROBOT_GROUP, Sensors
from .urdf import urdf

#: m: a robot is put down this far above its standing height (loading, :meth:`Hexapod.place`),
#: so that no foot starts inside the ground
DROP = 0.005
#: in-memory pybullet states a robot keeps for snapshots restored more than once (older ones are
#: removed from pybullet): memory stays bounded however many checkpoints a run takes
CACHED_STATES = 8
#: ``save_state`` writes pybullet's state to a file and reads it back: in memory where possible
_TMP_DIR = "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else None
_serials = itertools.count()

#: ``fn(robot)``, called after every control tick; an observer object may also have
#: ``save_state() -> Any`` and ``restore_state(state)`` to be saved and restored with the robot
Observer = Callable[["Hexapod"], Any]


@dataclass(frozen=True, eq=False)
class HexapodState:
    """Everything :meth:`Hexapod.restore_state` needs to put a robot back exactly: pybullet's
    state as a ``.bullet`` image (so it restores into any client holding the same robot and
    world, not only the one that saved it) and what pybullet does not keep."""

    model: tuple  # (world, robot params, sensor params): restores only into the same
    bullet: bytes  # pybullet's saveBullet image of every body
    tick: int
    targets: np.ndarray  # the last joint targets (the motors hold them)
    reading: dict  # the last sensor reading
    noise: Mapping[str, Any]  # the sensor-noise generator's bit-generator state
    env: EnvState  # the scripted events: predators' onset poses, which left, last time
    observers: tuple  # (observer, its saved state) for observers that save theirs
    serial: int  # identifies the snapshot in a robot's cache of in-memory states


def _copy_reading(reading: dict) -> dict:
    return {k: v.copy() if isinstance(v, np.ndarray) else v for k, v in reading.items()}


class Hexapod:
    """One robot in one pybullet world (its own physics client, DIRECT unless ``gui``).

    ``step(targets)`` is one control tick: exactly one ``setJointMotorControlArray`` call, then
    ``steps_per_tick`` physics steps; the sensors (:class:`cpgflow.robots.sensors.Sensors`) then
    read the state, and the observers are called. Deterministic: the same world, parameters, seed
    and command sequence give bit-identical states and sensor values.

    pybullet allows one window per process: a robot that asks for ``gui`` while another robot's
    window is open (a clone of a GUI simulator, instances 1.. of a batch) runs headless.
    """

    #: the client showing the one pybullet window of this process, if any
    _window: int | None = None

    def __init__(
        self,
        world=None,
        params: HexapodParams | None = None,
        sensors: SensorParams | None = None,
        seed: int = 0,
        gui: bool = False,
    ):
        self.params = params or HexapodParams()
        self.world = _worlds.resolve(world)
        self._observers: list[Observer] = []
        self._wall0: float | None = None
        #: snapshot serial -> its in-memory pybullet state (None: restored once, from its image)
        self._states: OrderedDict[int, int | None] = OrderedDict()
        self.cid: int | None = self._connect(gui)
        cid = self.cid
        try:
            self._build(cid, sensors or SensorParams(), seed)
        except BaseException:
            self.close()
            raise

    def _build(self, cid: int, sensors: SensorParams, seed: int) -> None:
        p = self.params
        pybullet.setPhysicsEngineParameter(
            fixedTimeStep=p.physics.time_step,
            numSubSteps=0,
            numSolverIterations=p.physics.solver_iterations,
            deterministicOverlappingPairs=1,
            physicsClientId=cid,
        )
        pybullet.setGravity(0, 0, -p.physics.gravity, physicsClientId=cid)
        self.env = Env(cid, self.world)
        self.robot = self._load()
        self.lower, self.upper = p.limits()
        self.tick = 0
        self.targets = p.neutral_pose()
        self.sensors = Sensors(self, sensors, seed=seed)
        self.reading = self.sensors.read()
        self._model = (self.world, self.params, self.sensors.params)

    def _connect(self, gui: bool) -> int:
        self.gui = gui and Hexapod._window is None
        if (
            self.gui
            and sys.platform.startswith("linux")
            and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
        ):
            # pybullet would end the whole process ("cannot connect to X server")
            raise RunError(
                "the pybullet window (--gui) needs a display, and DISPLAY is not set; run without --gui"
            )
        cid = pybullet.connect(pybullet.GUI if self.gui else pybullet.DIRECT)
        if self.gui:
            Hexapod._window = cid
        return cid

    def _load(self) -> int:
        p, cid = self.params, self.cid
        x, y = self.world.start.position
        z = self.env.height_at(x, y) + p.stand_height() + DROP
        orn = pybullet.getQuaternionFromEuler([0, 0, math.radians(self.world.start.yaw_deg)])
        fd, path = tempfile.mkstemp(suffix=".urdf", prefix="amos_wd06_")
        try:
            with os.fdopen(fd, "w") as fh:
                fh.write(urdf(p))
            robot = pybullet.loadURDF(
                path, [x, y, z], orn, flags=pybullet.URDF_USE_INERTIA_FROM_FILE, physicsClientId=cid
            )
        finally:
            os.unlink(path)
        info = [
            pybullet.getJointInfo(robot, i, physicsClientId=cid)
            for i in range(pybullet.getNumJoints(robot, physicsClientId=cid))
        ]
        joint = {j[1].decode(): j[0] for j in info}
        #: link index by URDF link name ("rear" is the base, -1)
        self.link = {"rear": -1, **{j[12].decode(): j[0] for j in info}}
        self.joint_index = [joint[n] for n in JOINT_NAMES]
        self.foot_links = [self.link[f"{leg}_foot"] for leg in LEGS]
        pybullet.changeDynamics(
            robot, -1, activationState=pybullet.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=cid
        )
        for link in self.link.values():
            pybullet.setCollisionFilterGroupMask(robot, link, ROBOT_GROUP, 0xFFFF, physicsClientId=cid)
        for link in self.foot_links:
            pybullet.changeDynamics(
                robot,
                link,
                lateralFriction=p.leg.foot_friction,
                frictionAnchor=int(p.leg.friction_anchor),
                physicsClientId=cid,
            )
        servos = [p.leg_servo] * 18 + [p.backbone_servo]
        for j, q, servo in zip(self.joint_index, p.neutral_pose(), servos):
            pybullet.resetJointState(robot, j, q, physicsClientId=cid)
            # the servo speed limit is the motor's velocity clamp: setJointMotorControlArray cannot
            # set it but keeps it. (changeDynamics' maxJointVelocity is one clamp for the whole
            # body, base included, not a per-joint limit.) This also replaces the default motors.
            pybullet.setJointMotorControl2(
                robot,
                j,
                pybullet.POSITION_CONTROL,
                targetPosition=q,
                force=servo.force,
                maxVelocity=servo.velocity,
                positionGain=servo.kp,
                velocityGain=servo.kd,
                physicsClientId=cid,
            )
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
        pybullet.setJointMotorControlArray(
            self.robot,
            self.joint_index,
            pybullet.POSITION_CONTROL,
            targetPositions=targets.tolist(),
            forces=self._forces,
            positionGains=self._kp,
            velocityGains=self._kd,
            physicsClientId=self.cid,
        )

    def step(self, targets) -> dict[str, np.ndarray | float]:
        """One control tick with the 19 joint targets (radians, command order, clipped to the
        joint limits); returns the sensor readings after the tick."""
        t = np.asarray(targets, dtype=float)
        if t.shape != (N_JOINTS,):
            raise ValueError(
                f"expected {N_JOINTS} joint targets ({', '.join(JOINT_NAMES)}), got shape {t.shape}"
            )
        self.targets = np.clip(t, self.lower, self.upper)
        self.env.update(self, self.time)
        self._command(self.targets)
        for _ in range(self.params.physics.steps_per_tick):
            pybullet.stepSimulation(physicsClientId=self.cid)
        self.tick += 1
        self.reading = self.sensors.read()
        for fn in self._observers:
            fn(self)
        if self.gui:
            self._pace()
        return self.reading

    def _pace(self) -> None:
        """With a window, hold the simulation to real time (headless runs go as fast as they can)."""
        now = time.perf_counter()
        if self._wall0 is None:  # the first tick shown, or the first after a restore
            self._wall0 = now - self.time
        ahead = self._wall0 + self.time - now
        if ahead > 0:
            time.sleep(ahead)

    # ----- scripting -----------------------------------------------------------------------------
    def place(
        self,
        *,
        x: float | None = None,
        y: float | None = None,
        yaw_deg: float | None = None,
        roll_deg: float = 0.0,
        pitch_deg: float = 0.0,
        height: float | None = None,
    ) -> None:
        """Put the body (the base) at ``x``, ``y`` with heading ``yaw_deg``, tilted by ``roll_deg``
        and ``pitch_deg``, its centre ``height`` m above the ground there, at rest (no linear or
        angular velocity); the joints stay as they are. Defaults: where it is, heading as it
        faces, level, standing height (plus 5 mm, so no foot starts in the ground)."""
        pos, _ = self.base_pose()
        x = float(pos[0]) if x is None else float(x)
        y = float(pos[1]) if y is None else float(y)
        yaw = self.heading() if yaw_deg is None else math.radians(yaw_deg)
        z = self.env.height_at(x, y) + (self.params.stand_height() + DROP if height is None else height)
        orn = pybullet.getQuaternionFromEuler([math.radians(roll_deg), math.radians(pitch_deg), yaw])
        pybullet.resetBasePositionAndOrientation(self.robot, [x, y, z], orn, physicsClientId=self.cid)
        pybullet.resetBaseVelocity(self.robot, [0, 0, 0], [0, 0, 0], physicsClientId=self.cid)

    def turn_over(self) -> None:
        """Lay the robot on its back where it stands (a hand turns it over): rolled by 180°, its
        body centre 6 cm above the ground, at rest."""
        self.place(roll_deg=180.0, height=0.06)

    def turn_back(self) -> None:
        """Put the robot back on its feet where it lies, heading as it faces, 1 cm above its
        standing height (its legs are wherever the controller holds them), at rest."""
        self.place(height=self.params.stand_height() + 0.01)

    def push(self, velocity_xyz) -> None:
        """Add ``velocity_xyz`` (m/s, world frame) to the body's linear velocity (a shove)."""
        lin, ang = pybullet.getBaseVelocity(self.robot, physicsClientId=self.cid)
        v = np.asarray(lin) + np.asarray(velocity_xyz, dtype=float).reshape(3)
        pybullet.resetBaseVelocity(self.robot, v.tolist(), ang, physicsClientId=self.cid)

    def obstacle_contact(self, max_range: float = 0.5) -> tuple[bool, float]:
        """Whether any part of the robot touches an obstacle of the world (its ``obstacles``), and
        the clearance to the nearest one (m; ``max_range`` when none is that close, negative
        when penetrating)."""
        touch, near = False, float(max_range)
        for body in self.env.obstacle_ids:
            if pybullet.getContactPoints(bodyA=self.robot, bodyB=body, physicsClientId=self.cid):
                touch = True
            for c in pybullet.getClosestPoints(self.robot, body, max_range, physicsClientId=self.cid):
                near = min(near, c[8])
        return touch, near

    def add_observer(self, fn: Observer) -> Observer:
        """Call ``fn(robot)`` after every control tick (after the sensors have read); returns
        ``fn``. An observer that has ``save_state()`` / ``restore_state(state)`` is saved and
        restored with the robot (:meth:`save_state`). Observers belong to this robot: a clone's
        robots have none."""
        self._observers.append(fn)
        return fn

    def remove_observer(self, fn: Observer) -> None:
        self._observers.remove(fn)

    # ----- state -------------------------------------------------------------------------------
    def save_state(self) -> HexapodState:
        """A snapshot of the whole robot: pybullet's state (every body of the world) and what
        pybullet does not keep: the tick, the last targets and reading, the sensor-noise
        generator, the scripted events, the observers' own state. About 0.3 ms and 100 kB."""
        fd, path = tempfile.mkstemp(suffix=".bullet", prefix="amos_wd06_", dir=_TMP_DIR)
        os.close(fd)
        try:
            pybullet.saveBullet(path, physicsClientId=self.cid)
            with open(path, "rb") as fh:
                bullet = fh.read()
        finally:
            os.unlink(path)
        return HexapodState(
            self._model,
            bullet,
            self.tick,
            self.targets.copy(),
            _copy_reading(self.reading),
            self.sensors.rng.bit_generator.state,
            self.env.save_state(),
            tuple((fn, fn.save_state()) for fn in self._observers if hasattr(fn, "save_state")),
            next(_serials),
        )

    def restore_state(self, snap: HexapodState) -> None:
        """Put the robot back to ``snap``, taken from this robot or from another one of the same
        parameters in the same world (another client: a clone). From the .bullet image the first
        time (about 2.5 ms); a snapshot restored again (a reset, repeated trials from one
        checkpoint) is kept as an in-memory pybullet state and restores in about 0.05 ms."""
        if snap.model is not self._model and snap.model != self._model:
            raise RunError(
                "this robot state was saved from a robot of other parameters or in another "
                "world: it restores only into the same robot in the same world"
            )
        self._restore_physics(snap)
        self.tick = snap.tick
        self.targets = snap.targets.copy()
        self.reading = _copy_reading(snap.reading)
        self.sensors.rng.bit_generator.state = snap.noise
        self.env.restore_state(snap.env)
        for fn, state in snap.observers:
            if any(fn is mine for mine in self._observers):
                fn.restore_state(state)
        self._wall0 = None
        self._command(self.targets)  # the motors hold the last targets, as when it was saved

    def _restore_physics(self, snap: HexapodState) -> None:
        states, cid = self._states, self.cid
        sid = states.get(snap.serial)
        if sid is not None:
            pybullet.restoreState(stateId=sid, physicsClientId=cid)
            states.move_to_end(snap.serial)
            return
        fd, path = tempfile.mkstemp(suffix=".bullet", prefix="amos_wd06_", dir=_TMP_DIR)
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(snap.bullet)
            pybullet.restoreState(fileName=path, physicsClientId=cid)
        finally:
            os.unlink(path)
        # the second restore of a snapshot keeps it in memory: a one-off restore (a clone) does
        # not pay for saveState (about 2.4 ms)
        states[snap.serial] = pybullet.saveState(physicsClientId=cid) if snap.serial in states else None
        states.move_to_end(snap.serial)
        while len(states) > CACHED_STATES:
            _, old = states.popitem(last=False)
            if old is not None:
                pybullet.removeState(old, physicsClientId=cid)

    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Position (m) and orientation quaternion (x, y, z, w) of the rear segment (the base)."""
        pos, orn = pybullet.getBasePositionAndOrientation(self.robot, physicsClientId=self.cid)
        return np.array(pos), np.array(orn)

    def heading(self) -> float:
        """Where the body faces in the ground plane, rad (its long axis; the same on its back)."""
        _, orn = pybullet.getBasePositionAndOrientation(self.robot, physicsClientId=self.cid)
        yaw = pybullet.getEulerFromQuaternion(orn)[2]  # the yaw recordings use (pose())
        m = pybullet.getMatrixFromQuaternion(orn)
        if math.hypot(m[0], m[3]) < 1e-6:  # standing on its nose or tail
            return yaw
        axis = math.atan2(m[3], m[0])
        # the Euler decomposition may flip the yaw by π (on its back); the long axis cannot
        return yaw if abs(math.remainder(yaw - axis, 2 * math.pi)) < 1e-6 else axis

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
        """Disconnect the physics client (idempotent)."""
        if self.cid is not None:
            pybullet.disconnect(physicsClientId=self.cid)
            if Hexapod._window == self.cid:
                Hexapod._window = None
            self.cid = None
            self._states.clear()

    def __enter__(self) -> Hexapod:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
