"""Worlds for the hexapod, declared in YAML files (``robots/worlds/*.yaml``) and built in pybullet.

A world is a corridor along +x (the robot starts at the origin facing +x): a floor, an optional
terrain profile of consecutive segments (flat, slope, rough with holes), box obstacles, light
sources and scripted predator events::

    name: parcours
    terrain:
      segments:
        - {kind: flat, length: 2.0}
        - {kind: slope, length: 1.5, angle_deg: 12}
        - {kind: rough, length: 2.0, roughness: 0.01, holes: 8}
    obstacles: [{position: [1.0, 0.3], size: [0.1, 0.1, 0.15]}]
    lights: [{position: [6.0, 0.0, 0.3], strength: normal}]
    predators: [{time: 5.0, bearing_deg: 180, distance: 0.35}]

The terrain is one heightfield (cells of ``cell`` m, row index along y, column index along x);
without one the floor is a plane at z = 0. Rough terrain and its holes are drawn from ``seed``,
so a world file always builds the same ground. Validation errors name ``file:line:column``.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Literal, Union

import numpy as np
import pybullet
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from cpgflow.runtime.errors import CpgflowError, ErrorList
from cpgflow.runtime.yamlio import Positions, load_yaml_file

WORLDS_DIR = Path(__file__).parent / "worlds"

#: light source strengths (cd): "normal" gives 100 lx at 1 m straight ahead of an LDR
LIGHT_STRENGTH = {"normal": 100.0, "strong": 1000.0}


class WorldError(CpgflowError):
    """A world file is malformed (names file:line:column)."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Floor(_Model):
    friction: float = Field(0.8, ge=0, description="lateral friction of floor and terrain")
    restitution: float = Field(0.0, ge=0, le=1)


class Surface(_Model):
    """What a terrain segment is made of, where it differs from the floor: friction, and a soft
    contact (loose ground the feet sink into: pybullet's contact stiffness and damping)."""

    friction: float | None = Field(None, ge=0, description="lateral friction (default: the floor's)")
    stiffness: float | None = Field(None, gt=0, description="contact stiffness, N/m (default: rigid)")
    damping: float | None = Field(None, ge=0, description="contact damping, N·s/m (with stiffness)")

    @model_validator(mode="after")
    def _soft_contact(self):
        if (self.stiffness is None) != (self.damping is None):
            raise ValueError("give 'stiffness' and 'damping' together (a soft contact needs both)")
        return self


class Flat(_Model):
    kind: Literal["flat"]
    length: float = Field(gt=0, description="m along x")
    surface: Surface | None = None


class Slope(_Model):
    """A straight ramp: positive angle rises (upward slope), negative falls."""

    kind: Literal["slope"]
    length: float = Field(gt=0, description="m along x (horizontal)")
    angle_deg: float = Field(ge=-40, le=40)
    surface: Surface | None = None


class Rough(_Model):
    """Smoothed random bumps plus square holes a foot can drop into, on the running height."""

    kind: Literal["rough"]
    length: float = Field(gt=0)
    surface: Surface | None = None
    roughness: float = Field(0.01, ge=0, description="peak bump height, m")
    bump_size: float = Field(0.08, gt=0, description="bump length scale, m")
    holes: int = Field(0, ge=0, description="number of holes")
    hole_size: float = Field(0.08, gt=0, description="side of a square hole, m")
    hole_depth: float = Field(0.08, gt=0, description="m below the surface")
    hole_band: float = Field(0.6, gt=0, description="holes lie within |y| < band/2, m")


Segment = Annotated[Union[Flat, Slope, Rough], Field(discriminator="kind")]


class Hole(_Model):
    """A rectangular pit placed by hand (a rough segment's holes are drawn at random): its floor
    lies ``depth`` below the ground at its centre."""

    position: tuple[float, float] = Field(description="centre x, y, m")
    size: tuple[float, float] = Field(description="extent along x and y, m")
    depth: float = Field(gt=0, description="m below the surface")

    @model_validator(mode="after")
    def _positive(self):
        if min(self.size) <= 0:
            raise ValueError(f"size must be positive, got {list(self.size)}")
        return self


class Terrain(_Model):
    segments: list[Segment] = Field(min_length=1)
    holes: list[Hole] = Field([], description="pits at given places, cut after the segments")
    x0: float = Field(-1.0, description="x where the first segment starts, m")
    start_height: float = Field(0.0, description="height of the first segment, m")
    width: float = Field(2.0, gt=0, description="extent along y, m")
    cell: float = Field(0.02, gt=0, le=0.1, description="heightfield cell, m")
    seed: int = 0


class Obstacle(_Model):
    """A static box standing on the ground (``z`` overrides the height of its bottom face)."""

    position: tuple[float, float]
    size: tuple[float, float, float] = (0.1, 0.1, 0.15)
    yaw_deg: float = 0.0
    z: float | None = None


class Light(_Model):
    position: tuple[float, float, float]
    strength: Literal["normal", "strong"] | None = Field(None, description="a preset intensity")
    intensity: float | None = Field(None, gt=0, description="cd; or give 'strength'")

    @model_validator(mode="after")
    def _one_intensity(self):
        if self.strength is not None and self.intensity is not None:
            raise ValueError("give 'strength' or 'intensity', not both")
        return self

    @property
    def candela(self) -> float:
        return self.intensity if self.intensity is not None else LIGHT_STRENGTH[self.strength or "normal"]


class Predator(_Model):
    """A scripted attack: from ``time`` for ``duration`` s the auditory-wind detector (AW) is
    stimulated from ``bearing_deg`` (robot frame at onset: 0 ahead, 90 left, 180 behind). With
    ``distance`` a predator body also stands there, so the IR sensors can see it; with ``speed``
    it chases the robot, up to ``reach`` from the base centre, until the attack ends."""

    time: float = Field(ge=0, description="onset, s")
    duration: float = Field(2.0, gt=0, description="s")
    bearing_deg: float = 180.0
    amplitude: float = Field(1.0, ge=0, le=1, description="AW stimulus strength")
    distance: float | None = Field(None, gt=0, description="m from the base centre")
    size: tuple[float, float, float] = (0.15, 0.3, 0.3)
    speed: float = Field(0.0, ge=0, description="m/s toward the robot (0: it stays where it appeared)")
    reach: float = Field(0.25, gt=0, description="m: a chasing predator comes no closer to the base centre")

    @model_validator(mode="after")
    def _body_to_chase(self):
        if self.speed > 0 and self.distance is None:
            raise ValueError("a chasing predator (speed > 0) needs a body: give 'distance'")
        return self


class Start(_Model):
    position: tuple[float, float] = (0.0, 0.0)
    yaw_deg: float = 0.0


class World(_Model):
    name: str = "world"
    doc: str | None = None
    floor: Floor = Floor()
    terrain: Terrain | None = None
    obstacles: list[Obstacle] = []
    lights: list[Light] = []
    ambient_light: float = Field(0.0, ge=0, description="lx added to every LDR reading")
    predators: list[Predator] = []
    start: Start = Start()


# ----- loading ---------------------------------------------------------------------------------

def load_world(path: str | Path) -> World:
    """A world from a YAML file, or a shipped world by name (``"parcours"``)."""
    p = Path(path)
    if not p.suffix and not p.exists():
        p = WORLDS_DIR / f"{path}.yaml"
        if not p.exists():
            shipped = ", ".join(sorted(f.stem for f in WORLDS_DIR.glob("*.yaml")))
            raise WorldError(f"no world '{path}' (shipped worlds: {shipped})")
    try:
        data, pos = load_yaml_file(p)
    except CpgflowError as exc:
        raise WorldError(exc.message, exc.where) from None
    if not isinstance(data, dict):
        raise WorldError("a world file must be a mapping", pos.at(()))
    try:
        return World.model_validate(data)
    except ValidationError as exc:
        raise _world_error(exc, pos) from None


def _world_error(exc: ValidationError, pos: Positions) -> CpgflowError:
    errors = []
    for err in exc.errors():
        path: tuple = ()
        loc = tuple(err["loc"])
        for i, part in enumerate(loc):
            # keep the document path; drop pydantic's union tags (e.g. a segment's 'kind' value)
            last_missing = i == len(loc) - 1 and err["type"] == "missing"
            if path + (part,) in pos.values or path + (part,) in pos.keys or last_missing:
                path += (part,)
        what = ".".join(map(str, path)) or "world"
        if err["type"] == "extra_forbidden":
            errors.append(WorldError(f"unknown field '{path[-1]}' in "
                                     f"{'.'.join(map(str, path[:-1])) or 'world'}", pos.at(path, key=True)))
        else:
            errors.append(WorldError(f"{what}: {err['msg'].removeprefix('Value error, ')}", pos.at(path)))
    return errors[0] if len(errors) == 1 else ErrorList(errors)


def resolve(world: World | str | Path | None) -> World:
    if world is None:
        return World(name="flat")
    if isinstance(world, World):
        return world
    return load_world(world)


# ----- terrain ---------------------------------------------------------------------------------

def heightmap(t: Terrain) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Heights (rows along y, columns along x) and the x and y of the grid points."""
    rng = np.random.default_rng(t.seed)
    total = sum(s.length for s in t.segments)
    xs = t.x0 + np.arange(int(round(total / t.cell)) + 1) * t.cell
    ys = (np.arange(int(round(t.width / t.cell)) + 1) - round(t.width / t.cell) / 2) * t.cell
    h = np.zeros((len(ys), len(xs)))
    x, z = t.x0, t.start_height
    for s in t.segments:
        cols = (xs >= x - 1e-9) & (xs <= x + s.length + 1e-9)
        u = xs[cols] - x
        if s.kind == "slope":
            h[:, cols] = z + u * math.tan(math.radians(s.angle_deg))
            z += s.length * math.tan(math.radians(s.angle_deg))
        else:
            h[:, cols] = z
        if s.kind == "rough":
            h[:, cols] += _bumps(rng, s, t.cell, u, h.shape[0])
            for _ in range(s.holes):
                hx = x + rng.uniform(s.hole_size, s.length - s.hole_size)
                hy = rng.uniform(-(s.hole_band - s.hole_size) / 2, (s.hole_band - s.hole_size) / 2)
                inx = np.abs(xs - hx) <= s.hole_size / 2
                iny = np.abs(ys - hy) <= s.hole_size / 2
                h[np.ix_(iny, inx)] = z - s.hole_depth
        x += s.length
    for hole in t.holes:
        j = int(np.argmin(np.abs(xs - hole.position[0])))
        i = int(np.argmin(np.abs(ys - hole.position[1])))
        inx = np.abs(xs - hole.position[0]) <= hole.size[0] / 2 + 1e-9
        iny = np.abs(ys - hole.position[1]) <= hole.size[1] / 2 + 1e-9
        h[np.ix_(iny, inx)] = np.minimum(h[np.ix_(iny, inx)], h[i, j] - hole.depth)
    return h, xs, ys


def _surface_runs(t: Terrain, xs: np.ndarray) -> list[tuple[int, int, Surface | None]]:
    """Column ranges [c0, c1] of consecutive segments made of the same surface."""
    runs: list[tuple[int, int, Surface | None]] = []
    x = t.x0
    for s in t.segments:
        c0 = int(np.searchsorted(xs, x - 1e-9))
        c1 = min(int(np.searchsorted(xs, x + s.length + 1e-9)) - 1, len(xs) - 1)
        if runs and runs[-1][2] == s.surface:
            runs[-1] = (runs[-1][0], c1, s.surface)
        else:
            runs.append((c0, c1, s.surface))
        x += s.length
    return runs


def _bumps(rng: np.random.Generator, s: Rough, cell: float, u: np.ndarray, rows: int) -> np.ndarray:
    if s.roughness == 0:
        return np.zeros((rows, len(u)))
    k = max(1, int(round(s.bump_size / cell)))
    noise = rng.standard_normal((rows + k, len(u) + k))
    kernel = np.ones(k) / k   # separable box filter: bumps of about bump_size
    noise = np.apply_along_axis(lambda r: np.convolve(r, kernel, "valid"), 1, noise)
    noise = np.apply_along_axis(lambda c: np.convolve(c, kernel, "valid"), 0, noise)
    noise = noise[:rows, :len(u)]
    noise *= s.roughness / max(np.abs(noise).max(), 1e-12)
    taper = np.clip(np.minimum(u, u[-1] - u) / s.bump_size, 0, 1)  # meet the neighbours smoothly
    return noise * taper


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
            for c0, c1, surface in _surface_runs(world.terrain, xs):
                body = self._heightfield(h[:, c0:c1 + 1], xs[c0:c1 + 1], ys, world.terrain.cell)
                surfaces.append((body, surface))
            self.terrain_ids = [b for b, _ in surfaces]
            self.terrain_id = self.terrain_ids[0]
            floor_z = float(h.min()) - 0.01
        self.floor_id = pybullet.createMultiBody(0, plane, basePosition=[0, 0, floor_z], physicsClientId=cid)
        for body, surface in [(self.floor_id, None), *surfaces]:
            sf = surface or Surface()
            pybullet.changeDynamics(body, -1, lateralFriction=world.floor.friction if sf.friction is None
                                    else sf.friction, restitution=world.floor.restitution, physicsClientId=cid)
            if sf.stiffness is not None:
                pybullet.changeDynamics(body, -1, contactStiffness=sf.stiffness, contactDamping=sf.damping,
                                        physicsClientId=cid)
        self.obstacle_ids = [self._box(o.size, (*o.position, (self.height_at(*o.position) if o.z is None
                                                              else o.z) + o.size[2] / 2), o.yaw_deg)
                             for o in world.obstacles]
        self.predator_ids = [self._box(pr.size, self.PARKED, 0.0) for pr in self.predators]
        self._onset_pose: dict[int, tuple[np.ndarray, float]] = {}
        self._gone: set[int] = set()
        self._t_last: float | None = None
        for light in self.lights:  # visual only: rays must not stop at the lamp itself
            vis = pybullet.createVisualShape(pybullet.GEOM_SPHERE, radius=0.03, rgbaColor=[1, 1, 0.3, 1],
                                             physicsClientId=cid)
            pybullet.createMultiBody(0, -1, vis, basePosition=light.position, physicsClientId=cid)

    def _heightfield(self, h: np.ndarray, xs: np.ndarray, ys: np.ndarray, cell: float) -> int:
        rows, cols = h.shape
        shape = pybullet.createCollisionShape(
            pybullet.GEOM_HEIGHTFIELD, meshScale=[cell, cell, 1.0], heightfieldTextureScaling=rows / 2,
            heightfieldData=h.ravel().tolist(), numHeightfieldRows=cols, numHeightfieldColumns=rows,
            physicsClientId=self.cid)
        # pybullet centres a heightfield on its base position, vertically at (min + max) / 2
        centre = [(xs[0] + xs[-1]) / 2, (ys[0] + ys[-1]) / 2, (h.min() + h.max()) / 2]
        return pybullet.createMultiBody(0, shape, basePosition=centre, physicsClientId=self.cid)

    def _box(self, size, position, yaw_deg: float) -> int:
        half = [s / 2 for s in size]
        col = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half, physicsClientId=self.cid)
        vis = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=half, rgbaColor=[0.6, 0.4, 0.3, 1],
                                         physicsClientId=self.cid)
        orn = pybullet.getQuaternionFromEuler([0, 0, math.radians(yaw_deg)])
        return pybullet.createMultiBody(0, col, vis, basePosition=list(position), baseOrientation=orn,
                                        physicsClientId=self.cid)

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
        return float((1 - fy) * ((1 - fx) * h[i, j] + fx * h[i, j + 1])
                     + fy * ((1 - fx) * h[i + 1, j] + fx * h[i + 1, j + 1]))

    def active_predators(self, t: float) -> list[tuple[Predator, float]]:
        """The predator events active at time ``t``, each with its bearing in the world frame
        (radians, fixed at onset)."""
        return [(pr, self._onset_pose[k][1]) for k, pr in enumerate(self.predators)
                if k in self._onset_pose and pr.time <= t < pr.time + pr.duration]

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
                        self.predator_ids[k], [x, y, z], pybullet.getQuaternionFromEuler([0, 0, bearing]),
                        physicsClientId=self.cid)
            elif k in self._onset_pose and k not in self._gone and t >= pr.time + pr.duration:
                self._gone.add(k)
                pybullet.resetBasePositionAndOrientation(self.predator_ids[k], self.PARKED, [0, 0, 0, 1],
                                                         physicsClientId=self.cid)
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
        pybullet.resetBasePositionAndOrientation(body, [x, y, z], pybullet.getQuaternionFromEuler(
            [0, 0, math.atan2(d[1], d[0])]), physicsClientId=self.cid)


def build(cid: int, world: World) -> Env:
    """Build ``world`` into the pybullet client ``cid``."""
    return Env(cid, world)
