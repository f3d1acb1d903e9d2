"""The corpus of graph files: every valid one loads and runs, every invalid one fails with its
exact message and location (tests/graphs/invalid/NAME.expected), exit code 2, no traceback."""

from pathlib import Path

import numpy as np
import pytest
from conftest import GRAPHS

from cpgflow.runtime import Graph
from cpgflow.runtime.cli import main

INVALID = sorted((GRAPHS / "invalid").glob("*.yaml"))
VALID = sorted((GRAPHS / "valid").glob("*.yaml"))


@pytest.mark.parametrize("path", INVALID, ids=[p.stem for p in INVALID])
def test_invalid_graph_reports_exact_error(path: Path, monkeypatch, capsys):
    monkeypatch.chdir(path.parent)
    code = main(["validate", path.name])
    err = capsys.readouterr().err
    assert code == 2
    assert "Traceback" not in err
    assert err == path.with_suffix(".expected").read_text()


def test_every_invalid_file_has_an_expected_message():
    assert len(INVALID) >= 20
    assert all(p.with_suffix(".expected").exists() for p in INVALID)


@pytest.mark.parametrize("path", VALID, ids=[p.stem for p in VALID])
def test_valid_graph_validates_and_runs(path: Path, capsys):
    assert main(["validate", str(path)]) == 0
    graph = Graph.load(path)
    sim = graph.build()
    sim.run(10, inputs={n: 0.1 for n, spec in graph.inputs.items() if spec.default is None})
    assert sim.t == 10


def test_error_names_line_and_column_of_the_bad_value(tmp_path):
    f = tmp_path / "g.yaml"
    f.write_text("blocks:\n  a: {type: Constant}\n  b:\n    type: TanhNeuron\n    inputs: {x: a.nope}\n")
    with pytest.raises(Exception) as info:
        Graph.load(f).validate()
    assert str(info.value).startswith(f"{f}:5:17: 'a.nope': Constant block 'a' has no output 'nope'")


def test_schema_describes_the_format(capsys):
    import json

    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["title"] == "cpgflow graph"
    assert {"blocks", "inputs", "outputs", "probes"} <= set(schema["properties"])


def test_shipped_graphs_are_found_from_any_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    g = Graph.load("recurrent_loop.yaml")
    assert g.label == "recurrent_loop"
    assert g.build().run(3).ticks == 3


def test_every_shipped_graph_validates(capsys):
    from cpgflow.runtime.plugins import graph_dirs

    files = sorted(graph_dirs()[0].glob("*.yaml"))
    assert files
    for f in files:
        assert main(["validate", str(f)]) == 0, f


def test_a_saved_copy_keeps_shipped_subgraphs_by_name(tmp_path):
    (tmp_path / "top.yaml").write_text(
        "blocks:\n  loop: {graph: recurrent_loop.yaml}\n  g: {type: Gain, inputs: {u: loop.y}}\n"
    )
    g = Graph.load(tmp_path / "top.yaml")
    g.save(tmp_path / "elsewhere" / "copy.yaml")
    assert Graph.load(tmp_path / "elsewhere" / "copy.yaml").to_dict()["blocks"]["loop"] == {
        "graph": "recurrent_loop.yaml"
    }


def test_a_variant_extends_its_base_graph():
    base = Graph.load(GRAPHS / "valid" / "loop.yaml")
    variant = Graph.load(GRAPHS / "valid" / "loop_variant.yaml")
    assert variant.label == "loop_variant"
    assert variant.nodes["neuron"].type == "SigmoidNeuron" and variant.nodes["gain"].rate == 2
    assert set(variant.nodes) == set(base.nodes)
    assert variant.probes == ["neuron.y", "sum.y", "gain.y"]
    rec = variant.build().run(20)
    y, s = rec["neuron.y"][:, 0], rec["sum.y"][:, 0]
    assert np.allclose(y[1:], 1 / (1 + np.exp(-s[:-1])))


def test_the_learning_controller_is_the_fixed_one_with_another_gait_module():
    fixed, learning = Graph.load("amos_wd06.yaml"), Graph.load("amos_wd06_learning.yaml")
    differ = {n for n in fixed.nodes if fixed.to_dict()["blocks"][n] != learning.to_dict()["blocks"][n]}
    assert differ == {"gait"}
    assert learning.nodes["gait"].graph.label != fixed.nodes["gait"].graph.label


def test_save_keeps_every_float_to_the_last_bit(tmp_path):
    """Values that no short decimal represents survive save and load exactly: a parameter, a list
    element, dt, an input default (one ulp off a round number, a third, tiny and huge values)."""
    awkward = [0.1 + 0.2, 1 / 3, np.nextafter(1.0, 2.0), 1e-300, 5e-324, 1.7976931348623157e308, -2 / 7]
    g = Graph(name="bits", dt=1 / 27)
    g.add_input("u", default=float(np.nextafter(0.5, 0.0)))
    g.add(
        "s", "Sum", {"n": len(awkward), "weights": awkward}, inputs={f"in{k}": "inputs.u" for k in range(7)}
    )
    g.add("k", "Gain", {"k": float(np.float64(2 / 3))}, inputs={"u": "s.y"})
    g.save(tmp_path / "bits.yaml")
    again = Graph.load(tmp_path / "bits.yaml")
    assert again.nodes["s"].params["weights"] == awkward
    assert again.nodes["k"].params["k"] == 2 / 3
    assert again.dt == 1 / 27 and again.inputs["u"].default == float(np.nextafter(0.5, 0.0))
    assert again.to_dict() == g.to_dict()
