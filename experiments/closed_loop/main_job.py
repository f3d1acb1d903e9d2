"""The main job, ``cpgflow run`` without a graph: the closed loop headless in a world (default the
Fig. 3B parcours, 600 s simulated, about 40 s of wall time), into a run folder: ``recording.npz``,
``summary.json``, ``trajectory.png``, ``period.png``, ``footfall.png``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cpgflow.runtime import Recording
from cpgflow.runtime.files import write_atomic

from .graph import closed_loop_graph, ticks_for, world_of
from .metrics import summary
from .plots import plot_footfall, plot_period, plot_trajectory

#: the main job's defaults; 600 s: the robot crosses the whole parcours (8.5 m)
MAIN_WORLD, MAIN_SECONDS, MAIN_OUT = "parcours", 600.0, "runs/main"


def main_job(args: argparse.Namespace, sets: Sequence[tuple[str, Any]] = ()) -> int:
    """Run the closed loop headless and write the run folder; a failed or interrupted run keeps
    what it recorded (``Simulator.partial``) and writes it before the error propagates."""
    out = Path(args.out or MAIN_OUT)
    g = closed_loop_graph(world=args.world or MAIN_WORLD, seed=args.seed, sets=sets, gui=args.gui)
    world = world_of(g)
    start = time.perf_counter()
    status = "completed"
    with g.build(seed=args.seed) as sim:
        try:
            rec = sim.run(
                ticks_for(sim.dt, args.seconds or MAIN_SECONDS),
                progress=False if args.quiet else f"{world.name}",
            )
        except BaseException as exc:
            status = (
                "interrupted"
                if isinstance(exc, KeyboardInterrupt)
                else f"failed: {type(exc).__name__}: {exc}"
            )
            if sim.partial is not None and sim.partial.ticks:
                write_run(out, sim.partial, world, args, status, time.perf_counter() - start)
                print(
                    f"run stopped at {sim.t * sim.dt:.1f} s simulated; kept what was recorded in {out}",
                    file=sys.stderr,
                )
            raise
    summ = write_run(out, rec, world, args, status, time.perf_counter() - start)
    if not args.quiet:
        print(
            f"{world.name}: {summ['simulated_s']:.0f} s simulated in {summ['wall_s']:.1f} s "
            f"({summ['real_time_factor']:.1f}x real time); walked {summ['distance_m']:.2f} m, "
            f"{summ['falls']} falls -> {out}"
        )
    return 0


def write_run(
    out: Path, rec: Recording, world, args: argparse.Namespace, status: str, wall: float
) -> dict[str, Any]:
    """The run folder of ``rec``: the recording, its summary (with ``status``, the world, the
    seed, the wall time) and the three figures; returns the summary."""
    out.mkdir(parents=True, exist_ok=True)
    rec.save(out / "recording.npz")
    summ = {
        "status": status,
        "world": world.name,
        "seed": args.seed,
        **summary(rec),
        "wall_s": wall,
        "real_time_factor": rec.ticks * rec.dt / wall if wall > 0 else None,
        "recording": sorted(rec),
    }
    write_atomic(out / "summary.json", json.dumps(summ, indent=2) + "\n")
    plot_trajectory(rec, world, out / "trajectory.png")
    plot_period(rec, out / "period.png")
    plot_footfall(rec, out / "footfall.png")
    return summ
