"""The neural modules of the controller against their equations in spec §2–§7, one block at a
time, each driven through a small graph; and every block bit-identical in both execution modes."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from cpgflow.blocks.motor import JOINT_NAMES, LEGS
from cpgflow.blocks.selector import PRIORITY, TABLE_1
from cpgflow.runtime import Graph, ParameterError
from cpgflow.runtime.fileformat import InputSpec

DTYPES = {"f": "float64", "i": "int64", "b": "bool"}
#: the motor neurons' outputs, the delay line's inputs
MOTOR_COMMANDS = ("TC_L", "TC_R", "CTr", "FTi_middle", "FTi_outer")


def run_block(type_name, params=None, inputs=None, ticks=None, batch=1, mode=None):
    """Drive one block from graph inputs named after its ports; return {output: recording}.

    Each input is an array of shape (ticks, *shape) or (ticks, batch, *shape); with batch 1 the
    recordings lose their batch axis.
    """
    inputs = {k: np.asarray(v) for k, v in (inputs or {}).items()}
    ticks = ticks or len(next(iter(inputs.values())))
    g = Graph()
    for port, arr in inputs.items():
        g.inputs[port] = InputSpec(dtype=DTYPES[arr.dtype.kind], shape=list(arr.shape[1 + (batch > 1) :]))
    g.add("b", type_name, params or {}, inputs={port: f"inputs.{port}" for port in inputs})
    block = g.validate().blocks["b"].block
    g.probe(*(f"b.{p.name}" for p in block.output_ports()))
    rec = g.build(batch=batch, mode=mode).run(ticks, inputs=inputs)
    return {
        p.name: rec[f"b.{p.name}"] if batch > 1 else rec[f"b.{p.name}"][:, 0] for p in block.output_ports()
    }


def controlled_orbit(p, ticks, lam=0.05):
    """x1, x2 of the chaos CPG controlled to period p from x = (0, 0) (spec §1), as plain numpy:
    the post-processing tests must not depend on the CPG block."""
    theta, w = np.array([-3.4, 3.8]), np.array([[-22.0, 5.9], [-6.6, 0.0]])
    x, x_ref, mu, n, out = np.zeros(2), np.zeros(2), -1.0, 0, np.empty((ticks, 2))
    for t in range(ticks):
        out[t] = x
        if n == p:
            d = x - x_ref
            x = 1.0 / (1.0 + np.exp(-(theta + w @ x + mu * w @ d)))
            mu, n, x_ref = mu + lam * (d @ d) / p, 0, x.copy()
        else:
            x, n = 1.0 / (1.0 + np.exp(-(theta + w @ x))), n + 1
    return out[:, 0], out[:, 1]


def minimal_period(x, atol=1e-9):
    return next(k for k in range(1, len(x) // 2) if np.allclose(x[k:], x[:-k], atol=atol))


# ---- §6 preprocessing ------------------------------------------------------------------------


def test_sensor_scale_maps_the_raw_range_linearly_and_clips():
    raw = np.array([0.0, 255.75, 511.5, 1023.0, -50.0, 2000.0])
    y = run_block("SensorScale", {"in_range": [0, 1023], "out_range": [-1, 1]}, {"x": raw})["y"]
    np.testing.assert_allclose(y, [-1.0, -0.5, 0.0, 1.0, -1.0, 1.0])
    inverted = run_block("SensorScale", {"in_range": [1023, 0]}, {"x": raw})["y"]
    np.testing.assert_allclose(inverted, [1.0, 0.75, 0.5, 0.0, 1.0, 0.0])


def test_foot_contact_neuron_follows_its_equation_and_has_hysteresis():
    rng = np.random.default_rng(1)
    s = rng.uniform(-1, 1, 50)
    y = run_block("HysteresisNeuron", {}, {"s": s})["y"]
    np.testing.assert_array_equal(y[1:], np.tanh(5.0 * s[:-1] + 2.0 * y[:-1]))

    # a slow sweep up and back down: it switches on at a higher s than it switches off
    sweep = np.r_[np.linspace(-1, 1, 400), np.linspace(1, -1, 400)]
    y = run_block("HysteresisNeuron", {}, {"s": sweep})["y"]
    on = sweep[np.argmax(y[1:400] > 0)]
    off = sweep[400 + np.argmax(y[401:] < 0)]
    assert on > 0.1 and off < -0.1  # the fold points of y = tanh(5s + 2y) lie at s = ±0.107


def test_low_pass_neuron_is_a_unit_gain_leaky_integrator():
    y = run_block("LowPassNeuron", {"w_self": 0.8}, {"x": np.ones(30)})["y"]
    np.testing.assert_allclose(y, 1.0 - 0.8 ** np.arange(30))
    # rectified: the envelope of a signal that flips sign every tick
    y = run_block("LowPassNeuron", {"w_self": 0.8, "rectify": True}, {"x": np.resize([1.0, -1.0], 60)})["y"]
    assert y[-1] == pytest.approx(1.0, abs=1e-4)


def test_threshold_detector_switches_on_and_off_at_its_two_thresholds():
    x = np.array([0.0, 0.5, 0.7, 0.5, 0.45, 0.3, 0.5, 0.65])
    y = run_block("ThresholdDetector", {"threshold": 0.6, "release": 0.4}, {"x": x})["y"]
    np.testing.assert_array_equal(y, [0, 0, 0, 1, 1, 1, 0, 0])  # one tick behind x
    below = {"threshold": 0.4, "release": 0.6, "direction": "below", "as_bool": True}
    y = run_block("ThresholdDetector", below, {"x": 1.0 - x})["y"]
    assert y.dtype == bool
    np.testing.assert_array_equal(y, [0, 0, 0, 1, 1, 1, 0, 0])
    with pytest.raises(ParameterError, match="inactive side"):
        Graph().add("d", "ThresholdDetector", {"threshold": 0.4, "release": 0.6})


def _stance_contact(ctr, contact, w=0.9, grade=None):
    """StanceContact driven by CTr commands (ticks, 6) and contacts (ticks, 6) of the legs R1..L3,
    and the body's pitch (ticks,) when given."""
    m = np.zeros((len(ctr), 18))
    m[:, 1::3] = ctr
    inputs = {"m": m, **{leg: contact[:, k] for k, leg in enumerate(LEGS)}}
    if grade is not None:
        inputs["grade"] = grade
    return run_block("StanceContact", {"w_self": w, "s_min": 0.1}, inputs)


def test_stance_contact_counts_only_the_stance_the_cpg_commands():
    ticks = 570  # ends with the last tick of a stance
    ctr = np.where(np.arange(ticks)[:, None] % 60 < 30, -1.0, 0.5) * np.ones((1, 6))  # 30 ticks of stance
    on = np.ones((ticks, 6))
    landing = np.where(np.arange(ticks)[:, None] % 60 < 8, -1.0, 1.0) * on  # each foot lands 8 ticks late
    out = _stance_contact(ctr, landing)
    assert np.abs(out["lost"][-1]).max() < 1e-12  # within the grace: walking, not lost contact
    on = np.ones((ticks, 6))
    off_in_swing = np.where(ctr < -0.5, 1.0, -1.0)  # lifted in every swing: walking, no lost contact
    out = _stance_contact(ctr, off_in_swing)
    assert np.abs(out["lost"][-1]).max() < 1e-12 and abs(out["single"][-1]) < 1e-12
    hanging = on.copy()
    hanging[:, 0] = -1.0  # R1's foot hangs in a hole: no ground in its stance
    out = _stance_contact(ctr, hanging)
    np.testing.assert_allclose(out["lost"][-1], [1, 0, 0, 0, 0, 0], atol=1e-9)
    assert out["single"][-1] == pytest.approx(1.0)  # one leg alone without ground
    assert out["uneven"][-1] == pytest.approx(1.0)  # R1 against L1
    pair = on.copy()
    pair[:, [1, 4]] = -1.0  # both middle legs in the air: the foot of a slope under a stiff body
    out = _stance_contact(ctr, pair)
    assert abs(out["single"][-1]) < 1e-9 and abs(out["uneven"][-1]) < 1e-9
    rocking = on.copy()
    rocking[::4, [0, 5]] = -1.0  # a body on its corner legs rocks on the diagonal R1-L3: no rough ground
    out = _stance_contact(ctr, rocking)
    assert 0.2 < out["lost"][-1, 0] < 0.3 and abs(out["uneven"][-1]) < 1e-9
    straddling = on.copy()
    straddling[:, [2, 3]] = -1.0  # R3 and L1 in dips for the whole window: longer than a rocking body's
    assert _stance_contact(ctr, straddling)["uneven"][-1] == pytest.approx(2 * (1.0 - 0.4))
    rough = on.copy()
    rough[:, [0, 2]] = -1.0  # the right front and hind feet find no ground, the left ones do
    assert _stance_contact(ctr, rough)["uneven"][-1] == pytest.approx(2.0)
    held_up = ctr.copy()
    held_up[:, 0] = 0.5  # a leg never told to stand counts for nothing, whatever its foot reads
    out = _stance_contact(held_up, hanging)
    assert abs(out["lost"][-1, 0]) < 1e-12


def test_stance_contact_leaves_a_hanging_leg_to_the_grade_at_a_crest():
    ticks = 570
    ctr = np.where(np.arange(ticks)[:, None] % 60 < 30, -1.0, 0.5) * np.ones((1, 6))
    on = np.ones((ticks, 6))

    def single(hang, pitch, also=None):
        contact = on.copy()
        contact[:, hang] = -1.0  # this foot hangs: no ground in its stance
        if also is not None:
            contact[::2, also] = -1.0  # another foot finds the ground half the time
        return _stance_contact(ctr, contact, grade=np.full(ticks, pitch))["single"][-1]

    r1, r3, r2 = 0, 2, 1  # R1 front, R2 middle, R3 hind
    assert single(r1, 0.0) == pytest.approx(1.0)  # level: a front foot in a hole
    assert single(r1, -0.07) == pytest.approx(1.0)  # the nose tipped down into it: still a hole
    assert single(r1, 0.065) == 0.0  # nose up: the ground falls away past a crest ahead
    assert single(r3, 0.065) == pytest.approx(1.0)  # ... which lifts no hind leg
    assert single(r3, -0.15) == 0.0  # nose down: a crest behind lifts a hind leg
    assert single(r2, 0.15) == pytest.approx(1.0)  # never a middle leg
    assert single(r2, -0.15) == pytest.approx(1.0)
    # the front leg the grade explains still counts against the others: a hind leg hanging half
    # the time is not alone without ground while the front one hangs more
    assert single(r1, 0.065, also=r3) == 0.0
    assert single(r3, 0.065, also=r1) == pytest.approx(0.5, abs=0.05)  # the hind leg hangs most


def test_minimal_recurrent_controller_pair_follows_its_equations():
    rng = np.random.default_rng(2)
    x_L, x_R = rng.uniform(-1, 1, (2, 40))
    out = run_block("MinimalRecurrentController", {}, {"x_L": x_L, "x_R": x_R})
    y_L, y_R = out["y_L"], out["y_R"]
    np.testing.assert_array_equal(y_L[1:], np.tanh(4.7 * x_L[:-1] + 2.4 * y_L[:-1] - 3.5 * y_R[:-1]))
    np.testing.assert_array_equal(y_R[1:], np.tanh(4.7 * x_R[:-1] + 2.4 * y_R[:-1] - 3.5 * y_L[:-1]))

    # an obstacle on the left: only the left neuron detects it, and holds it a few ticks after
    x_L = np.r_[-np.ones(5), np.ones(5), -np.ones(10)]
    out = run_block("MinimalRecurrentController", {}, {"x_L": x_L, "x_R": -np.ones(20)})
    assert (out["y_L"][6:11] > 0.5).all() and (out["y_R"] < 0).all()
    assert out["y_L"][12] > 0 and out["y_L"][-1] < -0.9
    # a stimulus a little left of centre: the left neuron wins, the right one is inhibited
    out = run_block("MinimalRecurrentController", {}, {"x_L": np.full(20, 0.5), "x_R": np.full(20, 0.4)})
    assert out["y_L"][-1] > 0.99 and out["y_R"][-1] < -0.99


# ---- §7 period selection ---------------------------------------------------------------------


def run_selector(stimuli, params=None):
    """stimuli: one dict {stimulus: value} per tick; returns p per tick."""
    data = {name: np.array([tick.get(name, 0.0) for tick in stimuli]) for name in TABLE_1}
    return run_block("PeriodSelector", params, data)["p"]


@pytest.mark.parametrize("stimulus,period", [(s, p) for s, p in TABLE_1.items() if p is not None])
def test_selector_picks_the_table_1_period_of_each_stimulus(stimulus, period):
    p = run_selector([{}] * 3 + [{stimulus: 1.0}] * 3)
    assert p.dtype == np.int64
    np.testing.assert_array_equal(p, [9, 9, 9, 9, period, period])  # default 9, then one tick late


def test_selector_keeps_the_period_while_upside_down():
    ticks = (
        [{"light": 1}] * 3
        + [{"light": 1, "upside_down": 1}] * 3
        + [{"upside_down": 1, "rough": 1}] * 3
        + [{"rough": 1}] * 3
    )
    np.testing.assert_array_equal(run_selector(ticks), [9] + [4] * 8 + [4, 8, 8])


@pytest.mark.parametrize("high,low", [(a, b) for a, b in itertools.combinations(PRIORITY[1:], 2)])
def test_selector_respects_the_priority_of_simultaneous_stimuli(high, low):
    assert run_selector([{high: 1.0, low: 1.0}] * 2)[-1] == TABLE_1[high]


def test_selector_priority_and_thresholds_are_parameters():
    params = {"priority": ["light", "predator"], "thresholds": {"light": 0.8}, "periods": {"predator": 5}}
    p = run_selector(
        [{"predator": 1, "light": 0.7}, {"predator": 1, "light": 0.9}, {"strong_light": 1}, {}], params
    )
    np.testing.assert_array_equal(p, [9, 5, 4, 9])  # strong light is not in this priority list
    with pytest.raises(ParameterError, match="unknown stimuli"):
        Graph().add("s", "PeriodSelector", {"priority": ["light", "lava"]})


def test_selector_changes_p_only_when_its_decision_changes():
    ticks = [{}] * 5 + [{"level_floor": 1}] * 10 + [{"level_floor": 1, "up_slope": 0.9}] * 10 + [{}] * 5
    p = run_selector(ticks)
    assert np.flatnonzero(np.diff(p)).tolist() == [5, 15, 25]  # one tick after each change of stimulus


# ---- §2 CPG post-processing ------------------------------------------------------------------


def postprocessing_graph():
    """CPG state x1, x2 and period p (graph inputs) -> hysteresis neurons -> integrators."""
    g = Graph()
    for name, dtype in (("x1", "float64"), ("x2", "float64"), ("p", "int64")):
        g.inputs[name] = InputSpec(dtype=dtype)
    g.add("hyst", "PostHysteresis", inputs={"x1": "inputs.x1", "x2": "inputs.x2", "p": "inputs.p"})
    g.add("integ", "PostIntegrator", inputs={"a1": "hyst.a1", "a2": "hyst.a2", "p": "inputs.p"})
    return g


def run_postprocessing(x1, x2, p):
    g = postprocessing_graph()
    g.probe("integ.o1", "integ.o2")
    sim = g.build()
    rec = sim.run(len(x1), inputs={"x1": x1, "x2": x2, "p": p})
    return rec["integ.o1"][:, 0], rec["integ.o2"][:, 0], sim


@pytest.mark.parametrize("p", [4, 5, 6, 8, 9])
def test_postprocessing_makes_two_sawtooth_waves_of_period_p_2p_plus_1(p):
    n, T = 2 * p + 1, p * (2 * p + 1)
    x1, x2 = controlled_orbit(p, 2000 + 3 * T)
    o1, o2, _ = run_postprocessing(x1, x2, np.full(len(x1), p))
    o1, o2 = o1[2000:], o2[2000:]
    assert minimal_period(o1) == T and minimal_period(o2) == T
    np.testing.assert_allclose(o2[n:], o1[:-n], atol=1e-12)  # output 2 lags output 1 by N ticks
    one = o1[:T]
    assert one.min() == pytest.approx(-1.0) and one.max() == pytest.approx(1.0)
    steps = np.diff(np.r_[one, one[0]])
    rising = steps > 0
    assert rising.sum() == n  # a fast rise over N ticks, a slow fall over (p − 1)·N
    np.testing.assert_allclose(steps[rising], 2.0 / n, atol=1e-12)


def test_postprocessing_output_is_constant_for_p_1():
    """Resting: at the p = 1 fixed point both integrators take s_down and hold at −1 (legs down;
    PostIntegrator's docs say why not +1) once the CPG has settled."""
    x1, x2 = controlled_orbit(1, 300)
    o1, o2, _ = run_postprocessing(x1, x2, np.ones(300, dtype=np.int64))
    assert (o1[100:] == -1.0).all() and (o2[100:] == -1.0).all()


def test_postprocessing_restarts_its_counter_on_a_change_of_p_and_keeps_its_state():
    x1, x2 = controlled_orbit(4, 1000)
    _, _, sim = run_postprocessing(x1, x2, np.full(1000, 4))
    before = sim.state
    # on the switch tick x sits at the thresholds (I = 0), so a state that was kept shows
    sim.run(1, inputs={"x1": [0.5], "x2": [0.6], "p": [5]})
    after = sim.state
    assert after["hyst"]["counter"][0] == 1  # restarted: the sample was taken on the switch tick
    for k in ("a1", "a2"):
        assert after["hyst"][k][0] == np.tanh(5.0 * 1.1 * before["hyst"][k][0])
    for k, iota in (("o1", 1.0), ("o2", -1.0)):  # no jump: o moves on by one slope of p = 5
        a = before["hyst"]["a" + k[1]][0]
        slope = 2 / 11 if iota * a > 0 else -2 / (4 * 11)
        assert after["integ"][k][0] == pytest.approx(np.clip(before["integ"][k][0] + slope, -1, 1))
    y1, y2 = controlled_orbit(5, 1000)  # the CPG re-initialises on the change of p
    rec = sim.run(1000, inputs={"x1": y1, "x2": y2, "p": np.full(1000, 5)})
    assert minimal_period(rec["integ.o1"][-300:, 0]) == 55


# ---- §3 PSN, §4 VRN and orienting --------------------------------------------------------------


def psn_reference(c_A, c_B, s):
    """The 12 PSN neurons of spec §3, updated synchronously, in plain numpy."""
    n, out = np.zeros(12), []
    for a, b, sw in zip(c_A, c_B, s):
        out.append(n[10:].copy())
        t = np.tanh
        n = np.array(
            [
                t(-sw + 1),
                t(sw),
                t(0.5 * a - 5 * n[0]),
                t(0.5 * b - 5 * n[1]),
                t(0.5 * b - 5 * n[0]),
                t(0.5 * a - 5 * n[1]),
                *t(0.5 * n[2:6] + 0.5),
                t(3 * (n[6] + n[7]) - 1.35),
                t(3 * (n[8] + n[9]) - 1.35),
            ]
        )
    return np.array(out)


def test_psn_follows_its_equations_and_swaps_its_outputs_under_the_switch():
    rng = np.random.default_rng(3)
    c_A, c_B = np.sin(np.arange(200) / 7.0), rng.uniform(-1, 1, 200)
    s = (np.arange(200) >= 100).astype(float)
    out = run_block("PSN", {}, {"c_A": c_A, "c_B": c_B, "s": s})
    np.testing.assert_allclose(np.c_[out["n10"], out["n11"]], psn_reference(c_A, c_B, s), rtol=0, atol=1e-15)

    normal = run_block("PSN", {}, {"c_A": c_A, "c_B": c_B, "s": np.zeros(200)})
    swapped = run_block("PSN", {}, {"c_A": c_B, "c_B": c_A, "s": np.ones(200)})
    np.testing.assert_array_equal(normal["n10"], swapped["n10"])
    np.testing.assert_array_equal(normal["n11"], swapped["n11"])
    # with s = 0, n10 follows c_B and n11 follows c_A, three neuron layers (ticks) later
    corr = lambda a, b: np.corrcoef(a[3:], b[:-3])[0, 1]  # noqa: E731
    assert corr(normal["n10"], c_B) > 0.95 and abs(corr(normal["n10"], c_A)) < 0.2
    assert corr(normal["n11"], c_A) > 0.95 and abs(corr(normal["n11"], c_B)) < 0.2


def test_vrn_multiplies_its_inputs():
    levels = np.linspace(-1.0, 1.0, 9)
    X, Y = np.meshgrid(levels, levels)  # [iy, ix]
    drive = lambda v, gain: np.where(np.abs(v) == 1, 30 * v, np.arctanh(np.clip(v, -0.9, 0.9)) / gain)  # noqa: E731
    n11, u = drive(X.ravel(), 1.75), drive(Y.ravel(), 5.0)
    out = run_block("VRN", {}, {"n11": np.tile(n11, (5, 1)), "u": np.tile(u, (5, 1))}, batch=X.size)["out"]
    out = out[-1].reshape(X.shape)
    X, Y = np.tanh(1.75 * n11).reshape(X.shape), np.tanh(5 * u).reshape(X.shape)  # the X, Y neurons
    assert np.abs(out - 0.70 * X * Y).max() < 0.13
    assert out[-1, -1] == pytest.approx(0.696, abs=5e-4)
    assert (np.sign(out[X * Y != 0]) == np.sign((X * Y)[X * Y != 0])).all()
    assert np.abs(out[X * Y == 0]).max() < 1e-12
    np.testing.assert_allclose(out[:, ::-1], -out, atol=1e-12)  # odd in X
    np.testing.assert_allclose(out[::-1, :], -out, atol=1e-12)  # odd in Y: u = +1 reverses the side


@pytest.mark.parametrize(
    "stimulus,u",
    [
        ({}, (-1, -1)),  # nothing: both sides forward
        ({"IR2": 1.0}, (1, -1)),  # obstacle right: turn left, away
        ({"IR1": 1.0}, (-1, 1)),  # obstacle left: turn right
        ({"IR3": 0.25}, (-1, -0.5)),  # weak obstacle left: right side slows
        ({"IR1": 1.0, "IR2": 1.0}, (1, 1)),  # obstacle ahead: back away
        ({"LDR1": 0.9, "LDR2": 0.1}, (0.6, -1)),  # light left: turn left, toward it
        ({"LDR1": 0.8, "LDR2": 0.8}, (-1, -1)),  # light ahead: walk on toward it
        ({"IR4": -1.0, "LDR2": -0.5}, (-1, -1)),  # negative = nothing sensed
    ],
)
def test_orienting_turns_away_from_obstacles_and_toward_light(stimulus, u):
    inputs = {k: np.full(1, v) for k, v in stimulus.items()} or {"IR1": np.zeros(1)}
    out = run_block("Orienting", {}, inputs)
    assert (out["u_L"][0], out["u_R"][0]) == pytest.approx(u)


# ---- §5 motor layer ----------------------------------------------------------------------------


def test_motor_neurons_follow_their_equations():
    rng = np.random.default_rng(4)
    ins = {k: rng.uniform(-1, 1, 30) for k in ("n10", "n11", "vrn_L", "vrn_R")}
    out = run_block("MotorNeurons", {}, ins)
    t = np.tanh
    expect = {
        "TC_L": t(-2.5 * ins["vrn_L"]),
        "TC_R": t(-2.5 * ins["vrn_R"]),
        "CTr": t(5 * ins["n11"] - 0.5),
        "FTi_middle": t(5 * ins["n10"] - 0.5),
        "FTi_outer": t(-5 * ins["n11"] - 0.5),
    }
    for name, value in expect.items():
        np.testing.assert_array_equal(out[name][1:], value[:-1], err_msg=name)


def test_delay_line_reads_each_leg_at_its_delay():
    tau, tau_L, ticks = 3, 7, 40
    t = np.arange(ticks, dtype=float)
    signals = {"TC_R": t, "TC_L": 100 + t, "CTr": 200 + t, "FTi_middle": 300 + t, "FTi_outer": 400 + t}
    m = run_block("DelayLine", {"tau": tau, "tau_L": tau_L, "initial": -1.0}, signals)["m"]
    delay = {"R1": 2 * tau, "R2": tau, "R3": 0, "L1": tau_L + 2 * tau, "L2": tau_L + tau, "L3": tau_L}
    for j, name in enumerate(JOINT_NAMES):
        leg, joint = name.split(".")
        src = {"TC": "TC_" + leg[0], "CTr": "CTr", "FTi": "FTi_middle" if leg[1] == "2" else "FTi_outer"}[
            joint
        ]
        d = delay[leg]
        np.testing.assert_array_equal(m[d:, j], signals[src][: ticks - d], err_msg=name)
        assert (m[:d, j] == -1.0).all(), name  # the initial buffer content


def test_delay_line_buffers_checkpoint_although_updated_in_place(mode):
    g = Graph()
    g.inputs["u"] = InputSpec(dtype="float64")
    g.add("delay", "DelayLine", {"tau": 2, "tau_L": 5}, inputs={p: "inputs.u" for p in MOTOR_COMMANDS})
    g.probe("delay.m")
    sim = g.build(mode=mode)
    u = np.random.default_rng(6).uniform(-1, 1, 40)
    sim.run(20, inputs={"u": u[:20]})
    ckpt = sim.checkpoint()
    first = sim.run(20, inputs={"u": u[20:]})["delay.m"]
    sim.restore(ckpt)
    np.testing.assert_array_equal(sim.run(20, inputs={"u": u[20:]})["delay.m"], first)


@pytest.mark.parametrize("p,lags", [(4, (0.5, 0.5)), (5, (0.33, 0.64)), (9, (0.11, 0.53))])
def test_default_delays_give_the_published_gaits(p, lags):
    from cpgflow.blocks.motor import DelayLine

    line, T = DelayLine(), p * (2 * p + 1)
    assert ((line.tau % T) / T, (line.tau_L % T) / T) == pytest.approx(lags, abs=0.01)


def test_swing_gating_holds_ctr_down_while_it_falls():
    ramp = np.r_[np.linspace(-1, 1, 5), np.linspace(1, -1, 9)[1:], np.linspace(-1, 1, 5)[1:]]
    m = np.tile(ramp[:, None], (1, 18))
    out = run_block("SwingGate", {}, {"m": m})["m"]
    ctr = [j for j, name in enumerate(JOINT_NAMES) if name.endswith("CTr")]
    others = [j for j in range(18) if j not in ctr]
    np.testing.assert_array_equal(out[:, others], m[:, others])
    falling = np.r_[False, np.diff(ramp) < 0]
    np.testing.assert_array_equal(out[falling][:, ctr], -1.0)
    np.testing.assert_array_equal(out[~falling][:, ctr], m[~falling][:, ctr])


def test_joint_mapping_maps_commands_onto_the_joint_windows_in_radians():
    m = np.array([np.full(18, -1.0), np.zeros(18), np.full(18, 1.0), np.full(18, 3.0)])
    out = run_block("JointMapping", {"backbone": 10.0}, {"m": m})
    q = np.degrees(out["q"])
    windows = {
        "R1.TC": (0, 50),
        "L2.TC": (-30, 20),
        "R3.TC": (-60, -10),
        "L1.CTr": (45, 75),
        "R2.FTi": (-130, -120),
    }
    for name, (lo, hi) in windows.items():
        j = JOINT_NAMES.index(name)
        np.testing.assert_allclose(q[:, j], [lo, (lo + hi) / 2, hi, hi], err_msg=name)
    np.testing.assert_allclose(out["backbone"], np.radians(10.0))


def test_upside_down_reflex_holds_the_posture_and_resumes_at_once():
    m = np.tile(np.linspace(-0.5, 0.5, 18), (6, 1))
    ud = np.array([0.0, 1.0, 1.0, 0.7, 0.2, 0.0])
    out = run_block("UpsideDownReflex", {}, {"m": m, "UD": ud})["m"]
    posture = np.tile([0.0, 1.0, -1.0], 6)
    for k, upside_down in enumerate(ud > 0.5):
        np.testing.assert_array_equal(out[k], posture if upside_down else m[k])


def test_the_motor_path_walks_a_tripod_at_p_4():
    """CPG orbit -> post-processing -> PSN -> VRNs -> motor neurons -> delay lines -> gating ->
    joints: at p = 4 the TC and CTr joints of R1, R3, L2 move as one, those of R2, L1, L3 as
    the other tripod, half a period apart, and the two tripods lift their legs at different
    times."""
    x1, x2 = controlled_orbit(4, 2000)
    g = postprocessing_graph()
    g.add("psn", "PSN", inputs={"c_A": "integ.o2", "c_B": "integ.o1"})
    g.add("vrn_L", "VRN", inputs={"n11": "psn.n11"})
    g.add("vrn_R", "VRN", inputs={"n11": "psn.n11"})
    g.add(
        "motor",
        "MotorNeurons",
        inputs={"n10": "psn.n10", "n11": "psn.n11", "vrn_L": "vrn_L.out", "vrn_R": "vrn_R.out"},
    )
    g.add("delay", "DelayLine", inputs={p: f"motor.{p}" for p in MOTOR_COMMANDS})
    g.add("gate", "SwingGate", inputs={"m": "delay.m"})
    g.add("joints", "JointMapping", inputs={"m": "gate.m"})
    g.probe("gate.m", "joints.q")
    rec = g.build().run(2000, inputs={"x1": x1, "x2": x2, "p": np.full(2000, 4)})
    m = {name: rec["gate.m"][-360:, 0, j] for j, name in enumerate(JOINT_NAMES)}
    hind_tc = np.degrees(rec["joints.q"][-360:, 0, JOINT_NAMES.index("R3.TC")])
    assert -60 <= hind_tc.min() < hind_tc.max() <= -10
    assert minimal_period(m["R3.TC"], atol=1e-6) == 36
    for tripod in (("R3", "R1", "L2"), ("R2", "L1", "L3")):
        for leg in tripod[1:]:
            for joint in ("TC", "CTr"):  # (FTi differs by design: middle legs have their own neuron)
                np.testing.assert_allclose(m[f"{leg}.{joint}"], m[f"{tripod[0]}.{joint}"], atol=1e-6)
    np.testing.assert_allclose(m["R2.TC"][18:], m["R3.TC"][:-18], atol=1e-6)
    lifted = {leg: m[f"{leg}.CTr"] > -1.0 + 1e-3 for leg in ("R3", "R2")}
    assert 0.15 < lifted["R3"].mean() < 0.35 and 0.15 < lifted["R2"].mean() < 0.35
    assert not (lifted["R3"] & lifted["R2"]).any()


# ---- both execution modes ------------------------------------------------------------------------


def _u(rng, *shape):
    return rng.uniform(-1.0, 1.0, shape)


def _periods(rng, choices, T, B):
    """A period per instance, drawn from ``choices``, held for 25 ticks at a time."""
    return np.repeat(rng.choice(choices, (T // 25, B)), 25, axis=0)


CASES = {
    "SensorScale": ({"in_range": [0, 10], "out_range": [-1, 1]}, lambda r, T, B: {"x": 6 * _u(r, T, B) + 5}),
    "HysteresisNeuron": ({}, lambda r, T, B: {"s": _u(r, T, B)}),
    "LowPassNeuron": ({"rectify": True}, lambda r, T, B: {"x": _u(r, T, B)}),
    "ThresholdDetector": ({"threshold": 0.3, "release": -0.3}, lambda r, T, B: {"x": _u(r, T, B)}),
    "MinimalRecurrentController": ({}, lambda r, T, B: {"x_L": _u(r, T, B), "x_R": _u(r, T, B)}),
    "PeriodSelector": ({}, lambda r, T, B: {k: (_u(r, T, B) > 0.6).astype(float) for k in TABLE_1}),
    "PostHysteresis": (
        {},
        lambda r, T, B: {
            "x1": r.uniform(0, 1, (T, B)),
            "x2": r.uniform(0, 1, (T, B)),
            "p": _periods(r, [0, 1, 4, 5], T, B),
        },
    ),
    "PostIntegrator": (
        {},
        lambda r, T, B: {"a1": _u(r, T, B), "a2": _u(r, T, B), "p": _periods(r, [0, 1, 4, 9], T, B)},
    ),
    "PSN": (
        {},
        lambda r, T, B: {"c_A": _u(r, T, B), "c_B": _u(r, T, B), "s": (_u(r, T, B) > 0).astype(float)},
    ),
    "VRN": ({}, lambda r, T, B: {"n11": _u(r, T, B), "u": _u(r, T, B)}),
    "Orienting": ({}, lambda r, T, B: {k: _u(r, T, B) for k in ("IR1", "IR2", "IR3", "IR4", "LDR1", "LDR2")}),
    "MotorNeurons": ({}, lambda r, T, B: {k: _u(r, T, B) for k in ("n10", "n11", "vrn_L", "vrn_R")}),
    "DelayLine": ({"tau": 5, "tau_L": 11}, lambda r, T, B: {k: _u(r, T, B) for k in MOTOR_COMMANDS}),
    "SwingGate": ({}, lambda r, T, B: {"m": _u(r, T, B, 18)}),
    "JointMapping": ({}, lambda r, T, B: {"m": 1.2 * _u(r, T, B, 18)}),
    "UpsideDownReflex": ({}, lambda r, T, B: {"m": _u(r, T, B, 18), "UD": _u(r, T, B)}),
}


@pytest.mark.parametrize("type_name", sorted(CASES))
def test_each_block_gives_identical_results_in_single_and_batched_mode(type_name):
    params, make = CASES[type_name]
    ticks, batch = 100, 3
    inputs = make(np.random.default_rng(5), ticks, batch)
    batched = run_block(type_name, params, inputs, batch=batch, mode="batched")
    for i in range(batch):
        single = run_block(type_name, params, {k: v[:, i] for k, v in inputs.items()}, mode="single")
        for port, rec in single.items():
            np.testing.assert_array_equal(
                rec, batched[port][:, i], err_msg=f"{type_name}.{port}, instance {i}"
            )
