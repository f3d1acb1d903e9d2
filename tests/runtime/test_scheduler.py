"""Scheduler semantics: two-phase update, loops, multi-rate, determinism, batches, replace."""

import numpy as np
import pytest
from conftest import GRAPHS, readme_loop

from cpgflow.runtime import Graph, GraphError, RunError


def loop_graph(k: float = 1.5) -> Graph:
    return readme_loop(k).probe("neuron.y", "delay.y", "sum.y")


def reference_loop(ticks: int, k: float = 1.5) -> np.ndarray:
    """The same maths by hand: y(t+1) = tanh(0.5 + k·y(t−1))."""
    y, d, out = 0.0, 0.0, []
    for _ in range(ticks):
        out.append(y)
        s = 0.5 + k * d
        y, d = float(np.tanh(s)), y
    return np.array(out)


def test_loop_matches_hand_written_two_phase_update(mode):
    rec = loop_graph().build(mode=mode).run(50)
    assert np.array_equal(rec["neuron.y"][:, 0], reference_loop(50))
    # the delay shows the neuron one tick late
    assert np.array_equal(rec["delay.y"][1:, 0], rec["neuron.y"][:-1, 0])


def test_neuron_output_is_state_from_previous_tick():
    g = Graph()
    g.add("src", "Replay", {"data": [1.0, 2.0, 3.0, 4.0]})
    g.add("n", "TanhNeuron", {"w": 0.1}, inputs={"x": "src.y"})
    rec = g.probe("n.y").build().run(4)
    assert np.array_equal(rec["n.y"][:, 0], [0.0, np.tanh(0.1 * 1.0), np.tanh(0.1 * 2.0), np.tanh(0.1 * 3.0)])


def test_algebraic_loop_prints_the_cycle_port_by_port():
    g = Graph()
    g.add("drive", "Constant", {"value": 0.5})
    g.add("sum", "Sum", inputs={"in0": "drive.y", "in1": "gain.y"})
    g.add("gain", "Gain", inputs={"u": "sum.y"})
    with pytest.raises(GraphError) as info:
        g.build()
    msg = str(info.value)
    assert "algebraic loop" in msg
    assert "sum.y -> gain.u" in msg and "gain.y -> sum.in1" in msg
    assert "UnitDelay" in msg


def test_feedback_through_a_neuron_is_legal():
    g = Graph()
    g.add("n", "TanhNeuron", {"w": 2.0, "b": 0.1}, inputs={"x": "n.y"})
    rec = g.probe("n.y").build().run(5)
    expect = [0.0]
    for _ in range(4):
        expect.append(float(np.tanh(2.0 * expect[-1] + 0.1)))
    assert np.array_equal(rec["n.y"][:, 0], expect)


def test_slow_block_updates_every_k_ticks_and_holds(mode):
    g = Graph()
    g.add("src", "Replay", {"data": list(range(12))})
    g.add("slow", "UnitDelay", inputs={"u": "src.y"}, rate=4)
    g.add("slowgain", "Gain", {"k": 2.0}, inputs={"u": "src.y"}, rate=3)
    rec = g.probe("slow.y", "slowgain.y").build(mode=mode).run(12)
    # the state taken at tick 4 shows from tick 5 on, like any state (two-phase update)
    assert rec["slow.y"][:, 0].tolist() == [0, 0, 0, 0, 0, 4, 4, 4, 4, 8, 8, 8]
    assert rec["slowgain.y"][:, 0].tolist() == [0, 0, 0, 6, 6, 6, 12, 12, 12, 18, 18, 18]


def test_holding_continues_across_runs():
    g = Graph()
    g.add("src", "Replay", {"data": list(range(12))})
    g.add("slowgain", "Gain", {"k": 2.0}, inputs={"u": "src.y"}, rate=3)
    sim = g.probe("slowgain.y").build()
    a = sim.run(5)["slowgain.y"][:, 0].tolist()
    b = sim.run(7)["slowgain.y"][:, 0].tolist()
    assert a + b == [0, 0, 0, 6, 6, 6, 12, 12, 12, 18, 18, 18]


def test_same_graph_and_seed_give_bit_identical_results():
    g = Graph.load(GRAPHS / "valid" / "composed.yaml")
    a = g.build(seed=3).run(300)
    b = g.build(seed=3).run(300)
    assert a.keys() == b.keys()
    for key in a:
        assert np.array_equal(a[key], b[key])


def test_batch_of_n_equals_n_single_runs_value_for_value():
    g = Graph.load(GRAPHS / "valid" / "composed.yaml")
    stim = np.random.default_rng(1).uniform(-1, 1, size=(400, 5))
    batched = g.build(batch=5).run(400, inputs={"stimulus": stim})
    for i in range(5):
        single = g.build().run(400, inputs={"stimulus": stim[:, i]})
        for key in single:
            assert np.array_equal(batched[key][:, i], single[key][:, 0]), key


def test_run_in_pieces_equals_one_run(mode):
    g = loop_graph()
    whole = g.build(mode=mode).run(100)["neuron.y"]
    sim = g.build(mode=mode)
    parts = np.concatenate([sim.run(n)["neuron.y"] for n in (1, 30, 69)])
    assert np.array_equal(whole, parts)


def test_checkpoint_restore_repeats_exactly():
    sim = loop_graph().build()
    sim.run(20)
    ckpt = sim.checkpoint()
    first = sim.run(30)["neuron.y"]
    sim.restore(ckpt)
    assert np.array_equal(sim.run(30)["neuron.y"], first)


def test_replace_keeps_connections_and_other_blocks_state():
    sim = loop_graph().build()
    sim.run(40)
    before = sim.state
    sim.replace("neuron", "SigmoidNeuron")
    assert sim.state["delay"] == before["delay"]
    assert sim.graph.nodes["neuron"].inputs == {"x": "sum.y"}
    assert sim.graph.nodes["delay"].inputs == {"u": "neuron.y"}
    rec = sim.run(5)
    # the delay still holds the old tanh neuron's last output at the first new tick
    assert rec["delay.y"][0, 0] == before["delay"]["x"][0]
    # the new neuron starts from its own initial state and computes sigmoids
    assert rec["neuron.y"][0, 0] == 0.0
    assert np.isclose(rec["neuron.y"][1, 0], 1 / (1 + np.exp(-rec["sum.y"][0, 0])))


def test_replace_with_incompatible_ports_is_a_clear_error():
    g = loop_graph()
    with pytest.raises(GraphError, match="cannot replace 'neuron' by Constant: it has no input 'x'"):
        g.replace("neuron", "Constant")
    with pytest.raises(GraphError, match="cannot replace 'gain' by Replay: it has no input 'u'"):
        g.replace("gain", "Replay", {"data": [0.0]})


def test_api_edits_round_trip_through_yaml(tmp_path):
    g = loop_graph()
    g.set_param("gain.k", 0.7)
    g.add("extra", "Gain", {"k": 3.0}, inputs={"u": "neuron.y"})
    g.disconnect("extra.u")
    g.connect("delay.y", "extra.u")
    g.remove("extra")
    g.save(tmp_path / "edited.yaml")
    again = Graph.load(tmp_path / "edited.yaml")
    assert again.to_dict() == g.to_dict()
    assert "extra" not in again.nodes
    assert np.array_equal(again.build().run(30)["neuron.y"], loop_graph(0.7).build().run(30)["neuron.y"])


@pytest.mark.parametrize("name", ["loop", "composed", "neuron_pair", "import_path", "loop_variant"])
def test_load_save_load_gives_the_same_graph(tmp_path, name):
    src = GRAPHS / "valid" / f"{name}.yaml"
    g = Graph.load(src)
    out = tmp_path / "sub" / f"{name}.yaml"
    g.save(out)
    again = Graph.load(out)
    assert again.to_dict() == Graph.load(src).to_dict() | {"blocks": again.to_dict()["blocks"]}
    assert {
        k: {kk: vv for kk, vv in v.items() if kk != "graph"} for k, v in again.to_dict()["blocks"].items()
    } == {
        k: {kk: vv for kk, vv in v.items() if kk != "graph"}
        for k, v in Graph.load(src).to_dict()["blocks"].items()
    }
    a, b = g.build().run(50, inputs=_inputs(g)), again.build().run(50, inputs=_inputs(g))
    for key in a:
        assert np.array_equal(a[key], b[key])


def _inputs(g: Graph) -> dict:
    return {name: 0.3 for name, spec in g.inputs.items() if spec.default is None}


def test_set_param_is_validated():
    g = loop_graph()
    with pytest.raises(GraphError, match="Gain parameter 'k'"):
        g.set_param("gain.k", "strong")
    with pytest.raises(GraphError, match="no block named 'gian' in graph 'loop' — did you mean 'gain'"):
        g.set_param("gian.k", 1.0)


def test_subgraph_override_from_api_and_members_probed_by_dotted_name():
    g = Graph.load(GRAPHS / "valid" / "composed.yaml")
    g.set_param("left.n1.w", 0.0)
    rec = g.build(probes=["left.n1.y"]).run(5)
    assert np.all(rec["left.n1.y"] == 0.0)


def test_missing_graph_input_is_a_run_error():
    g = Graph.load(GRAPHS / "valid" / "neuron_pair.yaml")
    with pytest.raises(RunError, match="graph input 'drive' .* is not driven"):
        g.build().run(3)


def test_failed_run_keeps_what_it_recorded():
    from cpgflow.runtime import Block, In, Out
    from cpgflow.runtime.block import State

    class Fuse(Block):
        inputs = (In("x"),)
        outputs = (Out("y", state="n"),)
        states = (State("n", 0.0),)

        def update(self, x, n):
            if n >= 7:
                raise RuntimeError("fuse blown")
            return n + 1

    g = Graph()
    g.add("c", "Constant")
    g.add("fuse", Fuse, inputs={"x": "c.y"})
    sim = g.probe("fuse.y").build()
    with pytest.raises(RuntimeError):
        sim.run(100, chunk=1)
    # ticks 0..6 completed; tick 7 failed in its update and is not kept half-done
    assert sim.partial["fuse.y"][:, 0].tolist() == list(range(7))
    assert sim.t == 7


def test_unprobed_run_generates_no_recording_code():
    sim = loop_graph().build()
    assert "append" in sim.source()
    g = loop_graph()
    g.probes.clear()
    assert "append" not in g.build().source() and "R[" not in g.build().source()


def test_recording_round_trips_through_npz(tmp_path):
    g = Graph.load(GRAPHS / "valid" / "composed.yaml")
    rec = g.build(batch=3).run(20)
    path = rec.save(tmp_path / "rec.npz")
    from cpgflow.runtime import Recording

    back = Recording.load(path)
    assert set(back) == {"left.a", "right.n2.y", "slow.y"}
    assert back.dt == 0.037 and np.allclose(back.time, np.arange(20) * 0.037)
    for key in rec:
        assert back[key].shape == (20, 3) and np.array_equal(back[key], rec[key])


def test_unrecorded_run_advances_the_same_and_records_nothing():
    a, b = loop_graph().build(), loop_graph().build()
    a.run(37, record=False)
    b.run(37)
    assert a.state == b.state
    rec = a.run(5)
    assert np.array_equal(rec["neuron.y"], b.run(5)["neuron.y"])
    assert a.run(3, record=False).keys() == set()


def test_block_type_declares_its_rate_and_the_graph_can_override_it():
    from cpgflow.blocks import UnitDelay

    class SlowDelay(UnitDelay):
        rate = 2

    g = Graph()
    g.add("src", "Replay", {"data": list(range(8))})
    g.add("d", SlowDelay, inputs={"u": "src.y"})
    g.add("d3", SlowDelay, inputs={"u": "src.y"}, rate=3)
    rec = g.probe("d.y", "d3.y").build().run(8)
    assert rec["d.y"][:, 0].tolist() == [0, 0, 0, 2, 2, 4, 4, 6]
    assert rec["d3.y"][:, 0].tolist() == [0, 0, 0, 0, 3, 3, 3, 6]


def test_clone_forks_an_independent_run():
    sim = loop_graph().build()
    sim.run(10)
    twin = sim.clone()
    a = sim.run(20)["neuron.y"]
    assert twin.t == 10
    assert np.array_equal(twin.run(20)["neuron.y"], a)


def test_graph_inputs_accept_per_tick_per_instance_constant_and_longer_arrays():
    g = Graph.load(GRAPHS / "valid" / "neuron_pair.yaml").probe("n1.y")
    sim = g.build(batch=2)
    per_tick = np.linspace(0, 1, 10)
    a = sim.run(10, inputs={"drive": per_tick})["n1.y"]
    sim.reset()
    b = sim.run(10, inputs={"drive": np.stack([per_tick, per_tick], axis=1)})["n1.y"]
    sim.reset()
    c = sim.run(10, inputs={"drive": np.r_[per_tick, np.ones(5)]})["n1.y"]
    assert np.array_equal(a, b) and np.array_equal(a, c)
    sim.reset()
    const = sim.run(10, inputs={"drive": 0.25})["n1.y"]
    assert np.array_equal(const[:, 0], const[:, 1]) and const[-1, 0] != 0.0
    with pytest.raises(RunError, match="graph input 'drive': expected shape"):
        sim.run(10, inputs={"drive": np.zeros((10, 3))})
