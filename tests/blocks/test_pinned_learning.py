"""The learning neuron's start (spec §8): initial weights from ``w0`` and a weight file, the fixed
period map, and every fault of a weight file with its exact message and location. Expected
values are hand-computed from the block's docstring: v = Σ ω_k s_k, p = periods[j] for
thresholds[j−1] ≤ v < thresholds[j]."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from cpgflow.blocks.learning import load_weights, save_weights
from cpgflow.runtime import Graph
from cpgflow.runtime.cli import main
from cpgflow.runtime.fileformat import InputSpec


def learning(params: dict, sensors=("A", "B", "C"), error: float = 0.0) -> Graph:
    """A LearningNeuron 'learn' under a constant error 'err', its sensors graph inputs."""
    g = Graph()
    for name in sensors:
        g.inputs[name] = InputSpec(dtype="float64")
    g.add("err", "Constant", {"value": error})
    wires = {name: f"inputs.{name}" for name in sensors}
    g.add("learn", "LearningNeuron", {"sensors": list(sensors), **params}, inputs={**wires, "e": "err.y"})
    g.probe("learn.w", "learn.v", "learn.p")
    return g


def frozen(params: dict, sensors=("A", "B", "C")) -> Graph:
    """A LearningNeuron that does not learn (e = 0)."""
    return learning(params, sensors)


def run_graph(g: Graph, mode: str, ticks: int = 2, **signals: float) -> dict:
    batch = 1 if mode == "single" else 2
    shape = (ticks,) if batch == 1 else (ticks, batch)
    inputs = {name: np.full(shape, value) for name, value in signals.items()}
    return g.build(batch=batch, mode=mode).run(ticks, inputs=inputs)


def test_a_weight_file_overrides_w0_only_for_the_sensors_it_names(tmp_path, mode):
    f = tmp_path / "w.yaml"
    f.write_text("weights: {B: 0.7}\n")
    g = frozen({"w0": [0.1, 0.2, 0.3], "weights_file": str(f), "learn": False})
    rec = run_graph(g, mode, A=1.0, B=0.5, C=2.0)
    for i in range(rec["learn.w"].shape[1]):
        assert rec["learn.w"][:, i].tolist() == [[0.1, 0.7, 0.3]] * 2
        # v(0) = 0 selects the first period; v(1) = 0.1·1 + 0.7·0.5 + 0.3·2 = 1.05 ≥ 0.8: period 9
        assert rec["learn.v"][0, i] == 0.0 and rec["learn.v"][1, i] == pytest.approx(1.05, abs=1e-12)
        assert rec["learn.p"][:, i].tolist() == [4, 9]


def test_without_w0_the_sensors_a_weight_file_does_not_name_start_at_zero(tmp_path, mode):
    f = tmp_path / "w.yaml"
    f.write_text("weights: {C: -2}\n")  # an int weight is a number too
    rec = run_graph(frozen({"weights_file": str(f)}), mode, A=1.0, B=1.0, C=0.0)
    assert rec["learn.w"][:, 0].tolist() == [[0.0, 0.0, -2.0]] * 2
    assert rec["learn.w"].dtype == np.float64


def test_integer_w0_weights_are_real_numbers_that_learn_in_fractions(mode):
    # ω ← ω + α·e·s: 1 + 0.25·0.5·1 = 1.125 after one tick, 1.25 after two
    g = learning({"w0": [1], "alpha": 0.25}, sensors=("A",), error=0.5)
    rec = run_graph(g, mode, ticks=3, A=1.0)
    assert rec["learn.w"][:, 0, 0].tolist() == [1.0, 1.125, 1.25]


@pytest.mark.parametrize(
    "v, p",
    [(-1.0, 7), (0.49, 7), (0.5, 3), (0.99, 3), (1.0, 5), (4.0, 5)],
)
def test_the_period_map_selects_the_next_period_from_each_threshold_on(v, p, mode):
    # thresholds [0.5, 1]: v < 0.5 -> 7, 0.5 ≤ v < 1 -> 3, v ≥ 1 -> 5 (any order of periods)
    g = frozen({"w0": [1.0], "thresholds": [0.5, 1.0], "periods": [7, 3, 5]}, ("A",))
    rec = run_graph(g, mode, A=v)
    assert rec["learn.p"].dtype == np.int64
    assert rec["learn.p"][:, 0].tolist() == [7, p]  # p(0) = map(v = 0) = 7


GRAPH = """name: l
blocks:
  c: {{type: Constant}}
  learn:
    type: LearningNeuron
    params:
      sensors: [A, B]
      weights_file: {file}
    inputs: {{A: c.y, B: c.y, e: c.y}}
"""


def validate(tmp_path, monkeypatch, capsys, file: str) -> str:
    (tmp_path / "g.yaml").write_text(GRAPH.format(file=file))
    monkeypatch.chdir(tmp_path)
    assert main(["validate", "g.yaml"]) == 2
    return capsys.readouterr().err.splitlines()[0]


def test_weights_for_sensors_the_neuron_lacks_are_named_sorted_at_the_weights_file_line(
    tmp_path, monkeypatch, capsys
):
    (tmp_path / "w.yaml").write_text("weights: {Z: 1.0, B: 0.5, C: 2.0}\n")
    assert validate(tmp_path, monkeypatch, capsys, "w.yaml") == (
        "g.yaml:8:21: block 'learn': LearningNeuron: weight file 'w.yaml' has weights for "
        "['C', 'Z'], which are not among sensors ['A', 'B']"
    )


@pytest.mark.parametrize(
    "name, content, message",
    [
        (
            "none.yaml",
            None,
            "g.yaml:8:21: block 'learn': cannot read weight file 'none.yaml': No such file or directory",
        ),
        ("dir", "dir", "g.yaml:8:21: block 'learn': cannot read weight file 'dir': Is a directory"),
        (
            "bin.yaml",
            b"weights: {A: 0.5}\n\xff\n",
            "g.yaml:8:21: block 'learn': weight file 'bin.yaml' is not a YAML text file "
            "(byte 18 is not UTF-8)",
        ),
        (
            "list.yaml",
            b"weights: [1, 2]\n",
            "list.yaml:1:10: block 'learn': weight file 'list.yaml' must hold "
            "'weights: {sensor: number, ...}'",
        ),
        (
            "nokey.yaml",
            b"other: 1\n",
            "nokey.yaml:1:1: block 'learn': weight file 'nokey.yaml' must hold "
            "'weights: {sensor: number, ...}'",
        ),
        (
            "top.yaml",
            b"- 1\n- 2\n",
            "top.yaml:1:1: block 'learn': weight file 'top.yaml' must hold 'weights: {sensor: number, ...}'",
        ),
        (
            "nan.yaml",
            b"weights:\n  A: 1\n  B: .nan\n",
            "nan.yaml:3:6: block 'learn': weight of 'B' must be a finite number, got .nan",
        ),
        (
            "text.yaml",
            b"weights: {A: '1.5'}\n",
            "text.yaml:1:14: block 'learn': weight of 'A' must be a finite number, got '1.5'",
        ),
    ],
)
def test_every_fault_of_a_weight_file_is_one_located_message(
    name, content, message, tmp_path, monkeypatch, capsys
):
    if content == "dir":
        (tmp_path / name).mkdir()
    elif content is not None:
        (tmp_path / name).write_bytes(content)
    assert validate(tmp_path, monkeypatch, capsys, name) == message


def test_load_weights_gives_sensor_names_as_text_and_weights_as_floats(tmp_path):
    f = tmp_path / "w.yaml"
    f.write_text("weights:\n  1: 2\n  IM: -0.25\n  GR: 0\n")
    got = load_weights(f)
    assert got == {"1": 2.0, "IM": -0.25, "GR": 0.0}
    assert [type(k) for k in got] == [str] * 3 and [type(v) for v in got.values()] == [float] * 3


def test_a_weight_file_is_utf8_whatever_the_locale(tmp_path):
    # a comment in the paper's letters, read by a process whose locale is plain ASCII
    f = tmp_path / "w.yaml"
    f.write_text("# ω learned on the slope, Θ = 0.01\nweights: {IM: 0.5}\n", encoding="utf-8")
    code = f"from cpgflow.blocks.learning import load_weights; print(load_weights({str(f)!r}))"
    env = {
        **os.environ,
        "LC_ALL": "C",
        "PYTHONUTF8": "0",
        "PYTHONCOERCECLOCALE": "0",
        "PYTHONIOENCODING": "utf-8",
    }
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=False)
    assert (out.returncode, out.stdout, out.stderr) == (0, "{'IM': 0.5}\n", "")


def test_save_weights_refuses_a_block_that_is_no_learning_neuron_and_writes_one_instance(tmp_path):
    sim = learning({"w0": [0.5], "alpha": 1.0}, sensors=("A",), error=1.0).build(batch=2)
    with pytest.raises(TypeError) as info:
        save_weights(tmp_path / "w.yaml", sim, "err")
    assert str(info.value) == "block 'err' is a Constant, not a LearningNeuron"
    sim.run(1, inputs={"A": np.array([[1.0, 2.0]])})  # ω = 0.5 + 1·1·s: 1.5 and 2.5
    path = save_weights(str(tmp_path / "w.yaml"), sim, "learn", instance=1)
    assert path == tmp_path / "w.yaml"
    assert load_weights(path) == {"A": 2.5}
    save_weights(path, sim, "learn")
    assert load_weights(path) == {"A": 1.5}
