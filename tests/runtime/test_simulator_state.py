"""The simulator owns all run state: resources included, the user's graph untouched, the base
clock derived from the blocks, a plan a person can read, block code checked at build.

The resource here is a small pure-Python "world" (a counter with its own random walk), so these
tests pin the runtime's side of the contract; tests/robots/test_robot_state.py holds the same
properties for the real pybullet robot in closed loop.
"""

import numpy as np
import pytest
from conftest import readme_loop
from pydantic import BaseModel

from cpgflow.runtime import Block, Graph, GraphError, In, Out, RunError, State


class CounterWorld:
    """A resource: a position that moves by the command plus its own noise."""

    opened: list["CounterWorld"] = []

    def __init__(self, seed: int):
        self.rng = np.random.default_rng(seed)
        self.x = 0.0
        self.closed = False
        CounterWorld.opened.append(self)

    def step(self, u: float) -> float:
        self.x += u + 0.01 * self.rng.standard_normal()
        return self.x

    def snapshot(self):
        return (self.x, self.rng.bit_generator.state)

    def restore(self, snap) -> None:
        self.x, self.rng.bit_generator.state = snap[0], snap[1]

    def close(self) -> None:
        self.closed = True


class Walker(Block):
    """A block with a resource: its output is the world's position after the last step."""

    class Params(BaseModel):
        seed: int = 0
        period: float = 0.25

    inputs = (In("u"),)
    outputs = (Out("x", state="x"),)
    states = (State("x"),)

    def tick_seconds(self) -> float:
        return self.period

    def open_resource(self) -> CounterWorld:
        return CounterWorld(self.seed)

    def initial_state(self, resource):
        return {"x": np.full((self.batch,), resource.x)}

    def update(self, u, resource):
        return resource.step(u)


def walker_graph() -> Graph:
    g = Graph("walker")
    g.add("drive", "Constant", {"value": 0.1})
    g.add("gain", "Gain", {"k": 1.0}, inputs={"u": "drive.y"})
    g.add("world", Walker, inputs={"u": "gain.y"})
    return g.probe("world.x")


def test_checkpoint_captures_the_resource_the_same_ticks_twice_are_bit_identical():
    sim = walker_graph().build()
    sim.run(20)
    ck = sim.checkpoint()
    first = sim.run(30)["world.x"]
    sim.restore(ck)
    again = sim.run(30)["world.x"]
    assert np.array_equal(first, again)


def test_clone_has_its_own_resource_and_graph_and_continues_identically():
    g = walker_graph()
    sim = g.build()
    sim.run(10)
    twin = sim.clone()
    assert twin.resource("world") is not sim.resource("world")
    assert twin.graph is not sim.graph and twin.blocks["gain"] is not sim.blocks["gain"]
    assert np.array_equal(twin.run(25)["world.x"], sim.run(25)["world.x"])
    twin.set_param("gain.k", 0.0)
    assert sim.graph.find_block("gain").params == {"k": 1.0}
    assert g.find_block("gain").params == {"k": 1.0}


def test_reset_returns_the_resource_to_tick_zero():
    sim = walker_graph().build()
    first = sim.run(15)["world.x"]
    sim.reset()
    assert sim.t == 0
    assert np.array_equal(sim.run(15)["world.x"], first)


def test_set_param_elsewhere_keeps_the_resource_where_it_is():
    sim = walker_graph().build()
    x_before = sim.run(10)["world.x"][-1, 0]
    world = sim.resource("world")
    sim.set_param("gain.k", 2.0)
    assert sim.resource("world") is world and sim.t == 10
    x_after = sim.run(2)["world.x"][:, 0]
    # moved on from where it was (not back at 0): one step at the old gain, then at the new
    assert x_after == pytest.approx([x_before + 0.1, x_before + 0.3], abs=0.05)


def test_changing_the_resource_block_after_tick_zero_is_refused():
    sim = walker_graph().build()
    sim.run(3)
    with pytest.raises(RunError, match="cannot change block 'world'.*owns a resource"):
        sim.set_param("world.seed", 5)
    assert sim.t == 3 and sim.run(1).ticks == 1  # still usable
    sim.reset()
    sim.set_param("world.seed", 5)  # at tick 0 it is rebuilt
    assert sim.graph.find_block("world").params["seed"] == 5


def test_a_simulator_never_mutates_the_graph_it_was_built_from():
    g = walker_graph()
    before = g.to_dict()
    sim = g.build()
    sim.set_param("gain.k", 3.0)
    sim.replace("gain", "Gain", {"k": 4.0})
    sim.clone().replace("gain", "Gain", {"k": 5.0})
    assert g.to_dict() == before


def test_close_releases_resources():
    with walker_graph().build() as sim:
        world = sim.resource("world")
    assert world.closed
    with pytest.raises(RunError, match="no resource"):
        walker_graph().build().resource("gain")


def test_dt_is_derived_from_the_block_that_demands_it(tmp_path):
    g = walker_graph()
    assert g.dt is None
    sim = g.build()
    assert sim.dt == 0.25 and sim.run(4).dt == 0.25
    g.dt = 0.3
    with pytest.raises(GraphError, match=r"dt is 0.3 s per tick, but Walker block 'world' runs at 0.25 s"):
        g.validate()


def test_a_graph_file_giving_another_dt_is_an_error_at_its_line(tmp_path):
    path = tmp_path / "walker.yaml"
    path.write_text(
        "name: walker\ndt: 0.5\nblocks:\n  drive: {type: Constant}\n"
        "  world: {type: 'test_simulator_state:Walker', inputs: {u: drive.y}}\n"
    )
    with pytest.raises(GraphError) as exc:
        Graph.load(path).validate()
    assert str(exc.value).startswith(f"{path}:2:5: dt is 0.5 s per tick")


class TwoStates(Block):
    """Declares two states but its update returns one value."""

    inputs = (In("u"),)
    outputs = (Out("a", state="a"),)
    states = (State("a"), State("b"))

    def update(self, u, a, b):
        return a + u


def test_update_returning_the_wrong_number_of_states_is_a_build_error_naming_the_block():
    g = Graph("bad")
    g.add("drive", "Constant")
    g.add("twice", TwoStates, inputs={"u": "drive.y"})
    with pytest.raises(
        GraphError,
        match=r"block 'twice' \(TwoStates\): update\(\) returns 1 value, "
        r"but the block declares 2 states \(a, b\)",
    ):
        g.build()


def test_the_plan_is_named_after_blocks_and_ports_with_a_comment_per_line():
    src = readme_loop().probe("neuron.y").build().source()
    assert "sum_y = sum_output(drive_y, gain_y)  # sum (Sum): output" in src
    assert "neuron_y = neuron_update(sum_y)  # neuron (TanhNeuron): update" in src
    lines = src.splitlines()
    # data-flow order: gain (from the delay's state) before the sum that reads it
    assert lines.index(next(ln for ln in lines if "gain_output" in ln)) < lines.index(
        next(ln for ln in lines if "sum_output" in ln)
    )
