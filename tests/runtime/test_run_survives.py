"""Runs that survive: a recording written while the run goes leaves a loadable prefix after a
SIGKILL and after a full disk; stop() ends a run after a chunk; Ctrl-C inside a chunk leaves a
consistent simulator and the prefix; held outputs of slow blocks come back with restore();
memory is estimated before a large batch or recording; a run without recording keeps nothing."""

import errno
import random
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import readme_loop
from pydantic import BaseModel

from cpgflow.runtime import (
    Block,
    Graph,
    In,
    MemoryLimitError,
    Out,
    OutputError,
    Recording,
    RecordingWriter,
    RunError,
    State,
)


def noisy_graph() -> Graph:
    """A graph input through a gain: a recording of random floats (it does not compress)."""
    g = Graph("noisy")
    g.add_input("x")
    g.add("gain", "Gain", {"k": 2.0}, inputs={"u": "inputs.x"})
    return g.probe("gain.y")


# ----- SIGKILL ------------------------------------------------------------------------------------
KILLED_RUN = textwrap.dedent(
    """
    import sys
    import numpy as np
    from cpgflow.runtime import Graph, RecordingWriter

    g = Graph("noisy")
    g.add_input("x")
    g.add("gain", "Gain", {"k": 2.0}, inputs={"u": "inputs.x"})
    sim = g.probe("gain.y").build()
    writer = RecordingWriter(sys.argv[1], flush_seconds=0.1)
    x = np.random.default_rng(7).standard_normal(2_000_000)
    print("running", flush=True)
    while True:  # runs of 20,000 ticks into one writer, until killed
        sim.run(20_000, inputs={"x": x[sim.t % 1_000_000 :][:20_000]}, sink=writer)
    """
)


def reference_noisy(ticks: int) -> np.ndarray:
    x = np.random.default_rng(7).standard_normal(2_000_000)
    blocks = [x[t % 1_000_000 :][:20_000] for t in range(0, ticks + 20_000, 20_000)]
    return 2.0 * np.concatenate(blocks)[:ticks]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_sigkilled_run_leaves_a_loadable_prefix_equal_to_an_uninterrupted_run(tmp_path, seed):
    out = tmp_path / "rec.npz"
    proc = subprocess.Popen(
        [sys.executable, "-c", KILLED_RUN, str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == "running"
        time.sleep(random.Random(seed).uniform(0.8, 2.5))
    finally:
        proc.kill()
        proc.wait()
    assert not out.exists()
    rec = Recording.load(out)
    assert rec.complete is False
    assert rec.ticks > 0
    assert np.array_equal(rec.t, np.arange(rec.ticks))
    assert np.array_equal(rec["gain.y"][:, 0], reference_noisy(rec.ticks))


# ----- a full disk --------------------------------------------------------------------------------
def _small_disk(path: Path) -> bool:
    """Mount a 256 KB tmpfs at ``path``; False if mounting is not permitted."""
    path.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(path)], capture_output=True)
    return r.returncode == 0


FULL_DISK_RUN = textwrap.dedent(
    """
    import resource, signal, sys
    import numpy as np
    from cpgflow.runtime import Graph, OutputError, RecordingWriter

    if sys.argv[2] == "rlimit":
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (64 * 1024, 64 * 1024))
    g = Graph("noisy")
    g.add_input("x")
    g.add("gain", "Gain", {"k": 2.0}, inputs={"u": "inputs.x"})
    sim = g.probe("gain.y").build()
    x = np.random.default_rng(7).standard_normal(200_000)
    writer = RecordingWriter(sys.argv[1], flush_seconds=0)
    try:
        sim.run(200_000, inputs={"x": x}, chunk=4000, sink=writer)
    except OutputError as exc:
        print(exc.errno, sim.partial.ticks, sim.t, sep="\\n")
        print(exc)
        sys.exit(3)
    """
)


def test_a_full_disk_is_an_error_naming_the_file_and_the_prefix_is_kept(tmp_path):
    disk = tmp_path / "disk"
    mounted = _small_disk(disk)
    try:
        out = disk / "rec.npz"
        how = "tmpfs" if mounted else "rlimit"  # RLIMIT_FSIZE: a file may not grow past 64 KB
        r = subprocess.run(
            [sys.executable, "-c", FULL_DISK_RUN, str(out), how], capture_output=True, text=True, timeout=120
        )
        assert r.returncode == 3, r.stderr
        code, partial_ticks, t, message = r.stdout.splitlines()
        assert int(code) in (errno.ENOSPC, errno.EFBIG)
        assert "cannot write '" + str(out) + ".partial/chunk-" in message
        assert "ticks written before are kept in" in message
        rec = Recording.load(out)
        assert rec.complete is False and 0 < rec.ticks < 200_000 and rec.ticks % 4000 == 0
        x = np.random.default_rng(7).standard_normal(200_000)
        assert np.array_equal(rec["gain.y"][:, 0], 2.0 * x[: rec.ticks])
        assert int(partial_ticks) == int(t) >= rec.ticks  # the run stopped at once, its ticks kept
    finally:
        if mounted:
            subprocess.run(["umount", str(disk)], check=True)


def test_an_unwritable_place_is_an_error_before_any_tick(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(OutputError) as info:
        RecordingWriter(blocker / "sub" / "rec.npz")
    assert str(blocker) in str(info.value) and isinstance(info.value, RunError)


# ----- the writer -----------------------------------------------------------------------------------
def test_close_joins_the_chunks_into_one_npz_numpy_loads(tmp_path):
    out = tmp_path / "rec.npz"
    out.write_bytes(b"a previous run's recording")
    (tmp_path / "rec.npz.partial").mkdir()
    (tmp_path / "rec.npz.partial" / "chunk-000000.npz").write_bytes(b"stale")
    sim = readme_loop().probe("neuron.y", "sum.y").build()
    writer = RecordingWriter(out, flush_seconds=0)
    assert not out.exists()  # a stale recording never passes for this run's
    rec = sim.run(3000, chunk=250, sink=writer)
    assert len(list((tmp_path / "rec.npz.partial").glob("chunk-*.npz"))) == 12
    assert writer.close() == out and not (tmp_path / "rec.npz.partial").exists()
    with np.load(out) as z:
        assert set(z.files) == {"neuron.y", "sum.y", "t"}
        assert np.array_equal(z["neuron.y"], rec["neuron.y"]) and np.array_equal(z["t"], np.arange(3000))
    loaded = Recording.load(out)
    assert loaded.complete and np.array_equal(loaded["sum.y"], rec["sum.y"])


def test_a_run_of_zero_ticks_writes_the_keys(tmp_path):
    sim = readme_loop().probe("neuron.y").build()
    with RecordingWriter(tmp_path / "rec.npz") as writer:
        sim.run(0, sink=writer)
    rec = Recording.load(tmp_path / "rec.npz")
    assert rec.ticks == 0 and list(rec) == ["neuron.y"]


# ----- stop and Ctrl-C ----------------------------------------------------------------------------
def test_stop_ends_the_run_after_the_chunk_it_returns_true(tmp_path):
    calls = []

    def stop():
        calls.append(1)
        return len(calls) == 3

    sim = readme_loop().probe("neuron.y").build()
    rec = sim.run(10_000, chunk=100, stop=stop)
    assert sim.stopped and sim.t == 300 and rec.ticks == 300
    expect = readme_loop().probe("neuron.y").build().run(300)
    assert np.array_equal(rec["neuron.y"], expect["neuron.y"])
    sim.run(10)
    assert not sim.stopped


class Interrupt(Block):
    """Raises KeyboardInterrupt (Ctrl-C) when it runs tick ``at``."""

    class Params(BaseModel):
        at: int = 0

    inputs = (In("u"),)
    outputs = (Out("y"),)
    states = (State("k", 0, "int64"),)

    def output(self, u, k):
        if int(np.asarray(k).reshape(-1)[0]) == self.at:
            raise KeyboardInterrupt
        return u

    def update(self, k):
        return k + 1


@pytest.mark.parametrize("mode", ["single", "batched"])
def test_ctrl_c_inside_a_chunk_leaves_the_last_whole_chunk_on_disk_and_in_the_simulator(tmp_path, mode):
    def graph(at):
        g = readme_loop()
        g.add("stopper", Interrupt, {"at": at}, inputs={"u": "neuron.y"})
        return g.probe("neuron.y", "stopper.y")

    sim = graph(1234).build(mode=mode, batch=2 if mode == "batched" else 1)
    writer = RecordingWriter(tmp_path / "rec.npz", flush_seconds=3600)
    with pytest.raises(KeyboardInterrupt):
        sim.run(5000, chunk=500, sink=writer)
    assert sim.t == 1000 and sim.partial is not None and sim.partial.ticks == 1000
    on_disk = Recording.load(tmp_path / "rec.npz")  # flushed on the way out
    twin = graph(10**6).build(mode=mode, batch=2 if mode == "batched" else 1)
    expect = twin.run(1000)
    assert np.array_equal(on_disk["neuron.y"], expect["neuron.y"])
    assert np.array_equal(sim.partial["stopper.y"], expect["stopper.y"])
    for block, states in twin.state.items():  # the context is that of tick 1000, not half a chunk on
        for name, value in states.items():
            assert np.array_equal(sim.state[block][name], value)


# ----- restore() of slow blocks ---------------------------------------------------------------------
@pytest.mark.parametrize("mode", ["single", "batched"])
@pytest.mark.parametrize("at", [7, 9, 10])
def test_restore_brings_back_the_held_outputs_of_a_slow_block(mode, at):
    def graph():
        g = Graph("slow")
        g.add("src", "Replay", {"data": [float(v) for v in np.random.default_rng(0).standard_normal(40)]})
        g.add("slow", "Gain", {"k": 2.0}, inputs={"u": "src.y"}, rate=3)
        g.add("slower", "Gain", {"k": 3.0, "shape": []}, inputs={"u": "slow.y"}, rate=4)
        g.add("d", "UnitDelay", inputs={"u": "slower.y"})
        return g.probe("slow.y", "slower.y", "d.y")

    batch = 2 if mode == "batched" else 1
    sim = graph().build(mode=mode, batch=batch)
    sim.run(at)
    ck = sim.checkpoint()
    sim.run(11)
    sim.restore(ck)
    again = sim.run(11)
    fresh = graph().build(mode=mode, batch=batch)  # the independent expectation: the same ticks from tick 0
    expect = fresh.run(at + 11)
    for key in again:
        assert np.array_equal(again[key], expect[key][at:])
    # the held value at the checkpoint is not the one a fresh start holds (zeros)
    assert not np.array_equal(expect["slower.y"][at], np.zeros_like(expect["slower.y"][at]))


# ----- memory ---------------------------------------------------------------------------------------
@pytest.mark.timeout(60)  # a guard against allocating first, not a timing
def test_a_huge_batch_is_refused_at_once_with_the_estimate():
    with pytest.raises(MemoryLimitError) as info:
        readme_loop().build(batch=1_000_000_000)
    assert info.value.what == "batch" and info.value.estimate > info.value.limit
    assert "batch 1,000,000,000: the states and outputs of 5 blocks would take about" in str(info.value)


def test_a_huge_recording_is_refused_at_once_with_the_estimate():
    sim = readme_loop().probe("neuron.y").build()
    with pytest.raises(MemoryLimitError) as info:
        sim.run(100_000_000_000)
    assert info.value.what == "ticks" and "ticks 100,000,000,000: recording 1 probe" in str(info.value)
    assert sim.t == 0
    sim.run(10**6, record=False, chunk=10**6)  # unrecorded, nothing is kept per tick: allowed


@pytest.mark.parametrize("ticks", [True, 10.0, "10", None, -1])
def test_ticks_must_be_an_int_at_least_zero(ticks):
    with pytest.raises(RunError, match="ticks must be"):
        readme_loop().build().run(ticks)


@pytest.mark.parametrize("batch", [True, 2.0, 0])
def test_batch_must_be_an_int_at_least_one(batch):
    with pytest.raises(RunError, match="batch must be an int >= 1"):
        readme_loop().build(batch=batch)


def _rss() -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) * 1024
    raise AssertionError("no VmRSS")


def test_a_run_without_recording_keeps_nothing_per_tick():
    sim = readme_loop().probe("neuron.y", "sum.y").build()
    sim.run(100_000, record=False)  # warm: the loop's objects exist
    before = _rss()
    sim.run(1_000_000, record=False)
    assert _rss() - before < 4 * 2**20  # recording 10**6 ticks of two probes would take ~80 MB
    assert sim.t == 1_100_000


def test_the_chunks_follow_the_wall_clock():
    sizes = []
    sim = readme_loop().build()
    sim.run(400_000, stop=lambda: sizes.append(sim.t) and False)
    steps = np.diff([0, *sizes])
    assert steps[0] == 16 and len(steps) < 12  # a small first chunk, then ~0.5 s each


def test_rlimit_fallback_is_what_a_full_disk_gives(tmp_path):
    # the fallback of the full-disk test raises the same error as a full tmpfs (the file named)
    code = textwrap.dedent(
        f"""
        import resource, signal
        from cpgflow.runtime import OutputError
        from cpgflow.runtime.files import write_atomic
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (1024, 1024))
        try:
            write_atomic({str(tmp_path / "big.bin")!r}, b"x" * 4096)
        except OutputError as exc:
            print(exc.errno, exc)
        """
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.stdout.startswith(f"{errno.EFBIG} cannot write '{tmp_path / 'big.bin'}': File too large")
    assert not list(tmp_path.iterdir())  # no temporary file left behind


def test_a_single_array_file_is_no_recording(tmp_path):
    f = tmp_path / "one.npy"
    np.save(f, np.zeros(3))
    with pytest.raises(
        RunError, match=r"one\.npy: cannot read recording: a single array \(\.npy\), not an \.npz"
    ):
        Recording.load(f)
