"""Videos of runs (experiments/video.py, robots/render.py): `cpgflow run --video`, `cpgflow render`,
read back with imageio. The runs are short (3 s, small frames): the 30 s clip of the issue is
benchmarks/bench_video.py's."""

from __future__ import annotations

import contextlib
import io
import os
import re
import shutil
import subprocess
import sys

import imageio.v3 as iio
import numpy as np
import pytest

from cpgflow.experiments import video
from cpgflow.experiments.closed_loop import GAIT_NAMES, PERIOD
from cpgflow.robots.hexapod import Hexapod
from cpgflow.robots.render import JOINTS, PoseLog, Poses, Renderer, pose_of
from cpgflow.runtime import Recording
from cpgflow.runtime.cli import main

SECONDS, FPS, W, H = 3, 5, 160, 90
FRAMES = SECONDS * FPS + 1  # t = 0, 0.2, ..., 3.0
SMALL = ["--video-size", f"{W}x{H}", "--video-fps", str(FPS)]


def frames_of(path) -> np.ndarray:
    """Every frame of an MP4 or GIF, (n, height, width, 3)."""
    return iio.imread(path, index=None, plugin="FFMPEG" if str(path).endswith(".mp4") else None)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A 3 s main-job run in the parcours with its video (and GIF); what the command printed."""
    out, printed = tmp_path_factory.mktemp("run"), io.StringIO()
    with contextlib.redirect_stdout(printed):
        code = main(["run", "--seconds", str(SECONDS), "--video", "--gif", *SMALL, "--out", str(out)])
    assert code == 0
    return out, printed.getvalue()


def test_run_video_reads_back(run_dir):
    out, printed = run_dir
    frames = frames_of(out / "video.mp4")
    assert frames.shape == (FRAMES, H, W, 3)
    # the robot walks and the camera follows: no two halves of the clip look alike
    assert np.abs(frames[0].astype(int) - frames[-1]).mean() > 2
    assert len({f.tobytes() for f in frames}) == FRAMES
    # the output says which renderer drew the frames, and where they went
    assert re.search(
        rf"video: {FRAMES} frames, {W}x{H} at {FPS} fps, (EGL \(OpenGL\)|Tiny \(software\)) renderer in ",
        printed,
    )
    assert str(out / "video.mp4") in printed and str(out / "video.gif") in printed


def test_frames_show_the_recorded_poses_under_the_overlay(run_dir):
    """A frame is the picture of its recorded pose from the following camera, with the time and
    the period written over its top left corner (which changes as the time does)."""
    out = run_dir[0]
    poses = Poses.load(out / "poses.npz")
    rec = Recording.load(out / "recording.npz")
    plan = video.plan(poses, video.VideoOptions(fps=FPS, size=(W, H)), rec[PERIOD][:, 0], rec.dt)
    frames = frames_of(out / "video.mp4").astype(int)
    with Renderer(poses.world, (W, H), video.video_camera(), poses.params) as r:
        for k in (0, FRAMES - 1):
            bare = r.frame(poses.pose[plan.rows[k]], plan.targets[k]).astype(int)
            bare = r.frame(poses.pose[plan.rows[k]], plan.targets[k]).astype(int)  # EGL's shadows
            diff = np.abs(frames[k] - bare).mean(axis=2)
            below, band = diff[H // 4 :].mean(), diff[: H // 8, : W // 2].mean()
            assert below < 4 and band > 20, (k, below, band)  # measured 1.5 and 60
    band = frames[:, : H // 8, : W // 2]
    assert np.abs(band[0] - band[-1]).mean() > 5
    p = int(rec[PERIOD][-1, 0])
    assert plan.texts[-1] == f"t = {SECONDS:.1f} s   p = {p} ({GAIT_NAMES[p]})"


def test_gif_has_the_same_frames(run_dir):
    gif = frames_of(run_dir[0] / "video.gif")
    assert gif.shape[:3] == (FRAMES, H, W)


def test_the_run_folder_keeps_the_poses(run_dir):
    poses = Poses.load(run_dir[0] / "poses.npz")
    ticks = round(SECONDS * 27)
    assert len(poses.t) == ticks + 1 and poses.t[0] == 0.0  # the start, then after every tick
    assert poses.world.name == "parcours"
    assert np.ptp(poses.pose[:, JOINTS], axis=0).max() > 0.1  # the legs move


def test_render_of_the_run_folder_gives_the_same_frames(run_dir, tmp_path, capsys):
    out = run_dir[0]
    before = frames_of(out / "video.mp4")
    assert main(["render", str(out), *SMALL]) == 0
    again = frames_of(out / "video.mp4")
    assert again.shape == before.shape
    assert np.abs(again.astype(int) - before).mean() < 2  # the same pictures (H.264 may differ a bit)
    assert "video: 16 frames" in capsys.readouterr().out
    # a window of the run at another rate, twice as fast: t = 1, 1.5, ..., 3
    window = ["--video-size", "96x54", "--video-fps", "4", "--video-speed", "2", "--start", "1", "--end", "3"]
    assert main(["render", str(out), *window, "--video-workers", "2"]) == 0  # in two processes
    assert frames_of(out / "video.mp4").shape == (5, 54, 96, 3)
    assert "5 frames, 96x54 at 4 fps (2x), " in capsys.readouterr().out


def test_without_egl_the_tinyrenderer_draws_and_the_output_says_so(run_dir, tmp_path):
    """Where no EGL display opens, pybullet's plugin would end the process that loads it: the
    renderer tries it in a child process first and falls back (here: glvnd finds no vendor)."""
    env = {**os.environ, "__EGL_VENDOR_LIBRARY_FILENAMES": str(tmp_path / "none.json")}
    env.pop("CPGFLOW_RENDERER", None)
    out = tmp_path / "run"
    shutil.copytree(run_dir[0], out)
    cli = [sys.executable, "-m", "cpgflow.runtime.cli", "render", str(out), "--video-size", "96x54"]
    r = subprocess.run([*cli, "--video-fps", "2"], env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "video: 7 frames, 96x54 at 2 fps, Tiny (software) renderer in 1 process" in r.stdout
    assert frames_of(out / "video.mp4").shape == (7, 54, 96, 3)


@pytest.mark.parametrize(
    "argv, first_line",
    [
        (["run", "--video", "--video-fps", "0"], "command line: --video-fps 0: frames per second"),
        (["run", "--video", "--video-fps", "nan"], "command line: --video-fps nan: frames per second"),
        (["run", "--gif", "--video-speed", "-1"], "command line: --video-speed -1: simulated seconds"),
        (
            ["run", "--video", "--video-size", "641x360"],
            "command line: --video-size 641x360: expected WIDTHxHEIGHT",
        ),
        (["run", "--video", "--video-size", "640"], "command line: --video-size 640: expected WIDTHxHEIGHT"),
        (
            ["run", "--video", "--video-workers", "0"],
            "command line: --video-workers 0: expected an integer >= 1",
        ),
        (["run", "--video-fps", "10"], "command line: --video-fps 10: applies with --video or --gif"),
        (["run", "amos_wd06.yaml", "--video"], "command line: --video: applies to the main job"),
        (["render", "no/such/folder"], "command line: RUN_DIR no/such/folder: is not a folder"),
        (["render", "{tmp}"], "{tmp}/poses.npz: no poses.npz: not a run folder of cpgflow run"),
        (["render", "{tmp}", "--start", "2", "--end", "1"], "command line: --end 1: must be after --start 2"),
    ],
)
def test_bad_options_exit_2_before_any_run(argv, first_line, tmp_path, capsys):
    argv = [a.format(tmp=tmp_path) for a in argv]
    main_job = argv[0] == "run" and argv[1].startswith("--")
    assert main([*argv, "--out", str(tmp_path)] if main_job else argv) == 2
    assert capsys.readouterr().err.startswith(first_line.format(tmp=tmp_path))
    assert not (tmp_path / "video.mp4").exists()


def test_a_restored_robot_takes_its_pose_log_back():
    with Hexapod("flat") as robot:
        log = PoseLog(robot)
        for _ in range(3):
            robot.step(robot.targets)
        snap = robot.save_state()
        for _ in range(5):
            robot.step(robot.targets)
        robot.restore_state(snap)
        robot.step(robot.targets)
        poses = log.poses()
    np.testing.assert_allclose(poses.t, np.arange(5) / 27, atol=1e-12)  # 0..3 kept, then tick 4 again


@pytest.mark.parametrize("renderer", ["tiny", "auto"])
def test_the_renderer_draws_the_pose_it_is_given(renderer):
    """A frame of a robot turned over differs from one of it standing; the same pose drawn again
    is the same picture (the TinyRenderer, the fallback where EGL does not load, exactly; EGL's
    shadows follow one picture late: measured 0.4 levels on average, against 12 between the
    two poses)."""
    with Hexapod("flat") as robot:
        standing = pose_of(robot)
        robot.turn_over()
        over = pose_of(robot)
    with Renderer("flat", (96, 64), renderer=renderer) as r:
        assert r.backend in ("egl", "tiny") and (renderer == "auto" or r.backend == "tiny")
        a, b, c = r.frame(standing), r.frame(over), r.frame(standing)
    assert a.shape == (64, 96, 3) and a.dtype == np.uint8
    assert np.abs(a.astype(int) - c).mean() <= (0 if r.backend == "tiny" else 1)
    assert np.abs(a.astype(int) - b).mean() > 5
