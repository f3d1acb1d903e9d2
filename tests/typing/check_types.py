"""What a user's type checker sees of cpgflow, checked by mypy in .ci/run against the installed
package (pytest collects no test here: the file is not named test_*.py).

Without ``py.typed`` in the installed package mypy sees ``cpgflow`` as untyped: every name is
``Any``, and ``assert_type(x, Simulator)`` would still pass (both sides ``Any``); the checks of
builtin types below (``int``, ``float | None``) are the ones that then fail.
"""

from typing import assert_type

from cpgflow.experiments.closed_loop import closed_loop_graph
from cpgflow.robots.channels import CHANNELS
from cpgflow.runtime import Graph, Recording, Simulator
from cpgflow.runtime.flatten import FlatGraph

graph = Graph.load("amos_wd06.yaml")
assert_type(graph, Graph)
assert_type(graph.validate(), FlatGraph)
assert_type(Graph.load("amos_wd06.yaml").build(), Simulator)
assert_type(Graph.load("amos_wd06.yaml").build(batch=2, seed=1), Simulator)
with graph.build() as sim:
    assert_type(sim, Simulator)
    assert_type(sim.t, int)
    assert_type(sim.dt, float | None)
    rec = sim.run(10)
    assert_type(rec, Recording)
    assert_type(rec.ticks, int)

# the other packages ship their py.typed too
assert_type(closed_loop_graph(world="flat"), Graph)
assert_type(CHANNELS[0].range, tuple[float, float])
