"""What checking a graph finds after parsing: strict parameter numbers, limits checked before any
allocation, wrong wires across subgraph boundaries reported in the user's file, located probe,
output and input-default errors. (The cost, linear in the number of blocks, is measured by
benchmarks/bench_validate.py, not timed here.)"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cpgflow.blocks import Constant, Gain, PeriodSelector, Replay, Sum
from cpgflow.runtime import flatten as flatten_module
from cpgflow.runtime.block import MAX_ELEMENTS, MAX_PORTS
from cpgflow.runtime.compiler import compile_plan
from cpgflow.runtime.errors import CpgflowError, GraphError, ParameterError
from cpgflow.runtime.graph import Graph


def load(tmp_path: Path, text: str, name: str = "g.yaml") -> Graph:
    path = tmp_path / name
    path.write_text(text)
    return Graph.load(path)


def error_of(tmp_path: Path, text: str, name: str = "g.yaml") -> str:
    with pytest.raises(CpgflowError) as err:
        load(tmp_path, text, name).validate()
    return str(err.value)


# ----- strict numbers ------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "cls, params, says",
    [
        (PeriodSelector, {"force": True}, "'force': expects an int, got the bool true"),
        (Gain, {"k": False}, "'k': expects a number, got the bool false"),
        (Gain, {"k": float("nan")}, "'k': must be finite, got .nan"),
        (Gain, {"k": float("-inf")}, "'k': must be finite, got -.inf"),
        (Gain, {"k": "2"}, "'k': expects a number, got the string '2'"),
        (Sum, {"weights": [1.0, True]}, "'weights': item 1: expects a number, got the bool true"),
        (PeriodSelector, {"periods": {"light": True}}, "'periods': 'light': expects an int"),
        (PeriodSelector, {"p0": 2**64}, "does not fit in a 64-bit int"),
    ],
)
def test_a_bool_a_string_or_a_non_finite_value_is_not_a_number(cls, params, says):
    with pytest.raises(ParameterError, match=says) as err:
        cls(**params)
    assert err.value.param == next(iter(params))


def test_numbers_that_are_numbers_still_validate():
    assert Gain(k=2).k == 2.0  # an int is a float
    assert PeriodSelector(force=5).force == 5
    assert PeriodSelector(force=None).force is None
    assert Constant(value=1, dtype="bool", shape=[2]).explicit_params() == {
        "value": 1.0,
        "dtype": "bool",
        "shape": [2],
    }


def test_force_true_in_a_file_is_located_at_the_value(tmp_path):
    msg = error_of(tmp_path, "blocks:\n  sel:\n    type: PeriodSelector\n    params: {force: true}\n")
    assert msg == (
        f"{tmp_path / 'g.yaml'}:4:21: block 'sel': PeriodSelector parameter 'force': "
        "expects an int, got the bool true (a bool is not a number)"
    )


def test_an_unknown_parameter_gets_the_closest_name():
    with pytest.raises(ParameterError, match="Gain has no parameter 'kk' — did you mean 'k'"):
        Gain(kk=1)


# ----- limits ----------------------------------------------------------------------------------
def test_a_74_gib_constant_is_refused_before_allocating(monkeypatch):
    def no_allocation(*a, **k):
        raise AssertionError("np.full called")

    monkeypatch.setattr(np, "full", no_allocation)
    with pytest.raises(ParameterError, match=r"10,000,000,000 elements \(74\.5 GiB as float64\)"):
        Constant(shape=[100_000, 100_000])
    with pytest.raises(ParameterError, match="greater than or equal to 0"):
        Constant(shape=[-1])


@pytest.mark.timeout(30)  # a guard against the hang (building a billion ports), not a timing
def test_a_billion_inputs_is_refused_at_once():
    with pytest.raises(ParameterError, match=f"less than or equal to {MAX_PORTS}"):
        Sum(n=1_000_000_000)


def test_a_state_too_large_is_a_graph_error_naming_the_limit(tmp_path):
    msg = error_of(
        tmp_path,
        "blocks:\n  lrn:\n    type: LearningNeuron\n    params: {sensors: [a, b, c], eligibility: 6000000}\n",
    )
    assert "state 'recent' of shape [6000000, 3] has 18,000,000 elements" in msg
    assert f"the limit is {MAX_ELEMENTS:,} elements (MAX_ELEMENTS" in msg


def test_blocks_per_graph_are_limited(tmp_path, monkeypatch):
    monkeypatch.setattr(flatten_module, "MAX_BLOCKS", 3)
    g = Graph("g")  # built in code: flatten counts (a file is already counted while it loads)
    for i in range(5):
        g.add(f"c{i}", "Constant")
    with pytest.raises(GraphError) as info:
        g.validate()
    assert str(info.value).startswith("graph 'g' has more than 3 blocks")
    assert "MAX_BLOCKS in cpgflow.runtime.flatten" in str(info.value)


# ----- Replay data and files ---------------------------------------------------------------------
@pytest.mark.parametrize(
    "data, says",
    [
        ([[1, 2], [3]], "ragged: sample 1 has shape (1,), sample 0 has (2,)"),
        (["a", "b"], "samples must be numbers, got strings"),
        ([True, False], "samples must be numbers, got bools"),
        ([0.0, float("inf")], "sample 1 is .inf"),
    ],
)
def test_replay_data_must_be_finite_numbers_of_one_shape(data, says):
    with pytest.raises(ParameterError, match=says.replace("(", r"\(").replace(")", r"\)")) as err:
        Replay(data=data)
    assert err.value.param == "data"


def test_a_replay_file_that_is_not_a_recording_is_a_parameter_error(tmp_path):
    good = tmp_path / "rec.npz"
    np.savez(good, **{"a.y": np.zeros((3, 1))})
    cut = tmp_path / "cut.npz"
    cut.write_bytes(good.read_bytes()[:100])
    text = tmp_path / "text.npz"
    text.write_text("weights: {}\n")
    strings = tmp_path / "strings.npz"
    np.savez(strings, **{"a.y": np.array([["x"]])})
    for path, says in [
        (cut, "is not a .npz recording"),
        (text, "is not a .npz recording"),
        (strings, "holds <U1 values, not numbers"),
    ]:
        with pytest.raises(ParameterError, match=says):
            Replay(file=str(path), key="a.y")
    assert Replay(file=str(good), key="a.y").output_ports()[0].shape == ()


# ----- subgraph boundaries --------------------------------------------------------------------------
def test_a_wrong_wire_into_a_shipped_subgraph_is_reported_at_the_users_line(tmp_path):
    """postprocessing.yaml (shipped) declares its input p int64; the user feeds it a float."""
    msg = error_of(
        tmp_path,
        "blocks:\n"
        "  src: {type: Constant}\n"
        "  post:\n"
        "    graph: postprocessing.yaml\n"
        "    inputs: {x1: src.y, x2: src.y, p: src.y}\n",
    )
    first = msg.splitlines()[0]
    assert first == (
        f"{tmp_path / 'g.yaml'}:5:39: post.hyst.p expects int64, got float64 from src.y "
        "(through subgraph input post.p)"
    )
    assert "postprocessing.yaml" not in msg


def test_rate_on_a_subgraph_entry_is_an_error_not_ignored(tmp_path):
    msg = error_of(
        tmp_path,
        "blocks:\n"
        "  src: {type: Constant}\n"
        "  post:\n"
        "    graph: postprocessing.yaml\n"
        "    rate: 4\n"
        "    inputs: {x1: src.y, x2: src.y}\n",
    )
    assert msg.startswith(
        f"{tmp_path / 'g.yaml'}:5:11: 'post' is a subgraph (postprocessing): 'rate' applies"
    )


# ----- probes, outputs, input defaults --------------------------------------------------------------
@pytest.mark.parametrize(
    "tail, line_col, says",
    [
        ("probes: [src.y, nosuch.y]\n", "3:17", "'nosuch.y': no block named 'nosuch'"),
        ("probes: [.src.y]\n", "3:10", "'.src.y' is not a 'block.port' reference"),
        ("probes: [a.b.c]\n", "3:10", "'a.b.c': no subgraph named 'a'"),
        ("outputs: {y: src}\n", "3:14", "'src' is not a 'block.port' reference"),
        ("outputs: {y: src.z}\n", "3:14", "'src.z': Constant block 'src' has no output 'z'"),
    ],
)
def test_probe_and_output_references_are_located(tmp_path, tail, line_col, says):
    msg = error_of(tmp_path, "blocks:\n  src: {type: Constant}\n" + tail)
    assert msg.startswith(f"{tmp_path / 'g.yaml'}:{line_col}: {says}")


@pytest.mark.parametrize(
    "spec, says",
    [
        ("{dtype: float64, default: high}", "default 'high' is not a float64 value"),
        ("{default: high}", "default 'high' is not a float64 value"),  # dtype from the consumer
        ("{default: true}", "true is not a number"),
        ("{default: .nan}", "default .nan must be finite"),
        ("{shape: [2], default: [1, 2, 3]}", "does not fit the input's shape [2]"),
    ],
)
def test_an_input_default_of_the_wrong_type_is_a_validate_error_at_its_line(tmp_path, spec, says):
    text = f"inputs:\n  level: {spec}\nblocks:\n  g: {{type: Gain, inputs: {{u: inputs.level}}}}\n"
    if "shape" in spec:
        text = text.replace("type: Gain,", "type: Gain, params: {shape: [2]},")
    msg = error_of(tmp_path, text)
    assert msg.startswith(f"{tmp_path / 'g.yaml'}:2:"), msg
    assert says in msg


def test_a_good_default_runs(tmp_path):
    g = load(
        tmp_path, "inputs:\n  level: {default: 0.5}\nblocks:\n  g: {type: Gain, inputs: {u: inputs.level}}\n"
    )
    g.validate()


# ----- the shipped graphs ------------------------------------------------------------------------
def test_every_shipped_graph_still_validates():
    for path in sorted((Path(__file__).parents[2] / "graphs").glob("*.yaml")):
        try:
            compile_plan(Graph.load(path).validate())
        except GraphError as exc:  # pragma: no cover - the failure message
            raise AssertionError(f"{path.name}: {exc}") from None
