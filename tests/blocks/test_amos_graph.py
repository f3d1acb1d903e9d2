"""The AMOS-WD06 controller as graph files (graphs/amos_wd06.yaml and its subgraphs), run
open-loop: forced periods give the published gaits, raw sensor patterns select the Table 1
periods through the preprocessing, and the command line runs it from recorded inputs."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest

from cpgflow.blocks.motor import CTR, LEGS
from cpgflow.robots.channels import CHANNEL_NAMES
from cpgflow.runtime import Graph
from cpgflow.runtime.cli import main
from cpgflow.runtime.fileformat import InputSpec
from cpgflow.runtime.plugins import graph_dirs

GRAPH_FILES = sorted(graph_dirs()[0].glob("*.yaml"))
AMOS = graph_dirs()[0] / "amos_wd06.yaml"


def test_the_controller_reads_the_20_sensors_and_writes_the_18_motor_commands():
    g = Graph.load(AMOS)
    assert sorted(g.inputs) == sorted(CHANNEL_NAMES)
    assert all(spec.default is not None and spec.doc for spec in g.inputs.values())
    flat = g.validate()
    assert list(flat.outputs) == ["m"] and flat.port_of(flat.outputs["m"]).shape == (18,)
    assert {"pre", "gait", "cpg", "post", "motor", "orient", "reflex"} <= set(flat.clusters)


@pytest.mark.parametrize("path", GRAPH_FILES, ids=[p.stem for p in GRAPH_FILES])
def test_every_graph_file_validates_and_draws(path: Path, tmp_path, capsys):
    assert main(["validate", str(path)]) == 0
    assert main(["draw", str(path), "-o", str(tmp_path / f"{path.stem}.svg")]) == 0
    assert (tmp_path / f"{path.stem}.svg").read_text().lstrip().startswith(("<?xml", "<svg"))


# ---- gaits at forced periods (spec §5) ---------------------------------------------------------


def ctr_commands(p: int, ticks: int = 2500) -> np.ndarray:
    """The CTr motor commands (ticks, 6) of legs R1..L3, the period forced to p, no robot."""
    g = Graph.load(AMOS)
    g.set_param("gait.selector.force", p)
    return g.build().run(ticks)["reflex.m"][:, 0, CTR]


def lag(ctr: np.ndarray, leg: str, ref: str, T: int) -> float:
    """How far leg runs behind ref, in cycles: the d that best gives leg(t) = ref(t − d), / T."""
    a, b = ctr[:, LEGS.index(leg)], ctr[:, LEGS.index(ref)]
    err = [np.sum((a[-T:] - b[len(b) - T - d : len(b) - d]) ** 2) for d in range(T)]
    return int(np.argmin(err)) / T


def cycles_apart(a: float, b: float) -> float:
    return abs((a - b + 0.5) % 1.0 - 0.5)


#: spec §5: the lags τ/T between neighbouring legs of a side and τ_L/T between the sides
PUBLISHED = {4: (0.5, 0.5), 5: (0.33, 0.64), 9: (0.11, 0.53)}


@functools.cache
def gait(p: int) -> tuple[int, np.ndarray, dict[str, float]]:
    """T, the CTr commands and each leg's lag behind R3, once the gait has locked."""
    T = p * (2 * p + 1)
    ctr = ctr_commands(p)
    tail = ctr[-2 * T :]
    assert np.allclose(tail[T:], tail[:T], atol=1e-9), f"p = {p}: not periodic with T = {T}"
    shorter = [k for k in range(1, T) if T % k == 0 and np.allclose(tail[k:], tail[:-k], atol=1e-6)]
    assert not shorter, f"p = {p}: period {shorter[0]} < T = {T}"
    return T, ctr, {leg: lag(ctr, leg, "R3", T) for leg in LEGS}


@pytest.mark.parametrize("p", sorted(PUBLISHED))
def test_neighbouring_legs_and_the_two_sides_lag_as_published(p):
    T, ctr, _ = gait(p)
    tau, tau_L = PUBLISHED[p]
    for front, hind in (("R2", "R3"), ("R1", "R2"), ("L2", "L3"), ("L1", "L2")):
        assert cycles_apart(lag(ctr, front, hind, T), tau) < 0.05, (front, hind)
    for left, right in zip(("L1", "L2", "L3"), ("R1", "R2", "R3")):
        assert cycles_apart(lag(ctr, left, right, T), tau_L) < 0.05, (left, right)


def test_p4_is_a_tripod():
    _, _, lags = gait(4)
    for leg in ("R1", "L2"):
        assert cycles_apart(lags[leg], 0.0) < 0.05, leg  # in phase with R3
    for leg in ("R2", "L1", "L3"):
        assert cycles_apart(lags[leg], 0.5) < 0.05, leg  # in antiphase


def test_p5_is_a_tetrapod():
    _, _, lags = gait(5)
    # three diagonal pairs, each stepping together, a third of a cycle after each other
    pairs = (("R3", "L2"), ("R2", "L1"), ("R1", "L3"))
    for a, b in pairs:
        assert cycles_apart(lags[a], lags[b]) < 0.05, (a, b)
    phases = sorted(lags[a] for a, _ in pairs)
    assert all(cycles_apart(y - x, 1 / 3) < 0.05 for x, y in zip(phases, phases[1:]))


def test_p9_is_a_back_to_front_wave_with_the_sides_in_antiphase():
    _, _, lags = gait(9)
    for side in "RL":
        hind, middle, front = (lags[f"{side}{k}"] for k in (3, 2, 1))
        assert 0 < (middle - hind) % 1 < 0.2 and 0 < (front - middle) % 1 < 0.2, side  # hind leg first
    assert cycles_apart(lags["L3"], 0.5) < 0.05


def test_resting_p1_holds_every_leg_still_and_down():
    ctr = ctr_commands(1, 600)
    assert np.ptp(ctr[-300:], axis=0).max() == 0.0
    assert ctr[-1].max() < -0.95  # CTr command −1 = leg down


def test_period_is_forced_from_the_command_line(tmp_path, capsys):
    out = tmp_path / "p5.npz"
    args = ["--ticks", "50", "--set", "gait.selector.force=5", "--record", str(out), "-q"]
    assert main(["run", str(AMOS), *args]) == 0
    with np.load(out) as rec:
        assert (rec["gait.p"] == 5).all()


def test_forced_selector_ignores_its_stimuli_in_both_modes(mode):
    g = Graph()
    g.inputs["light"] = InputSpec(dtype="float64")
    g.add("sel", "PeriodSelector", {"force": 6}, inputs={"light": "inputs.light"})
    g.probe("sel.p")
    batch = 1 if mode == "single" else 3
    rec = g.build(batch=batch, mode=mode).run(5, inputs={"light": np.ones(5)})
    assert rec["sel.p"].shape == (5, batch) and (rec["sel.p"] == 6).all()


# ---- period selection from raw sensor patterns (spec §6, §7) ---------------------------------

#: raw sensor values held for the whole run (the rest at the graph's defaults: a robot standing
#: on level floor in the dark) -> the period Table 1 gives
PATTERNS = {
    "level floor": ({}, 5),
    "nothing specific: a gentle incline, neither level nor slope": ({"IM": 0.075}, 9),
    "strong light": ({"LDR1": 0.9, "LDR2": 0.85}, 1),
    "light on the left": ({"LDR1": 0.5}, 4),
    "upward slope": ({"IM": 0.2}, 8),
    "downward slope": ({"IM": -0.2}, 6),
    "predator: auditory-wind": ({"AW": 1.0}, 4),
    "predator: something close behind": ({"IR7": 0.8}, 4),
    "rough: three feet in holes": ({"FC2": 0.0, "FC4": 0.0, "FC6": 0.0}, 8),
    "rough: shaking body": ({"GR": 1.0}, 8),
    "losing ground contact: one foot finds no ground": ({"FC1": 0.0}, 0),
    "upside-down: the period is kept": ({"UD": 1.0}, 9),
    "strong light and a predator: the predator wins": ({"LDR1": 0.9, "AW": 1.0}, 4),
}


@pytest.fixture(scope="module")
def patterns_run():
    g = Graph.load(AMOS)
    ticks, batch = 300, len(PATTERNS)
    inputs = {}
    for name, spec in g.inputs.items():
        arr = np.full((ticks, batch), float(spec.default))
        for b, (raw, _) in enumerate(PATTERNS.values()):
            arr[:, b] = raw.get(name, arr[:, b])
        inputs[name] = arr
    return g.build(batch=batch).run(ticks, inputs=inputs)


@pytest.mark.parametrize("name", PATTERNS)
def test_selector_picks_the_table_1_period_from_raw_sensors(patterns_run, name):
    b = list(PATTERNS).index(name)
    assert patterns_run["gait.p"][-1, b] == PATTERNS[name][1]


def test_the_predator_escape_outlasts_the_attack():
    aw = np.zeros(600)
    aw[50:104] = 1.0  # a 2 s attack
    p = Graph.load(AMOS).build().run(600, inputs={"AW": aw})["gait.p"][:, 0]
    assert (p[60:104] == 4).all()  # tripod escape at once
    back = 104 + np.argmax(p[104:] != 4)
    assert 6.5 < (back - 104) * 0.037 < 9.5 and p[back] == 5  # 8 s later: level floor again


def test_the_light_detector_waits_for_the_light_not_for_the_ldrs_noise():
    """A lamp a little too far away (27 lx against the 30 lx switch-on) under the closed loop's
    sensor noise (1 lx std) is not light; 32 lx is. The sensor interface maps 0-500 lx onto 0..1."""
    ticks, lx = 2000, np.array([27.0, 32.0])
    noise = np.random.default_rng(3).normal(0.0, 1.0, (ticks, 2))
    ldr = (lx + noise) / 500.0
    dark = np.zeros((ticks, 2))
    p = Graph.load(AMOS).build(batch=2).run(ticks, inputs={"LDR1": ldr, "LDR2": dark})["gait.p"]
    assert (p[:, 0] != 4).all() and p[-1, 1] == 4


def test_rough_ground_is_read_from_a_level_body_not_from_a_slope_left_behind():
    """Two legs of one side hang (uneven contact) on a body pitched nose down 0.2 rad, then the
    body levels and every foot stands. The stance windows still hold the hanging legs when the
    body reads as level (uneven 0.3, inside the threshold's hysteresis band): that is the slope's,
    not rough ground (parcours: the down slope's foot). The same hanging on a level body is."""
    ticks, half = 1200, 600
    im = np.zeros((ticks, 2))
    im[:half, 0] = -0.2  # instance 0 pitched, then level; instance 1 level throughout
    fc = {f"FC{k}": np.ones((ticks, 2)) for k in range(1, 7)}
    for k in (1, 2):  # R1 and R2 find no ground, then do
        fc[f"FC{k}"][:half] = 0.0
    quiet = {k: np.zeros((ticks, 2)) for k in ("GR", "LDR1", "LDR2", "IR7", "AW", "UD")}
    pre = Graph.load(graph_dirs()[0] / "preprocessing.yaml")
    sim = pre.build(batch=2, probes=["stance.uneven", "level_body.y"])
    out = sim.run(ticks, inputs={"IM": im, **fc, **quiet})
    leveled = half + int(np.argmax(out["level_body.y"][half:, 0] > 0.5))
    assert leveled > half and 0.2 < out["stance.uneven"][leveled, 0] < 0.4  # the windows still remember
    assert out["rough.y"][:, 0].max() == 0.0
    assert (out["rough.y"][:half, 1] > 0.5).mean() > 0.8 and out["losing_contact.y"].max() == 0.0


def test_upside_down_holds_the_protective_posture(patterns_run):
    b = list(PATTERNS).index("upside-down: the period is kept")
    posture = np.tile([0.0, 1.0, -1.0], 6)
    np.testing.assert_array_equal(patterns_run["reflex.m"][5:, b], np.broadcast_to(posture, (295, 18)))
    walking = list(PATTERNS).index("level floor")
    assert np.ptp(patterns_run["reflex.m"][-100:, walking, CTR]) > 1.0


# ---- open-loop runs from recorded sensor signals --------------------------------------------


def test_open_loop_run_from_an_input_file_records_the_motor_commands(tmp_path, capsys):
    ticks = 500
    light = np.where(np.arange(ticks) >= 200, 0.9, 0.0)  # a strong lamp at tick 200 (smoothed: 20 ticks)
    sensors = tmp_path / "sensors.npz"
    np.savez(sensors, LDR1=light, LDR2=light, FC1=np.ones(ticks))
    out = tmp_path / "out.npz"
    args = ["--input", str(sensors), "--record", str(out), "-q"]
    assert main(["run", str(AMOS), "--ticks", str(ticks), *args]) == 0
    with np.load(out) as rec:
        m, p = rec["reflex.m"], rec["gait.p"][:, 0]
        assert m.shape == (ticks, 1, 18)
        assert p[199] == 5 and p[-1] == 1  # level floor, then resting
        assert np.ptp(m[150:200, 0, CTR]) > 1.0 and np.ptp(m[-50:, 0], axis=0).max() == 0.0

    # one recorded column per batch instance: (ticks, batch)
    np.savez(sensors, IM=np.stack([np.zeros(ticks), np.full(ticks, 0.2)], axis=1))
    assert main(["run", str(AMOS), "--ticks", "100", "--batch", "2", *args]) == 0
    with np.load(out) as rec:
        assert rec["reflex.m"].shape == (100, 2, 18)
        assert rec["gait.p"][-1].tolist() == [5, 8]


def test_learning_variant_learns_the_slope_weight_only():
    g = Graph.load(graph_dirs()[0] / "amos_wd06_learning.yaml")
    g.set_param("gait.error.I_d", 0.1)  # 2 A, in the current sensor's units (20 A full scale)
    ticks = 1200
    rec = g.build().run(ticks, inputs={"IM": np.full(ticks, 0.2), "I": np.full(ticks, 5.0)})
    w, p = rec["gait.learner.w"][:, 0], rec["gait.p"][:, 0]
    eligibility = g.find_block("gait.learner").params["eligibility"]
    assert np.all(w[:eligibility, 0] == 0.0)  # the slope sensor not yet on for a whole window
    assert w[-1, 0] > 0.3 and w[-1, 1] == 0.0  # then ω_IM grows, ω_GR (no gyro signal) not
    assert p[0] == 4 and np.all(np.diff(p) >= 0) and p[-1] > 5  # v walks up the map v -> p
