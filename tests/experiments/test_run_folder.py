"""The main job's run folder survives what a user's machine does to a run: Ctrl-C, SIGTERM and
SIGKILL at random moments (seeded), and a full disk. Each run is a real `cpgflow run` subprocess
in pybullet; what it leaves must load, and be a bit-identical prefix of an uninterrupted run.
"""

from __future__ import annotations

import json
import math
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from cpgflow.experiments.closed_loop.main_job import json_text
from cpgflow.runtime import Recording

#: the reference run and the interrupted ones: the same command (the interrupted ones plan longer)
REF_SECONDS, LONG_SECONDS = 30, 120
COMMON = ["--world", "flat", "--seed", "0", "--quiet"]
STALE = {"summary.json": '{"status": "completed"}\n', "recording.npz": "stale", "trajectory.png": "stale"}


def start(out: Path, seconds: float, **kw) -> subprocess.Popen:
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "cpgflow.runtime.cli",
            "run",
            "--seconds",
            str(seconds),
            "--out",
            str(out),
            *COMMON,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kw,
    )


def interactive() -> None:
    """Let the child see Ctrl-C as an interactive user's run would (a background shell ignores it)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def status(out: Path) -> str | None:
    try:
        return json.loads((out / "summary.json").read_text())["status"]
    except (OSError, ValueError, KeyError):
        return None


def wait_for(cond, proc: subprocess.Popen, what: str, timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout
    while not cond():
        assert proc.poll() is None, f"the run ended before {what}: {proc.communicate()[1]}"
        assert time.monotonic() < end, f"no {what} after {timeout} s"
        time.sleep(0.02)


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Recording:
    out = tmp_path_factory.mktemp("ref") / "run"
    proc = start(out, REF_SECONDS)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert status(out) == "completed"
    return Recording.load(out / "recording.npz")


def assert_prefix(rec: Recording, ref: Recording) -> None:
    """``rec`` and the uninterrupted ``ref`` agree, bit for bit, key by key, over the ticks both
    hold (on a loaded machine a signal may arrive after the reference's length)."""
    n = min(rec.ticks, ref.ticks)
    assert n > 0
    assert set(rec) == set(ref)
    assert np.array_equal(rec.t[:n], ref.t[:n]) and rec.t[0] == 0
    for key in ref:
        assert rec[key][:n].tobytes() == ref[key][:n].tobytes(), key


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_finishes_the_chunk_and_writes_an_interrupted_run_folder(sig, reference, tmp_path):
    rng = np.random.default_rng(int(sig))
    for k, delay in enumerate(rng.uniform(0.3, 2.0, size=2)):
        out = tmp_path / f"run{k}"
        proc = start(out, LONG_SECONDS, preexec_fn=interactive)
        wait_for(lambda: status(out) == "running", proc, "the run folder said running")  # noqa: B023
        time.sleep(delay)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 128 + sig, err
        assert "Traceback" not in err
        summary = json.loads((out / "summary.json").read_text())
        assert summary["status"] == "interrupted" and summary["signal"] == sig.name
        rec = Recording.load(out / "recording.npz")
        assert rec.ticks == summary["ticks"] and rec.ticks < summary["ticks_planned"]
        assert (out / "footfall.png").stat().st_size > 0  # the figures of what ran
        assert_prefix(rec, reference)


@pytest.mark.slow
def test_sigkill_leaves_a_running_folder_and_a_loadable_prefix(reference, tmp_path):
    rng = np.random.default_rng(9)
    for k, delay in enumerate(rng.uniform(0.0, 2.0, size=2)):
        out = tmp_path / f"run{k}"
        out.mkdir()
        for name, text in STALE.items():  # a previous run's files: the new run must not look like it
            (out / name).write_text(text)
        proc = start(out, LONG_SECONDS)
        partial = out / "recording.npz.partial"
        wait_for(lambda: any(partial.glob("chunk-*.npz")), proc, "the first chunk was on disk")  # noqa: B023
        time.sleep(delay)
        proc.kill()
        proc.communicate(timeout=60)
        assert proc.returncode == -signal.SIGKILL
        assert status(out) == "running"
        assert not (out / "trajectory.png").exists()
        rec = Recording.load(out / "recording.npz")
        assert rec.complete is False
        assert_prefix(rec, reference)


def _tmpfs(path: Path, size: str) -> bool:
    path.mkdir()
    return subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)]).returncode == 0


@pytest.mark.slow
def test_a_full_disk_is_reported_naming_the_file_and_keeps_what_was_recorded(reference, tmp_path):
    disk = tmp_path / "disk"
    mounted = _tmpfs(disk, "96k")
    limit = None if mounted else 96 * 1024

    def small_files():  # without a mount: no file may grow past 96 KiB (EFBIG instead of ENOSPC)
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    try:
        out = disk / "run"
        proc = start(out, REF_SECONDS, preexec_fn=small_files if limit else None)
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 2, err
        assert "Traceback" not in err
        first = next(line for line in err.splitlines() if not line.startswith("pybullet build"))
        assert str(out / "recording.npz") in first, first  # the file that could not be written
        rec = Recording.load(out / "recording.npz")
        assert_prefix(rec, reference)
        assert rec.ticks < reference.ticks
        assert status(out) in ("running", f"failed: {first.removeprefix('error: ')}")
    finally:
        if mounted:
            subprocess.run(["umount", str(disk)])


@pytest.mark.slow
def test_seconds_zero_runs_no_tick(tmp_path):
    out = tmp_path / "run"
    proc = start(out, 0)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["ticks"] == 0 and summary["simulated_s"] == 0
    os.stat(out / "recording.npz")
    assert Recording.load(out / "recording.npz").ticks == 0


def test_summary_json_has_no_nan_and_names_what_was_not_finite():
    text = json_text({"distance_m": math.nan, "final_pose": {"x_m": math.inf, "y_m": 1.0}, "ok": [1.0]})

    def no_constants(name):
        raise ValueError(f"{name} is no JSON")

    data = json.loads(text, parse_constant=no_constants)
    assert data["distance_m"] is None and data["final_pose"] == {"x_m": None, "y_m": 1.0}
    assert data["non_finite"] == ["distance_m", "final_pose.x_m"]
