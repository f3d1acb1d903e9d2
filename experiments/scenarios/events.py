"""What happens to the robot besides its world: scripted events (turned over and back by hand),
and the watch on its distance to the obstacles. Both act through the robot's scripting API
(:class:`cpgflow.robots.hexapod.Hexapod`), given as ``sim.resource("robot")[0]``."""

from __future__ import annotations


def turn_over(robot) -> None:
    """Lay the robot on its back where it stands (a hand turns it over)."""
    robot.turn_over()


def turn_back(robot) -> None:
    """Put the robot back on its feet where it lies."""
    robot.turn_back()


class ObstacleWatch:
    """After every control tick: whether any part of the robot touches an obstacle of the world,
    and how close it is to the nearest one."""

    RANGE = 0.5  # m: closest points beyond this are not looked for

    def __init__(self, robot):
        self.touching: list[bool] = []
        self.clearance: list[float] = []
        robot.add_observer(self._sample)

    def _sample(self, robot) -> None:
        touching, clearance = robot.obstacle_contact(self.RANGE)
        self.touching.append(touching)
        self.clearance.append(clearance)
