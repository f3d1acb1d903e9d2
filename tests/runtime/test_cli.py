"""The `cpgflow` command line, run as a user runs it (a subprocess) where exit codes matter."""

import json
import subprocess
import sys

import numpy as np
from conftest import GRAPHS

from cpgflow.runtime import Recording
from cpgflow.runtime.cli import main

LOOP = str(GRAPHS / "valid" / "loop.yaml")


def cpgflow(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "cpgflow.runtime.cli", *args], capture_output=True, text=True, cwd=cwd
    )


def test_bad_graph_exits_2_without_traceback():
    r = cpgflow("validate", str(GRAPHS / "invalid" / "unknown_type.yaml"))
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert "unknown_type.yaml:4:11: unknown block type 'TanhNeurom' — did you mean 'TanhNeuron'?" in r.stderr


def test_good_graph_exits_0():
    r = cpgflow("validate", LOOP)
    assert r.returncode == 0, r.stderr
    assert "ok (5 blocks" in r.stdout


def test_run_records_npz_with_block_port_keys(tmp_path):
    out = tmp_path / "rec.npz"
    assert (
        main(
            [
                "run",
                LOOP,
                "--ticks",
                "200",
                "--record",
                str(out),
                "--quiet",
                "--set",
                "gain.k=0.5",
                "--probe",
                "delay.y",
            ]
        )
        == 0
    )
    rec = Recording.load(out)
    assert set(rec) == {"neuron.y", "sum.y", "delay.y"}
    assert rec["neuron.y"].shape == (200, 1)
    # --set took effect: the fixed point of y = tanh(0.5 + 0.5 y)
    y = rec["neuron.y"][-1, 0]
    assert np.isclose(y, np.tanh(0.5 + 0.5 * y))


def test_run_with_batch_and_input_file(tmp_path):
    stim = np.linspace(-1, 1, 50)
    np.savez(tmp_path / "in.npz", stimulus=stim)
    out = tmp_path / "rec.npz"
    assert (
        main(
            [
                "run",
                str(GRAPHS / "valid" / "composed.yaml"),
                "--ticks",
                "50",
                "--batch",
                "2",
                "--input",
                str(tmp_path / "in.npz"),
                "--record",
                str(out),
                "-q",
            ]
        )
        == 0
    )
    rec = Recording.load(out)
    assert rec["left.a"].shape == (50, 2)
    assert np.array_equal(rec["left.a"][:, 0], rec["left.a"][:, 1])


def test_bad_set_value_exits_2(capsys):
    assert main(["run", LOOP, "--ticks", "5", "--set", "gain.k=strong", "-q"]) == 2
    assert "Gain parameter 'k'" in capsys.readouterr().err


def test_bad_input_shape_exits_2(tmp_path, capsys):
    np.savez(tmp_path / "in.npz", stimulus=np.zeros((7, 3, 2)))
    code = main(
        [
            "run",
            str(GRAPHS / "valid" / "composed.yaml"),
            "--ticks",
            "7",
            "--input",
            str(tmp_path / "in.npz"),
            "-q",
        ]
    )
    assert code == 2
    assert "graph input 'stimulus': expected shape" in capsys.readouterr().err


def test_blocks_lists_types_with_ports_and_params(capsys):
    assert main(["blocks", "--json"]) == 0
    rows = {r["type"]: r for r in json.loads(capsys.readouterr().out)}
    assert {
        "Constant",
        "Gain",
        "Sum",
        "Product",
        "TanhNeuron",
        "SigmoidNeuron",
        "UnitDelay",
        "Replay",
    } <= set(rows)
    tanh = rows["TanhNeuron"]
    assert [p["name"] for p in tanh["inputs"]] == ["x"]
    assert set(tanh["params"]) == {"w", "b", "y0"}
    assert tanh["feedthrough"] == [] and rows["Gain"]["feedthrough"] == ["u"]


def test_draw_writes_every_format(tmp_path):
    for suffix in (".svg", ".png", ".dot", ".mmd"):
        out = tmp_path / f"loop{suffix}"
        assert main(["draw", LOOP, "-o", str(out)]) == 0
        assert out.stat().st_size > 100
