"""The selector, the detectors and the chaos control against values written out here by hand:
Table 1 of the paper (Steingrube et al. 2010, copied from its LaTeX source), the default priority
as spec §7 and the selector's docstring give it, and the comparison at each threshold (a level
exactly at the threshold is not above it). None of the expected values is read from the
implementation's own tables."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from cpgflow.experiments.fig2 import periodic
from cpgflow.runtime import Graph

#: Table 1 of the paper: stimulus -> period (0: "chaos"; None: "p = 4, 5, 6, 8 or 9", the one in use)
PAPER_TABLE_1 = {
    "level_floor": 5,  # Level floor: tetrapod gait
    "up_slope": 8,  # Upward slope: fast wave gait
    "rough": 8,  # Rough terrain (hole areas): fast wave gait
    "losing_contact": 0,  # Losing ground contact: chaos, self-untrapping
    "down_slope": 6,  # Downward slope: transition or mixture gait
    "light": 4,  # Light stimuli: tripod gait and orienting toward stimuli
    "strong_light": 1,  # Strong light stimuli: resting
    "upside_down": None,  # Turned upside-down: standing upside-down, the gait in use
    "predator": 4,  # Attack of a predator: tripod gait (escape behaviour)
}
PAPER_DEFAULT = 9  # Default (no specific input): slow wave gait
#: spec §7: upside-down > losing ground contact > predator > strong light > light > slopes >
#: rough terrain > level floor; the project ranks rough terrain between the two slopes (the
#: selector's docstring gives the reason: a foot in a hole tips the body nose down)
PRIORITY_BY_HAND = (
    "upside_down",
    "losing_contact",
    "predator",
    "strong_light",
    "light",
    "up_slope",
    "rough",
    "down_slope",
    "level_floor",
)
#: the selector's input ports, in the order gait_selection.yaml declares them
STIMULI = (
    "upside_down",
    "losing_contact",
    "predator",
    "strong_light",
    "light",
    "up_slope",
    "down_slope",
    "rough",
    "level_floor",
)


def selector_run(rows: list[dict[str, float]], **params) -> np.ndarray:
    """p of a PeriodSelector (shipped defaults unless ``params``), one row of inputs a tick."""
    g = Graph()
    for s in STIMULI:
        g.add_input(s, default=0.0)
    g.add("sel", "PeriodSelector", params, inputs={s: f"inputs.{s}" for s in STIMULI})
    g.probe("sel.p")
    inputs = {s: np.array([r.get(s, 0.0) for r in rows] + [0.0]) for s in STIMULI}
    return g.build().run(len(rows) + 1, inputs=inputs)["sel.p"][:, 0]


def shipped_selector_p(rows: list[dict[str, float]]) -> np.ndarray:
    g = Graph.load("gait_selection.yaml")
    g.probe("selector.p")
    inputs = {s: np.array([r.get(s, 0.0) for r in rows] + [0.0]) for s in STIMULI}
    return g.build().run(len(rows) + 1, inputs=inputs)["selector.p"][:, 0]


@pytest.mark.parametrize("stimulus", list(PAPER_TABLE_1))
def test_each_stimulus_alone_selects_its_table_1_period(stimulus):
    """The shipped selector, first sensing level floor (p = 5), then only ``stimulus``."""
    p = shipped_selector_p([{"level_floor": 1.0}] * 3 + [{stimulus: 1.0}] * 3)
    assert p[0] == PAPER_DEFAULT  # the default gait until the first decision
    assert p[1:4].tolist() == [5, 5, 5]
    expected = 5 if PAPER_TABLE_1[stimulus] is None else PAPER_TABLE_1[stimulus]
    assert p[4:7].tolist() == [expected] * 3, stimulus


def test_no_stimulus_is_the_default_slow_wave():
    assert shipped_selector_p([{}] * 3).tolist() == [PAPER_DEFAULT] * 4
    assert shipped_selector_p([{"light": 1.0}, {}]).tolist() == [PAPER_DEFAULT, 4, PAPER_DEFAULT]


def test_upside_down_keeps_whichever_gait_is_in_use():
    for before, period in (("light", 4), ("up_slope", 8), ("down_slope", 6), ("level_floor", 5)):
        p = shipped_selector_p([{before: 1.0}] * 2 + [{"upside_down": 1.0, before: 0.0}] * 3)
        assert p[1:6].tolist() == [period] * 5, before


@pytest.mark.parametrize("high, low", list(itertools.combinations(PRIORITY_BY_HAND, 2)))
def test_of_two_stimuli_the_higher_ranked_one_decides(high, low):
    """Every pair, both sensed at once after level floor: the period of the one ranked higher."""
    p = shipped_selector_p([{"level_floor": 1.0}] * 2 + [{high: 1.0, low: 1.0}] * 2)
    expected = 5 if PAPER_TABLE_1[high] is None else PAPER_TABLE_1[high]
    assert p[3:5].tolist() == [expected] * 2, (high, low)


def test_the_default_priority_is_the_documented_order():
    """Two stimuli of the same period (up_slope and rough: 8) swapped give the same periods for
    every combination: only the parameter tells them apart."""
    g = Graph.load("gait_selection.yaml")
    assert tuple(g.validate().blocks["selector"].block.priority) == PRIORITY_BY_HAND


def test_a_stimulus_is_active_only_strictly_above_its_threshold():
    """Threshold 0.5 [D]: an input of exactly 0.5 is not a stimulus, 0.5 + 1 ulp is."""
    above = np.nextafter(0.5, 1.0)
    for stimulus in ("light", "predator", "losing_contact"):
        p = shipped_selector_p([{stimulus: 0.5}, {stimulus: above}])
        assert p.tolist() == [PAPER_DEFAULT, PAPER_DEFAULT, PAPER_TABLE_1[stimulus]], stimulus
    # a threshold of its own: 0.2 exactly is not above 0.2
    p = selector_run([{"light": 0.2}, {"light": 0.25}], thresholds={"light": 0.2})
    assert p.tolist() == [PAPER_DEFAULT, PAPER_DEFAULT, 4]


def test_an_overridden_period_and_priority_are_used():
    p = selector_run([{"light": 1.0, "predator": 1.0}], periods={"light": 6}, priority=["light", "predator"])
    assert p.tolist() == [PAPER_DEFAULT, 6]
    p = selector_run([{"rough": 1.0}, {"up_slope": 1.0}], priority=["light"], default_period=5, p0=8)
    assert p.tolist() == [8, 5, 5]  # stimuli left out of the priority are ignored


# ----- detectors and the reflex at their thresholds -------------------------------------------
def block_run(type_: str, params: dict, inputs: dict[str, list[float]], out: str) -> list:
    g = Graph()
    for name in inputs:
        g.add_input(name, default=0.0)
    g.add("b", type_, params, inputs={name: f"inputs.{name}" for name in inputs})
    g.probe(f"b.{out}")
    n = len(next(iter(inputs.values())))
    rec = g.build().run(n, inputs={k: np.asarray(v, dtype=float) for k, v in inputs.items()})
    return rec[f"b.{out}"][:, 0].tolist()


def test_threshold_detector_switches_strictly_beyond_its_levels():
    """threshold 0.6, release 0.2: on once x > 0.6, held while x > 0.2, so off at 0.2 itself;
    y follows x one tick late."""
    x = [0.6, 0.7, 0.6, 0.2, 0.1, 0.6, 0.61]
    y = block_run("ThresholdDetector", {"threshold": 0.6, "release": 0.2}, {"x": x}, "y")
    assert y == [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    x = [0.3, 0.2, 0.1, 0.2, 0.5, 0.8, 0.9]  # below 0.2 on, above 0.8 off
    y = block_run(
        "ThresholdDetector", {"threshold": 0.2, "release": 0.8, "direction": "below"}, {"x": x}, "y"
    )
    assert y == [0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0]


def test_reflex_holds_the_posture_only_strictly_above_its_threshold():
    m = [[0.1] * 18] * 3
    g = Graph()
    g.add_input("UD", default=0.0)
    g.add_input("m", shape=[18], default=0.0)
    g.add("r", "UpsideDownReflex", {}, inputs={"UD": "inputs.UD", "m": "inputs.m"})
    g.probe("r.m")
    threshold = g.validate().blocks["r"].block.threshold
    ud = np.array([threshold, np.nextafter(threshold, 2.0), 0.0])
    out = g.build().run(3, inputs={"UD": ud, "m": np.array(m)})["r.m"][:, 0]
    assert np.array_equal(out[0], np.full(18, 0.1)) and np.array_equal(out[2], np.full(18, 0.1))
    assert not np.allclose(out[1], 0.1)


# ----- the periodicity test of Fig. 2C: ‖x(t) − x(t − d)‖₂ < tol ---------------------------------
def test_periodic_compares_the_euclidean_distance_with_tol():
    """Orbits of period 2 whose two points lie 0.5e-3, 1.5e-3 and 0.02 apart, tol = 1e-3: only the
    first is periodic (0.02 < √1e-3 = 0.0316 would pass a tolerance used unsquared)."""
    gaps = np.array([0.5e-3, 1.5e-3, 0.02, 0.0])
    t = np.arange(40)[:, None]
    x1 = 0.4 + gaps * 0.6 * (t % 2)
    x2 = 0.3 + gaps * 0.8 * (t % 2)  # ‖(0.6, 0.8)·gap‖ = gap
    assert periodic(x1, x2, 1, 30, 1e-3).tolist() == [True, False, False, True]
    assert periodic(x1, x2, 2, 30, 1e-3).tolist() == [True, True, True, True]
