"""The non-finite guard: a NaN or ±inf in any block's state or output, or in a graph input, is
named at its first occurrence (block, port or state, instance, tick), in both execution modes,
with the policies raise / warn / ignore; the replay that pinpoints it leaves the run as it was."""

import math
import warnings

import numpy as np
import pytest
from pydantic import BaseModel

from cpgflow.runtime import Block, Graph, In, NonFiniteError, NonFiniteWarning, Out, RunError, State

BATCH = {"single": 1, "batched": 3}


class Spike(Block):
    """Passes u through, but instance ``instance`` reads ``value`` at tick ``at`` (only then)."""

    class Params(BaseModel):
        at: int = 10
        instance: int = 0
        value: str = "nan"  # a float parameter must be finite: the value is spelled

    inputs = (In("u"),)
    outputs = (Out("y"),)
    states = (State("k", 0, "int64"),)

    def output(self, u, k):
        now = int(np.asarray(k).reshape(-1)[0])
        if self.batch == 1:
            return float(self.value) if now == self.at else u
        out = np.full(self.batch, u, dtype=float)
        if now == self.at:
            out[self.instance] = float(self.value)
        return out

    def update(self, k):
        return k + 1


def spiked_loop(at: int, instance: int = 0, value: str = "nan") -> Graph:
    """The README's 5-block loop with a spike between the drive and the sum: a NaN reaching
    the loop stays in the neuron and the delay for good."""
    g = Graph("spiked")
    g.add("drive", "Constant", {"value": 0.5})
    g.add("spike", Spike, {"at": at, "instance": instance, "value": value}, inputs={"u": "drive.y"})
    g.add("sum", "Sum", {"n": 2}, inputs={"in0": "spike.y", "in1": "gain.y"})
    g.add("neuron", "TanhNeuron", inputs={"x": "sum.y"})
    g.add("delay", "UnitDelay", inputs={"u": "neuron.y"})
    g.add("gain", "Gain", {"k": 1.5}, inputs={"u": "delay.y"})
    return g.probe("neuron.y")


@pytest.fixture(params=["single", "batched"])
def mode(request):
    return request.param


@pytest.mark.parametrize("chunk", [None, 7, 1000])
def test_raise_names_the_block_port_instance_and_tick_of_the_first_nan(mode, chunk):
    sim = spiked_loop(at=437, instance=BATCH[mode] - 1).build(mode=mode, batch=BATCH[mode])
    with pytest.raises(NonFiniteError) as info:
        sim.run(1000, chunk=chunk)
    err = info.value
    assert (err.block, err.port, err.kind, err.tick, err.instance) == (
        "spike",
        "y",
        "output",
        437,
        BATCH[mode] - 1,
    )
    assert math.isnan(err.value)
    assert "block 'spike' (Spike) output 'y' is nan at tick 437, instance" in str(err)
    # the run stopped after the tick that made it; what it recorded is kept and is right
    assert sim.t == 438 and sim.partial is not None and sim.partial.ticks == 438
    fresh = spiked_loop(at=437, instance=BATCH[mode] - 1).build(mode=mode, batch=BATCH[mode])
    expect = fresh.run(438, nonfinite="ignore")
    assert np.array_equal(sim.partial["neuron.y"], expect["neuron.y"], equal_nan=True)


def test_warn_reports_the_first_once_and_the_run_is_that_of_ignore(mode):
    b = BATCH[mode]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        warned = spiked_loop(at=300).build(mode=mode, batch=b).run(900, chunk=50, nonfinite="warn")
    msgs = [w for w in caught if issubclass(w.category, NonFiniteWarning)]
    assert len(msgs) == 1
    assert "block 'spike' (Spike) output 'y' is nan at tick 300, instance 0" in str(msgs[0].message)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # ignore: no check, no warning
        ignored = spiked_loop(at=300).build(mode=mode, batch=b).run(900, chunk=50, nonfinite="ignore")
    assert warned.ticks == ignored.ticks == 900
    assert np.array_equal(warned["neuron.y"], ignored["neuron.y"], equal_nan=True)
    assert np.isnan(warned["neuron.y"][-1, 0])  # the NaN stayed in the loop (what the guard is for)


def test_a_state_overflowing_to_inf_is_named_at_the_tick_it_first_shows():
    # x(t+1) = 10·x(t) + 1, x(0) = 0: the delay's state overflows to inf at a tick counted by hand
    g = Graph("overflow")
    g.add("one", "Constant", {"value": 1.0})
    g.add("sum", "Sum", {"n": 2}, inputs={"in0": "one.y", "in1": "gain.y"})
    g.add("delay", "UnitDelay", inputs={"u": "sum.y"})
    g.add("gain", "Gain", {"k": 10.0}, inputs={"u": "delay.y"})
    x, tick = 0.0, 0
    while math.isfinite(10.0 * x):  # gain.y = 10·x is the first value of a tick to overflow
        x, tick = 10.0 * x + 1.0, tick + 1
    with pytest.raises(NonFiniteError) as info:
        g.build().run(1000)
    assert (info.value.block, info.value.port, info.value.tick) == ("gain", "y", tick)
    assert info.value.value == math.inf


def test_a_non_finite_initial_state_is_reported_before_the_first_tick(mode):
    sim = spiked_loop(at=10**6).build(mode=mode, batch=BATCH[mode])
    state = sim.state["delay"]["x"].copy()
    state[-1] = -np.inf
    sim.set_state({"delay": {"x": state}})
    with pytest.raises(NonFiniteError) as info:
        sim.run(10)
    err = info.value
    assert (err.block, err.kind, err.state, err.port, err.tick, err.instance) == (
        "delay",
        "state",
        "x",
        "y",
        0,
        BATCH[mode] - 1,
    )
    assert "block 'delay' (UnitDelay) output 'y' (its state 'x') is -inf at tick 0" in str(err)
    assert sim.t == 0


def test_a_graph_input_sample_is_named_with_its_readers_and_the_run_stops_before_it(mode):
    b = BATCH[mode]
    g = Graph("in")
    g.add_input("x")
    g.add("n", "TanhNeuron", inputs={"x": "inputs.x"})
    x = np.zeros((50, b))
    x[20, b - 1] = np.inf
    sim = g.build(mode=mode, batch=b)
    with pytest.raises(NonFiniteError) as info:
        sim.run(50, inputs={"x": x})
    assert (info.value.kind, info.value.port, info.value.tick, info.value.instance) == (
        "input",
        "x",
        20,
        b - 1,
    )
    assert "graph input 'x' (read by n.x) is inf at tick 20" in str(info.value)
    assert sim.t == 20  # the bad sample was not consumed


def test_the_policy_is_checked():
    with pytest.raises(RunError, match="nonfinite must be one of raise, warn, ignore"):
        spiked_loop(at=1).build().run(3, nonfinite="skip")


def test_a_nan_sensor_sample_through_the_controller_graph_is_caught_at_the_interface():
    g = Graph.load("amos_wd06.yaml")
    fc1 = np.ones(400)
    fc1[123] = np.nan
    sim = g.build()
    with pytest.raises(NonFiniteError) as info:
        sim.run(400, inputs={"FC1": fc1})
    err = info.value
    assert (err.kind, err.port, err.tick) == ("input", "FC1", 123)
    assert "graph input 'FC1' (read by " in str(err) and sim.t == 123
    # unchecked, the sample stays in the controller's states for good (the latch)
    sim = g.build()
    sim.run(400, inputs={"FC1": fc1}, nonfinite="ignore")
    assert any(
        not np.isfinite(v).all() for s in sim.state.values() for v in s.values() if v.dtype.kind == "f"
    )


def test_a_nan_reading_of_the_real_robot_in_closed_loop_is_named_at_the_robot_block():
    from cpgflow.experiments.closed_loop import closed_loop_graph

    at = 40  # the robot's 40th reading (after the update of tick 39): shown at tick 40
    with closed_loop_graph(world="flat").build() as sim:
        robot = sim.resource("robot")[0]
        step = robot.step

        def faulty(targets):  # one bad sample, then the sensor reads fine again
            r = step(targets)
            return {**r, "FC1": math.nan} if robot.tick == at else r

        robot.step = faulty
        with pytest.raises(NonFiniteError) as info:
            sim.run(120, chunk=25)
        err = info.value
        assert (err.block, err.port, err.state, err.tick, err.instance) == ("robot", "FC1", "FC1", at, 0)
        assert sim.t == at
