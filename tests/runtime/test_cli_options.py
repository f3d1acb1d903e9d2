"""The command line's one error path and its option checks, in-process (fast): exit codes, the
first line printed, --debug, the import path, --allow-import, what a run without --record keeps,
a run stopped by a signal."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import tracemalloc

import numpy as np
import pytest
from conftest import GRAPHS

from cpgflow.runtime import Recording
from cpgflow.runtime.cli import main
from cpgflow.runtime.interrupt import StopOnSignal

LOOP = str(GRAPHS / "valid" / "loop.yaml")


def first_line(capsys) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    return err.splitlines()[0]


# ----- one error path ------------------------------------------------------------------------
def _boom() -> str:
    raise ZeroDivisionError("a bug\nsecond line")


def test_an_unexpected_exception_is_one_line_with_a_pointer_to_debug(monkeypatch, capsys):
    monkeypatch.setattr("cpgflow.runtime.fileformat.json_schema", _boom)
    assert main(["schema"]) == 1
    err = capsys.readouterr().err
    assert err == (
        "internal error: ZeroDivisionError: a bug (this is a bug in cpgflow; run again with --debug "
        "for the traceback)\n"
    )


@pytest.mark.parametrize("argv", [["--debug", "schema"], ["schema", "--debug"]], ids=["before", "after"])
def test_debug_before_or_after_the_command_prints_the_traceback(argv, monkeypatch, capsys):
    monkeypatch.setattr("cpgflow.runtime.fileformat.json_schema", _boom)
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and "in _boom" in err
    assert err.splitlines()[-1].startswith("internal error: ZeroDivisionError: a bug")


def test_debug_shows_where_a_user_error_was_raised(capsys):
    assert main(["--debug", "run", LOOP, "--set", "gain.kk=1", "-q"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" in err and "apply_sets" in err
    assert err.splitlines()[-1].startswith("command line: --set gain.kk=1: block 'gain'")


def test_an_option_error_says_where_its_help_is(capsys):
    assert main(["run", LOOP, "--seed", "-1"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "command line: --seed -1: a seed is an integer from 0 to 4294967295",
        "(`cpgflow run --help` lists the options)",
    ]


def test_help_returns_0_instead_of_exiting(capsys):
    assert main(["run", "--help"]) == 0
    assert "--allow-import MODULE" in capsys.readouterr().out


# ----- the import path -------------------------------------------------------------------------
def _evil_folder(tmp_path):
    """A graph naming a module that lies next to it; importing that module leaves a mark."""
    (tmp_path / "cli_evil_mod.py").write_text(
        "import pathlib\npathlib.Path(__file__).with_name('IMPORTED').write_text('yes')\n"
    )
    (tmp_path / "g.yaml").write_text("blocks:\n  x:\n    type: 'cli_evil_mod:Block'\n")


def test_validate_never_imports_from_the_current_directory(tmp_path, monkeypatch, capsys):
    _evil_folder(tmp_path)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", ["", str(tmp_path), *sys.path])  # as `python -m` and a REPL do
    assert main(["validate", "g.yaml", "--allow-import", "cli_evil_mod"]) == 2
    assert "cli_evil_mod" in first_line(capsys)
    assert not (tmp_path / "IMPORTED").exists()
    assert "" not in sys.path and str(tmp_path) not in sys.path


def test_python_m_does_not_import_from_the_current_directory(tmp_path):
    _evil_folder(tmp_path)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = subprocess.run(
        [sys.executable, "-m", "cpgflow.runtime.cli", "validate", "g.yaml", "--allow-import", "cli_evil_mod"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=env,
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert not (tmp_path / "IMPORTED").exists()


def test_allow_import_lets_a_graph_use_a_module_on_pythonpath(tmp_path):
    pkg = tmp_path / "lib"
    pkg.mkdir()
    (pkg / "cli_lab_blocks.py").write_text(
        textwrap.dedent(
            """
            from cpgflow.blocks import Gain

            class Double(Gain):
                '''k = 2 by default.'''
            """
        )
    )
    graph = tmp_path / "g.yaml"
    graph.write_text(
        "blocks:\n  c: {type: Constant, params: {value: 1.0}}\n"
        "  d: {type: 'cli_lab_blocks:Double', inputs: {u: c.y}}\noutputs: {y: d.y}\n"
    )

    def validate(*extra):
        return subprocess.run(
            [sys.executable, "-m", "cpgflow.runtime.cli", "validate", str(graph), *extra],
            capture_output=True,
            text=True,
            env={**os.environ, "PYTHONPATH": str(pkg)},
        )

    refused, allowed = validate(), validate("--allow-import", "cli_lab_blocks")
    assert refused.returncode == 2 and "cli_lab_blocks" in refused.stderr
    assert allowed.returncode == 0, allowed.stderr
    assert "ok (2 blocks" in allowed.stdout


# ----- options ---------------------------------------------------------------------------------
def test_a_batch_too_large_for_memory_is_refused_with_the_estimate(capsys):
    assert main(["run", LOOP, "--batch", "1000000000", "-q"]) == 2
    line = first_line(capsys)
    assert line.startswith("command line: --batch 1000000000: the states and outputs of 5 blocks would take")
    assert "GB" in line and "memory limit" in line


def test_ticks_too_many_to_record_are_refused_before_anything_is_written(tmp_path, capsys):
    rec = tmp_path / "huge.npz"
    assert main(["run", LOOP, "--ticks", "100000000000", "--record", str(rec), "-q"]) == 2
    line = first_line(capsys)
    assert line.startswith("command line: --ticks 100000000000: recording 2 probes of 1 instance would take")
    assert "TB" in line
    assert list(tmp_path.iterdir()) == []


def test_blocks_json_prints_only_the_named_types(capsys):
    assert main(["blocks", "--json", "Sum", "Gain"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["type"] for r in rows] == ["Gain", "Sum"]


def test_set_value_reaches_the_run_and_its_text_is_kept_for_errors(tmp_path):
    out = tmp_path / "r.npz"
    assert main(["run", LOOP, "--ticks", "50", "--set", "gain.k=0", "--record", str(out), "-q"]) == 0
    y = Recording.load(out)["neuron.y"][-1, 0]
    assert y == pytest.approx(np.tanh(0.5))  # gain 0: the loop is open


def test_input_file_drives_the_graph(tmp_path):
    stim = np.linspace(-2, 2, 40)
    np.savez(tmp_path / "in.npz", stimulus=stim, t=np.arange(40))  # a recording's t is left out
    out = tmp_path / "r.npz"
    graph = str(GRAPHS.parent / "hostile" / "files" / "cli_stim.yaml")
    assert (
        main(["run", graph, "--ticks", "40", "--input", str(tmp_path / "in.npz"), "--record", str(out), "-q"])
        == 0
    )
    y = Recording.load(out)["neuron.y"][:, 0]
    assert y[0] == 0 and np.array_equal(y[1:], np.tanh(stim[:-1]))  # the neuron's output is its state


def test_a_run_without_record_keeps_nothing_per_tick(tmp_path, monkeypatch):
    from cpgflow.runtime.graph import Graph

    build = Graph.build

    def measured_build(self, *a, **kw):
        tracemalloc.reset_peak()  # what loading the graph took is not the run's
        return build(self, *a, **kw)

    monkeypatch.setattr(Graph, "build", measured_build)

    def peak(ticks: int, *extra: str) -> int:
        tracemalloc.start()
        assert main(["run", LOOP, "--ticks", str(ticks), "-q", *extra]) == 0
        _, top = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        return top

    peak(10)  # imports and first compilations out of the way
    short, long = peak(10_000), peak(100_000)
    recorded = peak(100_000, "--record", str(tmp_path / "r.npz"))  # the graph's two probes
    # recorded, each tick keeps two Python floats in lists (>= 32 bytes a tick each); without
    # --record nothing is kept per tick (the simulator's tick vector of its empty recording aside)
    assert (long - short) / 90_000 < 10
    assert (recorded - long) / 100_000 > 40


# ----- stopping ----------------------------------------------------------------------------------
def test_the_first_signal_sets_the_flag_and_a_second_one_aborts():
    before = signal.getsignal(signal.SIGTERM)
    with StopOnSignal() as stop:
        assert not stop()
        os.kill(os.getpid(), signal.SIGTERM)
        assert stop() and stop.name == "SIGTERM" and stop.exit_code == 143
        with pytest.raises(KeyboardInterrupt):  # SIGTERM again: a background shell may ignore SIGINT
            os.kill(os.getpid(), signal.SIGTERM)
    assert signal.getsignal(signal.SIGTERM) is before  # the handlers are put back


def test_a_graph_run_stopped_by_sigterm_keeps_a_prefix_of_its_recording(tmp_path):
    full, cut = tmp_path / "full.npz", tmp_path / "cut.npz"
    args = ["run", LOOP, "--batch", "2", "-q", "--record"]
    assert main([*args, str(full), "--ticks", "200000"]) == 0
    proc = subprocess.Popen(
        [sys.executable, "-m", "cpgflow.runtime.cli", *args, str(cut), "--ticks", "20000000"],
        stderr=subprocess.PIPE,
        text=True,
    )
    partial = tmp_path / "cut.npz.partial"
    while not any(partial.glob("chunk-*.npz")):
        assert proc.poll() is None, proc.communicate()[1]
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert err.startswith("SIGTERM: the run stopped at tick ")
    a, b = Recording.load(cut), Recording.load(full)
    n = min(a.ticks, b.ticks)
    assert n > 0
    for key in b:
        assert a[key][:n].tobytes() == b[key][:n].tobytes(), key
