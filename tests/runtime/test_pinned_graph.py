"""Graph editing pinned branch by branch: adding subgraphs and outputs, with exact messages and the
values a build runs with (hand-computed). Mutants of these functions lived in the sampled run."""

from __future__ import annotations

import textwrap

import pytest

from cpgflow.runtime import Graph, GraphError

# a subgraph that scales its input by k (2.0 unless overridden)
SCALE = textwrap.dedent(
    """\
    name: scale
    inputs:
      u: {dtype: float64, default: 0.0}
    outputs:
      y: k.y
    blocks:
      k:
        type: Gain
        params: {k: 2.0}
        inputs: {u: inputs.u}
    """
)


def _host() -> Graph:
    g = Graph("host")
    g.add("c", "Constant", {"value": 3.0})
    return g


def _scale_file(tmp_path):
    path = tmp_path / "scale.yaml"
    path.write_text(SCALE)
    return path


def _first(g: Graph, ref: str) -> float:
    g.probe(ref)
    return float(g.build().run(1)[ref][0, 0])


# ----- add_subgraph -----------------------------------------------------------------------------
@pytest.mark.parametrize("kind", [str, lambda p: p])
def test_a_subgraph_added_by_path_is_loaded_and_saved_as_that_path(tmp_path, kind):
    path = _scale_file(tmp_path)
    g = _host()
    assert g.add_subgraph("s", kind(path), inputs={"u": "c.y"}) is g
    node = g.nodes["s"]
    assert node.is_subgraph and node.type is None and node.rate is None
    assert node.subgraph.name == "scale" and list(node.subgraph.nodes) == ["k"]
    assert g.to_dict()["blocks"]["s"] == {"graph": str(path), "inputs": {"u": "c.y"}}
    assert _first(g, "s.y") == 6.0


def test_a_loaded_graph_added_as_a_subgraph_is_saved_as_its_file(tmp_path):
    path = _scale_file(tmp_path)
    g = _host().add_subgraph("s", Graph.load(path), {"k.k": 5.0}, {"u": "c.y"})
    assert g.to_dict()["blocks"]["s"] == {"graph": str(path), "params": {"k.k": 5.0}, "inputs": {"u": "c.y"}}
    assert _first(g, "s.y") == 15.0


def test_a_subgraph_built_in_code_has_no_file_and_runs_with_its_defaults():
    sub = Graph("inner")
    sub.add("k", "Gain", {"k": 4.0}, inputs={"u": "inputs.u"})
    sub.add_input("u", default=0.5)
    sub.add_output("y", "k.y")
    g = Graph().add_subgraph("s", sub)
    node = g.nodes["s"]
    assert node.graph is sub and node.graph_file is None
    assert node.params == {} and node.inputs == {}
    assert g.to_dict()["blocks"]["s"] == {"graph": "<unsaved subgraph>"}
    assert _first(g, "s.y") == 2.0
    with pytest.raises(GraphError) as err:
        g.save("never.yaml")
    assert err.value.message == (
        "subgraph 's' was built in code: save it to a file and add it by path before saving this graph"
    )


def test_the_params_and_inputs_given_are_copied_not_shared(tmp_path):
    params, inputs = {"k.k": 5.0}, {"u": "c.y"}
    g = _host().add_subgraph("s", _scale_file(tmp_path), params, inputs)
    params["k.k"], inputs["u"] = 7.0, "x.y"
    assert g.nodes["s"].params == {"k.k": 5.0} and g.nodes["s"].inputs == {"u": "c.y"}


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("not a name", "block name 'not a name' must be an identifier (letters, digits, '_')"),
        (3, "block name 3 must be an identifier (letters, digits, '_')"),
        ("inputs", "'inputs' is reserved (sources 'inputs.NAME' name the graph's inputs)"),
        ("c", "duplicate block name 'c'"),
    ],
)
def test_a_subgraph_needs_a_new_identifier_as_its_name(tmp_path, name, message):
    g = _host()
    with pytest.raises(GraphError) as err:
        g.add_subgraph(name, _scale_file(tmp_path))
    assert err.value.message == message and err.value.where is None
    assert list(g.nodes) == ["c"]


# ----- add_output -------------------------------------------------------------------------------
def test_an_output_is_exposed_under_its_name_and_an_existing_one_is_redirected():
    g = _host()
    g.add("d", "Constant", {"value": 4.0})
    assert g.add_output("out", "c.y") is g
    assert g.outputs == {"out": "c.y"}
    g.add_output("out", "d.y")
    g.add_output("other", "c.y")
    assert g.outputs == {"out": "d.y", "other": "c.y"}
    assert g.to_dict()["outputs"] == {"out": "d.y", "other": "c.y"}


def test_an_exposed_output_is_the_subgraph_port_a_host_reads():
    sub = Graph("inner")
    sub.add("c", "Constant", {"value": 1.5})
    sub.add_output("level", "c.y")
    g = Graph().add_subgraph("s", sub)
    g.add("k", "Gain", {"k": 2.0}, inputs={"u": "s.level"})
    assert _first(g, "k.y") == 3.0


@pytest.mark.parametrize(
    ("name", "source", "message"),
    [
        ("bad name", "c.y", "graph output name 'bad name' must be an identifier (letters, digits, '_')"),
        (None, "c.y", "graph output name None must be an identifier (letters, digits, '_')"),
        ("inputs", "c.y", "'inputs' is reserved (sources 'inputs.NAME' name the graph's inputs)"),
        ("out", "c", "'c' is not a 'block.port' reference"),
        ("out", ".y", "'.y' is not a 'block.port' reference"),
    ],
)
def test_an_output_needs_an_identifier_and_a_block_port_source(name, source, message):
    g = _host()
    with pytest.raises(GraphError) as err:
        g.add_output(name, source)
    assert err.value.message == message and err.value.where is None
    assert g.outputs == {}
