"""Robot simulation speed: physics steps per second holding a pose, and with the 20 sensors read
and one motor command sent per control tick; the real-time factor at the default rates.

    python benchmarks/bench_robot.py [--seconds S] [--repeats R]

Medians of R runs of S simulated seconds each, one process, one core (a pybullet simulation runs
on one thread). The open-loop tripod of tests/robots/test_robot.py drives the "walking" rows.

Then what a snapshot of the robot costs (``Hexapod.save_state`` / ``restore_state``, the
simulator's checkpoint, restore, clone and reset of a robot), against one control tick and
against pybullet's in-memory ``saveState`` / ``restoreState``, in ms, medians of 50, walking.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from functools import partial
from pathlib import Path

import pybullet

from cpgflow.robots.hexapod import Hexapod
from cpgflow.robots.model import HexapodParams, Physics

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests" / "robots"))
from test_robot import tripod  # noqa: E402  (the hand-written open-loop gait of the tests)


def physics_only(params: HexapodParams, world: str, seconds: float) -> tuple[float, None]:
    """Steps/s of bare ``stepSimulation`` with the pose held by the motors set at load (no sensors)."""
    with Hexapod(world, params) as robot:
        n = int(seconds / params.physics.time_step)
        t = time.perf_counter()
        for _ in range(n):
            pybullet.stepSimulation(physicsClientId=robot.cid)
        return n / (time.perf_counter() - t), None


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


def snapshot_costs(params: HexapodParams, world: str) -> dict[str, float]:
    """ms per call: a control tick; save_state (the .bullet image); restore_state from the image
    (into the robot that saved it and into another client: the same); restore_state from the
    in-memory state it keeps from the second restore on; pybullet's own saveState/restoreState."""
    out: dict[str, list[float]] = {}

    def ms(key: str, t0: float) -> None:
        out.setdefault(key, []).append((time.perf_counter() - t0) * 1e3)

    with Hexapod(world, params) as robot, Hexapod(world, params) as other:
        dt = params.physics.control_dt
        for k in range(60):
            robot.step(tripod(k * dt))
        for _ in range(50):
            t = time.perf_counter()
            robot.step(tripod(robot.tick * dt))
            ms("control tick", t)
            t = time.perf_counter()
            snap = robot.save_state()
            ms("save_state", t)
            t = time.perf_counter()
            other.restore_state(snap)
            ms("restore_state (image)", t)
            other.restore_state(snap)  # the second restore keeps it in memory
            t = time.perf_counter()
            other.restore_state(snap)
            ms("restore_state (in memory)", t)
            t = time.perf_counter()
            sid = pybullet.saveState(physicsClientId=robot.cid)
            ms("pybullet saveState", t)
            t = time.perf_counter()
            pybullet.restoreState(sid, physicsClientId=robot.cid)
            ms("pybullet restoreState", t)
            pybullet.removeState(sid, physicsClientId=robot.cid)
        size = len(snap.bullet)
    med = {k: statistics.median(v) for k, v in out.items()}
    med["image kB"] = size / 1e3
    return med


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    rates = {
        "243 Hz physics, 9 steps/tick (27 Hz)": Physics(),  # the model's defaults
        "240 Hz physics, 8 steps/tick (30 Hz)": Physics(time_step=1 / 240, steps_per_tick=8),
    }
    print(
        f"{'configuration':40s} {'world':9s} {'case':26s} {'steps/s':>8s} {'x real time':>11s} "
        f"{'sensors µs':>10s}"
    )
    for label, phys in rates.items():
        params = HexapodParams(physics=phys)
        for world in ("flat", "rough"):
            cases = [
                ("physics only, pose held", partial(physics_only, params, world, args.seconds)),
                ("control+sensors, standing", partial(control_loop, params, world, args.seconds, False)),
                ("control+sensors, walking", partial(control_loop, params, world, args.seconds, True)),
            ]
            for case, fn in cases:
                runs = [fn() for _ in range(args.repeats)]
                sps = statistics.median(r[0] for r in runs)
                us = f"{statistics.median(r[1] for r in runs):10.1f}" if runs[0][1] is not None else " " * 10
                print(f"{label:40s} {world:9s} {case:26s} {sps:8.0f} {sps * phys.time_step:11.1f} {us}")
    print()
    for world in ("flat", "parcours"):
        costs = snapshot_costs(HexapodParams(), world)
        print(f"snapshot, {world:9s} " + ", ".join(f"{k} {v:.3f}" for k, v in costs.items()))


if __name__ == "__main__":
    main()
