"""The gymnasium env's observation Box comes from the channels' physical ranges
(robots/channels.py), and random-policy episodes stay inside it: noise-free, every channel in
its range; with the closed loop's sensor noise, the noisy channels unbounded."""

from __future__ import annotations

import math

import gymnasium
import numpy as np
import pytest

from cpgflow.experiments.gym_env import ENV_ID
from cpgflow.robots.channels import CHANNELS, SensorParams

NOISE_FREE = [("robot.noise", {})]


def bounds(env) -> dict[str, tuple[float, float]]:
    box = env.observation_space
    return {n: (lo, hi) for n, lo, hi in zip(env.unwrapped.observation_names, box.low, box.high)}


def episode(env, seed: int, steps: int) -> np.ndarray:
    """Observations of ``steps`` random actions (seeded)."""
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
        out.append(obs)
        if terminated or truncated:
            break
    return np.array(out)


def test_a_noise_free_box_is_each_channels_physical_range():
    env = gymnasium.make(ENV_ID, world="flat", sets=NOISE_FREE)
    b = bounds(env)
    assert b["IR1"] == b["IR7"] == (0.0, SensorParams().ir_max_range)  # the sensor's reach
    assert b["FC1"] == (0.0, math.inf) and b["I"] == (0.0, math.inf)
    assert b["UD"] == b["AW"] == (0.0, 1.0)
    assert b["IM[0]"] == b["IM[1]"] == (-math.pi, math.pi)
    assert b["GR[2]"] == (-math.inf, math.inf)  # a spin has no physical bound
    assert len(b) == sum(math.prod(c.shape) for c in CHANNELS) == 23
    env.close()


@pytest.mark.parametrize(
    "action, world", [("period", "obstacles"), ("joints", "light")], ids=["period-obstacles", "joints-light"]
)
def test_random_policy_observations_stay_in_the_channels_ranges(action, world):
    """2 s of random actions (random gaits; random joint targets thrash the legs, tip the body),
    noise-free: every number inside its range, and the ranges are not vacuous."""
    env = gymnasium.make(ENV_ID, action=action, world=world, sets=NOISE_FREE, max_episode_seconds=2.0)
    obs = episode(env, seed=3, steps=60)
    box = env.observation_space
    assert obs.shape[0] > 20
    assert all(box.contains(o) for o in obs)
    names = env.unwrapped.observation_names
    col = {n: obs[:, k] for k, n in enumerate(names)}
    assert col["FC1"].max() > 0 and col["I"].min() > 0 and np.ptp(col["IM[0]"]) > 0
    env.close()


def test_with_sensor_noise_the_noisy_channels_are_unbounded_and_the_others_bounded():
    env = gymnasium.make(ENV_ID, world="flat", max_episode_seconds=1.0)
    noise = env.unwrapped._graph.validate().blocks["robot"].block.noise
    b = bounds(env)
    assert noise["FC1"] > 0 and b["FC1"] == (-math.inf, math.inf)  # a noisy reading may be < 0 N
    assert "IR5" not in noise and b["IR5"] == (0.0, SensorParams().ir_max_range)
    assert "UD" not in noise and b["UD"] == (0.0, 1.0)
    obs = episode(env, seed=1, steps=27)
    assert all(env.observation_space.contains(o) for o in obs)
    assert (obs[:, env.unwrapped.observation_names.index("FC1")] < 0).any()  # why: noise leaves the range
    env.close()


def test_a_robot_turned_over_reads_at_the_edges_of_the_ranges_and_stays_inside():
    """Dropped on its back: UD reads 1, the roll comes to rest near π, the range's edge."""
    import pybullet

    env = gymnasium.make(ENV_ID, world="flat", sets=NOISE_FREE, max_episode_seconds=3.0)
    env.reset(seed=0)
    robot = env.unwrapped.simulator.resource("robot")[0]
    upside_down = pybullet.getQuaternionFromEuler([3.0, 0.3, 0.0])
    pybullet.resetBasePositionAndOrientation(robot.robot, [0, 0, 0.3], upside_down, physicsClientId=robot.cid)
    env.action_space.seed(0)
    obs = np.array([env.step(env.action_space.sample())[0] for _ in range(40)])
    names = env.unwrapped.observation_names
    assert all(env.observation_space.contains(o) for o in obs)
    roll = obs[-1, names.index("IM[1]")]  # ±π upside down: the sign is the side it fell to
    assert obs[-1, names.index("UD")] == 1.0 and abs(roll) > 3.0
    env.close()
