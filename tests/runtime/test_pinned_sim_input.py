"""A probed graph input whose array the caller changes during a run (its samples were checked
before the run) is named as that graph input when its non-finite sample shows."""

import math

import numpy as np
import pytest

from cpgflow.runtime import Graph, NonFiniteError

BATCH = {"single": 1, "batched": 3}


def test_a_probed_graph_input_changed_during_the_run_is_named_as_that_input(mode):
    b = BATCH[mode]
    g = Graph("changed")
    g.add_input("x")
    g.add("c", "Constant", {"value": 1.0})
    g.probe("inputs.x")
    x = np.zeros((40, b))
    sim = g.build(mode=mode, batch=b)

    def stop():  # after the first chunk: the caller's array (the run reads a view of it) changes
        x[13, b - 1] = math.inf
        return False

    with pytest.raises(NonFiniteError) as info:
        sim.run(40, inputs={"x": x}, chunk=5, stop=stop)
    err = info.value
    assert (err.kind, err.block, err.port, err.state, err.tick, err.instance, err.value) == (
        "input",
        None,
        "x",
        None,
        13,
        b - 1,
        math.inf,
    )
    assert str(err).startswith(f"non-finite value: graph input 'x' is inf at tick 13, instance {b - 1}: ")
    assert sim.t == 15 and sim.partial.ticks == 15
    assert np.array_equal(sim.partial["inputs.x"], x[:15])
