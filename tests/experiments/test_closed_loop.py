"""The closed loop in real pybullet physics: the robot block, the sensor interface, the AMOS-WD06
controller, wired in a loop (graphs/amos_wd06_closed_loop.yaml); the main job and the gaits.

Runs are a few simulated seconds each (the closed loop runs about 20x faster than real time).
"""
import json

import numpy as np
import pytest

from cpgflow.experiments.closed_loop import (PERIOD, POSE, closed_loop_graph, close_robot, contacts,
                                             robot_block, speed, ticks_for)
from cpgflow.robots.sensors import CHANNELS
from cpgflow.runtime import Graph, Recording
from cpgflow.runtime.cli import main
from cpgflow.runtime.order import block_order

from conftest import interrupt_cli


def run(seconds: float, **kw) -> Recording:
    g = closed_loop_graph(**kw)
    sim = g.build()
    try:
        return sim.run(ticks_for(g.dt, seconds))
    finally:
        close_robot(sim)


def test_the_loop_closes_through_the_robot_without_an_algebraic_loop():
    g = closed_loop_graph(world="flat")
    flat = g.validate()
    block_order(flat)                           # raises on an algebraic loop
    assert robot_block(g).feedthrough() == set()  # the physics step is the loop's delay
    # the robot's targets depend on its own sensor outputs: follow the wires back from targets
    seen, todo = set(), ["robot"]
    while todo:
        name = todo.pop()
        for src in flat.blocks[name].inputs.values():
            if src.kind == "block" and src.name not in seen:
                seen.add(src.name)
                todo.append(src.name)
    assert "robot" in seen and any(n.startswith("controller.") for n in seen)
    assert g.dt == pytest.approx(robot_block(g).control_dt)

    rec = run(1.0, world="flat")
    assert rec.ticks == round(1.0 / g.dt)
    assert rec["robot.IM"].shape == (rec.ticks, 1, 2) and rec["targets.y"].shape == (rec.ticks, 1, 19)
    assert np.isfinite(rec["targets.y"]).all()


def test_batched_closed_loop_runs_one_world_per_instance_like_single_runs():
    g = closed_loop_graph(world="flat", period=4)
    single, batched = g.build(), g.build(batch=2, mode="batched")
    try:
        a, b = single.run(40), batched.run(40)
    finally:
        close_robot(single)
        close_robot(batched)
    assert b["targets.y"].shape == (40, 2, 19)
    assert a["robot.pose"].tobytes() == b["robot.pose"][:, :1].tobytes()   # instance 0: seed 0
    assert not np.array_equal(b["robot.FC1"][:, 0], b["robot.FC1"][:, 1])  # instance 1: seed 1


def test_rates_are_parameters_and_dt_follows_the_robot():
    g = closed_loop_graph(sets=[("robot.time_step", 1 / 240), ("robot.steps_per_tick", 8)])
    assert g.dt == pytest.approx(8 / 240)
    default = closed_loop_graph()
    assert default.dt == pytest.approx(9 / 243)   # 27 Hz control, the controller's tick


def test_sensor_interface_scales_physical_units_to_the_controllers():
    g = Graph.load("sensor_interface.yaml")
    scaled = {name: ref for name, ref in g.outputs.items() if not ref.startswith("inputs.")}
    raw = {"FC1": 0.0, "FC2": 1.0, "FC3": 5.0, "FC4": 2.0, "FC5": -0.1, "FC6": 9.8,
           "LDR1": 250.0, "LDR2": 2000.0, "IR1": 0.8, "IR2": 0.4, "IR3": 0.0, "IR4": 0.8,
           "IR5": 0.8, "IR6": 0.8, "IR7": 0.2, "GR": [0.3, 0.4, 5.0], "IM": [0.1, -0.2],
           "I": 3.5, "UD": 1.0, "AW": 0.0}
    rec = g.build(probes=list(scaled.values())).run(1, inputs=raw)
    got = {name: float(rec[ref][0, 0]) for name, ref in scaled.items()}
    assert [got[f"FC{k}"] for k in range(1, 7)] == [0.0, 0.5, 1.0, 1.0, 0.0, 1.0]
    assert (got["LDR1"], got["LDR2"]) == (0.5, 1.0)
    assert [got[f"IR{k}"] for k in (1, 2, 3, 7)] == pytest.approx([0.0, 0.2, 1.0, 0.6])   # 1 − d/0.5 m
    assert got["GR"] == pytest.approx(0.5)        # tilt rate: roll and pitch, not yaw
    assert got["IM"] == pytest.approx(0.1)        # pitch
    assert set(g.outputs) == {c.name for c in CHANNELS}
    assert set(g.outputs) - set(scaled) == {"I", "UD", "AW"}   # already in the controller's units


def test_forced_tripod_walks_forward():
    rec = run(12.0, world="flat", period=4)
    # from 4 s on: the left legs get their first commands after τ_L + 2τ = 126 ticks (4.7 s)
    s = speed(rec, t_from=4.0)
    assert s["forward_m"] > 0.3, s                 # 5-7 cm/s
    assert abs(s["sideways_m"]) < 0.5 * s["forward_m"]
    assert (rec[PERIOD] == 4).all()
    assert rec[POSE][:, 0, 2].min() > 0.1          # the body never touched the ground
    on = contacts(rec)[ticks_for(rec.dt, 4.0):]
    a, b = on[:, [0, 2, 4]], on[:, [1, 3, 5]]     # tripods R1 R3 L2 | R2 L1 L3
    assert ((~a).all(axis=1) & (~b).all(axis=1)).mean() < 0.02   # (almost) never both in the air
    assert (~a).all(axis=1).mean() > 0.05 and (~b).all(axis=1).mean() > 0.05


def test_resting_period_stands_still_on_six_feet():
    rec = run(8.0, world="flat", period=1)
    s = speed(rec, t_from=5.5)                     # every leg has its (constant) command by 4.7 s
    assert s["distance_m"] < 0.002 and abs(s["turn_deg"]) < 0.5, s
    assert contacts(rec)[-30:].all()


@pytest.fixture(scope="module")
def main_runs(tmp_path_factory):
    """The main job three times, 3 simulated seconds each: seed 0 twice, seed 1 once."""
    root = tmp_path_factory.mktemp("main")
    outs = {}
    for label, seed in (("a", 0), ("b", 0), ("c", 1)):
        outs[label] = root / label
        assert main(["run", "--seconds", "3", "--seed", str(seed), "--out", str(outs[label]), "--quiet"]) == 0
    return outs


def test_main_job_writes_recording_summary_and_plots(main_runs):
    out = main_runs["a"]
    for name in ("recording.npz", "summary.json", "trajectory.png", "period.png", "footfall.png"):
        assert (out / name).stat().st_size > 0, name
    summary = json.loads((out / "summary.json").read_text())
    for key in ("distance_m", "mean_speed_m_s", "mean_current_A", "time_in_period_s", "falls"):
        assert key in summary, key
    assert summary["status"] == "completed" and summary["world"] == "parcours"
    assert summary["simulated_s"] == pytest.approx(3.0, abs=0.04)
    assert sum(summary["time_in_period_s"].values()) == pytest.approx(summary["simulated_s"])
    assert summary["falls"] == 0 and 2.0 < summary["mean_current_A"] < 10.0
    rec = Recording.load(out / "recording.npz")
    assert {f"robot.{c.name}" for c in CHANNELS} | {"targets.y", PERIOD, "controller.cpg.mu", POSE} <= set(rec)
    assert rec.dt == pytest.approx(9 / 243) and rec.ticks == summary["ticks"]


def test_same_seed_gives_a_bit_identical_recording(main_runs):
    def arrays(label):
        with np.load(main_runs[label] / "recording.npz") as z:
            return {k: z[k] for k in z.files}
    a, b, c = arrays("a"), arrays("b"), arrays("c")
    assert a.keys() == b.keys()
    assert all(a[k].tobytes() == b[k].tobytes() for k in a)
    assert not np.array_equal(a["robot.FC1"], c["robot.FC1"])   # the seed drives the sensor noise


def test_interrupted_main_job_keeps_what_it_recorded(tmp_path):
    out = tmp_path / "run"
    code, err = interrupt_cli(["run", "--seconds", "600", "--world", "flat", "--out", str(out)], "flat [")
    assert code == 130, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    rec = Recording.load(out / "recording.npz")
    assert 0 < rec.ticks < 600 / rec.dt and rec.ticks == summary["ticks"]
    assert (out / "footfall.png").exists()


def test_every_forced_gait_walks_forward_in_20_s_tripod_fastest_slow_wave_slowest(tmp_path):
    assert main(["experiment", "gaits", "--periods", "4,5,6,8,9", "--seconds", "20",
                 "--out", str(tmp_path), "--quiet"]) == 0
    rows = (tmp_path / "gaits.csv").read_text().splitlines()
    assert rows[0].startswith("period,gait,strides,seconds,speed_m_s,forward_m")
    cols = {int(r.split(",")[0]): r.split(",") for r in rows[1:]}
    speeds = {p: float(c[4]) for p, c in cols.items()}
    assert all(float(c[5]) > 0.1 for c in cols.values()), cols      # > 10 cm forward each
    assert speeds[4] > speeds[5] > speeds[6] > speeds[8] > speeds[9] > 0.005, speeds
    assert (tmp_path / "gaits.png").stat().st_size > 0



def test_the_main_job_with_its_defaults_crosses_the_parcours(tmp_path, monkeypatch):
    """`cpgflow run` exactly as the README's first command runs it (600 simulated seconds)."""
    monkeypatch.chdir(tmp_path)
    assert main(["run", "--quiet"]) == 0
    out = tmp_path / "runs" / "main"
    for name in ("recording.npz", "summary.json", "trajectory.png", "period.png", "footfall.png"):
        assert (out / name).stat().st_size > 0, name
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["simulated_s"] == pytest.approx(600, abs=0.04)
    assert summary["falls"] == 0
    assert summary["forward_x_m"] > 5.0   # past the rough terrain and down the slope
