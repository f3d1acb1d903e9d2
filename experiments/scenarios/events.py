"""What happens to the robot besides its world: scripted events (turned over and back by hand),
and the watch on its distance to the obstacles."""
from __future__ import annotations

import math


def turn_over(robot) -> None:
    """Lay the robot on its back where it stands (a hand turns it over)."""
    _reset_body(robot, roll=math.pi, height=0.06)


def turn_back(robot) -> None:
    """Put the robot back on its feet where it lies."""
    _reset_body(robot, roll=0.0, height=robot.params.stand_height() + 0.01)


def _reset_body(robot, roll: float, height: float) -> None:
    import pybullet
    pos, orn = robot.base_pose()
    yaw = pybullet.getEulerFromQuaternion(orn.tolist())[2]
    pybullet.resetBasePositionAndOrientation(
        robot.robot, [pos[0], pos[1], robot.env.height_at(pos[0], pos[1]) + height],
        pybullet.getQuaternionFromEuler([roll, 0.0, yaw]), physicsClientId=robot.cid)
    pybullet.resetBaseVelocity(robot.robot, [0, 0, 0], [0, 0, 0], physicsClientId=robot.cid)


class ObstacleWatch:
    """Checks after every control tick whether any part of the robot touches an obstacle of the
    world, and how close it is to the nearest one (pybullet contact and closest-point queries)."""

    RANGE = 0.5   # m: closest points beyond this are not looked for

    def __init__(self, robot):
        import pybullet
        self._pb, self.robot = pybullet, robot
        self.ids = list(robot.env.obstacle_ids)
        self.touching: list[bool] = []
        self.clearance: list[float] = []
        step = robot.step

        def watched(targets):
            out = step(targets)
            self._sample()
            return out
        robot.step = watched   # the robot block calls its robots' step once per tick

    def _sample(self) -> None:
        pb, r = self._pb, self.robot
        touch, near = False, self.RANGE
        for body in self.ids:
            if pb.getContactPoints(bodyA=r.robot, bodyB=body, physicsClientId=r.cid):
                touch = True
            for c in pb.getClosestPoints(r.robot, body, self.RANGE, physicsClientId=r.cid):
                near = min(near, c[8])
        self.touching.append(touch)
        self.clearance.append(near)
