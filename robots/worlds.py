"""Worlds for the hexapod, declared in YAML files (``robots/worlds/*.yaml``).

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
so a world file always builds the same ground. Validation errors name ``file:line:column``;
numbers are finite, and true/false is no number.

Nothing here imports pybullet: robots/env.py builds a world into a physics client.
"""

from __future__ import annotations

import math
import types
import typing
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from cpgflow.runtime.errors import CpgflowError, ErrorList, Location
from cpgflow.runtime.yamlio import Positions, load_yaml_file

WORLDS_DIR = Path(__file__).parent / "worlds"

#: light source strengths (cd): "normal" gives 100 lx at 1 m straight ahead of an LDR
LIGHT_STRENGTH = {"normal": 100.0, "strong": 1000.0}


class WorldError(CpgflowError):
    """A world file is malformed (names file:line:column)."""


def _numeric(annotation: Any) -> bool:
    """A field of this annotation holds a number (int, float, or one of them or None)."""
    if annotation in (int, float):
        return True
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = set(typing.get_args(annotation))
        return bool(args & {int, float}) and bool not in args and args <= {int, float, type(None)}
    return False


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _no_bool_number(cls, data: Any) -> Any:
        if isinstance(data, dict):
            for key, v in data.items():
                field = cls.model_fields.get(key) if isinstance(key, str) else None
                if isinstance(v, bool) and field is not None and _numeric(field.annotation):
                    raise ValueError(
                        f"{key}: expects a number, got {str(v).lower()} (a bool is not a number)"
                    )
        return data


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


Segment = Annotated[Flat | Slope | Rough, Field(discriminator="kind")]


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
    seed: int = Field(0, ge=0, le=2**32 - 1, description="seed of the rough bumps and the holes")


class Obstacle(_Model):
    """A static box standing on the ground (``z`` overrides the height of its bottom face)."""

    position: tuple[float, float]
    size: tuple[float, float, float] = (0.1, 0.1, 0.15)
    yaw_deg: float = 0.0
    z: float | None = None

    @model_validator(mode="after")
    def _positive(self):
        if min(self.size) <= 0:
            raise ValueError(f"size must be positive, got {list(self.size)}")
        return self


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
    size: tuple[float, float, float] = (0.15, 0.3, 0.3)  # checked positive below
    speed: float = Field(0.0, ge=0, description="m/s toward the robot (0: it stays where it appeared)")
    reach: float = Field(0.25, gt=0, description="m: a chasing predator comes no closer to the base centre")

    @model_validator(mode="after")
    def _body_to_chase(self):
        if min(self.size) <= 0:
            raise ValueError(f"size must be positive, got {list(self.size)}")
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
    if p.exists() and not p.is_file():
        kind = "a folder" if p.is_dir() else "not a regular file (a device, FIFO or socket)"
        raise WorldError(f"world file is {kind}", Location(str(path)))
    try:
        data, pos = load_yaml_file(p, what="world file")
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
            errors.append(
                WorldError(
                    f"unknown field '{path[-1]}' in {'.'.join(map(str, path[:-1])) or 'world'}",
                    pos.at(path, key=True),
                )
            )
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


def surface_runs(t: Terrain, xs: np.ndarray) -> list[tuple[int, int, Surface | None]]:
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
    kernel = np.ones(k) / k  # separable box filter: bumps of about bump_size
    noise = np.apply_along_axis(lambda r: np.convolve(r, kernel, "valid"), 1, noise)
    noise = np.apply_along_axis(lambda c: np.convolve(c, kernel, "valid"), 0, noise)
    noise = noise[:rows, : len(u)]
    noise *= s.roughness / max(np.abs(noise).max(), 1e-12)
    taper = np.clip(np.minimum(u, u[-1] - u) / s.bump_size, 0, 1)  # meet the neighbours smoothly
    return noise * taper
