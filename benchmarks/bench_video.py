"""Video speed: a 30 s parcours clip at 640×360, 15 fps, as ``cpgflow run --seconds 30 --video``
makes it (experiments/video.py). Target: the clip in at most 40 s of wall time on 2 cores.

    python benchmarks/bench_video.py [--seconds 30] [--repeats 3] [--frames 40] [--workers N]

- the command: ``cpgflow run --seconds S --video`` in all (the run, then its clip), the MP4 read
  back;
- the clip again: ``video_of_run`` of that folder, the frames drawn in ``--workers`` processes
  (default: one per core), median of R repeats, with the renderer the output names (EGL where
  its plugin loads);
- per frame: one Renderer in this process drawing ``--frames`` recorded poses of the run, for
  EGL and for the TinyRenderer, median ms per frame (after one warm-up frame).

The machine's load average is printed first: on a shared machine every figure is an upper bound.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
import time
from pathlib import Path

import imageio.v3 as iio
import numpy as np

from cpgflow.experiments import video
from cpgflow.runtime.cli import main


def per_frame_ms(poses, renderer: str, frames: int, size) -> tuple[str, float]:
    from cpgflow.robots.render import BASE, Renderer, follow

    rows = np.linspace(0, len(poses.t) - 1, frames).round().astype(int)
    targets = follow(poses.pose[:, BASE], poses.t)[rows]
    with Renderer(poses.world, size, video.video_camera(), poses.params, renderer=renderer) as r:
        r.frame(poses.pose[rows[0]], targets[0])  # warm-up: the first picture builds the GL state
        times = []
        for k, target in zip(rows, targets):
            t = time.perf_counter()
            r.frame(poses.pose[k], target)
            times.append(time.perf_counter() - t)
        return r.backend, 1000 * statistics.median(times)


def run(seconds: float, repeats: int, frames: int, workers: int | None) -> None:
    size = video.DEFAULT_SIZE
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}, {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        command = ["run", "--seconds", f"{seconds:g}", "--video", "--out", str(out), "--quiet"]
        t = time.perf_counter()
        assert main(command) == 0
        command_s = time.perf_counter() - t
        n = len(iio.imread(out / video.VIDEO, index=None, plugin="FFMPEG"))
        summary = json.loads((out / "summary.json").read_text())
        print(
            f"cpgflow {' '.join(command[:4])}: {command_s:.1f} s in all (the run {summary['wall_s']:.1f} s), "
            f"{n} frames read back (target <= 40 s)"
        )
        opts = video.VideoOptions(fps=video.DEFAULT_FPS, size=size, workers=workers)
        walls, written = [], None
        for _ in range(repeats):
            written = video.video_of_run(out, opts, out / "recording.npz", quiet=True)
            walls.append(written.wall_s)
        assert written is not None
        clip = statistics.median(walls)
        print(
            f"clip: {written.frames} frames {size[0]}x{size[1]} at {opts.fps:g} fps, {written.renderer} in "
            f"{written.workers} processes: median {clip:.1f} s of {repeats} "
            f"({', '.join(f'{w:.1f}' for w in walls)})"
        )
        poses = video.load_poses(out / video.POSES)
        for renderer in ("egl", "tiny"):
            backend, ms = per_frame_ms(poses, renderer, frames, size)
            print(f"per frame, {renderer:4s}: {ms:6.1f} ms median of {frames} (drawn by {backend})")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--frames", type=int, default=40)
    ap.add_argument("--workers", type=int, default=None)
    a = ap.parse_args()
    run(a.seconds, a.repeats, a.frames, a.workers)
