"""The application's sub-commands, declared to the framework's CLI under the entry-point groups
``cpgflow.commands`` (``experiment``, ``scenario``) and ``cpgflow.main`` (the main job that
``cpgflow run`` runs without a graph). Importing this module imports no experiment and no
pybullet: each command imports its code when it runs or adds its options.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from cpgflow.runtime.cliargs import non_negative_float
from cpgflow.runtime.commands import Command, writable_folder


# ----- experiment ---------------------------------------------------------------------------------
def _args_experiment(sp: argparse.ArgumentParser) -> None:
    from .options import strict
    from .registry import load_all

    esub = sp.add_subparsers(dest="experiment", required=True)
    for name, exp in sorted(load_all().items()):
        ep = esub.add_parser(name, help=exp.help)
        ep.add_argument("--out", type=Path, default=Path("runs") / name, help="output folder")
        ep.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
        exp.add_arguments(ep)
        strict(ep)
        ep.set_defaults(experiment_obj=exp)


def _experiment(args: argparse.Namespace) -> int:
    exp = args.experiment_obj
    start = time.perf_counter()
    if getattr(args, "out", None):
        writable_folder("--out", args.out)  # before the work: a bad --out fails at once
    code = exp.run(args)
    if not args.quiet:
        print(f"{exp.name}: done in {time.perf_counter() - start:.1f} s, results in {args.out}")
    return code


EXPERIMENT = Command("experiment", "reproduce a result of the paper", _args_experiment, _experiment)


# ----- scenario -----------------------------------------------------------------------------------
def _args_scenario(sp: argparse.ArgumentParser) -> None:
    from . import scenarios

    scenarios.add_arguments(sp)


def _scenario(args: argparse.Namespace) -> int:
    from . import scenarios

    return scenarios.main(args)


SCENARIO = Command(
    "scenario",
    "run a Table 1 scenario in the closed loop and print its verdict as JSON (--list: every scenario)",
    _args_scenario,
    _scenario,
)


# ----- the main job ---------------------------------------------------------------------------------
def _args_main(g) -> None:
    g.add_argument("--out", help="output folder (default runs/main)")
    g.add_argument("--world", help="a shipped world or a world YAML file (default parcours)")
    g.add_argument(
        "--seconds", type=non_negative_float, help="simulated seconds (default 600; or give --ticks)"
    )
    g.add_argument("--gui", action="store_true", help="show the pybullet window")
    g.add_argument(
        "--from",
        dest="from_run",
        metavar="RUN_DIR",
        help="repeat the run of this run folder exactly (its graph, --set, seed, world, ticks) "
        "into --out (default RUN_DIR-repeat)",
    )
    from .video import add_video_options

    add_video_options(g)


def _main(args: argparse.Namespace) -> int:
    from cpgflow.runtime import parse_set

    from .closed_loop.main_job import main_job
    from .video import video_request

    video_request(args)  # a bad --video-* is the command line's error, before the run
    if getattr(args, "from_run", None):
        from .repeat import repeat_run

        return repeat_run(args)
    return main_job(args, sets=parse_set(args.set))


MAIN = Command(
    "main job", "the closed-loop AMOS-WD06 walking the parcours headless into runs/main/", _args_main, _main
)


# ----- render -------------------------------------------------------------------------------------
def _args_render(sp: argparse.ArgumentParser) -> None:
    from .video import add_render_arguments

    add_render_arguments(sp)


def _render(args: argparse.Namespace) -> int:
    from .closed_loop.main_job import RECORDING
    from .video import render_command

    return render_command(args, RECORDING)


RENDER = Command(
    "render", "the video of a finished run of the main job (RUN_DIR/video.mp4)", _args_render, _render
)
