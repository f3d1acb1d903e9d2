"""A world (robots/worlds.py) built into one pybullet client, and its scripted events: the floor,
the terrain heightfields, obstacles, lamps, and predators that appear, chase and leave."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet

from .worlds import Predator, Surface, World, heightmap, surface_runs


@dataclass(frozen=True)
class EnvState:
    """What the scripted events remember besides pybullet's bodies (see :meth:`Env.save_state`)."""

    onset_pose: tuple[tuple[int, tuple[float, ...], float], ...]  # predator, base position, bearing
    gone: frozenset[int]
    t_last: float | None


class Env:
    """A world built into one pybullet client: floor, terrain, obstacles, lights, predators."""

    PARKED = (0.0, 0.0, -20.0)

    def __init__(self, cid: int, world: World):
        self.cid, self.world = cid, world
        self.lights = list(world.lights)
        self.predators = list(world.predators)
        self.terrain_id = None
        self.terrain_ids: list[int] = []
        self._h = None
        floor_z = 0.0
        plane = pybullet.createCollisionShape(pybullet.GEOM_PLANE, physicsClientId=cid)
        surfaces: list[tuple[int, Surface | None]] = []
        if world.terrain is not None:
            h, xs, ys = heightmap(world.terrain)
            self._h, self._xs, self._ys = h, xs, ys
            # one heightfield per run of segments made of the same surface; neighbours share
            # their boundary column, so the ground stays continuous
            for c0, c1, surface in surface_runs(world.terrain, xs):
                body = self._heightfield(h[:, c0 : c1 + 1], xs[c0 : c1 + 1], ys, world.terrain.cell)
                surfaces.append((body, surface))
            self.terrain_ids = [b for b, _ in surfaces]
            self.terrain_id = self.terrain_ids[0]
            floor_z = float(h.min()) - 0.01
        self.floor_id = pybullet.createMultiBody(0, plane, basePosition=[0, 0, floor_z], physicsClientId=cid)
        for body, surface in [(self.floor_id, None), *surfaces]:
            sf = surface or Surface()
            pybullet.changeDynamics(
                body,
                -1,
                lateralFriction=world.floor.friction if sf.friction is None else sf.friction,
                restitution=world.floor.restitution,
                physicsClientId=cid,
            )
            if sf.stiffness is not None:
                pybullet.changeDynamics(
                    body, -1, contactStiffness=sf.stiffness, contactDamping=sf.damping, physicsClientId=cid
                )
        self.obstacle_ids = [
            self._box(
                o.size,
                (*o.position, (self.height_at(*o.position) if o.z is None else o.z) + o.size[2] / 2),
                o.yaw_deg,
            )
            for o in world.obstacles
        ]
        self.predator_ids = [self._box(pr.size, self.PARKED, 0.0) for pr in self.predators]
        self._onset_pose: dict[int, tuple[np.ndarray, float]] = {}
        self._gone: set[int] = set()
        self._t_last: float | None = None
        for light in self.lights:  # visual only: rays must not stop at the lamp itself
            vis = pybullet.createVisualShape(
                pybullet.GEOM_SPHERE, radius=0.03, rgbaColor=[1, 1, 0.3, 1], physicsClientId=cid
            )
            pybullet.createMultiBody(0, -1, vis, basePosition=light.position, physicsClientId=cid)

    def save_state(self) -> EnvState:
        """The scripted events' own state: which predators have appeared (with the robot's pose at
        their onset, which fixes their bearing), which have left, the time of the last update.
        The predator bodies' poses are pybullet's and saved with its state."""
        return EnvState(
            tuple((k, tuple(map(float, pos)), bearing) for k, (pos, bearing) in self._onset_pose.items()),
            frozenset(self._gone),
            self._t_last,
        )

    def restore_state(self, state: EnvState) -> None:
        self._onset_pose = {k: (np.array(pos), bearing) for k, pos, bearing in state.onset_pose}
        self._gone = set(state.gone)
        self._t_last = state.t_last

    def _heightfield(self, h: np.ndarray, xs: np.ndarray, ys: np.ndarray, cell: float) -> int:
        rows, cols = h.shape
        shape = pybullet.createCollisionShape(
            pybullet.GEOM_HEIGHTFIELD,
            meshScale=[cell, cell, 1.0],
            heightfieldTextureScaling=rows / 2,
            heightfieldData=h.ravel().tolist(),
            numHeightfieldRows=cols,
            numHeightfieldColumns=rows,
            physicsClientId=self.cid,
        )
        # pybullet centres a heightfield on its base position, vertically at (min + max) / 2
        centre = [(xs[0] + xs[-1]) / 2, (ys[0] + ys[-1]) / 2, (h.min() + h.max()) / 2]
        return pybullet.createMultiBody(0, shape, basePosition=centre, physicsClientId=self.cid)

    def _box(self, size, position, yaw_deg: float) -> int:
        half = [s / 2 for s in size]
        col = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half, physicsClientId=self.cid)
        vis = pybullet.createVisualShape(
            pybullet.GEOM_BOX, halfExtents=half, rgbaColor=[0.6, 0.4, 0.3, 1], physicsClientId=self.cid
        )
        orn = pybullet.getQuaternionFromEuler([0, 0, math.radians(yaw_deg)])
        return pybullet.createMultiBody(
            0, col, vis, basePosition=list(position), baseOrientation=orn, physicsClientId=self.cid
        )

    def height_at(self, x: float, y: float) -> float:
        """Ground height at (x, y) (bilinear on the heightfield; 0 on the plain floor)."""
        if self._h is None:
            return 0.0
        xs, ys, h = self._xs, self._ys, self._h
        if not (xs[0] <= x <= xs[-1] and ys[0] <= y <= ys[-1]):
            return float(h.min()) - 0.01
        i = min(int((y - ys[0]) / (ys[1] - ys[0])), len(ys) - 2)
        j = min(int((x - xs[0]) / (xs[1] - xs[0])), len(xs) - 2)
        fy, fx = (y - ys[i]) / (ys[1] - ys[0]), (x - xs[j]) / (xs[1] - xs[0])
        return float(
            (1 - fy) * ((1 - fx) * h[i, j] + fx * h[i, j + 1])
            + fy * ((1 - fx) * h[i + 1, j] + fx * h[i + 1, j + 1])
        )

    def active_predators(self, t: float) -> list[tuple[Predator, float]]:
        """The predator events active at time ``t``, each with its bearing in the world frame
        (radians, fixed at onset)."""
        return [
            (pr, self._onset_pose[k][1])
            for k, pr in enumerate(self.predators)
            if k in self._onset_pose and pr.time <= t < pr.time + pr.duration
        ]

    def update(self, robot, t: float) -> None:
        """Scripted events at the start of a tick at time ``t``: predators appear, chase and leave."""
        dt = 0.0 if self._t_last is None else t - self._t_last
        self._t_last = t
        for k, pr in enumerate(self.predators):
            if k not in self._onset_pose and t >= pr.time:
                pos, orn = robot.base_pose()
                yaw = pybullet.getEulerFromQuaternion(orn.tolist())[2]
                bearing = yaw + math.radians(pr.bearing_deg)
                self._onset_pose[k] = (pos, bearing)
                if pr.distance is not None:
                    x = pos[0] + pr.distance * math.cos(bearing)
                    y = pos[1] + pr.distance * math.sin(bearing)
                    z = self.height_at(x, y) + pr.size[2] / 2
                    pybullet.resetBasePositionAndOrientation(
                        self.predator_ids[k],
                        [x, y, z],
                        pybullet.getQuaternionFromEuler([0, 0, bearing]),
                        physicsClientId=self.cid,
                    )
            elif k in self._onset_pose and k not in self._gone and t >= pr.time + pr.duration:
                self._gone.add(k)
                pybullet.resetBasePositionAndOrientation(
                    self.predator_ids[k], self.PARKED, [0, 0, 0, 1], physicsClientId=self.cid
                )
            elif k in self._onset_pose and k not in self._gone and pr.speed > 0:
                self._chase(k, pr, robot.base_pose()[0], dt)

    def _chase(self, k: int, pr: Predator, target: np.ndarray, dt: float) -> None:
        """Move predator ``k`` toward the robot's base by ``speed · dt``, no closer than ``reach``."""
        body = self.predator_ids[k]
        pos, _ = pybullet.getBasePositionAndOrientation(body, physicsClientId=self.cid)
        d = target[:2] - np.asarray(pos[:2])
        dist = float(np.hypot(*d))
        if dist < 1e-9:
            return
        step = min(pr.speed * dt, max(0.0, dist - pr.reach))
        x, y = np.asarray(pos[:2]) + d / dist * step
        z = self.height_at(x, y) + pr.size[2] / 2
        pybullet.resetBasePositionAndOrientation(
            body,
            [x, y, z],
            pybullet.getQuaternionFromEuler([0, 0, math.atan2(d[1], d[0])]),
            physicsClientId=self.cid,
        )


def build(cid: int, world: World) -> Env:
    """Build ``world`` into the pybullet client ``cid``."""
    return Env(cid, world)
