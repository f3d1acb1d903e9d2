"""Closed-loop speed: the AMOS-WD06 graph with the robot in pybullet, against the physics alone.

    python benchmarks/bench_closed_loop.py [--seconds S] [--repeats R] [--solver-iterations 50,20,10]

One process pinned to one core (a pybullet simulation runs on one thread); medians of R runs of
S simulated seconds each, at the robot model's default rates (robots/model.py ``Physics``).

- real-time factor of the closed loop (simulated s per wall s), recorded as the main job records,
  and unrecorded;
- physics only: the same robot holding its pose, ``stepSimulation`` alone, the same number of
  physics steps;
- the controller side: the graph without the robot (sensor interface + controller + joint
  targets), replaying the sensor readings of a closed-loop run, plus the robot's sensor reads and
  motor commands, each timed alone; as a share of the physics-only time.
- walking check: how far the closed loop walked on flat ground (the controller picks p = 5 there).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import pybullet

from cpgflow.experiments.closed_loop import closed_loop_graph, robot_block, speed, ticks_for
from cpgflow.robots.channels import CHANNELS
from cpgflow.robots.hexapod import Hexapod


def closed_loop(graph, ticks: int, record: bool):
    with graph.build() as sim:
        t = time.perf_counter()
        rec = sim.run(ticks, record=record)
        return time.perf_counter() - t, rec


def physics_only(graph, ticks: int) -> float:
    block = robot_block(graph)
    params = block.hexapod_params()
    with Hexapod(block.world, params) as robot:
        n = ticks * params.physics.steps_per_tick
        t = time.perf_counter()
        for _ in range(n):
            pybullet.stepSimulation(physicsClientId=robot.cid)
        return time.perf_counter() - t


def controller_only(graph, rec) -> float:
    """The graph minus the robot, its sensor inputs replayed from a closed-loop recording."""
    g = graph.copy()
    g.remove("robot")
    for c in CHANNELS:
        g.add_input(c.name, shape=list(c.shape))
        g.connect(f"inputs.{c.name}", f"sensors.{c.name}")
    sim = g.build()
    inputs = {c.name: rec[f"robot.{c.name}"] for c in CHANNELS}
    t = time.perf_counter()
    sim.run(rec.ticks, inputs=inputs, record=False)
    return time.perf_counter() - t


def sensors_and_commands(graph, ticks: int) -> tuple[float, float]:
    """Seconds for ``ticks`` sensor reads and ``ticks`` motor commands on a standing robot."""
    block = robot_block(graph)
    params = block.hexapod_params()
    with Hexapod(block.world, params) as robot:
        for _ in range(30):
            robot.step(params.neutral_pose())
        t = time.perf_counter()
        for _ in range(ticks):
            robot.sensors.read()
        t_read = time.perf_counter() - t
        pose = params.neutral_pose()
        t = time.perf_counter()
        for _ in range(ticks):
            robot._command(pose)
        return t_read, time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--world", default="flat")
    ap.add_argument(
        "--solver-iterations",
        default="",
        help="comma-separated numSolverIterations to compare (default: the graph's)",
    )
    args = ap.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    base = closed_loop_graph(world=args.world)
    rb = robot_block(base)
    iterations = [int(v) for v in args.solver_iterations.split(",") if v] or [rb.solver_iterations]
    print(
        f"world {args.world}, {args.seconds:g} s simulated per run, {args.repeats} runs, one core; "
        f"physics {1 / rb.time_step:.0f} Hz, {rb.steps_per_tick} steps per tick "
        f"({1 / rb.tick_seconds():.0f} Hz control)"
    )
    head = (
        f"{'solver it.':>10s} {'RTF rec.':>9s} {'RTF unrec.':>10s} {'RTF phys.':>9s} "
        f"{'ctrl µs/tick':>12s} {'sens µs':>8s} {'cmd µs':>7s} {'share':>6s} {'share (diff)':>12s} "
        f"{'walked m':>8s}"
    )
    print(head)
    for it in iterations:
        g = closed_loop_graph(world=args.world, sets=[("robot.solver_iterations", it)])
        dt = robot_block(g).tick_seconds()
        ticks = ticks_for(dt, args.seconds)
        rows = []
        for _ in range(args.repeats):
            t_rec, rec = closed_loop(g, ticks, record=True)
            t_unrec, _ = closed_loop(g, ticks, record=False)
            t_phys = physics_only(g, ticks)
            t_ctrl = controller_only(g, rec)
            t_read, t_cmd = sensors_and_commands(g, ticks)
            rows.append(
                dict(
                    rec=t_rec,
                    unrec=t_unrec,
                    phys=t_phys,
                    ctrl=t_ctrl,
                    read=t_read,
                    cmd=t_cmd,
                    share=(t_ctrl + t_read + t_cmd) / t_phys,
                    diff=(t_unrec - t_phys) / t_phys,
                    walked=speed(rec)["distance_m"],
                )
            )
        med = {k: statistics.median(r[k] for r in rows) for k in rows[0]}
        sim_s = ticks * dt
        us = {k: med[k] / ticks * 1e6 for k in ("ctrl", "read", "cmd")}
        print(
            f"{it:10d} {sim_s / med['rec']:9.1f} {sim_s / med['unrec']:10.1f} {sim_s / med['phys']:9.1f} "
            f"{us['ctrl']:12.1f} {us['read']:8.1f} {us['cmd']:7.1f} "
            f"{100 * med['share']:5.1f}% {100 * med['diff']:11.1f}% {med['walked']:8.2f}"
        )


if __name__ == "__main__":
    main()
