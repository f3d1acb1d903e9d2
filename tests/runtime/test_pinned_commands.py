"""`cpgflow run GRAPH` and `cpgflow draw` where the rest of the suite left them unpinned (mutants of
benchmarks/mutation.py lived): a recording given back as --input, what a failed recorded run
says and keeps, a run refused before its first tick leaving nothing, what draw prints."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cpgflow.runtime.cli import main

VALID = Path(__file__).parents[1] / "graphs" / "valid"

# x(t) = 1 + 10·x(t−1): finite until 10^309 overflows, at tick 309
GROW = """\
name: grow
blocks:
  seed: {type: Constant, params: {value: 1.0}}
  sum: {type: Sum, params: {n: 2}, inputs: {in0: seed.y, in1: gain.y}}
  delay: {type: UnitDelay, inputs: {u: sum.y}}
  gain: {type: Gain, params: {k: 10.0}, inputs: {u: delay.y}}
probes: [sum.y]
"""


def test_a_recording_is_an_input_file_its_time_keys_left_out_and_bools_read_as_numbers(tmp_path, capsys):
    composed = str(VALID / "composed.yaml")
    given = tmp_path / "in.npz"
    stimulus = np.array([True, False, True, True])
    np.savez(given, stimulus=stimulus, t=np.arange(4), time=np.arange(4) * 0.037, dt=np.array(0.037))
    as_floats = tmp_path / "floats.npz"
    np.savez(as_floats, stimulus=stimulus.astype(float))
    for name, inp in (("a", given), ("b", as_floats)):
        argv = ["run", composed, "--input", str(inp), "--ticks", "4", "--record", str(tmp_path / name), "-q"]
        assert main(argv) == 0, capsys.readouterr().err
    a, b = np.load(tmp_path / "a.npz"), np.load(tmp_path / "b.npz")
    assert a["left.a"].tolist() == b["left.a"].tolist()
    assert len(set(a["left.a"].ravel().tolist())) > 1  # the stimulus drove it


def test_a_failed_recorded_run_says_the_error_first_then_what_it_kept(tmp_path, capsys):
    graph = tmp_path / "grow.yaml"
    graph.write_text(GROW)
    record = tmp_path / "g.npz"
    assert main(["run", str(graph), "--ticks", "1000", "--record", str(record), "-q"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[0] == (
        f"{graph}:6:9: non-finite value: block 'gain' (Gain) output 'y' is inf at tick 309, instance 0: "
        "the first in this run (nonfinite='warn' reports it and runs on, 'ignore' does not check)"
    )
    assert err[1] == f"kept the 310 ticks recorded before tick 310 in {record}"
    kept = np.load(record)["sum.y"][:, 0]
    assert kept[:4].tolist() == [1.0, 11.0, 111.0, 1111.0]
    assert len(kept) == 310


def test_a_run_refused_before_its_first_tick_leaves_no_recording(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("cpgflow.runtime.simulator.MEMORY_LIMIT", 10**9)  # half of the RAM: a fixed one
    record = tmp_path / "r.npz"
    argv = ["run", str(VALID / "loop.yaml"), "--batch", "1000000000", "--record", str(record), "-q"]
    assert main(argv) == 2
    assert capsys.readouterr().err.splitlines()[0] == (
        "command line: --batch 1000000000: the states and outputs of 5 blocks would take about 128.0 GB "
        "(128 bytes per instance), more than the memory limit of 1.0 GB "
        "(cpgflow.runtime.simulator.MEMORY_LIMIT)"
    )
    assert list(tmp_path.iterdir()) == []


def test_draw_says_what_it_wrote(tmp_path, capsys):
    out = tmp_path / "loop.svg"
    assert main(["draw", str(VALID / "loop.yaml"), "-o", str(out)]) == 0
    assert capsys.readouterr().out == f"wrote {out}\n"
    assert out.read_text().startswith("<?xml") or out.read_text().startswith("<svg")
