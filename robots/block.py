"""The simulated robot as a graph block: 19 joint targets in, the 20 sensor channels out (plus
``pose`` and ``feet``, the simulator's ground truth of where the body and the feet are, for
recordings and plots).

In a graph file: ``type: AMOSWD06`` (graphs/amos_wd06_closed_loop.yaml closes the loop). The
block has no direct feedthrough: its outputs at tick t are the readings after the physics of tick
t-1 (the physics step is the delay), so a controller loop through it needs no extra UnitDelay.
One graph tick is one control tick: the block demands ``time_step * steps_per_tick`` seconds per
tick (:meth:`AMOSWD06.tick_seconds`), and the graph's ``dt`` follows.

The physics worlds are the simulator's, not the block's: :meth:`AMOSWD06.open_resource` opens
one :class:`Robots` per simulator, one pybullet world per batch instance, which the simulator
checkpoints, restores, clones, resets and closes with the rest of its context
(``sim.resource("robot")[0]`` is instance 0's :class:`~cpgflow.robots.hexapod.Hexapod`).
Importing this module does not import pybullet: a world is opened only when a simulator is built.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import BaseModel, Field

from cpgflow.runtime import Block, In, Out, State, register

from .channels import CHANNELS, Noise, SensorParams
from .model import JOINT_NAMES, N_JOINTS, HexapodParams, Physics, Servo

if TYPE_CHECKING:
    from .hexapod import Hexapod, HexapodState

POSE = Out(
    "pose",
    shape=(4,),
    state="pose",
    unit="m, m, m, rad",
    doc="ground truth, not a sensor: base x, y, z in the world and heading (yaw)",
)
FEET = Out(
    "feet",
    shape=(6, 3),
    state="feet",
    unit="m",
    doc="ground truth, not a sensor: x, y, z of the feet R1, R2, R3, L1, L2, L3 in the world",
)


class Robots(Sequence["Hexapod"]):
    """The robot block's resource: one :class:`~cpgflow.robots.hexapod.Hexapod` (its own pybullet
    world) per batch instance. Its snapshot is one :class:`~cpgflow.robots.hexapod.HexapodState`
    per instance, which restores into these robots or into another block's of the same parameters
    (a clone's)."""

    def __init__(self, robots: Sequence[Hexapod]):
        self._robots = tuple(robots)

    def __getitem__(self, k):
        return self._robots[k]

    def __len__(self) -> int:
        return len(self._robots)

    def snapshot(self) -> tuple[HexapodState, ...]:
        return tuple(r.save_state() for r in self._robots)

    def restore(self, snapshot: tuple[HexapodState, ...]) -> None:
        if len(snapshot) != len(self._robots):
            raise ValueError(f"a snapshot of {len(snapshot)} robots cannot restore {len(self._robots)}")
        for robot, snap in zip(self._robots, snapshot):
            robot.restore_state(snap)

    def close(self) -> None:
        for robot in self._robots:
            robot.close()

    def __repr__(self) -> str:
        return f"Robots({len(self)} × {self._robots[0].world.name if self._robots else '-'})"


def _like(model: type[BaseModel], name: str) -> Any:
    """A field of one of the model's parameter classes, default and constraints included: the
    block's parameters are those of robots/model.py, never typed twice."""
    return copy.copy(model.model_fields[name])


@register
class AMOSWD06(Block):
    """The hexapod in pybullet (robots/hexapod.py); one world per batch instance."""

    kind = "robot"

    class Params(BaseModel):
        world: str = Field("flat", description="a shipped world name or a world YAML file")
        seed: int = Field(0, ge=0, le=2**32 - 1, description="sensor-noise seed (instance k: seed + k)")
        noise: Noise = Field(default_factory=dict, description="Gaussian noise std per channel, in its unit")
        time_step: float = _like(Physics, "time_step")
        steps_per_tick: int = _like(Physics, "steps_per_tick")
        solver_iterations: int = _like(Physics, "solver_iterations")
        leg_servo: Servo = _like(HexapodParams, "leg_servo")
        gui: bool = Field(False, description="show instance 0 in the pybullet window (one per process)")

    inputs = (In("targets", shape=(N_JOINTS,), unit="rad", doc="joint targets: " + ", ".join(JOINT_NAMES)),)
    outputs = tuple(Out(c.name, shape=c.shape, state=c.name, unit=c.unit, doc=c.doc) for c in CHANNELS) + (
        POSE,
        FEET,
    )

    states = tuple(State(c.name, shape=c.shape) for c in CHANNELS) + (
        State("pose", shape=(4,)),
        State("feet", shape=(6, 3)),
    )

    @property
    def control_dt(self) -> float:
        """Seconds per graph tick: ``time_step * steps_per_tick``."""
        return self.time_step * self.steps_per_tick

    def tick_seconds(self) -> float:
        return self.control_dt

    def hexapod_params(self) -> HexapodParams:
        return HexapodParams(
            physics=Physics(
                time_step=self.time_step,
                steps_per_tick=self.steps_per_tick,
                solver_iterations=self.solver_iterations,
            ),
            leg_servo=self.leg_servo,
        )

    def open_resource(self) -> Robots:
        """One robot per batch instance in its own world; instance k's sensor noise is seeded
        ``seed + k``."""
        from .hexapod import Hexapod  # pybullet is imported here, when a simulator is built

        params, sensors = self.hexapod_params(), SensorParams(noise=self.noise)
        robots: list[Hexapod] = []
        try:
            for k in range(self.batch):
                robots.append(Hexapod(self.world, params, sensors, seed=self.seed + k, gui=self.gui))
        except BaseException:
            for r in robots:
                r.close()
            raise
        return Robots(robots)

    def initial_state(self, resource: Robots | None = None) -> dict[str, np.ndarray]:
        """The robots' first readings (after loading, before any tick)."""
        if resource is None:
            raise TypeError("AMOSWD06.initial_state reads the robots the simulator opened: pass resource=")
        state = {
            c.name: np.array([r.reading[c.name] for r in resource], dtype=float).reshape(self.batch, *c.shape)
            for c in CHANNELS
        }
        state["pose"] = np.array([r.pose() for r in resource])
        state["feet"] = np.array([r.feet() for r in resource])
        return state

    def update(self, targets, resource: Robots):
        if np.ndim(targets) == 1:  # single mode
            robot = resource[0]
            r = robot.step(targets)
            return (*(r[c.name] for c in CHANNELS), robot.pose(), robot.feet())
        rs = [robot.step(t) for robot, t in zip(resource, targets)]
        return (
            *(np.array([r[c.name] for r in rs]) for c in CHANNELS),
            np.array([robot.pose() for robot in resource]),
            np.array([robot.feet() for robot in resource]),
        )
