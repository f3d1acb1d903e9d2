"""check_paths / port_path / param_path branch by branch: every message written out in full, every
location as file:line:col."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import GRAPHS

from cpgflow.runtime import Graph, check_paths
from cpgflow.runtime.errors import ErrorList, GraphError
from cpgflow.runtime.paths import param_path, port_path

TOP = (
    "name: top\n"
    "blocks:\n"
    "  one: {type: Constant}\n"  # line 3; its value at column 8
    "  pair:\n"
    "    graph: sum_pair.yaml\n"  # line 5; the value at column 12
    "    inputs: {a: one.y, b: one.y}\n"
    "  psn: {type: PSN}\n"  # a block type without parameters
    "  cat: {type: Concat}\n"  # its outputs cannot be built without 'sizes'
)


@pytest.fixture
def top(tmp_path) -> tuple[Graph, Path]:
    (tmp_path / "sum_pair.yaml").write_text((GRAPHS / "valid" / "sum_pair.yaml").read_text())
    f = tmp_path / "top.yaml"
    f.write_text(TOP)
    return Graph.load(f), tmp_path


def error(fn, graph: Graph, ref: str) -> tuple[str, str]:
    with pytest.raises(GraphError) as err:
        fn(graph, ref)
    return str(err.value.where), err.value.message


# ----- port_path -----------------------------------------------------------------------------------
def test_a_port_path_returns_the_node_of_the_output(top):
    g, _ = top
    assert port_path(g, "one.y") is g.nodes["one"]
    assert port_path(g, "pair.y") is g.nodes["pair"]
    assert port_path(g, "pair.add.y") is g.nodes["pair"].subgraph.nodes["add"]


def test_a_missing_output_with_a_close_name_suggests_it_at_the_block(top):
    g, d = top
    assert error(port_path, g, "one.yy") == (
        f"{d}/top.yaml:3:8",
        "'one.yy': block 'one' has no output 'yy' — did you mean 'y'?",
    )


def test_a_missing_output_without_a_close_name_lists_the_outputs(top):
    g, d = top
    assert error(port_path, g, "one.q") == (
        f"{d}/top.yaml:3:8",
        "'one.q': block 'one' has no output 'q' (outputs: y)",
    )


def test_the_outputs_of_a_block_that_cannot_be_built_are_its_declared_ones(top):
    g, d = top
    assert error(port_path, g, "cat.q") == (
        f"{d}/top.yaml:8:8",
        "'cat.q': block 'cat' has no output 'q' (outputs: none)",
    )


def test_the_outputs_of_a_subgraph_are_its_outputs(top):
    g, d = top
    assert error(port_path, g, "pair.z") == (
        f"{d}/top.yaml:5:5",
        "'pair.z': block 'pair' has no output 'z' (outputs: y)",
    )


# ----- _walk through port_path ---------------------------------------------------------------------
def test_a_missing_top_block_is_located_at_the_blocks_key(top):
    g, d = top
    assert error(port_path, g, "onee.y") == (
        f"{d}/top.yaml:2:1",
        "'onee.y': graph 'top' has no block 'onee' — did you mean 'one'?",
    )
    assert error(port_path, g, "zzz.y") == (
        f"{d}/top.yaml:2:1",
        "'zzz.y': graph 'top' has no block 'zzz' (blocks: one, pair, psn, cat)",
    )


def test_a_missing_block_inside_a_subgraph_is_located_at_its_graph_line(top):
    g, d = top
    assert error(port_path, g, "pair.ad.y") == (
        f"{d}/top.yaml:5:12",
        "'pair.ad.y': graph 'sum_pair' has no block 'ad' — did you mean 'add'?",
    )


def test_a_path_through_a_block_is_located_at_its_type(top):
    g, d = top
    assert error(port_path, g, "one.x.y") == (
        f"{d}/top.yaml:3:15",
        "'one.x.y': 'one' is a Constant block, not a subgraph",
    )


def test_a_graph_built_in_code_has_no_location():
    g = Graph()
    g.add("a", "Constant", {})
    assert port_path(g, "a.y") is g.nodes["a"]
    with pytest.raises(GraphError) as err:
        port_path(g, "b.y")
    assert (err.value.where, err.value.message) == (None, "'b.y': graph 'graph' has no block 'b' (blocks: a)")
    with pytest.raises(GraphError) as err:
        port_path(g, "a.b.y")
    assert (err.value.where, err.value.message) == (None, "'a.b.y': 'a' is a Constant block, not a subgraph")


# ----- param_path ----------------------------------------------------------------------------------
def test_a_param_path_returns_the_block_node(top):
    g, _ = top
    assert param_path(g, "one.value") is g.nodes["one"]
    assert param_path(g, "pair.add.n") is g.nodes["pair"].subgraph.nodes["add"]


def test_a_missing_parameter_is_located_at_its_block(top):
    g, d = top
    assert error(param_path, g, "one.valu") == (
        f"{d}/top.yaml:3:8",
        "'one.valu': Constant block 'one' has no parameter 'valu' — did you mean 'value'?",
    )
    assert error(param_path, g, "one.zzz") == (
        f"{d}/top.yaml:3:8",
        "'one.zzz': Constant block 'one' has no parameter 'zzz' (parameters: shape, value, dtype)",
    )
    assert error(param_path, g, "psn.k") == (
        f"{d}/top.yaml:7:8",
        "'psn.k': PSN block 'psn' has no parameter 'k' (parameters: none)",
    )


def test_a_missing_parameter_inside_a_subgraph_is_located_in_the_subgraph_file(top):
    g, d = top
    assert error(param_path, g, "pair.add.nn") == (
        f"{d}/sum_pair.yaml:5:8",
        "'pair.add.nn': Sum block 'pair.add' has no parameter 'nn' — did you mean 'n'?",
    )


def test_a_param_path_to_a_subgraph_names_its_blocks(top):
    g, d = top
    assert error(param_path, g, "pair.x") == (
        f"{d}/top.yaml:5:5",
        "'pair.x': 'pair' is a subgraph; name a parameter of one of its blocks (add)",
    )


# ----- check_paths ---------------------------------------------------------------------------------
def test_check_paths_passes_on_good_paths(top):
    g, _ = top
    assert check_paths(g, ports=["one.y", "pair.add.y"], params=["pair.add.n"], purpose="x") is None


def test_one_bad_path_is_raised_as_itself_with_the_purpose(top):
    g, d = top
    with pytest.raises(GraphError) as err:
        check_paths(g, params=["one.valu"], purpose="the scenarios")
    assert not isinstance(err.value, ErrorList)
    assert str(err.value) == (
        f"{d}/top.yaml:3:8: the scenarios reads 'one.valu': Constant block 'one' has no parameter 'valu'"
        " — did you mean 'value'?"
    )


def test_all_bad_paths_are_reported_at_once_ports_first(top):
    g, d = top
    with pytest.raises(ErrorList) as err:
        check_paths(g, ports=["one.q", "one.y"], params=["pair.x", "one.value", "psn.k"])
    assert str(err.value).splitlines() == [
        f"{d}/top.yaml:3:8: 'one.q': block 'one' has no output 'q' (outputs: y)",
        f"{d}/top.yaml:5:5: 'pair.x': 'pair' is a subgraph; name a parameter of one of its blocks (add)",
        f"{d}/top.yaml:7:8: 'psn.k': PSN block 'psn' has no parameter 'k' (parameters: none)",
    ]


def test_a_path_through_a_block_inside_a_subgraph_names_the_block_by_its_path(top):
    g, d = top
    assert error(port_path, g, "pair.add.x.y") == (
        f"{d}/sum_pair.yaml:5:15",  # the value of its type
        "'pair.add.x.y': 'pair.add' is a Sum block, not a subgraph",
    )


def test_the_outputs_listed_are_all_the_outputs(top):
    g, d = top
    assert error(port_path, g, "psn.q") == (
        f"{d}/top.yaml:7:8",
        "'psn.q': block 'psn' has no output 'q' (outputs: n10, n11)",
    )


def test_a_missing_block_in_a_loaded_subgraph_of_a_graph_built_in_code_is_located_at_its_file():
    sub = GRAPHS / "valid" / "sum_pair.yaml"
    g = Graph()
    g.add_subgraph("pair", Graph.load(sub))
    with pytest.raises(GraphError) as err:
        port_path(g, "pair.q.y")
    assert str(err.value) == f"{sub}: 'pair.q.y': graph 'sum_pair' has no block 'q' (blocks: add)"


def test_a_param_path_to_a_missing_block_names_the_path(top):
    g, d = top
    assert error(param_path, g, "zzz.k") == (
        f"{d}/top.yaml:2:1",
        "'zzz.k': graph 'top' has no block 'zzz' (blocks: one, pair, psn, cat)",
    )


def test_a_param_path_to_a_subgraph_lists_all_its_blocks():
    g = Graph()
    g.add_subgraph("loop", GRAPHS / "valid" / "loop.yaml")
    with pytest.raises(GraphError) as err:
        param_path(g, "loop.x")
    assert (err.value.where, err.value.message) == (
        None,
        "'loop.x': 'loop' is a subgraph; name a parameter of one of its blocks"
        " (drive, sum, neuron, delay, gain)",
    )


def test_the_purpose_prefixes_a_bad_port_path_too(top):
    g, d = top
    with pytest.raises(GraphError) as err:
        check_paths(g, ports=["one.q"], purpose="the recorder")
    assert (
        str(err.value)
        == f"{d}/top.yaml:3:8: the recorder reads 'one.q': block 'one' has no output 'q' (outputs: y)"
    )
