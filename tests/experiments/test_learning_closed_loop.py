"""The learning neuron in the closed loop (paper Fig. 4): on the energy-hungry slope the slope weight
grows until the gait with zero current error is selected; against the predator the weight of the
predator sensor grows until a gait outruns it; the stored weights select the learned gait at once
on the next visit. Shortened runs: the slope learning starts from a weight in the mixture gait's
band (the full experiment starts from 0)."""

import dataclasses
import os

import numpy as np
import pytest

from cpgflow.blocks.learning import load_weights, save_weights
from cpgflow.experiments import learning as L
from cpgflow.experiments.closed_loop.paths import DEFAULT_CURRENT, ERROR, PERIOD, W0, WEIGHTS
from cpgflow.runtime import Graph
from cpgflow.runtime.fileformat import InputSpec


def controller_entry(path):
    node = Graph.load(path).find_block("controller")
    return node.params, node.inputs


@pytest.mark.parametrize(
    "path", ["amos_wd06_learning_closed_loop.yaml", "amos_wd06_learning_escape_closed_loop.yaml"]
)
def test_the_learning_closed_loops_keep_the_base_controllers_parameters_and_wiring(path):
    """A replacing block repeats the whole entry: it must not drift from the base's."""
    assert controller_entry(path) == controller_entry("amos_wd06_closed_loop.yaml")
    g = Graph.load(path)
    assert g.find_block("controller").graph_file != "amos_wd06.yaml"
    g.validate()


@pytest.fixture(scope="module")
def currents():
    """I_d (the tripod on level floor, measured as the experiment does) and every gait's mean
    current on the slope (shorter runs than the experiment's: ~50 s on the slope per gait)."""
    I_d = L.default_current()
    rows = {p: L.slope_current((p, 90.0, 0)) for p in L.learner_map(L.SLOPE)[1]}
    I_a = {p: r["mean_current_A"] for p, r in rows.items()}
    return I_d, I_a, min(I_a, key=lambda p: abs(I_a[p] - I_d))  # ..., the gait closest to I_d


@pytest.mark.slow
def test_the_slope_is_energy_hungry_and_one_gait_climbs_it_at_the_default_current(currents):
    """What makes learning stop at one gait: every gait before it in the map v -> p costs more
    than I_d + Θ on the slope, and it costs less than I_d + Θ."""
    I_d, I_a, best = currents
    theta = 0.01 * L.current_scale()
    assert 3.0 < I_d < 4.5, I_d
    assert abs(I_a[best] - I_d) < theta, (I_d, I_a)
    order = L.learner_map(L.SLOPE)[1]
    assert all(I_a[p] > I_d + theta for p in order[: order.index(best)]), (I_d, I_a)
    assert I_a[4] > I_d + 1.5 * theta  # the tripod: the slope is energy-hungry


@pytest.fixture(scope="module")
def slope(tmp_path_factory, currents):
    """Experiment 1 from ω_IM = 0.45 (p = 6), then experiment 2 from the saved weights."""
    I_d, _, _ = currents
    task = dataclasses.replace(L.SLOPE, max_seconds=260.0, settle=20.0, after=0.0, reload_seconds=65.0)
    sets = ((DEFAULT_CURRENT, I_d / L.current_scale()), (W0, [0.45, 0.0]))
    res = L.learn_and_reload((task, tmp_path_factory.mktemp("slope"), sets, 0))
    return task, res


@pytest.mark.slow
def test_on_the_slope_only_the_slope_weight_grows_until_the_error_is_zero(slope, currents):
    task, res = slope
    _, _, best = currents  # the gait closest to I_d, measured
    rec, w = res["rec1"], res["rec1"][WEIGHTS][:, 0]
    assert res["t_converged"] is not None, "learning did not converge"
    assert w[-1, 0] > 0.6 > 0.45 and np.all(np.diff(w[:, 0]) >= -1e-3)  # the slope weight grew ...
    assert abs(w[-1, 1]) < 0.02 * w[-1, 0]  # ... the gyro's did not
    on = rec[task.sensor][:, 0] > 0.5
    p = rec[PERIOD][:, 0]
    assert set(p[on]) >= {6, best}  # stepping through the map ...
    done = rec.time >= res["t_converged"]
    assert np.all(p[done & on] == best)  # ... to the gait closest to I_d
    assert np.all(rec[ERROR][done & on, 0] == 0.0)


@pytest.mark.slow
def test_the_stored_slope_weights_select_the_learned_gait_at_once(slope, currents):
    task, res = slope
    _, _, best = currents
    o = L.outcome(task, res["rec1"], res["rec2"], res["t_converged"], res["w1"], res["w2"])
    assert o["learned_period"] == best
    assert o["reload_selects_at_once"], o  # the learned gait from the tick the slope is sensed
    assert o["reload_sensor_on_s"] is not None and o["reload_sensor_on_s"] < 60
    # without further learning: the climb onto the soil, still in the error's 20 s mean for the
    # first 20 s on the slope, is not credited to the slope sensor (eligibility), so the stored
    # weight stays (with the paper's bare rule it moved by 0.12 per visit)
    assert o["reload_weight_change"] < 0.03 * o["w_sensor"], o
    thresholds, periods = L.learner_map(task)
    band = periods.index(o["learned_period"])
    assert thresholds[band - 1] <= res["w2"][0] < thresholds[band], o


@pytest.mark.slow
def test_escape_learning_steps_to_the_tripod_and_the_reload_escapes_at_once(tmp_path):
    task = dataclasses.replace(L.ESCAPE, max_seconds=240.0, after=0.0, reload_seconds=40.0)
    res = L.learn_and_reload((task, tmp_path, (), 0))
    o = L.outcome(task, res["rec1"], res["rec2"], res["t_converged"], res["w1"], res["w2"])
    assert o["learned_period"] == 4 and o["converged_s"] is not None, o  # the only gait faster than it
    p = res["rec1"][PERIOD][:, 0]
    assert [int(q) for q in dict.fromkeys(p)][:5] == [9, 8, 6, 5, 4]  # slow wave first, then faster
    assert abs(o["w_gyro"]) < 0.01
    assert o["reload_selects_at_once"] and o["reload_weight_change"] < 0.01, o
    assert load_weights(tmp_path / "weights_escape.yaml") == pytest.approx(
        {"AW": res["w1"][0], "GR": res["w1"][1]}
    )


def test_a_crash_while_saving_the_weights_leaves_the_old_file(tmp_path, monkeypatch):
    g = Graph()
    g.inputs["IM"] = InputSpec(dtype="float64")
    g.add("err", "Constant", {"value": 0.5})
    g.add(
        "learn",
        "LearningNeuron",
        {"sensors": ["IM", "GR"], "alpha": 0.1},
        inputs={"IM": "inputs.IM", "GR": "err.y", "e": "err.y"},
    )
    sim = g.build()
    sim.run(10, inputs={"IM": np.ones(10)})
    path = save_weights(tmp_path / "w.yaml", sim, "learn")
    old = load_weights(path)
    sim.run(10, inputs={"IM": np.ones(10)})

    real_fdopen = os.fdopen

    class HalfWriter:  # writes half of the new file, then the "power fails"
        def __init__(self, f):
            self.f = f

        def write(self, data):
            self.f.write(data[: len(data) // 2])
            self.f.flush()
            raise OSError("power failure")

        def __getattr__(self, name):
            return getattr(self.f, name)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.f.close()

    monkeypatch.setattr(os, "fdopen", lambda *a, **k: HalfWriter(real_fdopen(*a, **k)))
    with pytest.raises(OSError, match="power failure"):
        save_weights(path, sim, "learn")
    monkeypatch.undo()
    assert load_weights(path) == old  # the old weights, intact
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.yaml"]  # no half-written file left over
    assert save_weights(path, sim, "learn") and load_weights(path) != old
