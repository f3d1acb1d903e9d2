"""The closed loop as a gymnasium environment (experiments/gym_env.py), in real pybullet."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from cpgflow.blocks.selector import DEFAULT_PERIOD, TABLE_1
from cpgflow.experiments import gym_env
from cpgflow.experiments.closed_loop import paths as P
from cpgflow.experiments.closed_loop.graph import closed_loop_graph, simulate
from cpgflow.experiments.closed_loop.metrics import GAIT_NAMES
from cpgflow.robots.channels import CHANNELS
from cpgflow.robots.model import HexapodParams
from cpgflow.runtime import CpgflowError, GraphError

ID = gym_env.ENV_ID
PERIOD_OF = {name: p for p, name in GAIT_NAMES.items()}
TRIPOD, RESTING = PERIOD_OF["tripod"], PERIOD_OF["resting"]


def episode(env, seed: int, actions) -> np.ndarray:
    """The observations of one episode: the reset's, then one per action."""
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        out.append(env.step(a)[0])
    return np.array(out)


def test_make_by_module_and_id():
    env = gymnasium.make(f"{gym_env.__name__}:{ID}")
    assert isinstance(env.unwrapped, gym_env.AMOSWD06Env)
    assert gymnasium.spec(ID).entry_point == f"{gym_env.__name__}:AMOSWD06Env"
    env.close()


@pytest.mark.parametrize("action", ["period", "joints"])
def test_check_env(action):
    env = gymnasium.make(ID, action=action, render_mode="rgb_array")
    check_env(env.unwrapped)  # spec set by make: reset and step determinism are checked too
    env.close()


def test_period_actions_are_table_1():
    env = gymnasium.make(ID)
    periods = env.unwrapped.periods
    assert set(periods) == {p for p in TABLE_1.values() if p is not None} | {DEFAULT_PERIOD}
    assert env.action_space.n == len(periods)
    assert periods[env.unwrapped.action_of(TRIPOD)] == TRIPOD
    with pytest.raises(CpgflowError, match="not one of Table 1's"):
        env.unwrapped.action_of(3)
    env.reset(seed=0)
    with pytest.raises(CpgflowError, match="not one of 0..6"):
        env.step(len(periods))
    env.close()


def test_observation_is_the_20_channels():
    env = gymnasium.make(ID)
    obs, info = env.reset(seed=0)
    names = env.unwrapped.observation_names
    assert obs.shape == env.observation_space.shape == (len(names),)
    assert list(dict.fromkeys(n.split("[")[0] for n in names)) == [c.name for c in CHANNELS]
    assert info["t"] == 0.0 and info["seed"] == 0
    for _ in range(10):  # put down 5 mm above the floor, it lands
        obs, *_, info = env.step(env.unwrapped.action_of(RESTING))
    standing = dict(zip(names, obs))
    assert standing["UD"] == 0.0 and sum(standing[f"FC{k}"] for k in range(1, 7)) > 20  # 29 N, 3 kg
    env.close()


def test_same_seed_same_episode_other_seed_differs():
    actions = np.random.default_rng(1).integers(0, 7, 30)
    a, b = gymnasium.make(ID), gymnasium.make(ID)
    first = episode(a, 3, actions)
    again = episode(a, 3, actions)  # the same simulator, reset
    fresh = episode(b, 3, actions)  # another one, built for the seed
    other = episode(a, 4, actions)
    assert np.array_equal(first, again) and np.array_equal(first, fresh)
    assert not np.array_equal(first, other)
    a.reset(seed=5)
    drawn = [a.reset()[1]["seed"] for _ in range(2)]  # reset(): the next seed from the env's generator
    a.reset(seed=5)
    assert [a.reset()[1]["seed"] for _ in range(2)] == drawn and drawn[0] != drawn[1]
    a.close()
    b.close()


def test_a_constant_period_is_the_forced_closed_loop_run():
    """The period action drives the controller as the selector's ``force`` does: the robot's
    outputs of ``cpgflow run --seed 2 --set controller.gait.selector.force=4``, bit for bit."""
    rec = simulate(closed_loop_graph(world="flat", period=TRIPOD, seed=2), 1.5)
    n = len(rec[P.POSE])
    env = gymnasium.make(ID, world="flat")
    obs = episode(env, 2, [env.unwrapped.action_of(TRIPOD)] * (n - 1))
    recorded = np.concatenate([rec[f"robot.{c.name}"][:, 0].reshape(n, -1) for c in CHANNELS], axis=1)
    assert np.array_equal(obs, recorded)
    env.close()


def test_the_tripod_walks_forward_a_resting_robot_does_not():
    env = gymnasium.make(ID, world="flat", max_episode_seconds=7.0)
    returns = {}
    for period in (TRIPOD, RESTING):
        env.reset(seed=0)
        total, done = 0.0, False
        while not done:
            _, reward, terminated, truncated, info = env.step(env.unwrapped.action_of(period))
            total += reward
            done = terminated or truncated
        assert truncated and not terminated and info["t"] == pytest.approx(7.0, abs=env.unwrapped.dt)
        returns[period] = total
    # measured: 0.14 m and 0.025 m (the legs settling) in the first 7 s; the tripod's left legs
    # get their first command after the delay lines' 4.7 s
    assert returns[TRIPOD] > returns[RESTING] + 0.05
    assert abs(returns[RESTING]) < 0.05
    env.close()


def test_joints_drive_the_robot_directly():
    env = gymnasium.make(ID, action="joints", frame_skip=3)
    assert env.unwrapped.dt == pytest.approx(3 / 27)
    neutral = HexapodParams().neutral_pose()
    box = env.action_space
    assert box.shape == (len(neutral),) and np.all(box.low <= neutral) and np.all(neutral <= box.high)
    env.reset(seed=0)
    x = [env.step(neutral)[4]["pose"][0] for _ in range(10)]
    assert np.ptp(x) < 0.002  # standing still in the neutral pose
    lifted, ctr = neutral.copy(), slice(1, 18, 3)
    lifted[ctr] = box.high[ctr]  # every CTr up: the body sinks onto its belly
    z = [env.step(lifted)[4]["pose"][2] for _ in range(10)]
    assert z[-1] < env.unwrapped.simulator.resource("robot")[0].params.stand_height() - 0.03
    env.close()
    limits = gymnasium.make(ID, action="joints", joint_range="limits").action_space
    assert np.allclose((limits.low, limits.high), HexapodParams().limits())


def test_a_fall_terminates():
    env = gymnasium.make(ID, action="joints")
    env.reset(seed=0)
    env.unwrapped.simulator.resource("robot")[0].turn_over()  # a hand turns it over
    _, _, terminated, truncated, _ = env.step(HexapodParams().neutral_pose())
    assert terminated and not truncated
    env.close()


def test_render_follows_the_robot():
    env = gymnasium.make(ID, action="joints", render_mode="rgb_array", render_size=(64, 48))
    assert env.metadata["render_fps"] == pytest.approx(27)
    env.reset(seed=0)
    frame = env.render().astype(int)
    assert frame.shape == (48, 64, 3) and frame.std() > 10  # not a blank image
    env.unwrapped.simulator.resource("robot")[0].place(x=2.0)  # two checker squares on
    env.step(HexapodParams().neutral_pose())
    moved = env.render()
    assert moved.dtype == np.uint8
    centre = np.abs(moved.astype(int) - frame)[16:32, 20:44]
    # measured 0.5; a camera left where the robot was shows the floor there: 11
    assert centre.mean() < 3
    env.close()


def test_errors_name_the_choices():
    with pytest.raises(CpgflowError, match="action must be one of 'period', 'joints'"):
        gymnasium.make(ID, action="torques")
    with pytest.raises(CpgflowError, match="frame_skip"):
        gymnasium.make(ID, frame_skip=0)
    # --set overrides apply to the env's graph: the selector is not in it
    with pytest.raises(GraphError, match="gait"):
        gymnasium.make(ID, sets=[(P.FORCE, 4)])


def test_the_example_prints_both_returns():
    example = Path(__file__).resolve().parents[2] / "examples" / "gym_policies.py"
    out = subprocess.run(
        [sys.executable, str(example), "--seconds", "1"], capture_output=True, text=True, check=True
    ).stdout
    assert "random period" in out and f"fixed tripod (p = {TRIPOD})" in out
    assert out.count(" return ") == 2 and "27 steps" in out
