"""The learning neuron in the closed loop (paper Fig. 4): on the energy-hungry slope the slope weight
grows, stepping v through the map's gaits, until it selects the first gait whose current error is
within the dead zone Θ (the rule learning.stopping_gait computes from the measured currents; with
the servo current model that is not the paper's slow wave); against the predator the weight of
the predator sensor grows until a gait outruns it; the stored weights select the learned gait at
once on the next visit. Shortened runs: the slope learning starts just below the top of the band
before the predicted gait (the full experiment starts from 0)."""

import dataclasses
import os

import numpy as np
import pytest

from cpgflow.blocks.learning import load_weights, save_weights
from cpgflow.experiments import learning as L
from cpgflow.experiments.closed_loop.gaits import run_gait
from cpgflow.experiments.closed_loop.paths import DEFAULT_CURRENT, ERROR, PERIOD, W0, WEIGHTS
from cpgflow.robots.channels import SensorParams
from cpgflow.robots.model import N_JOINTS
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
    """I_d (the tripod on level floor, measured as the experiment does), every gait's mean current
    on the slope (shorter runs than the experiment's: ~44 s on the slope per gait), the dead zone Θ
    (A) and the gait the error's rule says learning must stop at."""
    I_d = L.default_current()
    order = L.learner_map(L.SLOPE)[1]
    I_a = {p: L.slope_current((p, 90.0, 0))["mean_current_A"] for p in order}
    theta = L.dead_zone()
    return I_d, I_a, theta, L.stopping_gait(I_d, I_a, order, theta)


def test_learning_stops_at_the_first_gait_of_the_map_within_the_dead_zone_not_the_closest():
    order, theta = [4, 5, 6, 8, 9], 0.2
    # p = 8 is the closest to I_d, but v reaches p = 6's band first and e = 0 there
    assert L.stopping_gait(1.5, {4: 1.9, 5: 1.75, 6: 1.62, 8: 1.48, 9: 1.6}, order, theta) == 6
    assert L.stopping_gait(1.5, {4: 1.9, 5: 1.8, 6: 1.8, 8: 1.8, 9: 1.8}, order, theta) is None  # none within
    # a gait before the zero-error one costs less than I_d - Θ: e < 0 pushes v back, no settling
    assert L.stopping_gait(1.5, {4: 1.9, 5: 1.2, 6: 1.5, 8: 1.5, 9: 1.5}, order, theta) is None
    assert L.stopping_gait(1.5, {4: 1.9, 5: float("nan"), 6: 1.5, 8: 1.5, 9: 1.5}, order, theta) is None


@pytest.mark.slow
def test_the_slope_is_energy_hungry_and_the_rule_names_a_gait_that_climbs_it_at_the_default_current(
    currents,
):
    """What makes learning stop at one gait: every gait before it in the map v -> p costs more
    than I_d + Θ on the slope, and it costs less than I_d + Θ. I_d from the servo model's physics:
    more than the 19 servos' standby current and than standing on six legs (walking holds the body
    on three and moves), less than one servo stalled at the battery's voltage (V/R: no joint of a
    walking robot is near its stall torque)."""
    I_d, I_a, theta, predicted = currents
    model = SensorParams().current
    standing, _ = run_gait(1, 30.0, 8.0, world="flat")
    assert N_JOINTS * model.standby_current < standing["mean_current_A"] < I_d, (standing, I_d)
    assert I_d < N_JOINTS * model.standby_current + model.supply_voltage / model.resistance, I_d
    assert predicted is not None, (I_d, I_a)
    assert abs(I_a[predicted] - I_d) < theta, (I_d, I_a)
    order = L.learner_map(L.SLOPE)[1]
    assert all(I_a[p] > I_d + theta for p in order[: order.index(predicted)]), (I_d, I_a)
    assert I_a[4] > I_d + theta, (I_d, I_a)  # the tripod: the slope is energy-hungry
    assert order.index(predicted) > 0  # so there is a band before it to learn from


#: how far a gait's 20 s mean current on the slope strays from its whole-run mean within one run
#: (A): the learning error averages over 20 s, so a gait this close to the dead zone's upper edge
#: can read as above it for a window and be passed over (measured: the tetrapod's 20 s means
#: 1.65-1.78 A about its 1.70 A, sd 0.027, with the edge at 1.72 A)
SPREAD = 0.06


def settling_gaits(currents) -> set[int]:
    """The gaits slope learning may settle at: the rule's, and the next one of the map as well when
    the rule's lies within SPREAD of the dead zone's upper edge and the next one within the zone."""
    I_d, I_a, theta, predicted = currents
    order = L.learner_map(L.SLOPE)[1]
    gaits = {predicted}
    later = order[order.index(predicted) + 1 :]
    if I_d + theta - I_a[predicted] < SPREAD and later and abs(I_a[later[0]] - I_d) < theta:
        gaits.add(later[0])
    return gaits


@pytest.fixture(scope="module")
def slope(tmp_path_factory, currents):
    """Experiment 1 from ω_IM just below the top of the band before the predicted gait (the full
    experiment starts from 0, through every band), then experiment 2 from the saved weights."""
    I_d, _, _, predicted = currents
    thresholds, periods = L.learner_map(L.SLOPE)
    before = periods[periods.index(predicted) - 1]
    w_start = thresholds[periods.index(predicted) - 1] - 0.01
    task = dataclasses.replace(L.SLOPE, max_seconds=260.0, settle=20.0, after=0.0, reload_seconds=65.0)
    sets = ((DEFAULT_CURRENT, I_d / L.current_scale()), (W0, [w_start, 0.0]))
    res = L.learn_and_reload((task, tmp_path_factory.mktemp("slope"), sets, 0))
    return task, res, before, w_start


@pytest.mark.slow
def test_on_the_slope_only_the_slope_weight_grows_until_the_predicted_gait_has_zero_error(slope, currents):
    task, res, before, w_start = slope
    predicted = currents[3]
    rec, w = res["rec1"], res["rec1"][WEIGHTS][:, 0]
    assert res["t_converged"] is not None, "learning did not converge"
    thresholds, periods = L.learner_map(task)
    assert w[-1, 0] >= thresholds[periods.index(predicted) - 1] > w_start  # the slope weight grew ...
    assert np.all(np.diff(w[:, 0]) >= -1e-3)
    assert abs(w[-1, 1]) < 0.02 * w[-1, 0]  # ... the gyro's did not
    on = rec[task.sensor][:, 0] > 0.5
    p = rec[PERIOD][:, 0]
    assert set(p[on]) >= {before, predicted}  # stepping through the map ...
    done = rec.time >= res["t_converged"]
    settled = set(p[done & on])
    assert len(settled) == 1 and settled <= settling_gaits(currents), (settled, currents)  # ... to the
    # gait the rule predicts (or, at the dead zone's edge, the next one), and staying there
    assert np.all(rec[ERROR][done & on, 0] == 0.0)


@pytest.mark.slow
def test_the_stored_slope_weights_select_the_learned_gait_at_once(slope, currents):
    task, res, _, _ = slope
    o = L.outcome(task, res["rec1"], res["rec2"], res["t_converged"], res["w1"], res["w2"])
    assert o["learned_period"] in settling_gaits(currents), (o, currents)
    assert o["reload_selects_at_once"], o  # the learned gait from the tick the slope is sensed
    assert o["reload_sensor_on_s"] is not None and o["reload_sensor_on_s"] < 60
    # without further learning: the climb onto the soil, still in the error's 20 s mean for the
    # first 20 s on the slope, is not credited to the slope sensor (eligibility), so the stored
    # weight stays (with the paper's bare rule it moved on every visit)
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
