"""FC1..FC6 are the feet R1, R2, R3, L1, L2, L3 (paper Fig. 1; robots/channels.py): checked against
the world, not against the model's own leg list. One leg is lifted by the URDF's joint name; the
foot that rises is found in pybullet's world frame (x forward, y to the robot's left), and the one
channel that reads no force must be the one of that foot's side and position."""

from __future__ import annotations

import numpy as np
import pybullet
import pytest

from cpgflow.robots.hexapod import Hexapod
from cpgflow.robots.model import JOINT_NAMES, HexapodParams, window_arrays

PARAMS = HexapodParams()
WEIGHT = PARAMS.total_mass * PARAMS.physics.gravity
#: channel -> (side: +1 left, −1 right; position: +1 front, 0 middle, −1 hind), from the paper
CHANNEL_PLACE = {
    "FC1": (-1, 1),
    "FC2": (-1, 0),
    "FC3": (-1, -1),
    "FC4": (1, 1),
    "FC5": (1, 0),
    "FC6": (1, -1),
}


def _feet_world(robot: Hexapod) -> dict[str, np.ndarray]:
    out = {}
    for j in range(pybullet.getNumJoints(robot.robot, physicsClientId=robot.cid)):
        link = pybullet.getJointInfo(robot.robot, j, physicsClientId=robot.cid)[12].decode()
        if link.endswith("_foot"):
            out[link] = np.array(pybullet.getLinkState(robot.robot, j, physicsClientId=robot.cid)[4])
    return out


@pytest.mark.parametrize("leg, channel", [("R1", "FC1"), ("L1", "FC4"), ("R3", "FC3"), ("L2", "FC5")])
def test_lifting_one_leg_unloads_its_own_channel(leg, channel):
    with Hexapod() as robot:
        pose = PARAMS.neutral_pose()
        for _ in range(20):
            robot.step(pose)
        ctr = JOINT_NAMES.index(f"{leg}_CTr")  # the URDF's joint name: the joint targets' order
        lifted = pose.copy()
        lifted[ctr] = window_arrays()[1][ctr]  # CTr at m = +1: up (swing)
        for _ in range(30):
            reading = robot.step(lifted)
        feet = _feet_world(robot)
    z = {name: p[2] for name, p in feet.items()}
    up = max(z, key=z.get)
    assert up == f"{leg}_foot" and z[up] > sorted(z.values())[-2] + 0.01, z
    centre = np.mean(list(feet.values()), axis=0)  # the robot stands facing +x
    side, position = CHANNEL_PLACE[channel]
    assert np.sign(feet[up][1] - centre[1]) == side  # left of the body axis is +y
    same_side = sorted(p[0] for p in feet.values() if np.sign(p[1] - centre[1]) == side)
    assert len(same_side) == 3 and same_side.index(feet[up][0]) == position + 1  # hind, middle, front
    forces = {c: reading[c] for c in CHANNEL_PLACE}
    assert forces[channel] < 0.02 * WEIGHT, forces
    assert all(f > 0.05 * WEIGHT for c, f in forces.items() if c != channel), forces
