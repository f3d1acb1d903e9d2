"""The simulator names a non-finite value exactly (kind, block, port or state, instance, element,
tick, value, and the message's full text) for outputs and states of shaped ports in both modes;
a value that the replay cannot find again is said so; the memory limits print their sizes in
bytes, KB .. PB."""

import math

import numpy as np
import pytest
from pydantic import BaseModel

from cpgflow.runtime import Block, Graph, In, NonFiniteError, Out, RunError, State
from cpgflow.runtime import simulator as simulator_module
from cpgflow.runtime.simulator import MemoryLimitError

BATCH = {"single": 1, "batched": 3}


class Shaped(Block):
    """A 3-element output ``y`` (zeros) and a 3-element state ``s`` (zeros, no port); at tick
    ``at`` the element ``element`` of instance ``instance`` becomes ``value``, in ``y`` (that
    tick's output) or in ``s`` (its update at that tick)."""

    class Params(BaseModel):
        at: int = 5
        instance: int = 0
        element: int = 0
        value: str = "nan"
        into: str = "output"

    outputs = (Out("y", shape=(3,)),)
    states = (State("k", 0, "int64"), State("s", 0.0, shape=(3,)))

    def _spiked(self, k, into):
        now = int(np.asarray(k).reshape(-1)[0])
        out = np.zeros((self.batch, 3))
        if now == self.at and self.into == into:
            out[self.instance, self.element] = float(self.value)
        return out[0] if self.batch == 1 else out

    def output(self, k, s):
        return self._spiked(k, "output")

    def update(self, k, s):
        return k + 1, s + self._spiked(k, "state")


def shaped(mode, **params) -> Graph:
    g = Graph("shaped")
    g.add("src", Shaped, {"instance": BATCH[mode] - 1, **params})
    return g.probe("src.y")


@pytest.fixture(params=["single", "batched"])
def mode(request):
    return request.param


@pytest.mark.parametrize("chunk", [None, 4, 6])
def test_a_nan_in_an_element_of_a_shaped_output_is_named_with_its_index(mode, chunk):
    sim = shaped(mode, at=5, element=2).build(mode=mode, batch=BATCH[mode])
    with pytest.raises(NonFiniteError) as info:
        sim.run(20, chunk=chunk)
    err = info.value
    last = BATCH[mode] - 1
    assert (err.kind, err.block, err.port, err.state, err.tick, err.instance) == (
        "output",
        "src",
        "y",
        None,
        5,
        last,
    )
    assert err.hit.index == (2,) and math.isnan(err.value)
    assert str(err).startswith(
        f"non-finite value: block 'src' (Shaped) output 'y'[2] is nan at tick 5, instance {last}: the "
        f"first in this run (nonfinite='warn' reports it and runs on, 'ignore' does not check)"
    )
    # stopped after the tick that made it, with the ticks 0..5 recorded
    assert sim.t == 6 and sim.partial.ticks == 6
    assert list(sim.partial.t) == [0, 1, 2, 3, 4, 5]
    assert np.isnan(sim.partial["src.y"][5, last, 2])
    assert np.isfinite(sim.partial["src.y"][:5]).all()


@pytest.mark.parametrize("chunk", [None, 3, 10])
def test_a_state_without_a_port_is_named_at_the_tick_after_its_update(mode, chunk):
    sim = shaped(mode, at=7, element=1, value="-inf", into="state").build(mode=mode, batch=BATCH[mode])
    with pytest.raises(NonFiniteError) as info:
        sim.run(30, chunk=chunk)
    err = info.value
    last = BATCH[mode] - 1
    assert (err.kind, err.block, err.port, err.state, err.tick, err.instance, err.value) == (
        "state",
        "src",
        None,
        "s",
        8,
        last,
        -math.inf,
    )
    assert err.hit.index == (1,)
    assert f"block 'src' (Shaped) state 's'[1] is -inf at tick 8, instance {last}: the first" in str(err)
    # the update of tick 7 made it: the ticks 0..7 ran, the state shows it at tick 8
    assert sim.t == 8 and sim.partial.ticks == 8
    assert sim.state["src"]["s"][last, 1] == -math.inf


class Shown(Block):
    """A 2-element state ``x`` shown by the output ``y``; its update at tick ``at`` writes
    inf into element 1 of instance ``instance``."""

    class Params(BaseModel):
        at: int = 5
        instance: int = 0

    outputs = (Out("y", shape=(2,), state="x"),)
    states = (State("k", 0, "int64"), State("x", 0.0, shape=(2,)))

    def update(self, k, x):
        now = int(np.asarray(k).reshape(-1)[0])
        new = np.zeros((self.batch, 2))
        if now == self.at:
            new[self.instance, 1] = math.inf
        return k + 1, x + (new[0] if self.batch == 1 else new)  # inf stays


def test_a_state_shown_by_a_port_is_named_with_that_port(mode):
    g = Graph("shown")
    g.add("latch", Shown, {"at": 11, "instance": BATCH[mode] - 1})
    sim = g.build(mode=mode, batch=BATCH[mode])
    with pytest.raises(NonFiniteError) as info:
        sim.run(40, chunk=5)
    err = info.value
    last = BATCH[mode] - 1
    assert (err.kind, err.block, err.port, err.state, err.tick, err.instance, err.value) == (
        "state",
        "latch",
        "y",
        "x",
        12,
        last,
        math.inf,
    )
    assert f"block 'latch' (Shown) output 'y' (its state 'x')[1] is inf at tick 12, instance {last}:" in str(
        err
    )
    assert sim.t == 12


class Flaky(Block):
    """Makes a NaN at tick ``at`` on the first run only: a replay of that tick finds none."""

    class Params(BaseModel):
        at: int = 3

    outputs = (Out("y"),)
    states = (State("k", 0, "int64"),)
    calls: list = []

    def output(self, k):
        now = int(np.asarray(k).reshape(-1)[0])
        bad = now == self.at and now not in Flaky.calls
        if now == self.at:
            Flaky.calls.append(now)
        value = math.nan if bad else 1.0
        return value if self.batch == 1 else np.full(self.batch, value)

    def update(self, k):
        return k + 1


def test_a_value_the_replay_does_not_find_again_is_said_so(mode):
    Flaky.calls.clear()
    g = Graph("flaky")
    g.add("f", Flaky, {"at": 9})
    g.probe("f.y")
    sim = g.build(mode=mode, batch=BATCH[mode])
    sim.run(4, chunk=4)
    with pytest.raises(RunError) as info:
        sim.run(20, chunk=8)
    assert str(info.value) == "a non-finite value appeared in ticks 4..11, and the replay did not find it"


# ----- the sizes of the memory limits ---------------------------------------------------------
def one_state() -> Graph:
    """A Constant (a float output, 2 copies) and a UnitDelay (a float state, 3 copies, and its
    output, 2 copies): 7 floats, 56 bytes per instance."""
    g = Graph("one")
    g.add("one", "Constant", {"value": 1.0})
    g.add("delay", "UnitDelay", inputs={"u": "one.y"})
    return g


@pytest.mark.parametrize(
    "limit, batch, text",
    [
        (0, 1, "56 bytes (56 bytes per instance), more than the memory limit of 0 bytes"),
        (999, 18, "1.0 KB (56 bytes per instance), more than the memory limit of 999 bytes"),
        (1000, 18, "1.0 KB (56 bytes per instance), more than the memory limit of 1.0 KB"),
        (1049, 19, "1.1 KB (56 bytes per instance), more than the memory limit of 1.0 KB"),
        (999_999, 17_858, "1.0 MB (56 bytes per instance), more than the memory limit of 1000.0 KB"),
        (2_500_000, 53_572, "3.0 MB (56 bytes per instance), more than the memory limit of 2.5 MB"),
        (7_250_000_000, 10**9, "56.0 GB (56 bytes per instance), more than the memory limit of 7.2 GB"),
        (10**12, 10**11, "5.6 TB (56 bytes per instance), more than the memory limit of 1.0 TB"),
        (10**15, 10**14, "5.6 PB (56 bytes per instance), more than the memory limit of 1.0 PB"),
        (10**18, 10**17, "5600.0 PB (56 bytes per instance), more than the memory limit of 1000.0 PB"),
    ],
)
def test_a_batch_over_the_memory_limit_prints_its_sizes(monkeypatch, limit, batch, text):
    monkeypatch.setattr(simulator_module, "MEMORY_LIMIT", limit)
    with pytest.raises(MemoryLimitError) as info:
        one_state().build(mode="batched", batch=batch)
    assert str(info.value) == (
        f"batch {batch:,}: the states and outputs of 2 blocks would take about {text} "
        f"(cpgflow.runtime.simulator.MEMORY_LIMIT)"
    )
    assert (info.value.what, info.value.estimate, info.value.limit) == ("batch", 56 * batch, limit)


def test_a_negative_limit_prints_its_thousands(monkeypatch):
    monkeypatch.setattr(simulator_module, "MEMORY_LIMIT", -12_345)
    with pytest.raises(MemoryLimitError, match=r"memory limit of -12,345 bytes \("):
        one_state().build()


# ----- the replay of a chunk: inputs, held outputs of a slow block, a resource ----------------
class Pole(Block):
    """y = u, except NaN where u equals ``at``."""

    class Params(BaseModel):
        at: float = 14.0

    inputs = (In("u"),)
    outputs = (Out("y"),)

    def output(self, u):
        return self.m.where(u == self.at, math.nan, u)


class Tally:
    """A resource: a sum of what it is given."""

    def __init__(self):
        self.x = 0.0

    def step(self, u):
        self.x = self.x + u
        return self.x

    def snapshot(self):
        return self.x

    def restore(self, snap):
        self.x = snap

    def close(self):
        pass


class Summer(Block):
    """A block with a resource: its state x is the sum of its inputs so far, kept by a Tally."""

    inputs = (In("u"),)
    outputs = (Out("x", state="x"),)
    states = (State("x"),)

    def tick_seconds(self):
        return 0.25

    def open_resource(self):
        return Tally()

    def initial_state(self, resource):
        return {"x": np.full((self.batch,), resource.x)}

    def update(self, u, resource):
        return resource.step(u)


def test_a_replayed_chunk_reads_its_inputs_held_outputs_and_resource(mode):
    # instance i reads x = t + 2i; the slow gain (rate 2) holds x of the even ticks: s(t) =
    # t - t % 2 + 2i, which is 14 first at tick 14 - 2i (tick 14 single, tick 10 for instance 2)
    b = BATCH[mode]
    g = Graph("replay")
    g.add_input("x")
    g.add("slow", "Gain", {"k": 1.0}, inputs={"u": "inputs.x"}, rate=2)
    g.add("pole", Pole, {"at": 14.0}, inputs={"u": "slow.y"})
    g.add("sum", Summer, inputs={"u": "slow.y"})
    g.probe("pole.y").probe("sum.x")
    x = np.arange(40.0)[:, None] + 2.0 * np.arange(b)
    sim = g.build(mode=mode, batch=b)
    with pytest.raises(NonFiniteError) as info:
        sim.run(40, inputs={"x": x}, chunk=5)
    tick = 14 - 2 * (b - 1)
    assert str(info.value).startswith(
        f"non-finite value: block 'pole' (Pole) output 'y' is nan at tick {tick} ({tick * 0.25:.3f} s), "
        f"instance {b - 1}: the first in this run"
    )
    # s(t) of instance 0 is 0 0 2 2 4 4 ..; the sum's state is the sum of s before tick t
    s = [0, 0, 2, 2, 4, 4, 6, 6, 8, 8, 10, 10, 12, 12, 14]
    sums = [0, 0, 0, 2, 4, 8, 12, 18, 24, 32, 40, 50, 60, 72, 84]
    assert sim.t == tick + 1 and sim.partial.ticks == tick + 1
    assert sim.partial["sum.x"][:, 0].tolist() == sums[: tick + 1]
    assert sim.partial["pole.y"][:tick, 0].tolist() == s[:tick]
    # the world ran the updates of the ticks 0..tick, once each (the replay restored it first)
    assert np.asarray(sim.resource("sum").x).reshape(-1)[0] == sums[tick] + s[tick]


def test_an_unrecorded_run_whose_replay_finds_nothing_says_so(mode):
    Flaky.calls.clear()
    g = Graph("flaky")
    g.add("f", Flaky, {"at": 6})
    g.add("sum", "Sum", {"n": 2}, inputs={"in0": "f.y", "in1": "delay.y"})
    g.add("delay", "UnitDelay", inputs={"u": "sum.y"})  # keeps the NaN of the first run
    g.probe("delay.y")
    sim = g.build(mode=mode, batch=BATCH[mode])
    with pytest.raises(RunError) as info:
        sim.run(20, chunk=5, record=False)
    assert str(info.value) == "a non-finite value appeared in ticks 5..9, and the replay did not find it"
