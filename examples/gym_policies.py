"""Two policies in the gymnasium environment ``cpgflow/AMOSWD06-v0``, nothing trained: a random
choice of Table 1's periods every step, and the fixed tripod gait; prints each one's return
(metres walked along x) and the environment's steps per second.

    python examples/gym_policies.py --seconds 10
    python examples/gym_policies.py --seconds 30 --world parcours --seed 3
"""

from __future__ import annotations

import argparse
import time

import gymnasium

from cpgflow.experiments import gym_env
from cpgflow.experiments.closed_loop.metrics import GAIT_NAMES

TRIPOD = next(p for p, name in GAIT_NAMES.items() if name == "tripod")


def run(env: gymnasium.Env, policy, seed: int) -> tuple[float, int, float, bool]:
    """One episode: its return, steps, wall seconds and whether the robot fell."""
    env.reset(seed=seed)
    env.action_space.seed(seed)
    total, steps, done, fell = 0.0, 0, False, False
    start = time.perf_counter()
    while not done:
        _, reward, fell, truncated, _ = env.step(policy())
        total += float(reward)
        steps += 1
        done = fell or truncated
    return total, steps, time.perf_counter() - start, fell


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per episode (default 10)")
    ap.add_argument("--world", default="flat", help="a shipped world or a world YAML file (default flat)")
    ap.add_argument("--seed", type=int, default=0, help="sensor-noise seed (default 0)")
    ap.add_argument("--frame-skip", type=int, default=1, help="control ticks per step (default 1)")
    args = ap.parse_args()

    env = gymnasium.make(
        gym_env.ENV_ID, world=args.world, frame_skip=args.frame_skip, max_episode_seconds=args.seconds
    )
    tripod = gym_env.AMOSWD06Env.action_of(TRIPOD)
    policies = {"random period": env.action_space.sample, f"fixed tripod (p = {TRIPOD})": lambda: tripod}
    print(f"{gym_env.ENV_ID}: {args.world}, {args.seconds:g} s, seed {args.seed}")
    for name, policy in policies.items():
        total, steps, wall, fell = run(env, policy, args.seed)
        print(
            f"  {name:<22} return {total:+.3f} m in {steps} steps"
            f"{' (fell)' if fell else ''}, {steps / wall:.0f} steps/s"
        )
    env.close()


if __name__ == "__main__":
    main()
