"""Flattening pinned where mutants lived: the type of a probed constant (a subgraph input left at
its default) and where a wrong wire inside a subgraph is reported."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from cpgflow.runtime import Graph, GraphError


def _exposed_default(**spec) -> Graph:
    """A subgraph whose output ``y`` is its own input ``u``, left at its default; ``s.y`` probed."""
    sub = Graph("inner")
    sub.add("c", "Constant")
    sub.add_input("u", **spec)
    sub.add_output("y", "inputs.u")
    return Graph().add_subgraph("s", sub).probe("s.y")


@pytest.mark.parametrize(
    ("spec", "dtype", "rows"),
    [
        ({"default": 2.5}, "float64", [2.5, 2.5]),
        ({"dtype": "int64", "default": 3}, "int64", [3, 3]),
        ({"dtype": "bool", "default": True}, "bool", [True, True]),
        ({"dtype": "bool", "default": False}, "bool", [False, False]),
    ],
)
def test_a_probed_input_default_is_recorded_with_the_input_type(mode, spec, dtype, rows):
    rec = _exposed_default(**spec).build(mode=mode).run(2)
    assert rec["s.y"].dtype == np.dtype(dtype)
    assert rec["s.y"].shape == (2, 1)
    assert rec["s.y"][:, 0].tolist() == rows


def test_a_probed_vector_default_keeps_its_shape(mode):
    rec = _exposed_default(shape=[2], default=[1.5, -0.5]).build(mode=mode).run(3)
    assert rec["s.y"].dtype == np.dtype("float64") and rec["s.y"].shape == (3, 1, 2)
    assert rec["s.y"][:, 0].tolist() == [[1.5, -0.5]] * 3


SUB = textwrap.dedent(
    """\
    name: sub
    inputs:
      y: {dtype: float64}
    blocks:
      c:
        type: Constant
      cpg:
        type: ChaosCPG
        inputs: {p: c.y}
      g:
        type: Gain
        inputs: {u: inputs.y}
    """
)
HOST = textwrap.dedent(
    """\
    blocks:
      k:
        type: Constant
      s:
        graph: sub.yaml
        inputs: {y: k.y}
    """
)


def test_a_wrong_wire_from_a_block_is_reported_where_it_is_written_not_at_a_bound_input_of_its_name(
    tmp_path,
):
    # the subgraph's block output c.y shares its port name with the bound input inputs.y: the
    # mismatch is in the subgraph's own wire (line 9, column 17), not in the host's
    (tmp_path / "sub.yaml").write_text(SUB)
    (tmp_path / "host.yaml").write_text(HOST)
    with pytest.raises(GraphError) as err:
        Graph.load(tmp_path / "host.yaml").build()
    assert str(err.value) == f"{tmp_path / 'sub.yaml'}:9:17: s.cpg.p expects int64, got float64 from s.c.y"
