"""The scenario judges against expectations of their own: every check's name, comparison and
threshold as docs/results.md published them (recorded in tests/reference/scenario_checks.json),
and verdicts on made-up runs whose boundaries are computed here by hand. A judge loosened in
experiments/scenarios/judges.py (a threshold, a comparison, the ticks a share is taken over)
fails here without any physics."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from cpgflow.experiments.closed_loop.paths import FC, FEET, PERIOD, POSE
from cpgflow.experiments.scenarios import SCENARIOS
from cpgflow.experiments.scenarios.model import Run
from cpgflow.experiments.scenarios.paths import PORTS, REFLEX, ROBOT_UD, TARGETS
from cpgflow.robots.worlds import load_world
from cpgflow.runtime import Recording

REFERENCE = json.loads((Path(__file__).parents[1] / "reference" / "scenario_checks.json").read_text("utf-8"))
DT = 1 / 27
SHAPES = {POSE: (4,), REFLEX: (18,), TARGETS: (19,), FEET: (6, 3)}


def made_up_run(name: str, seconds: float | None = None, p: int = 5, **data) -> Run:
    """A run of scenario ``name``: every port the judges read, walking straight along x at
    0.05 m/s with period ``p`` and every foot down, unless ``data`` says otherwise."""
    sc = SCENARIOS[name]
    n = int(round((seconds or sc.seconds) / DT))
    rec = {k: np.zeros((n, 1, *SHAPES.get(k, ()))) for k in PORTS}
    rec[PERIOD] = np.full((n, 1), p, dtype=np.int64)
    rec[POSE][:, 0, 0] = 0.05 * DT * np.arange(n)
    for k in FC:
        rec[k][:] = 5.0
    for k, v in data.items():
        rec[k] = np.asarray(v).reshape(n, 1, *SHAPES.get(k, ()))
    run = Run(sc, 0, Recording(np.arange(n), rec, DT), load_world(sc.world), posture=np.zeros(18))
    run.touching, run.clearance = np.zeros(n, bool), np.full(n, 0.5)
    return run


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_each_judge_checks_what_the_results_page_published(name):
    checks = SCENARIOS[name].judge(made_up_run(name))
    assert [[c.name, c.op, c.threshold] for c in checks] == REFERENCE[name]


def test_every_scenario_has_a_reference():
    assert set(REFERENCE) == set(SCENARIOS)


def _verdicts(run: Run) -> dict[str, bool]:
    return {c.name: c.passed for c in run.scenario.judge(run)}


def test_level_floor_share_of_p5_counts_from_8_s_on():
    """40 s at 27 Hz = 1080 ticks; from 8 s (tick 216) on 864 ticks, of which 95 % = 820.8: 43
    ticks of another period after 8 s pass, 44 fail; any number before 8 s does not count."""
    name, check = "level_floor", "share of p = 5 after settling"
    for off, passed in ((43, True), (44, False)):
        p = np.full(1080, 5)
        p[-off:] = 9
        assert _verdicts(made_up_run(name, **{PERIOD: p}))[check] is passed, off
    p = np.full(1080, 5)
    p[:216] = 9
    assert _verdicts(made_up_run(name, **{PERIOD: p}))[check]


def test_default_needs_p9_and_ten_centimetres_forward():
    name = "default"
    n = int(round(40.0 / DT))
    run = made_up_run(name, p=9)
    v = _verdicts(run)
    assert v["share of p = 9 after settling"]
    # 0.05 m/s over the 30 s after settling: 1.5 m; at 0.003 m/s 0.09 m fails, 0.004 m/s 0.12 m passes
    for speed, passed in ((0.003, False), (0.004, True)):
        pose = np.zeros((n, 4))
        pose[:, 0] = speed * DT * np.arange(n)
        assert _verdicts(made_up_run(name, p=9, **{POSE: pose}))["forward (m)"] is passed, speed
    assert not _verdicts(made_up_run(name, p=5))["share of p = 9 after settling"]


def test_losing_contact_reads_the_chaos_onset_and_when_the_caught_leg_left_the_pit():
    """The trap's pit spans x 0.19-0.35, y -0.214..-0.054 (trap.yaml: centre (0.27, -0.134), 16 cm
    square); R1's foot starts in it. Out of it for good at 60 s passes, at 60.1 s fails, never out
    fails; chaos from 25 s passes, from 25.1 s fails."""
    name = "losing_contact"
    n = int(round(120.0 / DT))

    def feet(out_s: float | None) -> np.ndarray:
        f = np.zeros((n, 6, 3))
        f[:, :, 0] = -1.0  # every other foot far from the pit
        f[:, 0, :2] = (0.27, -0.134)  # R1 over the pit ...
        if out_s is not None:
            f[int(round(out_s / DT)) :, 0, :2] = (0.40, -0.134)  # ... until it is out for good
        return f

    for out_s, passed in ((60.0, True), (60.1, False), (None, False)):
        v = _verdicts(made_up_run(name, **{FEET: feet(out_s)}))
        assert v["caught leg out of the pit for good after (s)"] is passed, out_s
    for onset_s, passed in ((25.0, True), (25.1, False)):
        p = np.full(n, 5)
        p[int(round(onset_s / DT)) : int(round(onset_s / DT)) + 200] = 0
        v = _verdicts(made_up_run(name, **{PERIOD: p, FEET: feet(30.0)}))
        assert v["control off (chaos) after (s)"] is passed, onset_s
        assert v["seconds of chaos"]  # 200 ticks = 7.4 s >= 3 s


def test_upside_down_requires_the_posture_held_exactly():
    name = "upside_down"
    n = int(round(36.0 / DT))
    ud = np.zeros(n)
    ud[int(10 / DT) : int(22 / DT)] = 1.0
    run = made_up_run(name, **{ROBOT_UD: ud})
    assert _verdicts(run)["posture error while upside-down"]
    reflex = np.zeros((n, 18))
    reflex[int(15 / DT), 3] = 1e-6
    assert not _verdicts(made_up_run(name, **{ROBOT_UD: ud, REFLEX: reflex}))[
        "posture error while upside-down"
    ]
    assert _verdicts(run)["seconds upside-down"]  # 12 s held, 8 s needed


def test_default_share_counts_only_after_settling():
    """p = 5 for the first 10 s (the settling time), 9 after: 30 of 30 s count, the verdict passes;
    over all 40 s it would be 75 %."""
    p = np.full(int(round(40.0 / DT)), 9)
    p[: int(round(10.0 / DT))] = 5
    assert _verdicts(made_up_run("default", **{PERIOD: p}))["share of p = 9 after settling"]
