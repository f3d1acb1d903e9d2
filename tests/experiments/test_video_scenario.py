"""``cpgflow scenario NAME --video``: the scenario's MP4 (and GIF) beside its verdict, read back with
imageio. The scenario is one of the test's own, registered for the test: 4 s of the predator
scenario's world (the shortest of Table 1 is 32 s), in small frames, as a time-lapse."""

from __future__ import annotations

import contextlib
import io
import json
import re

import imageio.v3 as iio
import numpy as np
import pytest

from cpgflow.experiments.scenarios import SCENARIOS, Check, Scenario
from cpgflow.runtime.cli import main

NAME, SECONDS = "video_test", 4
FPS, SPEED, W, H = 5, 2, 96, 64
FRAMES = SECONDS * FPS // SPEED + 1  # t = 0, 0.4, ..., 4 s


def walked(run) -> list[Check]:
    """Passes if the robot went somewhere."""
    xy = run.pose[:, :2]
    return [Check("distance (m)", float(np.hypot(*(xy[-1] - xy[0]))), ">", 0.01)]


SHORT = Scenario(NAME, "test", "scenario_predator", SECONDS, walked, "walking")
SMALL = ["--video-size", f"{W}x{H}", "--video-fps", str(FPS), "--video-speed", str(SPEED)]


@pytest.fixture(scope="module")
def scenario_dir(tmp_path_factory):
    """The scenario run with --video --gif: its folder, what it printed on stdout and stderr."""
    out, stdout, stderr = tmp_path_factory.mktemp("scenario"), io.StringIO(), io.StringIO()
    with pytest.MonkeyPatch.context() as mp:
        mp.setitem(SCENARIOS, NAME, SHORT)
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            code = main(["scenario", NAME, "--video", "--gif", *SMALL, "--out", str(out), "-q"])
    assert code == 0, stderr.getvalue()
    return out, stdout.getvalue(), stderr.getvalue()


def test_scenario_video_reads_back(scenario_dir):
    out, _, _ = scenario_dir
    frames = iio.imread(out / f"{NAME}.mp4", index=None, plugin="FFMPEG")
    assert frames.shape == (FRAMES, H, W, 3)
    # the robot escapes and the camera follows it: every frame differs, the last from the first
    assert len({f.tobytes() for f in frames}) == FRAMES
    assert np.abs(frames[0].astype(int) - frames[-1]).mean() > 2
    gif = iio.imread(out / f"{NAME}.gif", index=None)
    assert gif.shape[:3] == (FRAMES, H, W)


def test_scenario_stdout_stays_the_verdict_and_stderr_says_the_video(scenario_dir):
    out, stdout, stderr = scenario_dir
    verdict = json.loads(stdout)  # the whole of stdout: one JSON line, nothing of the video
    assert verdict["scenario"] == NAME and verdict["passed"]
    assert re.search(
        rf"video: {FRAMES} frames, {W}x{H} at {FPS} fps \({SPEED}x\), "
        r"(EGL \(OpenGL\)|Tiny \(software\)) renderer in ",
        stderr,
    )
    assert str(out / f"{NAME}.mp4") in stderr and str(out / f"{NAME}.gif") in stderr
    # the verdict, its plot and the video are side by side; no partial file is left
    assert {p.name for p in out.iterdir() if p.is_file()} == {
        f"{NAME}.{ext}" for ext in ("json", "png", "mp4", "gif")
    }


def test_a_video_option_without_video_fails_before_the_run(tmp_path, capsys):
    assert main(["scenario", "predator_aw", "--video-fps", "5", "--out", str(tmp_path)]) == 2
    assert "command line: --video-fps 5: applies with --video or --gif" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())  # no physics ran: no verdict, no plot
