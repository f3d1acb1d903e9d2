"""The closed loop: the simulated AMOS-WD06 driven by its neural controller (paper Fig. 1, Fig. 3).

- the main job (``cpgflow run`` without a graph, :func:`main_job`): the closed-loop graph
  ``graphs/amos_wd06_closed_loop.yaml`` in a world (default the Fig. 3B parcours, 600 s
  simulated, about 40 s of wall time), headless, into a run folder: ``recording.npz``,
  ``summary.json``, ``trajectory.png``, ``period.png``, ``footfall.png``;
- ``gaits``: the period forced to each gait on flat ground, speeds and footfall diagrams in the
  style of the paper's Fig. 3A.

Both build the same graph with :func:`closed_loop_graph`, which keeps its ``dt`` equal to the
robot's control step whatever ``--set`` changes.

The [D] values of the closed loop, and why (``cpgflow experiment gaits``, 30 s per gait, speed
over the whole strides in that window):

=====================  ========  ========  ========  ========  ========  ========
                       p = 1     p = 4     p = 5     p = 6     p = 8     p = 9
=====================  ========  ========  ========  ========  ========  ========
first try (cm/s) [*]   0.22      6.60      4.22      1.52      1.42      1.13
defaults (cm/s)        0.00      6.84      2.65      1.32      0.89      0.77
=====================  ========  ========  ========  ========  ========  ========

- [*] measured over 10..30 s. First try: the model's windows as they are (FTi 0..20°), servo gain 0.3, 50 solver
  iterations. Speeds fell, but the FTi neurons swing the foot 1 cm up and down out of step with
  CTr (lowest at lift-off, highest at touch-down): the hind legs were off the ground 75 % of the
  tripod cycle, p = 1 stood on four legs, the robot turned up to 50° in 30 s, and the foot
  contacts read three of six feet off on level floor. FTi is now held at its neutral 10°; a 10°
  window (AMOS II's width) still left 2.7 feet off.
- a standing robot crept (1.6 mm/s at 50 solver iterations, 5 mm/s at 20): pybullet's friction
  anchor on the feet stops it (robots/hexapod.py ``Leg.friction_anchor``).
- leg servo position gain 0.1 instead of 0.3 (a 40 ms instead of 14 ms time constant): compliant
  legs share the load; the tetrapod walks 40 % faster.
- 20 solver iterations: the real-time factor goes from 16 (50) to 22 on flat ground, and the
  controller side stays below 15 % of the physics (at 10 it is 15.4 %, the physics being
  cheaper). p = 8 and p = 9 are the closest pair (only the stride time ratio 171/136 = 1.26
  separates them, and p = 8 slips more per stride): 16 % apart at 20 iterations, 25 % at 10,
  4 % at 50.
- the delay lines start at −1 (legs down and back) instead of 0, so the left legs do not hang
  half lifted for the 4.7 s before their first command arrives.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from cpgflow.runtime import Graph, Recording
from cpgflow.runtime.errors import RunError
from cpgflow.runtime.files import write_atomic

from . import experiment

GRAPH = "amos_wd06_closed_loop.yaml"
#: the controller's period selector: an int pins the period (open-loop gait runs)
FORCE = "controller.gait.selector.force"
PERIOD, MU, POSE = "controller.gait.p", "controller.cpg.mu", "robot.pose"
LEGS = ("R1", "R2", "R3", "L1", "L2", "L3")
FC = tuple(f"robot.FC{k}" for k in range(1, 7))   # FC1..FC6 = R1..L3
#: a foot is on the ground above this normal force (half the sensor interface's 0..2 N scale)
CONTACT_N = 1.0
#: a fall: the body tilted beyond this (pitch or roll), or the upside-down detector on
FALL_TILT_DEG = 60.0
#: the main job's defaults (`cpgflow run` without a graph)
#: 600 s: the robot crosses the whole parcours (8.5 m), about 40 s of wall time
MAIN_WORLD, MAIN_SECONDS, MAIN_OUT = "parcours", 600.0, "runs/main"
GAIT_NAMES = {0: "chaos", 1: "resting", 4: "tripod", 5: "tetrapod", 6: "transition",
              8: "fast wave", 9: "slow wave"}


# ----- the graph --------------------------------------------------------------------------------
def closed_loop_graph(world: str | None = None, period: int | None = None, seed: int | None = None,
                      sets: Sequence[tuple[str, Any]] = (), gui: bool = False,
                      path: str | Path = GRAPH) -> Graph:
    """The closed-loop graph with its world, a forced period (None: the sensors decide), the
    robot's noise seed and parameter overrides; its ``dt`` is set to the robot's control step."""
    g = Graph.load(path)
    control_dt = robot_block(g).control_dt
    if g.dt is not None and not math.isclose(g.dt, control_dt, rel_tol=1e-9):
        raise RunError(f"{g.source}: dt = {g.dt} s, but its robot's control step is "
                       f"time_step · steps_per_tick = {control_dt} s")
    if world is not None:
        g.set_param("robot.world", world)
    if period is not None:
        g.set_param(FORCE, int(period))
    if seed is not None:
        g.set_param("robot.seed", int(seed))
    if gui:
        g.set_param("robot.gui", True)
    for target, value in sets:
        g.set_param(target, value)
    g.dt = robot_block(g).control_dt   # --set may have changed the rates
    return g


def robot_block(graph: Graph):
    """The graph's robot block as configured (no physics client is opened until a build)."""
    node = graph.find_block("robot")
    return node.block_class()(**node.params)


def world_of(graph: Graph):
    """The graph's robot's world, loaded from its file."""
    from cpgflow.robots.worlds import resolve
    return resolve(robot_block(graph).world)


def ticks_for(dt: float, seconds: float) -> int:
    """Ticks of ``dt`` seconds in ``seconds`` (at least one)."""
    return max(1, int(round(seconds / dt)))


def close_robot(sim) -> None:
    """Disconnect the robot's pybullet client(s) now (not whenever the simulator is collected)."""
    for block in sim.blocks.values():
        if hasattr(block, "close") and block.kind == "robot":
            block.close()


# ----- what a run did ---------------------------------------------------------------------------
def contacts(rec: Recording, i: int = 0) -> np.ndarray:
    """(ticks, 6) bool: foot R1..L3 on the ground."""
    return np.stack([rec[k][:, i] > CONTACT_N for k in FC], axis=1)


def falls(rec: Recording, i: int = 0) -> int:
    """How many times the robot fell: tilt beyond FALL_TILT_DEG or upside down (rising edges)."""
    tilt = np.degrees(np.abs(rec["robot.IM"][:, i])).max(axis=1)
    down = (tilt > FALL_TILT_DEG) | (rec["robot.UD"][:, i] > 0.5)
    return int(np.count_nonzero(down[1:] & ~down[:-1]) + bool(len(down) and down[0]))


def speed(rec: Recording, t_from: float = 0.0, i: int = 0) -> dict[str, float]:
    """Net displacement of the base over [t_from, end] and its speed, forward and sideways
    relative to the heading at t_from, and the change of heading."""
    pose = rec[POSE][:, i]
    k = min(int(round(t_from / rec.dt)), len(pose) - 1)
    d = pose[-1, :2] - pose[k, :2]
    yaw = pose[k, 3]
    seconds = (len(pose) - 1 - k) * rec.dt
    fwd = d[0] * math.cos(yaw) + d[1] * math.sin(yaw)
    side = -d[0] * math.sin(yaw) + d[1] * math.cos(yaw)
    turn = math.degrees(math.remainder(pose[-1, 3] - yaw, 2 * math.pi))
    return {"seconds": seconds, "distance_m": float(np.hypot(*d)),
            "speed_m_s": float(np.hypot(*d) / seconds) if seconds > 0 else 0.0,
            "forward_m": float(fwd), "sideways_m": float(side), "turn_deg": float(turn)}


def summary(rec: Recording, i: int = 0) -> dict[str, Any]:
    """The main job's summary.json: distance, speed, current, time in each period, falls."""
    pose, p = rec[POSE][:, i], rec[PERIOD][:, i]
    seconds = rec.ticks * rec.dt
    step = np.diff(pose[:, :2], axis=0)
    periods, counts = np.unique(p, return_counts=True)
    return {
        "simulated_s": seconds,
        "ticks": rec.ticks,
        "dt_s": rec.dt,
        "distance_m": float(np.hypot(*(pose[-1, :2] - pose[0, :2]))),
        "path_length_m": float(np.hypot(step[:, 0], step[:, 1]).sum()),
        "forward_x_m": float(pose[-1, 0] - pose[0, 0]),
        "mean_speed_m_s": float(np.hypot(*(pose[-1, :2] - pose[0, :2])) / seconds) if seconds else 0.0,
        "mean_current_A": float(rec["robot.I"][:, i].mean()),
        "time_in_period_s": {f"{int(q)} ({GAIT_NAMES.get(int(q), 'period ' + str(int(q)))})":
                             float(c * rec.dt) for q, c in zip(periods, counts)},
        "period_changes": int(np.count_nonzero(np.diff(p))),
        "falls": falls(rec, i),
        "final_pose": {"x_m": float(pose[-1, 0]), "y_m": float(pose[-1, 1]), "z_m": float(pose[-1, 2]),
                       "yaw_deg": float(np.degrees(pose[-1, 3]))},
    }


# ----- plots --------------------------------------------------------------------------------
def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _period_colours(periods) -> dict[int, Any]:
    plt = _pyplot()
    cmap = plt.get_cmap("tab10")
    return {int(q): cmap(k % 10) for k, q in enumerate(sorted(set(int(x) for x in periods)))}


def draw_world(ax, world) -> None:
    """Top view of a world: terrain segments as bands, holes, obstacles, lights."""
    from matplotlib.patches import Circle, Polygon, Rectangle

    colours = {"flat": "#f2f2f2", "slope": "#e0c9a6", "rough": "#c9d8b6"}
    t = world.terrain
    if t is not None:
        x = t.x0
        for s in t.segments:
            label = s.kind if s.kind != "slope" else f"slope {s.angle_deg:+g}°"
            ax.add_patch(Rectangle((x, -t.width / 2), s.length, t.width, color=colours[s.kind], zorder=0))
            ax.text(x + s.length / 2, t.width / 2 - 0.08, label, ha="center", va="top", fontsize=7)
            x += s.length
        from cpgflow.robots.worlds import heightmap
        h, xs, ys = heightmap(t)
        # holes: well below the ground of their column (the terrain varies along x only)
        hole = h < np.median(h, axis=0) - 0.03
        if hole.any():
            ax.contourf(xs, ys, hole.astype(float), levels=[0.5, 1.5], colors=["0.35"], zorder=1)
    for o in world.obstacles:
        c, s = math.cos(math.radians(o.yaw_deg)), math.sin(math.radians(o.yaw_deg))
        hx, hy = o.size[0] / 2, o.size[1] / 2
        corners = [(o.position[0] + c * u - s * v, o.position[1] + s * u + c * v)
                   for u, v in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]
        ax.add_patch(Polygon(corners, color="#8a6642", zorder=2))
    for lt in world.lights:
        ax.add_patch(Circle(lt.position[:2], 0.06, color="gold", ec="orange", zorder=3))


def plot_trajectory(rec: Recording, world, path: Path, i: int = 0) -> None:
    plt = _pyplot()
    pose, p = rec[POSE][:, i], rec[PERIOD][:, i]
    xs = [pose[:, 0].min(), pose[:, 0].max()]
    ys = [pose[:, 1].min(), pose[:, 1].max()]
    if world.terrain is not None:
        total = sum(s.length for s in world.terrain.segments)
        xs += [world.terrain.x0, world.terrain.x0 + total]
        ys += [-world.terrain.width / 2, world.terrain.width / 2]
    span_x, span_y = max(xs) - min(xs) + 0.4, max(ys) - min(ys) + 0.4
    fig, ax = plt.subplots(figsize=(min(14, max(5, 1.3 * span_x + 1)), min(8, max(3, 1.3 * span_y + 1))))
    draw_world(ax, world)
    from matplotlib.lines import Line2D

    colours = _period_colours(p)
    handles = []
    for q in colours:
        sel = p == q
        ax.plot(pose[sel, 0], pose[sel, 1], ".", ms=1.5, color=colours[q])
        handles.append(Line2D([], [], ls="", marker="o", ms=4, color=colours[q],
                              label=f"p = {q} ({GAIT_NAMES.get(q, '')})"))
    ax.plot(*pose[0, :2], "o", color="black", ms=5)
    ax.plot(*pose[-1, :2], "s", color="black", ms=5)
    handles += [Line2D([], [], ls="", marker=m, ms=4, color="black", label=n)
                for m, n in (("o", "start"), ("s", "end"))]
    ax.set_xlim(min(xs) - 0.2, max(xs) + 0.2)
    ax.set_ylim(min(ys) - 0.2, max(ys) + 0.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(handles=handles, loc="lower right", fontsize=7)
    ax.set_title(f"{world.name}: top view, {rec.ticks * rec.dt:.0f} s, coloured by period", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_period(rec: Recording, path: Path, i: int = 0) -> None:
    plt = _pyplot()
    t = rec.time
    fig, (ax, ax_mu) = plt.subplots(2, 1, figsize=(10, 4), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    ax.step(t, rec[PERIOD][:, i], where="post", color="black", lw=1)
    ax.set_yticks([0, 1, 4, 5, 6, 8, 9], ["0 chaos", "1", "4", "5", "6", "8", "9"])
    ax.set_ylabel("period p")
    ax.grid(axis="y", lw=0.3)
    ax_mu.plot(t, rec[MU][:, i], color="tab:red", lw=0.8)
    ax_mu.set_ylabel("μ")
    ax_mu.set_xlabel("t (s)")
    fig.suptitle("target period chosen by the controller, and the control strength μ", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def footfall_axes(ax, on: np.ndarray, t: np.ndarray) -> None:
    """Stance as black bars, one row per leg, R1 on top (paper Fig. 3A style)."""
    ax.imshow(on.T, aspect="auto", cmap="Greys", vmin=0, vmax=1, interpolation="nearest",
              extent=(t[0], t[-1] + (t[1] - t[0] if len(t) > 1 else 1.0), 5.5, -0.5))
    ax.set_yticks(range(6), LEGS)
    ax.tick_params(axis="y", labelsize=7)


def plot_footfall(rec: Recording, path: Path, i: int = 0) -> None:
    plt = _pyplot()
    on, t, p = contacts(rec, i), rec.time, rec[PERIOD][:, i]
    fig, (ax_p, ax) = plt.subplots(2, 1, figsize=(12, 3.2), sharex=True,
                                   gridspec_kw={"height_ratios": [1, 5]})
    ax_p.step(t, p, where="post", color="black", lw=0.8)
    ax_p.set_ylabel("p", fontsize=8)
    ax_p.tick_params(labelsize=7)
    footfall_axes(ax, on, t)
    ax.set_xlabel("t (s)")
    fig.suptitle(f"footfall diagram: black = foot on the ground (normal force > {CONTACT_N:g} N)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# ----- the main job -------------------------------------------------------------------------
def main_job(args: argparse.Namespace, sets: Sequence[tuple[str, Any]] = ()) -> int:
    """Run the closed loop headless and write the run folder; a failed or interrupted run keeps
    what it recorded (``Simulator.partial``) and writes it before the error propagates."""
    out = Path(args.out or MAIN_OUT)
    g = closed_loop_graph(world=args.world or MAIN_WORLD, seed=args.seed, sets=sets, gui=args.gui)
    sim = g.build(seed=args.seed)
    ticks = ticks_for(g.dt, args.seconds or MAIN_SECONDS)
    world = world_of(g)
    start = time.perf_counter()
    status = "completed"
    try:
        rec = sim.run(ticks, progress=False if args.quiet else f"{world.name}")
    except BaseException as exc:
        status = "interrupted" if isinstance(exc, KeyboardInterrupt) else f"failed: {type(exc).__name__}: {exc}"
        if sim.partial is not None and sim.partial.ticks:
            write_run(out, sim.partial, world, args, status, time.perf_counter() - start)
            print(f"run stopped at {sim.t * g.dt:.1f} s simulated; kept what was recorded in {out}",
                  file=sys.stderr)
        raise
    finally:
        close_robot(sim)
    summ = write_run(out, rec, world, args, status, time.perf_counter() - start)
    if not args.quiet:
        print(f"{world.name}: {summ['simulated_s']:.0f} s simulated in {summ['wall_s']:.1f} s "
              f"({summ['real_time_factor']:.1f}x real time); walked {summ['distance_m']:.2f} m, "
              f"{summ['falls']} falls -> {out}")
    return 0


def write_run(out: Path, rec: Recording, world, args: argparse.Namespace, status: str,
              wall: float) -> dict[str, Any]:
    out.mkdir(parents=True, exist_ok=True)
    rec.save(out / "recording.npz")
    summ = {"status": status, "world": world.name, "seed": args.seed, **summary(rec),
            "wall_s": wall, "real_time_factor": rec.ticks * rec.dt / wall if wall > 0 else None,
            "recording": sorted(rec)}
    write_atomic(out / "summary.json", json.dumps(summ, indent=2) + "\n")
    plot_trajectory(rec, world, out / "trajectory.png")
    plot_period(rec, out / "period.png")
    plot_footfall(rec, out / "footfall.png")
    return summ


# ----- Fig. 3A: the gaits on flat ground ---------------------------------------------------
def _args_gaits(p: argparse.ArgumentParser) -> None:
    p.add_argument("--periods", type=lambda s: [int(v) for v in s.split(",")], default=[1, 4, 5, 6, 8, 9],
                   help="forced periods (default 1,4,5,6,8,9)")
    p.add_argument("--seconds", type=float, default=30.0, help="measured simulated seconds per gait (default 30)")
    p.add_argument("--warmup", type=float, default=8.0,
                   help="simulated seconds before the measurement: the delay lines fill (τ_L + 2τ = "
                        "126 ticks) and the CPG locks (default 8)")
    p.add_argument("--show", type=float, default=12.0, help="seconds shown per footfall diagram (default 12)")
    p.add_argument("--world", default="flat")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--set", action="append", default=[], metavar="BLOCK.PARAM=VALUE",
                   help="override a closed-loop graph parameter (repeatable)")


def cycle_ticks(period: int) -> int:
    """Ticks per stride of a gait: T = p(2p + 1) (spec §2); 1 for p < 2 (no stride)."""
    return period * (2 * period + 1) if period >= 2 else 1


def run_gait(period: int, seconds: float, warmup: float, world: str = "flat", seed: int = 0,
             sets: Sequence[tuple[str, Any]] = ()) -> tuple[dict[str, Any], Recording]:
    """One forced-period run of ``warmup + seconds``; returns its measures and the recording.

    The speed is measured over the whole strides that fit in the last ``seconds`` (a slow wave
    stride takes 6.3 s and the body does not move evenly within it)."""
    g = closed_loop_graph(world=world, period=period, seed=seed, sets=sets)
    sim = g.build(seed=seed)
    ticks = ticks_for(g.dt, warmup + seconds)
    try:
        rec = sim.run(ticks)
    finally:
        close_robot(sim)
    cycle = cycle_ticks(period)
    cycles = ticks_for(g.dt, seconds) // cycle
    k0 = ticks - cycles * cycle
    row = {"period": period, "gait": GAIT_NAMES.get(period, ""), "strides": cycles if period >= 2 else 0,
           **speed(rec, k0 * g.dt), "mean_current_A": float(rec["robot.I"][k0:, 0].mean()),
           "duty_factor": float(contacts(rec)[k0:].mean()), "falls": falls(rec)}
    return row, rec


@experiment("gaits", "forced gaits on flat ground: speeds and footfall diagrams (Fig. 3A)", _args_gaits)
def gaits(args: argparse.Namespace) -> int:
    from cpgflow.runtime import parse_set
    from cpgflow.runtime.progress import Progress

    from cpgflow.runtime.files import write_csv

    start = time.perf_counter()
    sets = parse_set(args.set)
    bar = Progress(len(args.periods), "gaits", enabled=not args.quiet)
    rows, recs = [], {}
    for k, p in enumerate(args.periods):
        row, recs[p] = run_gait(p, args.seconds, args.warmup, args.world, args.seed, sets)
        rows.append(row)
        bar.update(k + 1)
    bar.close()
    out = Path(args.out)
    keys = ["period", "gait", "strides", "seconds", "speed_m_s", "forward_m", "sideways_m", "turn_deg",
            "mean_current_A", "duty_factor", "falls"]
    write_csv(out / "gaits.csv", keys, [[r[k] for k in keys] for r in rows])

    plt = _pyplot()
    fig, axes = plt.subplots(len(rows), 1, figsize=(8, 1.25 * len(rows) + 0.6), squeeze=False)
    for ax, r in zip(axes[:, 0], rows):
        rec = recs[r["period"]]
        k0 = ticks_for(rec.dt, args.warmup)
        k1 = min(rec.ticks, k0 + ticks_for(rec.dt, args.show))
        footfall_axes(ax, contacts(rec)[k0:k1], rec.time[k0:k1] - rec.time[k0])
        ax.set_title(f"p = {r['period']} {r['gait']}: {100 * r['speed_m_s']:.1f} cm/s", fontsize=8, loc="left")
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle("footfall diagrams on flat ground (black: stance)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "gaits.png", dpi=120)
    plt.close(fig)

    walking = sorted((r for r in rows if r["period"] > 1), key=lambda r: r["period"])
    falling = all(a["speed_m_s"] > b["speed_m_s"] for a, b in zip(walking, walking[1:]))
    for r in rows:
        print(f"p = {r['period']} ({r['gait']}): {100 * r['speed_m_s']:.2f} cm/s, forward "
              f"{100 * r['forward_m']:.1f} cm, turned {r['turn_deg']:+.0f}°, {r['mean_current_A']:.2f} A")
    if not falling:
        print("gaits: WARNING the speeds do not fall with the period")
    print(f"gaits: wrote {out / 'gaits.csv'}, {out / 'gaits.png'} in {time.perf_counter() - start:.1f} s")
    return 0
