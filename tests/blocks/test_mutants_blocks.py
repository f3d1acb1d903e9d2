"""Blocks whose behaviour the rest of the fast suite left unpinned (mutants of
benchmarks/mutation.py lived): Replay after its end, Concat in both modes, the post-integrator's
saturation. Expected values are written out by hand from each block's documented equation."""

from __future__ import annotations

import numpy as np
import pytest

from cpgflow.blocks import Sum
from cpgflow.runtime import Graph, ParameterError
from cpgflow.runtime.cli import main
from cpgflow.runtime.fileformat import InputSpec


def _run(g: Graph, probe: str, ticks: int, batch: int, mode: str, inputs=None) -> np.ndarray:
    g.probe(probe)
    return g.build(batch=batch, mode=mode).run(ticks, inputs=inputs or {})[probe]


@pytest.mark.parametrize(
    "after_end, expected",
    [
        ("hold", [1, 2, 3, 3, 3, 3, 3]),
        ("cycle", [1, 2, 3, 1, 2, 3, 1]),
        ("zero", [1, 2, 3, 0, 0, 0, 0]),
    ],
)
def test_replay_after_its_end_holds_cycles_or_outputs_zeros(after_end, expected, mode):
    batch = 1 if mode == "single" else 2
    g = Graph()
    g.add("src", "Replay", {"data": [1.0, 2.0, 3.0], "after_end": after_end})
    y = _run(g, "src.y", 7, batch, mode)
    assert y.shape == (7, batch)
    for i in range(batch):
        assert y[:, i].tolist() == expected


def test_concat_joins_vectors_and_scalars_in_input_order(mode):
    g = Graph()
    g.inputs["v"] = InputSpec(dtype="float64", shape=[2])
    g.inputs["s"] = InputSpec(dtype="float64")
    g.add("cat", "Concat", {"sizes": [2, None]}, inputs={"in0": "inputs.v", "in1": "inputs.s"})
    v = np.array([[[1.0, 2.0], [10.0, 20.0]], [[3.0, 4.0], [30.0, 40.0]]])  # (ticks 2, batch 2, 2)
    s = np.array([[5.0, 50.0], [6.0, 60.0]])
    expected = [[[1, 2, 5], [10, 20, 50]], [[3, 4, 6], [30, 40, 60]]]
    if mode == "single":  # one instance: the first column
        v, s, expected = v[:, 0], s[:, 0], [[row[0]] for row in expected]
    y = _run(g, "cat.y", 2, 1 if mode == "single" else 2, mode, {"v": v, "s": s})
    assert y.tolist() == expected


def test_the_post_integrator_saturates_at_plus_and_minus_one(mode):
    # a1 = +1 and a2 = +1 held: no jumps; o1 (iota +1) climbs by s_up = 2/(2p+1) and stops at 1,
    # o2 (iota -1) falls by s_down = -2/((p-1)(2p+1)) and stops at -1 (spec §2)
    g = Graph()
    g.inputs["a"] = InputSpec(dtype="float64")
    g.inputs["p"] = InputSpec(dtype="int64")
    g.add("post", "PostIntegrator", {}, inputs={"a1": "inputs.a", "a2": "inputs.a", "p": "inputs.p"})
    g.probe("post.o1", "post.o2")
    ticks = 40
    rec = g.build(mode=mode).run(ticks, inputs={"a": np.ones(ticks), "p": np.full(ticks, 4, dtype=np.int64)})
    o1, o2 = rec["post.o1"][:, 0], rec["post.o2"][:, 0]
    assert o1.max() == 1.0 and o1[-1] == 1.0
    assert o2.min() == -1.0 and o2[-1] == -1.0
    assert np.allclose(np.diff(o1[1:6]), 2 / 9)  # s_up at p = 4: N = 9


# ----- parameter errors: every fault in one message, each at its parameter's line ------------------
def test_every_fault_of_a_block_s_parameters_is_in_its_one_message():
    with pytest.raises(ParameterError) as err:
        Sum(n=-1, weight=[1])
    assert err.value.message == (
        "Sum parameter 'n': Input should be greater than or equal to 1 (got -1); "
        "Sum has no parameter 'weight' — did you mean 'weights'?"
    )


@pytest.mark.parametrize(
    "file, key, line, message",
    [
        ("one.npy", "a.y", "6:13", "'one.npy' is a single .npy array, not a .npz recording of named arrays"),
        ("rec.npz", "b.y", "7:12", "'rec.npz' has no array 'b.y' (it has a.y, s)"),
        ("rec.npz", "s", "7:12", "array 's' of 'rec.npz' holds <U1 values, not numbers"),
    ],
)
def test_a_replay_file_at_fault_is_reported_at_the_parameter_that_names_it(
    file, key, line, message, tmp_path, monkeypatch, capsys
):
    np.save(tmp_path / "one.npy", np.zeros(3))
    np.savez(tmp_path / "rec.npz", **{"a.y": np.zeros((3, 1))}, s=np.array(["x", "y", "z"]))
    g = tmp_path / "g.yaml"
    g.write_text(
        f"name: r\nblocks:\n  src:\n    type: Replay\n    params:\n      file: {file}\n      key: {key}\n"
        "outputs: {y: src.y}\n"
    )
    monkeypatch.chdir(tmp_path)
    assert main(["validate", "g.yaml"]) == 2
    assert capsys.readouterr().err.splitlines()[0] == f"g.yaml:{line}: block 'src': Replay: {message}"


# ----- Replay of a recording, per instance --------------------------------------------------------
def test_a_recording_of_one_instance_replays_to_every_instance_of_a_batch(tmp_path):
    rec = np.arange(4.0)[:, None] * 10  # (T, 1): tick t holds 10 t
    np.savez(tmp_path / "r.npz", **{"a.y": rec})
    g = Graph()
    g.add("src", "Replay", {"file": str(tmp_path / "r.npz"), "key": "a.y"})
    y = _run(g, "src.y", 4, 3, "batched")
    expected = [[10 * t for _ in range(3)] for t in range(4)]
    assert y.tolist() == expected


# ----- joint mapping (spec §5): q = lo + (m + 1)/2 (hi - lo), windows of AMOS II in degrees -------
# legs R1 R2 R3 L1 L2 L3; per leg TC (front 0..50, middle -30..20, hind -60..-10), CTr 45..75,
# FTi -130..-120
LO = [0, 45, -130, -30, 45, -130, -60, 45, -130] * 2
HI = [50, 75, -120, 20, 75, -120, -10, 75, -120] * 2


@pytest.mark.parametrize(
    "command, degrees", [(-1.0, LO), (1.0, HI), (0.0, [(a + b) / 2 for a, b in zip(LO, HI)])]
)
def test_joint_mapping_puts_commands_minus_one_and_plus_one_on_the_window_ends(command, degrees, mode):
    batch = 1 if mode == "single" else 2
    g = Graph()
    g.inputs["m"] = InputSpec(dtype="float64", shape=[18])
    g.add("jm", "JointMapping", {"backbone": 10.0}, inputs={"m": "inputs.m"})
    g.probe("jm.q", "jm.backbone")
    m = np.full((2, 18) if batch == 1 else (2, batch, 18), command)
    rec = g.build(batch=batch, mode=mode).run(2, inputs={"m": m})
    assert rec["jm.q"].shape == (2, batch, 18)
    assert np.allclose(rec["jm.q"], np.radians(degrees))
    assert rec["jm.backbone"].shape == (2, batch)
    assert np.allclose(rec["jm.backbone"], np.radians(10.0))


# ----- the current error (spec §8): e = mean of I - I_d over the last `window` ticks, 0 below theta -
def test_the_current_error_is_the_windowed_mean_excess_one_tick_late(mode):
    batch = 1 if mode == "single" else 2
    I = np.array([1.5, 1.0, 1.0, 1.0, 3.0, 1.0])  # noqa: E741  (the paper's name)
    # window 3, I_d 1: excess 0.5, 0, 0 | 0 (0.5 left the window), 2 -> means 0.5, 0.25, 1/6, 0, 2/3
    expected = [0.0, 0.5, 0.25, 1 / 6, 0.0, 2 / 3]
    g = Graph()
    g.inputs["I"] = InputSpec(dtype="float64")
    g.add("ce", "CurrentError", {"I_d": 1.0, "window": 3, "theta": 0.1}, inputs={"I": "inputs.I"})
    g.probe("ce.e")
    inputs = I if batch == 1 else np.stack([I, np.full(6, 1.0)], axis=1)  # instance 1: no excess
    e = g.build(batch=batch, mode=mode).run(6, inputs={"I": inputs})["ce.e"]
    assert np.allclose(e[:, 0], expected)
    if batch == 2:
        assert np.all(e[:, 1] == 0.0)  # each instance averages its own window


def test_replay_plays_a_per_instance_recording_to_its_batch_and_refuses_another_width(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a Replay's file is read from the working directory
    rec = np.arange(12.0).reshape(4, 3)  # 4 ticks x 3 instances
    np.savez(tmp_path / "r3.npz", **{"a.y": rec})
    (tmp_path / "r3.yaml").write_text(
        "name: r\nblocks:\n  src: {type: Replay, params: {file: r3.npz, key: a.y}}\nprobes: [src.y]\n"
    )
    g = Graph.load(tmp_path / "r3.yaml")
    out = g.build(batch=3).run(4)["src.y"]
    assert out.tolist() == rec.tolist()  # column i feeds instance i
    with pytest.raises(ParameterError) as info:
        g.build(batch=2)
    assert str(info.value) == (
        f"{tmp_path / 'r3.yaml'}:3:38: block 'src': Replay: recording has 3 instances for a batch of 2"
    )


@pytest.mark.parametrize("batch", [1, 3])
def test_a_weighted_sum_weighs_each_input_by_its_own_weight(batch):
    g = Graph("weighted")
    for name, value in (("a", 1.0), ("b", 2.0), ("c", 4.0)):
        g.add(name, "Constant", {"value": value})
    wires = {"in0": "a.y", "in1": "b.y", "in2": "c.y"}
    g.add("s", "Sum", {"n": 3, "weights": [2.0, -3.0, 0.5]}, inputs=wires)
    g.probe("s.y")
    y = g.build(batch=batch).run(2)["s.y"]
    assert y.tolist() == [[2.0 * 1 - 3.0 * 2 + 0.5 * 4] * batch] * 2  # -2.0, by hand


@pytest.mark.parametrize("bad", [".nan", ".inf", "true", "high"])
def test_a_weight_file_with_a_weight_that_is_no_finite_number_is_an_error_at_its_line(tmp_path, bad):
    from cpgflow.blocks.learning import load_weights

    f = tmp_path / "w.yaml"
    f.write_text(f"weights:\n  IM: 0.5\n  GR: {bad}\n")
    with pytest.raises(ParameterError) as info:
        load_weights(f)
    assert str(info.value).startswith(f"{f}:3:7: weight of 'GR' must be a finite number, got ")
    f.write_text("weights:\n  IM: 0.5\n  GR: -2\n")
    assert load_weights(f) == {"IM": 0.5, "GR": -2.0}
