"""The learning neuron and its current error (spec §8) on a synthetic slope: the motor current is a
known function of the selected period, lowest (equal to the default current) for the slow wave."""

from __future__ import annotations

import numpy as np
import pytest

from cpgflow.blocks.learning import load_weights, save_weights
from cpgflow.runtime import Block, Graph, In, Out, ParameterError
from cpgflow.runtime.fileformat import InputSpec

I_D = 0.5
#: total motor current on the slope per period: only the slow wave (p = 9) climbs at I_d
SLOPE_CURRENT = {4: 1.0, 5: 0.9, 6: 0.8, 8: 0.7, 9: I_D}


class SlopeCurrent(Block):
    """The environment of the synthetic task: I = SLOPE_CURRENT[p] on the slope, I_d on the flat."""

    inputs = (In("p", "int64"), In("slope"))
    outputs = (Out("I"),)

    def configure(self):
        self._table = np.full(10, np.nan)
        for p, current in SLOPE_CURRENT.items():
            self._table[p] = current

    def output(self, p, slope):
        return self.m.where(slope > 0.5, self._table[p], I_D)


def slope_task(params=None, window=100, alpha=0.01):
    g = Graph()
    g.inputs["IM"] = InputSpec(dtype="float64", doc="inclinometer: 1 on the slope")
    g.inputs["GR"] = InputSpec(dtype="float64", doc="gyro: noise, uncorrelated with the slope")
    g.add(
        "learn",
        "LearningNeuron",
        {"sensors": ["IM", "GR"], "alpha": alpha, **(params or {})},
        inputs={"IM": "inputs.IM", "GR": "inputs.GR", "e": "err.e"},
    )
    g.add("terrain", SlopeCurrent, inputs={"p": "learn.p", "slope": "inputs.IM"})
    g.add("err", "CurrentError", {"I_d": I_D, "window": window}, inputs={"I": "terrain.I"})
    g.probe("learn.w", "learn.p", "learn.v", "err.e")
    return g


def visit(flat, slope, seed=0):
    """Inputs for `flat` ticks of level floor, then `slope` ticks on the slope."""
    gyro = np.random.default_rng(seed).normal(0.0, 0.2, flat + slope)
    return {"IM": np.r_[np.zeros(flat), np.ones(slope)], "GR": gyro}


def test_current_error_is_the_thresholded_window_mean():
    g = Graph()
    g.inputs["I"] = InputSpec(dtype="float64")
    g.add("err", "CurrentError", {"I_d": 1.0, "window": 4, "theta": 0.01}, inputs={"I": "inputs.I"})
    g.probe("err.e")
    current = np.array([2.0, 1.0, 1.0, 1.0, 1.0, 1.02, 1.02, 1.0, 1.0])
    e = g.build().run(len(current), inputs={"I": current})["err.e"][:, 0]
    # the mean over the ticks seen so far, then over the last 4; |e| < 0.01 counts as 0
    np.testing.assert_allclose(e, [0.0, 1.0, 0.5, 1 / 3, 0.25, 0.0, 0.0, 0.01, 0.01])


def test_current_error_needs_a_measured_default_current():
    with pytest.raises(ParameterError, match="I_d"):
        Graph().add("err", "CurrentError", {})


def test_learning_grows_only_the_correlated_weight_and_stops_at_the_zero_error_gait():
    sim = slope_task().build()
    rec = sim.run(1700, inputs=visit(200, 1500))
    w, p, e = rec["learn.w"][:, 0], rec["learn.p"][:, 0], rec["err.e"][:, 0]

    np.testing.assert_array_equal(w[:201], 0.0)  # level floor: no error, no learning
    w_im, w_gr = w[:, 0], w[:, 1]
    assert (np.diff(w_im) >= 0).all()  # e ≥ 0 and IM ≥ 0: the slope weight only grows
    assert set(p[200:]) == {4, 5, 6, 8, 9}  # it tries the gaits one by one ...
    assert (p[-500:] == 9).all()  # ... and settles on the slow wave, the zero-error gait
    assert w_im[-1] > 0.8 and abs(w_gr[-1]) < 0.05 * w_im[-1]

    stopped = np.flatnonzero(e != 0)[-1] + 1  # from here on the error is zero
    assert stopped < 1200
    np.testing.assert_array_equal(w[stopped + 1 :], np.broadcast_to(w[stopped + 1], w[stopped + 1 :].shape))


def test_reloaded_weights_select_the_learned_gait_at_once(tmp_path):
    sim = slope_task().build()
    sim.run(1700, inputs=visit(200, 1500))
    path = save_weights(tmp_path / "slope.yaml", sim, "learn")
    learned = sim.state["learn"]["w"][0]
    assert load_weights(path) == {"IM": learned[0], "GR": learned[1]}  # exact round trip

    again = slope_task({"weights_file": str(path)}).build()
    rec = again.run(400, inputs=visit(150, 250, seed=1))
    p, e, w = rec["learn.p"][:, 0], rec["err.e"][:, 0], rec["learn.w"][:, 0]
    assert (p[151:] == 9).all()  # the tick after the slope starts: no trying out
    assert (e == 0).all()
    np.testing.assert_array_equal(w, np.broadcast_to(learned, w.shape))  # nothing left to learn


def test_weights_are_state_and_checkpoint_with_the_simulator():
    sim = slope_task().build()
    sim.run(400, inputs=visit(100, 300))
    ckpt, w = sim.checkpoint(), sim.state["learn"]["w"]
    sim.run(300, inputs=visit(0, 300))
    assert not np.array_equal(sim.state["learn"]["w"], w)
    sim.restore(ckpt)
    np.testing.assert_array_equal(sim.state["learn"]["w"], w)


def test_the_period_map_and_weight_files_are_checked(tmp_path):
    with pytest.raises(ParameterError, match="thresholds need"):
        Graph().add("l", "LearningNeuron", {"sensors": ["IM"], "thresholds": [0.1], "periods": [4]})
    with pytest.raises(ParameterError, match="increase"):
        Graph().add(
            "l", "LearningNeuron", {"sensors": ["IM"], "thresholds": [0.5, 0.1], "periods": [4, 5, 9]}
        )
    bad = tmp_path / "w.yaml"
    bad.write_text("weights: {IM: 0.5, FC1: 0.2}\n")
    for file, problem in ((bad, "FC1"), (tmp_path / "none.yaml", "cannot read")):
        g = (
            Graph()
            .add(
                "l",
                "LearningNeuron",
                {"sensors": ["IM"], "weights_file": str(file)},
                inputs={"IM": "c.y", "e": "c.y"},
            )
            .add("c", "Constant")
        )
        with pytest.raises(ParameterError, match=problem):
            g.validate()


def test_learning_is_identical_in_single_and_batched_mode():
    batch, inputs = 3, [visit(100, 400, seed=i) for i in range(3)]
    stacked = {k: np.stack([x[k] for x in inputs], axis=1) for k in ("IM", "GR")}
    batched = slope_task().build(batch=batch, mode="batched").run(500, inputs=stacked)
    for i in range(batch):
        single = slope_task().build(mode="single").run(500, inputs=inputs[i])
        for key in single:
            np.testing.assert_array_equal(
                single[key][:, 0], batched[key][:, i], err_msg=f"{key}, instance {i}"
            )


@pytest.mark.parametrize("batched", [False, True])
def test_eligibility_credits_the_error_only_to_a_sensor_on_throughout_its_window(batched):
    """With eligibility N a weight learns from its sensor's minimum over the last N ticks: a
    sensor that has just come on does not take the blame for an error averaged over the time
    before it; once it has been on for N ticks it learns as in the paper's rule."""
    g = Graph()
    g.inputs["IM"] = InputSpec(dtype="float64")
    g.add("err", "Constant", {"value": 0.5})
    g.add(
        "learn",
        "LearningNeuron",
        {"sensors": ["IM"], "alpha": 0.1, "eligibility": 4},
        inputs={"IM": "inputs.IM", "e": "err.y"},
    )
    g.probe("learn.w")
    im = np.r_[np.ones(2), np.zeros(3), np.ones(10)]  # on, off, then on for good
    sim = g.build(batch=2) if batched else g.build()
    rec = sim.run(len(im), inputs={"IM": np.stack([im, im], axis=-1) if batched else im})
    w = rec["learn.w"][:, 0, 0]
    steps = np.diff(w)  # steps[t]: the update of tick t (recorded at t + 1)
    # on for 2 ticks: never eligible; on again from tick 5: eligible from its 4th tick, 8, on
    assert np.all(steps[:8] == 0.0) and np.allclose(steps[8:], 0.1 * 0.5, rtol=1e-12, atol=0)
