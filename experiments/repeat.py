"""``cpgflow run --from RUN_DIR``: the main job of a run folder again, from what the folder
recorded (experiments/provenance.py), bit for bit."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cpgflow.runtime import parse_set
from cpgflow.runtime.cliargs import CommandLineError, option_error

from .closed_loop.main_job import main_job
from .provenance import read

#: the options that say what a main-job run is: --from takes them from the folder, not from the
#: command line
REPEATED = ("--world", "--seed", "--seconds", "--ticks", "--set", "--nonfinite")


def _given(args: argparse.Namespace, option: str) -> bool:
    argv = getattr(args, "argv", None) or sys.argv
    return any(a == option or a.startswith(option + "=") for a in argv)


def repeat_run(args: argparse.Namespace) -> int:
    """``cpgflow run --from FOLDER [--out OUT]``: the main job of FOLDER again, from its copy of
    the graph, with its --set, seed, world and ticks, into OUT (default FOLDER-repeat)."""
    for option in REPEATED:
        if _given(args, option):
            raise CommandLineError(
                f"{option}: --from {args.from_run} repeats the run with the {option} it recorded; "
                "give only --out, --quiet, --gui (and the video options) with --from"
            )
    folder = Path(args.from_run)
    out = Path(args.out) if args.out else folder.resolve().with_name(folder.resolve().name + "-repeat")
    if out.resolve() == folder.resolve():
        raise option_error(
            "--out", args.out, "is the folder --from repeats: a repeat never overwrites its run"
        )
    prov = read(args.from_run)["provenance"]
    copies = folder / prov["graph"]["folder"]
    again = argparse.Namespace(**vars(args))
    again.out, again.seed, again.nonfinite = str(out), prov["seed"], prov["nonfinite"]
    again.world, again.seconds, again.ticks = None, None, prov["ticks"]
    again.set = [s["given"] for s in prov["sets"]]
    world = copies / prov["graph"]["world_file"] if prov["graph"].get("world_file") else None
    return main_job(
        again,
        sets=parse_set(again.set),
        graph=copies / prov["graph"]["file"],
        world_file=world,
        repeat_of=str(folder),
    )
