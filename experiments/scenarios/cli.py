"""The command line: ``cpgflow scenario [NAME] [--list] [--seed S] [--out DIR] ...``."""

from __future__ import annotations

import argparse
import difflib
import json
import sys
from pathlib import Path

from cpgflow.runtime.cliargs import CommandLineError, seed
from cpgflow.runtime.interrupt import StopOnSignal

from .model import SCENARIOS
from .plots import plot_run
from .runner import run_scenario, verdict


def add_arguments(sp: argparse.ArgumentParser) -> None:
    sp.add_argument("name", nargs="?", help="the scenario (see --list)")
    sp.add_argument("--list", action="store_true", help="list the scenarios and exit")
    sp.add_argument("--seed", type=seed, default=0, help="sensor-noise seed (default 0)")
    sp.add_argument(
        "--out",
        type=Path,
        default=Path("runs") / "scenarios",
        help="folder for NAME.png, NAME.json (and NAME.npz, NAME.mp4, NAME.gif) (default runs/scenarios)",
    )
    sp.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="BLOCK.PARAM=VALUE",
        help="override a closed-loop graph parameter (repeatable)",
    )
    sp.add_argument(
        "--recording",
        action="store_true",
        help="also write the run's recording, NAME.npz (kept if the run fails or is interrupted)",
    )
    sp.add_argument("--gui", action="store_true", help="show the pybullet window")
    sp.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    from ..video import add_video_options

    add_video_options(sp)  # NAME.mp4 (and NAME.gif), drawn after the run from its poses


def main(args: argparse.Namespace) -> int:
    """``cpgflow scenario``: exit 0 if the scenario passed, 1 if it failed."""
    if args.list or not args.name:
        width = max(map(len, SCENARIOS))
        for sc in SCENARIOS.values():
            print(f"{sc.name:{width}s}  {sc.row}: {sc.expect} ({sc.world}, {sc.seconds:g} s)")
        return 0
    from cpgflow.runtime import Graph, apply_sets, parse_set
    from cpgflow.runtime.commands import writable_folder
    from cpgflow.runtime.files import write_atomic

    from ..closed_loop import GRAPH, param_value
    from ..closed_loop.paths import WORLD
    from ..provenance import record
    from ..video import video_request, write_video

    if args.name not in SCENARIOS:
        close = difflib.get_close_matches(args.name, list(SCENARIOS), n=1)
        hint = f" — did you mean '{close[0]}'?" if close else f" (scenarios: {', '.join(SCENARIOS)})"
        raise CommandLineError(f"scenario {args.name}: no such scenario{hint}")
    sets = parse_set(args.set)
    # a bad --set is the command line's error, before any physics
    checked = apply_sets(Graph.load(GRAPH).set_param(WORLD, SCENARIOS[args.name].world), sets)
    writable_folder("--out", args.out)  # before the run: a bad --out fails at once
    video = video_request(args)  # a bad --video-* too
    stem = f"{args.name}" if args.seed == 0 else f"{args.name}_seed{args.seed}"
    npz = args.out / f"{stem}.npz" if args.recording else None
    with StopOnSignal() as stop:
        run = run_scenario(
            args.name, args.seed, sets, progress=not args.quiet, keep_partial=npz, gui=args.gui, stop=stop
        )
    if stop():  # no verdict on part of a scenario
        kept = f"; its recording is kept in {npz}" if npz is not None else ""
        print(
            f"{stop.name}: scenario {args.name} stopped at {run.rec.ticks * run.dt:.1f} s{kept}",
            file=sys.stderr,
        )
        return stop.exit_code
    v = verdict(run)
    world = param_value(checked, WORLD)
    v["provenance"] = record(f"scenario {args.name}", args, sets, checked, world, args.out / f"{stem}.graph")
    write_atomic(args.out / f"{stem}.json", json.dumps(v, indent=2) + "\n")
    plot_run(run, args.out / f"{stem}.png", v)
    if video is not None:  # drawn from the poses after the run; stderr: stdout is the verdict
        gif = args.out / f"{stem}.gif" if video.gif else None
        written = write_video(
            run.poses, args.out / f"{stem}.mp4", video, run.p, run.dt, gif, progress=not args.quiet
        )
        print(written.line(video), file=sys.stderr)
    print(json.dumps({k: v[k] for k in ("scenario", "passed", "measured", "seed")}))
    return 0 if v["passed"] else 1
