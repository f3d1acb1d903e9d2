"""The robot's scripting API (robots/hexapod.py): what experiments do to the robot besides its
world, without reaching into pybullet: place it, turn it over and back, push it, ask whether it
touches an obstacle, watch every tick."""

import math

import numpy as np
import pytest

from cpgflow.robots.hexapod import DROP, Hexapod
from cpgflow.robots.model import HexapodParams
from cpgflow.robots.worlds import Obstacle, World
from cpgflow.runtime import Graph

PARAMS = HexapodParams()
WEIGHT = PARAMS.total_mass * PARAMS.physics.gravity
TICKS_PER_S = round(1 / PARAMS.physics.control_dt)


def stand(robot: Hexapod, seconds: float) -> dict:
    for _ in range(round(seconds * TICKS_PER_S)):
        r = robot.step(PARAMS.neutral_pose())
    return r


def velocity(robot: Hexapod) -> tuple[np.ndarray, np.ndarray]:
    import pybullet

    lin, ang = pybullet.getBaseVelocity(robot.robot, physicsClientId=robot.cid)
    return np.array(lin), np.array(ang)


def test_place_puts_the_body_there_at_rest_and_it_stands():
    with Hexapod("slope_up") as robot:
        stand(robot, 0.3)
        robot.place(x=2.8, y=-0.2, yaw_deg=30)  # onto the plateau above the slope
        pos, _ = robot.base_pose()
        ground = robot.env.height_at(2.8, -0.2)
        assert ground > 0.3
        assert pos.tolist() == pytest.approx([2.8, -0.2, ground + PARAMS.stand_height() + DROP], abs=1e-9)
        assert math.degrees(robot.heading()) == pytest.approx(30)
        assert all((v == 0).all() for v in velocity(robot))
        r = stand(robot, 1.0)
        pos, _ = robot.base_pose()
    assert np.hypot(pos[0] - 2.8, pos[1] + 0.2) < 0.02 and r["UD"] == 0.0
    assert sum(r[f"FC{k}"] for k in range(1, 7)) == pytest.approx(WEIGHT, rel=0.1)


def test_place_by_default_keeps_where_it_is_and_where_it_faces():
    with Hexapod() as robot:
        robot.place(yaw_deg=-40, roll_deg=10)
        stand(robot, 0.5)
        (x, y, _), _ = robot.base_pose()
        heading = robot.heading()
        robot.place()
        pos, _ = robot.base_pose()
        assert pos.tolist() == pytest.approx([x, y, PARAMS.stand_height() + DROP], abs=1e-9)
        assert robot.heading() == pytest.approx(heading, abs=1e-9)
        assert robot.reading["IM"] == pytest.approx(robot.step(PARAMS.neutral_pose())["IM"], abs=0.02)


def test_turned_over_it_lies_on_its_back_and_turned_back_it_stands():
    with Hexapod() as robot:
        stand(robot, 0.3)
        (x, y, _), _ = robot.base_pose()
        robot.place(yaw_deg=25)
        robot.turn_over()
        pos, _ = robot.base_pose()
        assert pos.tolist() == pytest.approx([x, y, 0.06], abs=1e-9)
        assert math.degrees(robot.heading()) == pytest.approx(25)
        on_back = stand(robot, 1.0)
        assert on_back["UD"] == 1.0 and abs(on_back["IM"][1]) > math.radians(150)
        robot.turn_back()
        pos, _ = robot.base_pose()
        assert pos[2] == pytest.approx(PARAMS.stand_height() + 0.01, abs=1e-9)
        assert math.degrees(robot.heading()) == pytest.approx(25, abs=2)
        righted = stand(robot, 1.0)
    assert righted["UD"] == 0.0 and max(abs(a) for a in righted["IM"]) < math.radians(5)
    assert sum(righted[f"FC{k}"] for k in range(1, 7)) == pytest.approx(WEIGHT, rel=0.1)


def test_a_push_adds_to_the_body_velocity_and_moves_it():
    with Hexapod() as robot:
        stand(robot, 0.3)
        before, ang = velocity(robot)
        (x, y, _), _ = robot.base_pose()
        robot.push((0.0, 0.6, 0.0))
        lin, ang_after = velocity(robot)
        assert lin - before == pytest.approx([0.0, 0.6, 0.0], abs=1e-12)
        assert np.array_equal(ang, ang_after)
        stand(robot, 0.5)
        pos, _ = robot.base_pose()
    assert pos[1] - y > 0.005 and abs(pos[0] - x) < pos[1] - y


def test_obstacle_contact_tells_touching_and_clearance():
    box = Obstacle(position=(0.6, 0.0), size=(0.1, 0.4, 0.3))  # its face 0.3 m ahead of the body
    with Hexapod(World(obstacles=[box])) as robot:
        stand(robot, 0.3)
        touching, far = robot.obstacle_contact()
        assert not touching and 0.1 < far < 0.5
        assert robot.obstacle_contact(max_range=0.05) == (False, 0.05)  # nothing that close
        robot.place(x=0.15)
        stand(robot, 0.1)
        touching, near = robot.obstacle_contact()
        assert not touching and 0 < near < far - 0.1
        robot.place(x=0.3)  # the front segment inside the box's face
        stand(robot, 0.1)
        touching, inside = robot.obstacle_contact()
    assert touching and inside < 1e-3  # in contact: within the contact margin or penetrating
    with Hexapod() as robot:  # a world without obstacles
        assert robot.obstacle_contact() == (False, 0.5)


def test_an_observer_is_called_after_every_tick_and_can_be_removed():
    seen = []
    with Hexapod() as robot:
        fn = robot.add_observer(lambda r: seen.append((r.tick, r.reading)))
        readings = [robot.step(PARAMS.neutral_pose()) for _ in range(5)]
        robot.remove_observer(fn)
        robot.step(PARAMS.neutral_pose())
    assert [t for t, _ in seen] == [1, 2, 3, 4, 5]
    assert all(r is mine for (_, r), mine in zip(seen, readings))  # after the sensors have read


class TickCounter:
    """An observer with its own state, saved and restored with the robot."""

    def __init__(self):
        self.n = 0

    def __call__(self, robot):
        self.n += 1

    def save_state(self):
        return self.n

    def restore_state(self, n):
        self.n = n


def test_an_observers_own_state_is_saved_and_restored_with_the_robot():
    with Hexapod() as robot:
        count = robot.add_observer(TickCounter())
        stand(robot, 0.1)
        snap, n = robot.save_state(), count.n
        stand(robot, 0.2)
        assert count.n > n
        robot.restore_state(snap)
    assert count.n == n


@pytest.mark.slow
def test_experiments_script_the_robot_of_a_running_simulator():
    """What a Table 1 scenario does: the closed loop's robot turned over mid-run and watched for
    obstacle contact every tick, through sim.resource("robot")."""
    g = Graph.load("amos_wd06_closed_loop.yaml")
    g.set_param("robot.world", "obstacles")
    with g.build() as sim:
        robot = sim.resource("robot")[0]
        watch = robot.add_observer(lambda r: clearance.append(r.obstacle_contact()[1]))
        clearance: list[float] = []
        sim.run(50, record=False)
        robot.turn_over()
        rec = sim.run(40)
        robot.remove_observer(watch)
    assert len(clearance) == 90 and all(0 < c <= 0.5 for c in clearance)
    assert (rec["robot.UD"][-10:] == 1.0).all()
