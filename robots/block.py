"""The simulated robot as a graph block: 19 joint targets in, the 20 sensor channels out (plus
``pose`` and ``feet``, the simulator's ground truth of where the body and the feet are, for
recordings and plots).

In a graph file: ``type: AMOSWD06`` (graphs/amos_wd06_closed_loop.yaml closes the loop). The
block has no direct feedthrough: its outputs at tick t are the readings after the physics of tick
t-1 (the physics step is the delay), so a controller loop through it needs no extra UnitDelay.
One graph tick is one control tick: set the graph's ``dt`` to the robot's ``control_dt``
(``time_step * steps_per_tick``).

The physics state lives in pybullet, not in the simulator's context: ``reset`` rebuilds the
world(s), but a checkpoint or clone of the context does not copy the robot.
"""
from __future__ import annotations

import numpy as np
from pydantic import BaseModel, Field

from cpgflow.runtime import Block, In, Out, State, register

from .hexapod import JOINT_NAMES, N_JOINTS, Hexapod, HexapodParams, Physics, Servo
from .sensors import CHANNELS, SensorParams

POSE = Out("pose", shape=(4,), state="pose", unit="m, m, m, rad",
           doc="ground truth, not a sensor: base x, y, z in the world and heading (yaw)")
FEET = Out("feet", shape=(6, 3), state="feet", unit="m",
           doc="ground truth, not a sensor: x, y, z of the feet R1, R2, R3, L1, L2, L3 in the world")


@register
class AMOSWD06(Block):
    """The hexapod in pybullet (robots/hexapod.py); one world per batch instance."""

    kind = "robot"

    class Params(BaseModel):
        world: str = Field("flat", description="a shipped world name or a world YAML file")
        seed: int = Field(0, description="seed of the sensor noise")
        noise: dict[str, float] = Field(default_factory=dict, description="noise std per channel")
        time_step: float = Field(1 / 240, gt=0, description="physics step, s")
        steps_per_tick: int = Field(8, ge=1, description="physics steps per graph tick")
        solver_iterations: int = Field(50, ge=1, description="pybullet numSolverIterations")
        leg_servo: Servo = Field(HexapodParams().leg_servo,
                                 description="the 18 leg servos: force (N·m), velocity (rad/s), kp, kd")
        gui: bool = False

    inputs = (In("targets", shape=(N_JOINTS,), unit="rad",
                 doc="joint targets: " + ", ".join(JOINT_NAMES)),)
    outputs = tuple(Out(c.name, shape=c.shape, state=c.name, unit=c.unit, doc=c.doc) for c in CHANNELS) + (POSE, FEET)

    states = tuple(State(c.name, shape=c.shape) for c in CHANNELS) + (State("pose", shape=(4,)),
                                                                      State("feet", shape=(6, 3)))

    @property
    def control_dt(self) -> float:
        """Seconds per graph tick: the graph's ``dt`` must be this."""
        return self.time_step * self.steps_per_tick

    def initial_state(self) -> dict[str, np.ndarray]:
        """(Re)build one robot per batch instance; their first readings are the initial state."""
        self.close()
        params = HexapodParams(physics=Physics(time_step=self.time_step, steps_per_tick=self.steps_per_tick,
                                               solver_iterations=self.solver_iterations),
                               leg_servo=self.leg_servo)
        sensors = SensorParams(noise=self.noise)
        self._robots = [Hexapod(self.world, params, sensors, seed=self.seed + k, gui=self.gui)
                        for k in range(self.batch)]
        state = {c.name: np.array([r.reading[c.name] for r in self._robots], dtype=float)
                 .reshape(self.batch, *c.shape) for c in CHANNELS}
        state["pose"] = np.array([r.pose() for r in self._robots])
        state["feet"] = np.array([r.feet() for r in self._robots])
        return state

    def update(self, targets):
        if np.ndim(targets) == 1:  # single mode
            robot = self._robots[0]
            r = robot.step(targets)
            return (*(r[c.name] for c in CHANNELS), robot.pose(), robot.feet())
        rs = [robot.step(t) for robot, t in zip(self._robots, targets)]
        return (*(np.array([r[c.name] for r in rs]) for c in CHANNELS),
                np.array([robot.pose() for robot in self._robots]),
                np.array([robot.feet() for robot in self._robots]))

    def close(self) -> None:
        for robot in getattr(self, "_robots", ()):
            robot.close()
        self._robots = []

    def __del__(self):
        try:
            self.close()
        except Exception:  # interpreter shutdown: pybullet may be gone already
            pass
