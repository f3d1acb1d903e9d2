"""The robot's state belongs to the simulator: checkpoint, restore, clone, reset and edits of the
closed loop (graphs/amos_wd06_closed_loop.yaml) in real pybullet physics, bit for bit.

The checkpoints are taken mid-run (the legs are walking by tick 150; in the parcours the predator
appears at tick 270, inside the repeated ticks), so the snapshot has to carry pybullet's bodies,
the contacts' history, the sensor noise and the scripted events.
"""

import subprocess
import sys

import numpy as np
import pytest

from cpgflow.robots.channels import CHANNELS, SensorParams, as_vector
from cpgflow.robots.hexapod import CACHED_STATES, Hexapod
from cpgflow.robots.worlds import Obstacle, Predator, World
from cpgflow.runtime import Graph
from cpgflow.runtime.errors import RunError

GRAPH = "amos_wd06_closed_loop.yaml"
FORCE = "controller.gait.selector.force"
#: where the checkpoint is taken: walking (flat), 20 ticks before the predator (parcours)
AT = {"flat": 150, "parcours": 250}


def closed_loop(world: str = "flat") -> Graph:
    g = Graph.load(GRAPH)
    g.set_param("robot.world", world)
    return g


def identical(a, b) -> list[str]:
    """The recorded arrays that differ between two recordings (none: bit-identical)."""
    assert set(a) == set(b) and len(a) > 20
    return [k for k in a if not np.array_equal(a[k], b[k])]


def body(sim) -> tuple[np.ndarray, ...]:
    """Where instance 0's robot is and how it moves: base pose, velocities, joint positions."""
    import pybullet

    r = sim.resource("robot")[0]
    pos, orn = r.base_pose()
    lin, ang = pybullet.getBaseVelocity(r.robot, physicsClientId=r.cid)
    q, dq, _ = r.joint_states()
    return pos, orn, np.array(lin), np.array(ang), q, dq


@pytest.mark.slow
@pytest.mark.parametrize("world", ["flat", "parcours"])
def test_the_same_ticks_from_one_checkpoint_record_bit_identical(world):
    with closed_loop(world).build() as sim:
        sim.run(AT[world], record=False)
        ck = sim.checkpoint()
        r1 = sim.run(100)
        sim.restore(ck)
        r2 = sim.run(100)
        sim.restore(ck)  # a third time: from pybullet's in-memory state
        r3 = sim.run(100)
    assert identical(r1, r2) == [] and identical(r1, r3) == []
    assert np.ptp(r1["robot.pose"][:, 0, 0]) > 0.002  # the robot moved in those ticks


@pytest.mark.slow
@pytest.mark.parametrize("world", ["flat", "parcours"])
def test_a_clone_runs_bit_identical_to_its_original(world):
    with closed_loop(world).build() as sim:
        sim.run(AT[world], record=False)
        with sim.clone() as twin:
            assert twin.resource("robot") is not sim.resource("robot")
            assert twin.resource("robot")[0].cid != sim.resource("robot")[0].cid  # its own world
            a, b = sim.run(100), twin.run(100)
    assert identical(a, b) == []


@pytest.mark.slow
def test_reset_returns_the_robot_to_its_start_pose_exactly():
    with closed_loop().build() as sim:
        start = body(sim)
        first = sim.run(200)
        assert np.linalg.norm(body(sim)[0][:2] - start[0][:2]) > 0.01
        sim.reset()
        assert all(np.array_equal(x, y) for x, y in zip(body(sim), start))
        again = sim.run(200)
    assert identical(first, again) == []


@pytest.mark.slow
def test_setting_a_controller_parameter_keeps_the_robot_where_it_is():
    with closed_loop().build() as sim:
        sim.run(200, record=False)
        robots, here = sim.resource("robot"), body(sim)
        sim.set_param(FORCE, 4)
        assert sim.resource("robot") is robots
        assert all(np.array_equal(x, y) for x, y in zip(body(sim), here))
        rec = sim.run(30)
    # the first recorded tick shows the readings after the last tick before the edit
    assert np.array_equal(rec["robot.pose"][0, 0, :3], here[0])
    assert np.abs(np.diff(rec["robot.pose"][:, 0, :2], axis=0)).max() < 0.01  # no jump back


def test_changing_the_robot_after_tick_0_is_a_clear_error():
    with closed_loop().build() as sim:
        sim.set_param("robot.world", "obstacles")  # before the first tick: a new world
        assert sim.resource("robot")[0].world.name == "obstacles"
        sim.run(3, record=False)
        with pytest.raises(RunError, match=r"cannot change block 'robot' \(AMOSWD06\) at tick 3"):
            sim.set_param("robot.world", "parcours")
        assert sim.resource("robot")[0].world.name == "obstacles" and sim.t == 3


@pytest.mark.slow
def test_editing_a_clone_leaves_the_original_graph_and_simulator_unchanged():
    g = closed_loop()
    before = g.to_dict()
    with g.build() as sim:
        sim.run(60, record=False)
        own = sim.graph.to_dict()
        with sim.clone() as untouched, sim.clone() as edited:
            edited.set_param(FORCE, 4)
            edited.replace("actuators", "cpgflow.robots.actuators:AMOSWD06Joints")
            edited.run(20, record=False)
            assert sim.graph.to_dict() == own and g.to_dict() == before
            assert identical(sim.run(60), untouched.run(60)) == []


def test_a_simulator_never_mutates_the_graph_it_was_built_from():
    g = closed_loop()
    before = g.to_dict()
    with g.build() as sim:
        sim.set_param(FORCE, 4)
        sim.run(5, record=False)
        sim.set_param(FORCE, 5)
        sim.replace("actuators", "cpgflow.robots.actuators:AMOSWD06Joints")
        with sim.clone() as twin:
            twin.set_param(FORCE, 8)
        sim.reset()
        sim.restore(sim.checkpoint())
    assert g.to_dict() == before


def test_the_robot_of_a_simulator_is_its_resource(mode):
    batch = 2 if mode == "batched" else 1
    with closed_loop().build(batch=batch, mode=mode) as sim:
        robots = sim.resource("robot")
        assert len(robots) == batch and all(isinstance(r, Hexapod) for r in robots)
        sim.run(3, record=False)
        assert [r.tick for r in robots] == [3] * batch
    assert all(r.cid is None for r in robots)  # closing the simulator closes its worlds


# ----- Hexapod.save_state / restore_state ---------------------------------------------------------


def _busy_world() -> World:
    """A predator that appears at 0.5 s and chases the robot, an obstacle ahead."""
    return World(
        obstacles=[Obstacle(position=(0.9, 0.0))],
        predators=[Predator(time=0.5, duration=1.0, distance=0.35, speed=0.1)],
    )


def _walk(robot: Hexapod, ticks: int) -> np.ndarray:
    from test_robot import tripod  # the tests' hand-written open-loop tripod

    dt = robot.params.physics.control_dt
    return np.array([as_vector(robot.step(tripod(robot.tick * dt))) for _ in range(ticks)])


@pytest.mark.parametrize("at", [5, 20], ids=["before the predator", "during its chase"])
def test_a_robot_state_restores_into_its_own_and_into_another_client(at):
    noise = SensorParams(noise={c.name: 0.01 for c in CHANNELS})
    with (
        Hexapod(_busy_world(), sensors=noise, seed=3) as robot,
        Hexapod(_busy_world(), sensors=noise, seed=9) as other,
    ):
        _walk(robot, at)
        snap = robot.save_state()
        a = _walk(robot, 40)
        robot.restore_state(snap)
        b = _walk(robot, 40)
        other.restore_state(snap)  # noise generator, tick, predator state too
        c = _walk(other, 40)
    assert a.tobytes() == b.tobytes() == c.tobytes()
    assert CHANNELS[-1].name == "AW" and (a[:, -1] > 0).any()  # the predator was there


def test_a_robot_state_does_not_restore_into_another_world():
    with Hexapod("flat") as flat, Hexapod("obstacles") as other:
        with pytest.raises(RunError, match="another world"):
            other.restore_state(flat.save_state())


def test_many_checkpoints_keep_a_bounded_number_of_pybullet_states():
    with Hexapod() as robot:
        snaps = [robot.save_state() for _ in range(3 * CACHED_STATES)]
        for s in snaps:  # restored twice each: the second restore keeps it in memory
            robot.restore_state(s)
            robot.restore_state(s)
        assert len(robot._states) <= CACHED_STATES


def test_a_clone_of_a_gui_robot_opens_no_second_window(monkeypatch):
    import pybullet

    import cpgflow.robots.hexapod as hexapod

    asked, connect = [], pybullet.connect
    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setattr(hexapod.pybullet, "connect", lambda m: asked.append(m) or connect(pybullet.DIRECT))
    monkeypatch.setattr(hexapod.time, "sleep", lambda s: None)  # the window's real-time pacing
    g = closed_loop()
    g.set_param("robot.gui", True)
    with g.build() as sim:
        sim.run(2, record=False)
        with sim.clone() as twin:
            assert twin.resource("robot")[0].gui is False
        assert sim.resource("robot")[0].gui is True
    assert asked == [pybullet.GUI, pybullet.DIRECT]
    assert hexapod.Hexapod._window is None  # closing the window's robot frees it


def test_importing_the_robot_block_does_not_import_pybullet():
    code = "import sys, cpgflow.robots.block, cpgflow.robots.worlds; print('pybullet' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
