"""Robot simulation speed: physics steps per second holding a pose, and with the 20 sensors read
and one motor command sent per control tick; the real-time factor at the default rates.

    python benchmarks/bench_robot.py [--seconds S] [--repeats R]

Medians of R runs of S simulated seconds each, one process, one core (a pybullet simulation runs
on one thread). The open-loop tripod of tests/test_robot.py drives the "walking" rows.
"""
from __future__ import annotations

import argparse
import os
import statistics
import time

import sys
from pathlib import Path

import pybullet

from cpgflow.robots.hexapod import Hexapod, HexapodParams, Physics

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from test_robot import tripod  # noqa: E402  (the hand-written open-loop gait of the tests)


def physics_only(params: HexapodParams, world: str, seconds: float) -> float:
    """Steps/s of bare ``stepSimulation`` with the pose held by the motors set at load."""
    with Hexapod(world, params) as robot:
        n = int(seconds / params.physics.time_step)
        t = time.perf_counter()
        for _ in range(n):
            pybullet.stepSimulation(physicsClientId=robot.cid)
        return n / (time.perf_counter() - t)


def control_loop(params: HexapodParams, world: str, seconds: float, walk: bool) -> tuple[float, float]:
    """Steps/s of full control ticks (command + physics + sensors), and µs per sensor read."""
    with Hexapod(world, params) as robot:
        dt = params.physics.control_dt
        n = int(seconds / dt)
        pose = params.neutral_pose()
        targets = [tripod(k * dt) if walk else pose for k in range(n)]
        t = time.perf_counter()
        for tg in targets:
            robot.step(tg)
        elapsed = time.perf_counter() - t
        t = time.perf_counter()
        for _ in range(200):
            robot.sensors.read()
        read_us = (time.perf_counter() - t) / 200 * 1e6
        return n * params.physics.steps_per_tick / elapsed, read_us


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    rates = {"240 Hz physics, 8 steps/tick (30 Hz)": Physics(),
             "243 Hz physics, 9 steps/tick (27 Hz)": Physics(time_step=1 / 243, steps_per_tick=9)}
    print(f"{'configuration':40s} {'world':9s} {'case':26s} {'steps/s':>8s} {'x real time':>11s} "
          f"{'sensors µs':>10s}")
    for label, phys in rates.items():
        params = HexapodParams(physics=phys)
        for world in ("flat", "rough"):
            cases = [("physics only, pose held", lambda: (physics_only(params, world, args.seconds), None)),
                     ("control+sensors, standing", lambda: control_loop(params, world, args.seconds, False)),
                     ("control+sensors, walking", lambda: control_loop(params, world, args.seconds, True))]
            for case, fn in cases:
                runs = [fn() for _ in range(args.repeats)]
                sps = statistics.median(r[0] for r in runs)
                us = f"{statistics.median(r[1] for r in runs):10.1f}" if runs[0][1] is not None else " " * 10
                print(f"{label:40s} {world:9s} {case:26s} {sps:8.0f} {sps * phys.time_step:11.1f} {us}")


if __name__ == "__main__":
    main()
