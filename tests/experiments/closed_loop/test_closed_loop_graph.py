"""The closed-loop graph (graphs/amos_wd06_closed_loop.yaml): the robot block, the sensor
interface, the AMOS-WD06 controller and the actuator interface wired in a loop; its rates; one
world per batch instance. The runs are a few simulated seconds in real pybullet physics."""

import numpy as np
import pytest

from cpgflow.experiments.closed_loop import paths as P
from cpgflow.experiments.closed_loop.graph import closed_loop_graph, robot_block, simulate
from cpgflow.robots.channels import CHANNELS
from cpgflow.runtime import Graph
from cpgflow.runtime.order import block_order


def test_the_loop_closes_through_the_robot_without_an_algebraic_loop():
    g = closed_loop_graph(world="flat")
    flat = g.validate()
    block_order(flat)  # raises on an algebraic loop
    assert robot_block(g).feedthrough() == set()  # the physics step is the loop's delay
    # the robot's targets depend on its own sensor outputs: follow the wires back from the robot
    seen, todo = set(), [P.ROBOT_BLOCK]
    while todo:
        name = todo.pop()
        for src in flat.blocks[name].inputs.values():
            if src.kind == "block" and src.name not in seen:
                seen.add(src.name)
                todo.append(src.name)
    assert P.ROBOT_BLOCK in seen and any(n.startswith("controller.") for n in seen)
    assert flat.dt == pytest.approx(robot_block(g).control_dt)


def test_rates_are_parameters_and_dt_follows_the_robot():
    g = closed_loop_graph(sets=[("robot.time_step", 1 / 240), ("robot.steps_per_tick", 8)])
    assert g.validate().dt == pytest.approx(8 / 240)
    assert closed_loop_graph().validate().dt == pytest.approx(9 / 243)  # 27 Hz control, the controller's tick


def test_sensor_interface_scales_physical_units_to_the_controllers():
    g = Graph.load("sensor_interface.yaml")
    scaled = {name: ref for name, ref in g.outputs.items() if not ref.startswith("inputs.")}
    raw = {
        "FC1": 0.0,
        "FC2": 1.0,
        "FC3": 5.0,
        "FC4": 2.0,
        "FC5": -0.1,
        "FC6": 9.8,
        "LDR1": 250.0,
        "LDR2": 2000.0,
        "IR1": 0.8,
        "IR2": 0.4,
        "IR3": 0.0,
        "IR4": 0.8,
        "IR5": 0.8,
        "IR6": 0.8,
        "IR7": 0.2,
        "GR": [0.3, 0.4, 5.0],
        "IM": [0.1, -0.2],
        "I": 3.5,
        "UD": 1.0,
        "AW": 0.0,
    }
    rec = g.build(probes=list(scaled.values())).run(1, inputs=raw)
    got = {name: float(rec[ref][0, 0]) for name, ref in scaled.items()}
    assert [got[f"FC{k}"] for k in range(1, 7)] == [0.0, 0.5, 1.0, 1.0, 0.0, 1.0]
    assert (got["LDR1"], got["LDR2"]) == (0.5, 1.0)
    assert [got[f"IR{k}"] for k in (1, 2, 3, 7)] == pytest.approx([0.0, 0.2, 1.0, 0.6])  # 1 − d/0.5 m
    assert got["GR"] == pytest.approx(0.5)  # tilt rate: roll and pitch, not yaw
    assert got["IM"] == pytest.approx(0.1)  # pitch
    assert set(g.outputs) == {c.name for c in CHANNELS}
    assert set(g.outputs) - set(scaled) == {"I", "UD", "AW"}  # already in the controller's units


@pytest.mark.slow
def test_one_second_of_the_closed_loop_records_every_tick():
    g = closed_loop_graph(world="flat")
    rec = simulate(g, 1.0)
    assert rec.ticks == round(1.0 / g.validate().dt)
    assert rec[P.INCLINE].shape == (rec.ticks, 1, 2) and rec[P.TARGETS].shape == (rec.ticks, 1, 19)
    assert np.isfinite(rec[P.TARGETS]).all()


@pytest.mark.slow
def test_batched_closed_loop_runs_one_world_per_instance_like_single_runs():
    g = closed_loop_graph(world="flat", period=4)
    with g.build() as single, g.build(batch=2, mode="batched") as batched:
        a, b = single.run(40), batched.run(40)
    assert b[P.TARGETS].shape == (40, 2, 19)
    assert a[P.POSE].tobytes() == b[P.POSE][:, :1].tobytes()  # instance 0: seed 0
    assert not np.array_equal(b[P.FC[0]][:, 0], b[P.FC[0]][:, 1])  # instance 1: seed 1
