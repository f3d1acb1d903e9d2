"""The closed loop as a gymnasium environment, ``cpgflow/AMOSWD06-v0`` (registered on import)::

    import gymnasium
    env = gymnasium.make("cpgflow.experiments.gym_env:cpgflow/AMOSWD06-v0", world="flat")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.unwrapped.action_of(4))  # tripod

One step is one control tick of the compiled closed loop (``frame_skip`` ticks, 1/27 s each);
the simulator is built once per noise seed and reset between episodes (no rebuilding per step).

- **observation**: the robot's 20 sensor channels in their physical units (with the closed
  loop's sensor noise), one flat float64 vector of 23 numbers in ``CHANNELS`` order (GR has 3,
  IM 2; ``observation_names`` labels each number). A noise-free channel is bounded by its
  physical range (``Channel.range`` in robots/channels.py: FC >= 0 N, IR in [0, 0.8] m, UD and
  AW in [0, 1], ...; ``inf`` where physics sets no bound, as for GR); a channel with sensor
  noise (Gaussian) is unbounded, and never clipped: the observation is the recorded reading.
  ``sets=[("robot.noise", {})]`` switches the noise off.
- **action** (``action=``): ``"period"`` (default), a ``Discrete`` over Table 1's periods
  (:data:`PERIODS`, from blocks/selector.py; ``action_of(period)`` is the index of one), the whole
  controller below the gait selector running: the commanded period replaces the selector's, a
  graph input of the env's graph (:func:`env_graph`). ``"joints"``: the 19 joint targets in rad
  (a ``Box`` over the robot model's joint windows, or its joint limits with
  ``joint_range="limits"``; actions are clipped to it), the robot driven directly, no controller.
- **reward**: forward progress, metres along the world's x per step (``reward=`` takes a
  function of the base pose before and after a step, each x, y, z, yaw).
- **terminated** when the robot falls (upside-down detector, or tilted beyond
  ``FALL_TILT_DEG``, as ``falls`` counts them); **truncated** after ``max_episode_seconds``.
- **seed**: ``reset(seed=s)`` runs the sensor noise of ``cpgflow run --seed s``; ``reset()``
  draws the next episode's seed from the env's generator. The same seed and the same actions
  give bit-identical observations; a constant period p gives exactly the recording of
  ``cpgflow run --world W --seed s --set controller.gait.selector.force=p`` (its robot outputs,
  row 0 the reset's observation).
- ``render_mode="rgb_array"``: a frame of a camera following the robot, headless, from the
  renderer of the videos (robots/render.py: a world of its own that shows the robot's pose,
  EGL where its plugin loads, else the TinyRenderer; ``render_size`` is width, height).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from cpgflow.blocks.selector import DEFAULT_PERIOD, TABLE_1
from cpgflow.robots.actuators import AMOSWD06Joints
from cpgflow.robots.camera import Camera
from cpgflow.robots.channels import CHANNELS, as_vector
from cpgflow.robots.model import JOINT_NAMES, N_JOINTS, HexapodParams, Physics, window_arrays
from cpgflow.runtime import Graph, RunError, Simulator

from .closed_loop import paths as P
from .closed_loop.graph import closed_loop_graph
from .closed_loop.metrics import FALL_TILT_DEG, GAIT_NAMES

ENV_ID = "cpgflow/AMOSWD06-v0"
#: Table 1's target periods, ascending (0 = chaos): the period action's choices
PERIODS: tuple[int, ...] = tuple(sorted({p for p in TABLE_1.values() if p is not None} | {DEFAULT_PERIOD}))
ACTIONS = ("period", "joints")
JOINT_RANGES = ("windows", "limits")
#: the graph inputs the env drives: the commanded period, the joint targets
PERIOD_INPUT, TARGETS_INPUT = "period", "targets"

_ROBOT_IN = f"{P.ROBOT_BLOCK}.targets"
_UD, _IM = (path.rpartition(".")[2] for path in (P.UPSIDE_DOWN, P.INCLINE))

#: the default camera: close behind the robot's right (a Camera is frozen, so one serves all)
CAMERA = Camera()
#: ``reward(pose_before, pose_after)``: each pose is the base's x, y, z (m) and yaw (rad)
Reward = Callable[[np.ndarray, np.ndarray], float]


def forward_progress(before: np.ndarray, after: np.ndarray) -> float:
    """The default reward: metres the base moved along the world's x."""
    return float(after[0] - before[0])


def env_graph(
    action: str = "period", world: str | None = None, seed: int | None = None, sets: Sequence = ()
) -> Graph:
    """The closed-loop graph the env drives: with ``action="period"`` every reader of the gait
    selector's period (``controller.gait.p``) reads the graph input ``period`` instead, and the
    selector is gone; with ``action="joints"`` only the robot is left, its targets the graph
    input ``targets`` (rad). ``world`` and ``seed`` as :func:`closed_loop_graph` sets them;
    ``sets`` (``--set`` overrides) apply to the edited graph, so one that names a removed block
    is an error. A subgraph edited here has no file any more: saving the graph is refused."""
    _choice("action", action, ACTIONS)
    g = closed_loop_graph(world=world, seed=seed)
    if action == "joints":
        for name in [n for n in g.nodes if n != P.ROBOT_BLOCK]:
            g.remove(name)
        doc = "joint targets: " + ", ".join(JOINT_NAMES)
        g.add_input(TARGETS_INPUT, "float64", [N_JOINTS], unit="rad", doc=doc)
        g.connect(f"inputs.{TARGETS_INPUT}", _ROBOT_IN)
    else:
        _command_period(g)
    g.set_params(sets)
    return g


def _command_period(g: Graph) -> None:
    """Replace the gait selector of ``g`` by the graph input ``period``, fed down to it."""
    gait_path, _, port = P.PERIOD.rpartition(".")
    owner_path, _, gait = gait_path.rpartition(".")
    owner = g.find_block(owner_path).subgraph
    readers = [
        (node.name, p)
        for node in owner.nodes.values()
        for p, ref in node.inputs.items()
        if ref == f"{gait}.{port}"
    ]
    owner.remove(gait)
    doc = "the commanded target period (0 = chaos), in place of the gait selector's"
    owner.add_input(PERIOD_INPUT, "int64", default=DEFAULT_PERIOD, doc=doc)
    for name, p in readers:
        owner.connect(f"inputs.{PERIOD_INPUT}", f"{name}.{p}")
    for path in _prefixes(owner_path):  # every subgraph from the selector's owner up
        head, _, name = path.rpartition(".")
        outer = g if not head else g.find_block(head).subgraph
        outer.add_input(PERIOD_INPUT, "int64", default=DEFAULT_PERIOD, doc=doc)
        outer.connect(f"inputs.{PERIOD_INPUT}", f"{name}.{PERIOD_INPUT}")
        g.find_block(path).graph_file = None  # edited: no longer its file


def _prefixes(path: str) -> list[str]:
    """'a.b.c' -> ['a.b.c', 'a.b', 'a']: the subgraphs on the way to ``path``, innermost first."""
    parts = path.split(".")
    return [".".join(parts[:k]) for k in range(len(parts), 0, -1)]


def _choice(what: str, value: Any, choices: Sequence[str | None]) -> None:
    if value not in choices:
        raise RunError(f"{what} must be one of {', '.join(map(repr, choices))}, got {value!r}")


def _observation_space(noise: dict[str, float]) -> tuple[spaces.Box, tuple[str, ...]]:
    """The 20 channels as one flat Box, each noise-free one bounded by its physical range
    (robots/channels.py), each noisy one unbounded; the label of each number."""
    low, high, names = [], [], []
    for c in CHANNELS:
        n = math.prod(c.shape)
        lo, hi = c.range if not noise.get(c.name) else (-np.inf, np.inf)
        low += [lo] * n
        high += [hi] * n
        names += [c.name] if not c.shape else [f"{c.name}[{k}]" for k in range(n)]
    return spaces.Box(np.array(low), np.array(high), dtype=np.float64), tuple(names)


def _joint_space(joint_range: str) -> spaces.Box:
    """The 19 joint targets: the model's joint windows (legs) and the backbone angle the actuator
    interface holds, or the joint limits."""
    if joint_range == "limits":
        lo, hi = HexapodParams().limits()
    else:
        leg_lo, leg_hi = window_arrays()
        bj = math.radians(AMOSWD06Joints.Params.model_fields["backbone"].default)
        lo, hi = np.append(leg_lo, bj), np.append(leg_hi, bj)
    return spaces.Box(lo, hi, dtype=np.float64)


class AMOSWD06Env(gymnasium.Env):
    """The simulated AMOS-WD06 in a world, as a gymnasium environment (see the module)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": round(1 / Physics().control_dt)}

    def __init__(
        self,
        action: str = "period",
        world: str = "flat",
        frame_skip: int = 1,
        max_episode_seconds: float = 30.0,
        reward: Reward = forward_progress,
        joint_range: str = "windows",
        sets: Sequence[tuple[str, Any]] = (),
        render_mode: str | None = None,
        render_size: tuple[int, int] = (320, 240),
        camera: Camera = CAMERA,
    ):
        _choice("action", action, ACTIONS)
        _choice("joint_range", joint_range, JOINT_RANGES)
        _choice("render_mode", render_mode, (None, *self.metadata["render_modes"]))
        if isinstance(frame_skip, bool) or not isinstance(frame_skip, int) or frame_skip < 1:
            raise RunError(f"frame_skip must be an int >= 1 (control ticks per step), got {frame_skip!r}")
        self.action, self.world, self.frame_skip, self.reward_fn = action, world, frame_skip, reward
        self.render_mode, self.render_size, self.camera = render_mode, tuple(render_size), camera
        self.sets = list(sets)
        self._graph = env_graph(action, world=world, sets=self.sets)  # checked now: a bad --set fails here
        flat = self._graph.validate()
        self.tick_dt = float(flat.dt)  # seconds per control tick
        self.dt = self.tick_dt * frame_skip  # seconds per step
        if not max_episode_seconds > 0:
            raise RunError(f"max_episode_seconds must be > 0, got {max_episode_seconds!r}")
        self.max_episode_steps = max(1, int(round(max_episode_seconds / self.dt)))
        robot = flat.blocks[P.ROBOT_BLOCK].block
        self.observation_space, self.observation_names = _observation_space(robot.noise)
        self.periods = PERIODS
        self._box = None if action == "period" else _joint_space(joint_range)
        self.action_space = spaces.Discrete(len(PERIODS)) if self._box is None else self._box
        self.metadata = {**self.metadata, "render_fps": 1 / self.dt}
        self._sim: Simulator | None = None
        self._seed: int | None = None
        self._steps = 0
        self._pose: np.ndarray | None = None
        self._renderer: Any = None  # robots/render.py's Renderer, made by the first render()

    # ----- gymnasium ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        noise_seed = int(seed) if seed is not None else int(self.np_random.integers(2**32))
        if self._sim is None or noise_seed != self._seed:
            self._close_sim()
            graph = self._graph.copy()
            graph.set_param(P.SEED, noise_seed)
            self._sim = graph.build(seed=noise_seed, probes=[])
            self._seed = noise_seed
        else:
            self._sim.reset()
        self._steps = 0
        self._pose = self._robot().pose()
        return self._observation(), self._info()

    def step(self, action):
        if self._sim is None:
            raise RunError("step() before reset(): reset the environment first")
        box, inputs = self._box, {}
        if box is None:
            if not self.action_space.contains(action):
                raise RunError(f"action {action!r} is not one of 0..{len(PERIODS) - 1} (periods {PERIODS})")
            inputs[PERIOD_INPUT] = PERIODS[int(action)]
        else:
            a = np.asarray(action, dtype=float)
            if a.shape != box.shape:
                raise RunError(
                    f"action: {N_JOINTS} joint targets ({', '.join(JOINT_NAMES)}), got shape {a.shape}"
                )
            inputs[TARGETS_INPUT] = np.clip(a, box.low, box.high)
        self._sim.run(self.frame_skip, inputs=inputs, record=False)
        self._steps += 1
        before, self._pose = self._pose, self._robot().pose()
        assert before is not None
        reward = float(self.reward_fn(before, self._pose))
        obs = self._observation()
        return obs, reward, self.fallen(), self._steps >= self.max_episode_steps, self._info()

    def render(self):
        if self.render_mode != "rgb_array" or self._sim is None:
            return None
        from cpgflow.robots.render import Renderer, pose_of

        robot = self._robot()
        if self._renderer is None or self._renderer.world != robot.world:
            self._close_renderer()
            self._renderer = Renderer(robot.world, self.render_size, self.camera, robot.params)
        return self._renderer.frame(pose_of(robot))

    def close(self):
        self._close_sim()
        self._close_renderer()
        super().close()

    # ----- helpers ------------------------------------------------------------------------------
    @staticmethod
    def action_of(period: int) -> int:
        """The period action that commands ``period`` (e.g. 4, the tripod)."""
        if period not in PERIODS:
            names = ", ".join(f"{p} ({GAIT_NAMES.get(p, '?')})" for p in PERIODS)
            raise RunError(f"period {period!r} is not one of Table 1's: {names}")
        return PERIODS.index(period)

    def fallen(self) -> bool:
        """Upside down, or tilted beyond FALL_TILT_DEG (the robot fell)."""
        reading = self._robot().reading
        tilt = np.degrees(np.abs(np.asarray(reading[_IM]))).max()
        return bool(reading[_UD] > 0.5 or tilt > FALL_TILT_DEG)

    @property
    def simulator(self) -> Simulator | None:
        """The simulator of the current episode (None before the first reset)."""
        return self._sim

    def _robot(self):
        assert self._sim is not None
        return self._sim.resource(P.ROBOT_BLOCK)[0]

    def _observation(self) -> np.ndarray:
        return as_vector(self._robot().reading)

    def _info(self) -> dict[str, Any]:
        assert self._sim is not None and self._pose is not None
        return {"t": self._sim.t * self.tick_dt, "pose": self._pose.copy(), "seed": self._seed}

    def _close_renderer(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def _close_sim(self) -> None:
        if self._sim is not None:
            self._sim.close()
            self._sim = None


if ENV_ID not in gymnasium.registry:
    gymnasium.register(ENV_ID, entry_point=f"{__name__}:AMOSWD06Env", nondeterministic=False)
