"""Videos of closed-loop runs: ``cpgflow run --video``, ``cpgflow render RUN_DIR``.

The main job records the robot's pose every control tick while it runs (``poses.npz`` in its run
folder: base position and orientation, 19 joint angles, the predators; robots/render.py's
:class:`~cpgflow.robots.render.PoseLog`, about 10 µs a tick). The video is drawn from those
poses after the run, never during it: the frames are split among worker processes (one per
core), each building its own headless pybullet world of the same world file and setting the
robot's pose frame by frame (:class:`~cpgflow.robots.render.Renderer`: EGL where its plugin loads,
else the TinyRenderer; the output says which). The camera follows the base, averaged over a
second so that it does not bob with every step; each frame shows the simulated time and the
current period p (from the run's recording). The frames go to ``video.mp4`` (H.264 through
imageio-ffmpeg, which brings its own ffmpeg) and, with ``--gif``, to ``video.gif``.

Importing this module imports neither pybullet nor imageio (the CLI adds its options from it).
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import os
import re
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from cpgflow.robots.camera import Camera
from cpgflow.runtime.cliargs import CommandLineError, option_error, positive_int
from cpgflow.runtime.errors import Location, RunError

if TYPE_CHECKING:
    from cpgflow.robots.render import Poses

POSES, VIDEO, GIF = "poses.npz", "video.mp4", "video.gif"
DEFAULT_FPS, DEFAULT_SIZE = 15.0, (640, 360)
#: frames per second at most: the poses are recorded at the control rate (27 per second)
MAX_FPS = 60.0
#: simulated seconds per second of video at most (a time-lapse of the 600 s main job in 6 s)
MAX_SPEED = 100.0
#: pixels: width and height are even (H.264's 4:2:0 colour) and at most 4K
MIN_SIDE, MAX_SIZE = 16, (3840, 2160)
#: seconds the camera's target is averaged over
FOLLOW_S = 1.0
#: frames per task handed to a worker (small: the frames come back in order, and few wait)
CHUNK = 8
#: frames a worker process is worth starting for (its imports, world and EGL context take
#: seconds): a shorter clip is drawn in this process, unless ``--video-workers`` says otherwise
FRAMES_PER_WORKER = 60


def video_camera() -> Camera:
    """The videos' camera: from behind the robot's right, over the parcours' barriers."""
    return Camera(distance=1.5, yaw_deg=-50.0, pitch_deg=-45.0, fov_deg=60.0)


# ----- options ------------------------------------------------------------------------------------
def _up_to(text: str, high: float, what: str) -> float:
    """A number > 0 and at most ``high``; else the error says it is ``what``."""
    try:
        x = float(text)
    except ValueError:
        x = math.nan
    if not (math.isfinite(x) and 0 < x <= high):
        raise argparse.ArgumentTypeError(f"{what}: a number > 0 and <= {high:g}")
    return x


def fps_value(text: str) -> float:
    """``--video-fps``: a number > 0 and at most MAX_FPS."""
    return _up_to(text, MAX_FPS, "frames per second")


def speed_value(text: str) -> float:
    """``--video-speed``: simulated seconds per second of video, > 0 and at most MAX_SPEED."""
    return _up_to(text, MAX_SPEED, "simulated seconds per second of video")


def size_value(text: str) -> tuple[int, int]:
    """``--video-size``: WIDTHxHEIGHT, both even, from MIN_SIDE to MAX_SIZE."""
    m = re.fullmatch(r"\s*(\d+)[xX](\d+)\s*", text)
    w, h = (int(m[1]), int(m[2])) if m else (0, 0)
    if not (MIN_SIDE <= w <= MAX_SIZE[0] and MIN_SIDE <= h <= MAX_SIZE[1] and w % 2 == 0 == h % 2):
        raise argparse.ArgumentTypeError(
            f"expected WIDTHxHEIGHT in pixels, even numbers from {MIN_SIDE} to "
            f"{MAX_SIZE[0]}x{MAX_SIZE[1]}, e.g. 640x360"
        )
    return w, h


def add_video_options(p, always: bool = False) -> None:
    """The video options of a command (``always``: the command makes a video anyhow, no
    ``--video`` switch)."""
    if not always:
        p.add_argument(
            "--video", action="store_true", help=f"write {VIDEO}: the run seen by a following camera"
        )
    p.add_argument("--gif", action="store_true", help=f"also write {GIF} (the same frames)")
    p.add_argument(
        "--video-fps", type=fps_value, metavar="FPS", help=f"frames per second (default {DEFAULT_FPS:g})"
    )
    p.add_argument(
        "--video-speed",
        type=speed_value,
        metavar="X",
        help="simulated seconds per second of video (default 1; 10: a time-lapse, ten times as fast)",
    )
    p.add_argument(
        "--video-size",
        type=size_value,
        metavar="WxH",
        help=f"frame size in pixels (default {DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]})",
    )
    p.add_argument(
        "--video-workers",
        type=positive_int,
        metavar="N",
        help=f"rendering processes (default: one per core, at most one per {FRAMES_PER_WORKER} frames)",
    )


@dataclass(frozen=True)
class VideoOptions:
    fps: float = DEFAULT_FPS
    speed: float = 1.0
    size: tuple[int, int] = DEFAULT_SIZE
    gif: bool = False
    workers: int | None = None
    start: float = 0.0
    end: float | None = None


def video_request(args: argparse.Namespace, always: bool = False) -> VideoOptions | None:
    """The video the command line asks for (None: none); ``--video-*`` without ``--video`` or
    ``--gif`` is an error."""
    wanted = always or getattr(args, "video", False) or getattr(args, "gif", False)
    if not wanted:
        for name in ("fps", "speed", "size", "workers"):
            value = getattr(args, f"video_{name}", None)
            if value is not None:
                shown = "x".join(map(str, value)) if name == "size" else f"{value:g}"
                raise CommandLineError(f"--video-{name} {shown}: applies with --video or --gif")
        return None
    return VideoOptions(
        fps=getattr(args, "video_fps", None) or DEFAULT_FPS,
        speed=getattr(args, "video_speed", None) or 1.0,
        size=getattr(args, "video_size", None) or DEFAULT_SIZE,
        gif=getattr(args, "gif", False),
        workers=getattr(args, "video_workers", None),
        start=getattr(args, "start", None) or 0.0,
        end=getattr(args, "end", None),
    )


# ----- frames -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Plan:
    """What each frame shows: its simulated time, the pose row, the camera's target, the text."""

    t: np.ndarray
    rows: np.ndarray
    targets: np.ndarray
    texts: list[str]


def plan(
    poses: Poses, opts: VideoOptions, periods: np.ndarray | None = None, dt: float | None = None
) -> Plan:
    """The frames of ``poses`` from ``opts.start`` to ``opts.end`` (default: the last pose),
    ``opts.fps`` per second of video, each second of video ``opts.speed`` simulated seconds;
    ``periods`` (the recording's p per tick of ``dt`` s) labels each frame."""
    from cpgflow.robots.render import BASE, follow

    from .closed_loop.metrics import GAIT_NAMES

    last = float(poses.t[-1]) if len(poses.t) else 0.0
    end = last if opts.end is None else min(opts.end, last)
    step = opts.speed / opts.fps  # simulated seconds from one frame to the next
    n = max(0, int(math.floor((end - opts.start) / step + 1e-9)) + 1) if end >= opts.start else 0
    t = opts.start + np.arange(n) * step
    # the pose nearest each frame's time
    rows = np.clip(np.searchsorted(poses.t, t - 1e-9), 0, max(len(poses.t) - 1, 0))
    prev = np.maximum(rows - 1, 0)
    rows = np.where(np.abs(poses.t[prev] - t) <= np.abs(poses.t[rows] - t), prev, rows)
    targets = follow(poses.pose[:, BASE], poses.t, FOLLOW_S)[rows] if n else np.zeros((0, 3))
    texts = []
    for ti in t:
        line = f"t = {ti:.1f} s"
        if periods is not None and dt and len(periods):
            p = int(periods[min(int(round(ti / dt)), len(periods) - 1)])
            line += f"   p = {p} ({GAIT_NAMES.get(p, '?')})"
        texts.append(line)
    return Plan(t, rows, targets, texts)


def overlay(frame: np.ndarray, text: str) -> np.ndarray:
    """``frame`` with ``text`` in its top left corner, white on a dark band (Pillow)."""
    from PIL import Image, ImageDraw, ImageFont

    h = frame.shape[0]
    image = Image.fromarray(frame)
    font = ImageFont.load_default(size=max(9, h // 22))
    draw = ImageDraw.Draw(image, "RGBA")
    pad = max(2, h // 90)
    box = draw.textbbox((2 * pad, pad), text, font=font)
    draw.rectangle((0, 0, box[2] + 2 * pad, box[3] + pad), fill=(0, 0, 0, 150))
    draw.text((2 * pad, pad), text, font=font, fill=(255, 255, 255, 255))
    return np.asarray(image)


_renderer: Any = None  # a worker's Renderer


def _open(world_json: str, params_json: str, size, camera: Camera, renderer: str):
    """A Renderer of the run's world and robot."""
    from cpgflow.robots.model import HexapodParams
    from cpgflow.robots.render import Renderer
    from cpgflow.robots.worlds import World

    world, params = World.model_validate_json(world_json), HexapodParams.model_validate_json(params_json)
    return Renderer(world, size, camera, params, renderer)


def _start_worker(*init) -> None:
    """A worker process: its own pybullet world (:func:`_open`). It says nothing: stdout goes
    nowhere, and stderr while pybullet tells its build time. Mesa's software OpenGL draws on one
    thread here (one worker per core; its default, a thread per core in every worker,
    oversubscribes the cores: a 451-frame clip took 43-52 s so, 39 s with one thread each)."""
    global _renderer
    os.environ.setdefault("LP_NUM_THREADS", "1")
    with open(os.devnull, "wb") as null:
        os.dup2(null.fileno(), 1)
        err = os.dup(2)
        os.dup2(null.fileno(), 2)
        try:
            import pybullet  # noqa: F401
        finally:
            os.dup2(err, 2)
            os.close(err)
    _renderer = _open(*init)


def _draw(task: tuple[np.ndarray, np.ndarray, Sequence[str]]) -> tuple[str, np.ndarray]:
    poses, targets, texts = task
    frames = np.stack([overlay(_renderer.frame(p, t), s) for p, t, s in zip(poses, targets, texts)])
    return _renderer.backend, frames


def frames(
    poses: Poses, p: Plan, size: tuple[int, int], workers: int | None = None, camera: Camera | None = None
) -> Iterator[tuple[str, np.ndarray]]:
    """(renderer, frames) in order, chunk by chunk, drawn in ``workers`` processes (default: one
    per core; 1: in this one)."""
    camera = camera or video_camera()
    n = len(p.t)
    tasks = [
        (poses.pose[p.rows[k : k + CHUNK]], p.targets[k : k + CHUNK], p.texts[k : k + CHUNK])
        for k in range(0, n, CHUNK)
    ]
    workers = min(workers or os.cpu_count() or 1, len(tasks))
    from cpgflow.robots.render import choose

    # chosen once here: the workers need not try EGL each
    init = (poses.world.model_dump_json(), poses.params.model_dump_json(), size, camera, choose())
    if workers <= 1:
        global _renderer
        _renderer = _open(*init)
        try:
            yield from map(_draw, tasks)
        finally:
            _renderer.close()
            _renderer = None
        return
    # spawned: a fork would share this process's pybullet state
    with multiprocessing.get_context("spawn").Pool(workers, _start_worker, init) as pool:
        yield from pool.imap(_draw, tasks)


@dataclass(frozen=True)
class Written:
    paths: list[Path]
    frames: int
    renderer: str
    workers: int
    wall_s: float

    def line(self, opts: VideoOptions) -> str:
        from cpgflow.robots.render import NAMES

        w, h = opts.size
        return (
            f"video: {self.frames} frames, {w}x{h} at {opts.fps:g} fps"
            + (f" ({opts.speed:g}x)" if opts.speed != 1 else "")
            + f", {NAMES.get(self.renderer, '-')} "
            f"renderer in {self.workers} process{'es' if self.workers > 1 else ''}, {self.wall_s:.1f} s "
            f"-> {', '.join(map(str, self.paths))}"
        )


def write_video(
    poses: Poses,
    out: Path,
    opts: VideoOptions,
    periods: np.ndarray | None = None,
    dt: float | None = None,
    gif: Path | None = None,
    progress: bool = False,
    camera: Camera | None = None,
) -> Written:
    """Draw the frames of ``poses`` (see :func:`plan`) into the MP4 ``out`` and, if ``gif``,
    that GIF too; each is written under a temporary name and renamed when complete."""
    import imageio_ffmpeg

    from cpgflow.runtime.progress import Progress

    start = time.perf_counter()
    p = plan(poses, opts, periods, dt)
    if not len(p.t):
        raise RunError("no frames: the run recorded no poses in the time asked for", Location(str(out)))
    targets = [(out, {"codec": "libx264", "quality": 7, "pix_fmt_out": "yuv420p"})]
    if gif is not None:  # one palette for the whole clip, made by ffmpeg from every frame
        palette = (
            "split[a][b];[a]palettegen=max_colors=128[p];"
            "[b][p]paletteuse=dither=bayer:bayer_scale=3:diff_mode=rectangle"  # only what changed
        )
        targets.append(
            (gif, {"codec": "gif", "quality": None, "pix_fmt_out": "pal8", "output_params": ["-vf", palette]})
        )
    tmp = [path.with_name(f".{path.stem}.partial{path.suffix}") for path, _ in targets]
    writers = []
    for path, (_, kw) in zip(tmp, targets):
        writer = imageio_ffmpeg.write_frames(
            str(path), opts.size, fps=opts.fps, macro_block_size=1, ffmpeg_log_level="error", **kw
        )
        writer.send(None)
        writers.append(writer)
    bar = Progress(len(p.t), "video", enabled=progress)
    renderer, done = "-", 0
    workers = opts.workers or min(os.cpu_count() or 1, len(p.t) // FRAMES_PER_WORKER)
    workers = max(1, min(workers, math.ceil(len(p.t) / CHUNK)))
    try:
        for backend, chunk in frames(poses, p, opts.size, workers, camera):
            renderer = backend
            for frame in chunk:
                for writer in writers:
                    writer.send(np.ascontiguousarray(frame))
            done += len(chunk)
            bar.update(done)
    except BaseException:
        for writer in writers:
            writer.close()
        for path in tmp:
            path.unlink(missing_ok=True)
        raise
    finally:
        bar.close()
    for writer in writers:
        writer.close()
    for path, (final, _) in zip(tmp, targets):
        path.replace(final)
    return Written([path for path, _ in targets], done, renderer, workers, time.perf_counter() - start)


# ----- run folders --------------------------------------------------------------------------------
def load_poses(path: Path) -> Poses:
    """The poses a run saved at ``path``, or an error saying why there are none."""
    if not path.is_file():
        raise RunError(
            f"no {path.name}: not a run folder of cpgflow run (or the run was killed before it ended); "
            "run it again",
            Location(str(path)),
        )
    from cpgflow.robots.render import Poses

    try:
        return Poses.load(path)
    except Exception as exc:  # a damaged file
        raise RunError(f"cannot read the poses: {exc}", Location(str(path))) from None


def video_of_run(
    folder: Path,
    opts: VideoOptions,
    recording: Path | None = None,
    progress: bool = False,
    quiet: bool = False,
) -> Written:
    """The video of the run in ``folder`` (its ``poses.npz``; p from its ``recording``, if
    given): ``video.mp4`` (and ``video.gif``) in the folder."""
    from cpgflow.runtime import Recording

    from .closed_loop.paths import PERIOD

    poses = load_poses(folder / POSES)
    periods = dt = None
    try:
        rec = Recording.load(recording) if recording is not None else None
    except Exception:  # no recording: the frames show the time only
        rec = None
    if rec is not None and PERIOD in rec:
        periods, dt = rec[PERIOD][:, 0], rec.dt
    written = write_video(
        poses, folder / VIDEO, opts, periods, dt, folder / GIF if opts.gif else None, progress=progress
    )
    if not quiet:
        print(written.line(opts))
    return written


# ----- cpgflow render -----------------------------------------------------------------------------
def add_render_arguments(p: argparse.ArgumentParser) -> None:
    from cpgflow.runtime.cliargs import non_negative_float

    p.add_argument(
        "run_dir", metavar="RUN_DIR", type=Path, help=f"a run folder of cpgflow run (with {POSES})"
    )
    add_video_options(p, always=True)
    p.add_argument(
        "--start", type=non_negative_float, metavar="S", help="from this simulated second (default 0)"
    )
    p.add_argument(
        "--end", type=non_negative_float, metavar="S", help="to this simulated second (default: the end)"
    )
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")


def render_command(args: argparse.Namespace, recording: str) -> int:
    """``cpgflow render RUN_DIR``: the video of a finished run (its recording's file name
    ``recording``, for p)."""
    if not args.run_dir.is_dir():
        raise option_error("RUN_DIR", args.run_dir, "is not a folder")
    opts = video_request(args, always=True)
    assert opts is not None
    if opts.end is not None and opts.end <= opts.start:
        raise CommandLineError(f"--end {opts.end:g}: must be after --start {opts.start:g}")
    video_of_run(args.run_dir, opts, args.run_dir / recording, progress=not args.quiet, quiet=args.quiet)
    return 0
