"""The main job, ``cpgflow run`` without a graph: the closed loop headless in a world (default the
Fig. 3B parcours, 600 s simulated, about 40 s of wall time), into a run folder: ``recording.npz``,
``summary.json``, ``trajectory.png``, ``period.png``, ``footfall.png``, ``poses.npz`` (the robot's
pose every tick, what ``cpgflow render`` and ``--video`` draw: experiments/video.py).

The run folder says what happened to the run, whatever happened:

- before the first tick, the previous run's files are removed and ``summary.json`` says
  ``"status": "running"`` (with the command line and the start time), so a killed run never
  looks complete;
- the recording is written in chunks while the run goes (``recording.npz.partial/``), so
  SIGKILL leaves a loadable prefix (``Recording.load(folder / "recording.npz")``);
- Ctrl-C or SIGTERM finish the current chunk; the summary says ``interrupted`` with the figures
  of what ran, and the job exits with 130 or 143;
- an error (a non-finite value, a full disk) writes the summary ``failed: ...`` with what ran and
  is reported as the error (exit 2).
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import sys
import time
from collections.abc import Callable, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from cpgflow.robots.worlds import WorldError, resolve
from cpgflow.runtime import Recording, apply_sets
from cpgflow.runtime.cliargs import CommandLineError, option_error
from cpgflow.runtime.commands import writable_folder
from cpgflow.runtime.files import write_atomic
from cpgflow.runtime.interrupt import StopOnSignal
from cpgflow.runtime.recording import RecordingWriter

from ..provenance import GRAPH_DIR, record
from ..video import GIF, POSES, VIDEO, video_of_run, video_request
from . import paths as P
from .graph import GRAPH, closed_loop_graph, param_value, world_of
from .metrics import summary
from .plots import plot_footfall, plot_period, plot_trajectory

#: the main job's defaults; 600 s: the robot crosses the whole parcours (8.5 m)
MAIN_WORLD, MAIN_SECONDS, MAIN_OUT = "parcours", 600.0, "runs/main"
RECORDING, SUMMARY = "recording.npz", "summary.json"
FIGURES = ("trajectory.png", "period.png", "footfall.png")


def main_job(
    args: argparse.Namespace,
    sets: Sequence[tuple[str, Any]] = (),
    graph: str | Path = GRAPH,
    world_file: Path | None = None,
    repeat_of: str | None = None,
) -> int:
    """Run the closed loop headless and write the run folder (see the module's docstring);
    returns 0, or 128 + the signal that stopped it. A repeat (``cpgflow run --from``) gives the
    copies of the ``graph`` and ``world_file`` in the folder it repeats (the world whatever
    ``--set`` says: the sets chose it the first time)."""
    ticks, seconds = getattr(args, "ticks", None), args.seconds
    if ticks is not None and seconds is not None:
        raise CommandLineError(f"--ticks {ticks}: give --ticks or --seconds, not both")
    if args.world:
        try:
            resolve(args.world)
        except WorldError as exc:
            if exc.where is None:  # no such world (a world file's own error names its line)
                raise option_error("--world", args.world, exc.message) from None
            raise
    g = closed_loop_graph(world=args.world or MAIN_WORLD, seed=args.seed, gui=args.gui, path=graph)
    apply_sets(g, sets)
    if world_file is not None:
        g.set_param(P.WORLD, str(world_file))
    world = world_of(g)  # a bad world file is its located error, before the folder is touched
    out = writable_folder("--out", args.out or MAIN_OUT)  # a bad --out fails before the run
    folder = RunFolder(out, world.name, args)

    with g.build(seed=args.seed) as sim:
        from cpgflow.robots.render import PoseLog

        folder.poses = PoseLog(sim.resource(P.ROBOT_BLOCK)[0])  # what `cpgflow render` draws
        n = ticks if ticks is not None else round((MAIN_SECONDS if seconds is None else seconds) / sim.dt)
        world_param = param_value(g, P.WORLD)
        folder.start(
            n,
            sim.dt,
            lambda: (
                record("main", args, sets, g, world_param, out / GRAPH_DIR, repeat_of)
                | {"ticks": n, "dt": sim.dt}
            ),
        )
        start = time.perf_counter()
        with StopOnSignal() as stop:
            try:
                with RecordingWriter(folder.recording) as writer:
                    sim.run(
                        n,
                        progress=False if args.quiet else f"{world.name}",
                        sink=writer,
                        stop=stop,
                        nonfinite=getattr(args, "nonfinite", "raise"),
                    )
            except BaseException as exc:
                if isinstance(exc, KeyboardInterrupt):
                    folder.head["signal"] = stop.name or "SIGINT"
                status = "interrupted" if isinstance(exc, KeyboardInterrupt) else f"failed: {exc}"
                folder.finish(world, status, time.perf_counter() - start, exc)
                raise
    if sim.stopped:
        folder.head["signal"] = stop.name
    summ = folder.finish(world, "interrupted" if sim.stopped else "completed", time.perf_counter() - start)
    if sim.stopped:
        return stop.exit_code
    if not args.quiet and summ.get("ticks"):
        print(
            f"{world.name}: {summ['simulated_s']:.0f} s simulated in {summ['wall_s']:.1f} s "
            f"({summ['real_time_factor']:.1f}x real time); walked {summ['distance_m']:.2f} m, "
            f"{summ['falls']} falls -> {out}"
        )
    video = video_request(args)
    if video is not None:  # drawn from poses.npz, after the run
        video_of_run(out, video, folder.recording, progress=not args.quiet, quiet=args.quiet)
    return 0


class RunFolder:
    """The files of one run of the main job in its folder."""

    def __init__(self, out: Path, world: str, args: argparse.Namespace):
        self.out, self.recording = out, out / RECORDING
        self.poses = None  # a PoseLog: the robot's pose every tick, saved as poses.npz
        self.head: dict[str, Any] = {
            "world": world,
            "seed": args.seed,
            "command": getattr(args, "argv", None) or sys.argv,
        }

    def start(self, ticks: int, dt: float, provenance: Callable[[], dict[str, Any]] | None = None) -> None:
        """Remove the previous run's files and say ``running`` (with the run's ``provenance()``,
        which copies the graph into the folder: after the previous run's files are gone)."""
        for name in (RECORDING, SUMMARY, *FIGURES, POSES, VIDEO, GIF):
            (self.out / name).unlink(missing_ok=True)
        shutil.rmtree(self.out / f"{RECORDING}.partial", ignore_errors=True)
        if provenance is not None:
            self.head["provenance"] = provenance()
        self.head["started"] = datetime.now(UTC).isoformat(timespec="seconds")
        self.head["ticks_planned"] = ticks
        self.head["seconds_planned"] = ticks * dt
        self._write({"status": "running", **self.head})

    def finish(self, world, status: str, wall: float, exc: BaseException | None = None) -> dict[str, Any]:
        """The summary (with ``status``) and the figures of what reached the disk; what was kept
        is said on stderr (as a note of ``exc``, printed after the error that stopped the run)."""
        try:
            rec = Recording.load(self.recording)
        except Exception:  # nothing reached the disk (a disk full at once, an error at tick 0)
            rec = None
        try:
            if self.poses is not None:
                self.poses.poses().save(self.out / POSES)
            summ = write_summary(self.out, rec, world, self.head, status, wall)
        except OSError as err:  # the disk is full: the error that stopped the run says so
            summ, kept = {"status": status}, f"could not finish the run folder {self.out}: {err}"
        else:
            kept = (
                f"run {status.split(':')[0]} at {summ['simulated_s']:.1f} s simulated "
                f"({summ['ticks']} ticks); kept what was recorded in {self.out}"
            )
        if status != "completed":
            if exc is not None:
                exc.add_note(kept)
            else:
                print(kept, file=sys.stderr)
        return summ

    def _write(self, summ: dict[str, Any]) -> None:
        write_atomic(self.out / SUMMARY, json_text(summ))


def write_run(
    out: Path, rec: Recording, world, args: argparse.Namespace, status: str, wall: float
) -> dict[str, Any]:
    """The run folder of an in-memory recording ``rec``: the recording, its summary (with
    ``status``, the world, the seed, the command and its provenance, the wall time) and the three
    figures; returns the summary."""
    out.mkdir(parents=True, exist_ok=True)
    rec.save(out / RECORDING)
    head = {"world": world.name, "seed": args.seed, "command": getattr(args, "argv", None) or sys.argv}
    job = f"experiment {getattr(args, 'experiment', '')}".strip()
    head["provenance"] = record(job, args, world=getattr(args, "world", None))  # its graph: the job's own
    return write_summary(out, rec, world, head, status, wall)


def write_summary(
    out: Path, rec: Recording | None, world, head: dict[str, Any], status: str, wall: float
) -> dict[str, Any]:
    """``summary.json`` (``status``, ``head``, the metrics of ``rec``) and the figures of ``rec``;
    a recording of no ticks (or None) has a summary without metrics and no figures."""
    summ: dict[str, Any] = {"status": status, **head}
    if rec is None or not rec.ticks:
        summ |= {"ticks": 0, "simulated_s": 0.0, "wall_s": wall}
        write_atomic(out / SUMMARY, json_text(summ))
        return summ
    summ |= {
        **summary(rec),
        "wall_s": wall,
        "real_time_factor": rec.ticks * rec.dt / wall if wall > 0 else None,
        "recording": sorted(rec),
    }
    write_atomic(out / SUMMARY, json_text(summ))
    plot_trajectory(rec, world, out / FIGURES[0])
    plot_period(rec, out / FIGURES[1])
    plot_footfall(rec, out / FIGURES[2])
    return summ


def json_text(data: dict[str, Any]) -> str:
    """``data`` as strict JSON: a non-finite number becomes null, and the keys that held one are
    listed under ``"non_finite"`` (a reader can tell 'no value' from 'not a number')."""
    bad: list[str] = []

    def clean(v: Any, key: str) -> Any:
        if isinstance(v, float) and not math.isfinite(v):
            bad.append(key)
            return None
        if isinstance(v, dict):
            return {k: clean(x, f"{key}.{k}" if key else str(k)) for k, x in v.items()}
        if isinstance(v, list | tuple):
            return [clean(x, f"{key}[{i}]") for i, x in enumerate(v)]
        return v

    out = clean(data, "")
    if bad:
        out["non_finite"] = bad
    return json.dumps(out, indent=2, allow_nan=False) + "\n"
