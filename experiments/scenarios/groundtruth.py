"""Ground truth for the behaviours: which causes of Table 1 were where the robot was, tick by tick,
and how the detected behaviour episodes compare with them (precision and recall per behaviour).

The behaviour read from a recording (:func:`~.behaviour.behaviours`) says what the controller
did; this module says, from the world file and the simulator's ground truth (``robot.pose``:
base x, y, z, yaw; ``robot.feet``: the six foot centres), what it had reason to do. Each cause
is named by its row of Table 1 (:data:`~.behaviour.ROWS`: the stimulus, ``obstacles``,
``default``), so :data:`CAUSE_OF` maps every behaviour label to its cause through that one table.

How each cause is computed (exactly, at every tick):

- ``level_floor``, ``up_slope``, ``down_slope``: the segment under the base (its x). The grade
  along the robot's heading, atan(tan(angle)·cos(yaw)), is a slope from the slope detectors'
  switch-on pitch on (``controller.pre.up_slope.threshold``, 0.12 rad = 6.9°; upward if it rises
  ahead) and level floor up to the level-floor detector's (``controller.pre.level_floor
  .threshold``, 0.04 rad = 2.3°): a flat segment, or the plain floor beyond the terrain, is level.
  A gentle incline between the two (the parcours' 4°) is neither: nothing specific is there, the
  default's cause. A rough segment is rough ground, not level floor.
- ``rough``: a rough segment under the base, or a foot over a pit.
- ``losing_contact``: a foot over a pit (it can hang there without ground contact): a heightfield
  cell lower than the segment's nominal ground by more than a foot's radius (plus the segment's
  bump height on rough ground) — a rough segment's holes and the hand-placed holes of
  ``terrain.holes``, the trap world's pit among them. A robot stranded on a ridge with no pit
  (``scenario_trap``) has no cause here.
- ``light``, ``strong_light``: a lamp within the distance at which its light can reach the
  detector's switch-on level at an LDR (``controller.pre.light_L`` / ``strong_L`` thresholds,
  times the sensor interface's full scale ``sensors.ldr1.in_range``, less the world's ambient
  light), with the LDR model's best case, the lamp straight along the LDR's axis:
  E = I / (d² + near²) (robots/sensors.py, :class:`~cpgflow.robots.channels.SensorParams`), so
  d = sqrt(I / E_on − near²): for a normal lamp (100 cd) 1.83 m for light (30 lx) and 0.50 m for
  strong light (400 lx); for a strong one (1000 cd) 5.8 m and 1.58 m. Occlusion is not modelled.
- ``obstacles``: a box obstacle hit by a ray of a front IR sensor (IR1..IR4, from their mounts)
  within the distance at which its reading turns the orienting unit's IR controller on
  (:func:`ir_switch_on`: the minimal recurrent controllers ``controller.orient.ir_front`` and
  ``ir_legs`` from rest, the other side sensing nothing, through the sensor interface's
  ``sensors.irK`` and the orienting graph's ``irK_s`` scalings: 0.39 m with the shipped [G]
  weights, where the interface's range alone would say 0.5 m), the box spanning the sensor's
  height. Like the lamps' reach, it is where the controller responds, not where a sensor reads
  anything at all.
- ``predator``: a predator event of the world active (from its time for its duration).
- ``upside_down``: the robot turned over: its feet, on average, above its base.
- ``default``: none of the others.

The tolerance is the robot's body length (:attr:`HexapodParams.length`, 0.36 m): a cause of the
ground (:data:`GROUND`: level floor, the slopes, rough ground, a pit, nothing specific) counts as
present at a tick if it is exactly present at some tick at which the robot's base was within that
distance of where it is now (along the path it walked). The causes a sensor reaches at a distance
(lamps, obstacles) have their reach as their criterion and no tolerance on top: with it, the
parcours' barriers 0.6 m from its axis would be "in reach" everywhere. The time-bound causes
(predator, upside-down) have none either.

An episode (a behaviour lasting at least ``min_s`` without a break, :func:`~.behaviour.episodes`)
is **correct** if its cause is present, with the tolerance, at its first tick. Its start, not
most of its duration: several behaviours outlast their cause by design (the escape runs 8 s past a
2 s attack; the slope detectors' 3.7 s low-pass holds past the crest), and the start is where a
detector fired. Each episode also reports the share of its ticks at which the cause was present.
A **cause stretch** is a run of ticks with the cause present (with the tolerance), gaps shorter
than ``min_s`` closed; it is found if an episode of its behaviour overlaps it. Per behaviour:
precision = correct episodes / episodes, recall = stretches found / stretches. The **due**
recall asks the same of the stretches in which the cause, exactly present, is the one Table 1's
priority ranks highest (:data:`RANK`; :func:`expected`): where the behaviour should have been
shown, not one ranked above it (those of a place-bound cause from ``min_s`` on: slivers at a
segment's end are no stretch).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from cpgflow.blocks.selector import PRIORITY
from cpgflow.robots.channels import SensorParams
from cpgflow.robots.model import HexapodParams
from cpgflow.robots.worlds import World, heightmap
from cpgflow.runtime import Recording

from ..closed_loop.paths import FEET, POSE
from .behaviour import DEFAULT, OBSTACLES, OBSTACLES_BELOW, OTHER, ROWS

#: the tolerance: the robot's body length, m
BODY_LENGTH = HexapodParams().length
#: the causes, by their row of Table 1 (the stimulus, ``obstacles``, ``default``)
CAUSES = tuple(key for key, _, _ in ROWS if key != OTHER)
#: behaviour label -> its cause
CAUSE_OF = {label: key for key, label, _ in ROWS if key != OTHER}
#: the causes, highest priority first, as the behaviours rank (behaviour.py): Table 1's priority,
#: the obstacles just below the light, the default last
RANK = (
    *PRIORITY[: PRIORITY.index(OBSTACLES_BELOW) + 1],
    OBSTACLES,
    *PRIORITY[PRIORITY.index(OBSTACLES_BELOW) + 1 :],
    DEFAULT,
)
assert set(RANK) == set(CAUSES)
#: the causes of the ground under the robot: the only ones with the tolerance along the path
GROUND = ("level_floor", "up_slope", "down_slope", "rough", "losing_contact", DEFAULT)
#: the causes bound to a time: their behaviours outlast them by design
TIMED = ("predator", "upside_down")

#: the parameters of the closed-loop graph the causes are computed from (their one source)
LEVEL, SLOPE = "controller.pre.level_floor.threshold", "controller.pre.up_slope.threshold"
LIGHT, STRONG = "controller.pre.light_L.threshold", "controller.pre.strong_L.threshold"
LDR_SCALE = "sensors.ldr1.in_range"
#: the front IR sensors' scalings (metres -> proximity -> the controller's −1..1) and the
#: orienting unit's IR controllers (MinimalRecurrentController) they feed
IR_SENSORS = ("ir1", "ir2", "ir3", "ir4")
IR_SCALES = tuple(
    f"{b}.{r}"
    for k in IR_SENSORS
    for b in (f"sensors.{k}", f"controller.orient.{k}_s")
    for r in ("in_range", "out_range")
)
IR_CONTROLLERS = ("controller.orient.ir_front", "controller.orient.ir_legs")
PARAMS = (LEVEL, SLOPE, LIGHT, STRONG, LDR_SCALE, *IR_SCALES, *(f"{c}.g" for c in IR_CONTROLLERS))
#: the grid on which positions are compared for the tolerance, m
CELL = 0.02
#: an episode this long shows its behaviour (shorter ones are transitions between two): the
#: parcours' and the scenarios' ground-truth comparisons
MIN_EPISODE_S = 3.0


@dataclass(frozen=True)
class Thresholds:
    """What the causes are measured against, read from the closed-loop graph."""

    level_rad: float
    slope_rad: float
    light_lx: float
    strong_lx: float
    ir_on_m: float


@lru_cache(maxsize=4)
def thresholds(graph: str | None = None) -> Thresholds:
    """The detectors' switch-on levels in physical units, from ``graph`` (default the shipped
    closed loop): a renamed block is a located GraphError."""
    from cpgflow.runtime import check_paths

    from ..closed_loop.graph import GRAPH, closed_loop_graph, param_value

    g = closed_loop_graph(path=graph or GRAPH)
    check_paths(g, params=PARAMS, purpose=__name__)
    v = {p: param_value(g, p) for p in PARAMS}
    full_scale = float(v[LDR_SCALE][1]) - float(v[LDR_SCALE][0])
    blocks = g.validate().blocks
    switch_on = {ir_switch_on(blocks[c].block) for c in IR_CONTROLLERS}  # scaled inputs, −1..1
    return Thresholds(
        level_rad=float(v[LEVEL]),
        slope_rad=float(v[SLOPE]),
        light_lx=float(v[LIGHT]) * full_scale,
        strong_lx=float(v[STRONG]) * full_scale,
        ir_on_m=max(
            _unscale(
                _unscale(x, v[f"controller.orient.{k}_s.in_range"], v[f"controller.orient.{k}_s.out_range"]),
                v[f"sensors.{k}.in_range"],
                v[f"sensors.{k}.out_range"],
            )
            for k in IR_SENSORS
            for x in switch_on
        ),
    )


def _unscale(y: float, in_range, out_range) -> float:
    """The raw value a SensorScale maps onto ``y`` (the inverse of its linear map)."""
    (a, b), (c, d) = in_range, out_range
    return float(a + (y - c) * (b - a) / (d - c))


def ir_switch_on(mrc: Any, ticks: int = 300, tol: float = 1e-6) -> float:
    """The least input (−1..1, held) on one side of a minimal recurrent controller ``mrc`` (a
    MinimalRecurrentController block) that turns that side on (y > 0 within ``ticks``) from rest,
    the other side sensing nothing (−1): bisection over the block's own update. 1.0 if none does."""

    def turns_on(x: float) -> bool:
        yl = yr = mrc.y0
        for _ in range(ticks):
            yl, yr = mrc.update(x, -1.0, yl, yr)
        return bool(yl > 0.0)

    lo, hi = -1.0, 1.0
    if turns_on(lo):  # on with nothing sensed
        return lo
    if not turns_on(hi):  # never on short of touching
        return hi
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if turns_on(mid) else (mid, hi)
    return hi


def light_distance(candela: float, lux: float, ambient: float = 0.0, near: float | None = None) -> float:
    """The farthest an LDR can be from a lamp of ``candela`` and still read ``lux`` (ambient light
    included): the lamp on the sensor's axis, E = I / (d² + near²). inf if the ambient light alone
    reaches it, 0 if the lamp never does."""
    near = SensorParams().ldr_near if near is None else near
    need = lux - ambient
    if need <= 0:
        return math.inf
    return math.sqrt(max(candela / need - near**2, 0.0))


# ----- the ground ------------------------------------------------------------------------------
def _segments(world: World) -> list[tuple[float, float, Any, float]]:
    """(x start, x end, segment, height at its start) along the terrain."""
    t = world.terrain
    out, x, z = [], t.x0, t.start_height
    for s in t.segments:
        out.append((x, x + s.length, s, z))
        if s.kind == "slope":
            z += s.length * math.tan(math.radians(s.angle_deg))
        x += s.length
    return out


def _nominal(world: World, xs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ground without bumps or holes at ``xs``, and how deep below it a cell is a pit."""
    z, deep = np.zeros(len(xs)), np.full(len(xs), HexapodParams().leg.foot_radius)
    for x0, x1, s, z0 in _segments(world):
        on = (xs >= x0 - 1e-9) & (xs <= x1 + 1e-9)
        z[on] = z0 + (xs[on] - x0) * (math.tan(math.radians(s.angle_deg)) if s.kind == "slope" else 0.0)
        if s.kind == "rough":
            deep[on] += s.roughness
    return z, deep


def _pits(world: World, grid) -> np.ndarray:
    """Heightfield cells (rows along y) a foot can drop into."""
    h, xs, _ = grid
    z, deep = _nominal(world, xs)
    return h < z[None, :] - deep[None, :]


def _ground(world: World, x: np.ndarray, yaw: np.ndarray, th: Thresholds) -> dict[str, np.ndarray]:
    """Level floor, upward and downward slope, rough ground under a base at ``x`` heading ``yaw``."""
    grade = np.zeros(len(x))
    rough = np.zeros(len(x), bool)
    if world.terrain is not None:
        for x0, x1, s, _ in _segments(world):
            on = (x >= x0) & (x < x1)
            if s.kind == "slope":
                grade[on] = np.arctan(math.tan(math.radians(s.angle_deg)) * np.cos(yaw[on]))
            rough |= on & (s.kind == "rough")
    return {
        "level_floor": (np.abs(grade) <= th.level_rad) & ~rough,
        "up_slope": grade >= th.slope_rad,
        "down_slope": grade <= -th.slope_rad,
        "rough": rough,
    }


def _over_pit(world: World, grid, feet: np.ndarray) -> np.ndarray:
    """True where a foot (ticks, 6, 3) is over a pit."""
    if grid is None:
        return np.zeros(len(feet), bool)
    pit, (_, xs, ys) = _pits(world, grid), grid
    cell = world.terrain.cell
    j = np.rint((feet[..., 0] - xs[0]) / cell).astype(int)
    i = np.rint((feet[..., 1] - ys[0]) / cell).astype(int)
    inside = (j >= 0) & (j < len(xs)) & (i >= 0) & (i < len(ys))
    hit = np.zeros(j.shape, bool)
    hit[inside] = pit[i[inside], j[inside]]
    return hit.any(axis=1)


# ----- what the sensors can reach ---------------------------------------------------------------
def _mount_xy(mount) -> tuple[float, float]:
    """A sensor mount's x, y in the base frame (the front segment's frame is on the backbone axis)."""
    p = HexapodParams()
    ahead = p.rear.length / 2 + p.backbone_gap if mount.segment == "front" else 0.0
    return ahead + mount.xyz[0], mount.xyz[1]


def _at(pose: np.ndarray, mount) -> np.ndarray:
    """(ticks, 2): where ``mount`` is in the world, horizontally."""
    mx, my = _mount_xy(mount)
    c, s = np.cos(pose[:, 3]), np.sin(pose[:, 3])
    return np.stack([pose[:, 0] + c * mx - s * my, pose[:, 1] + s * mx + c * my], axis=1)


def _lamps(world: World, pose: np.ndarray, th: Thresholds) -> dict[str, np.ndarray]:
    """Light and strong light: a lamp within reach of either LDR."""
    sp = SensorParams()
    out = {k: np.zeros(len(pose), bool) for k in ("light", "strong_light")}
    for mount in sp.ldr_mounts.values():
        xy = _at(pose, mount)
        z = pose[:, 2] + mount.xyz[2]
        for lamp in world.lights:
            d = np.sqrt(((xy - lamp.position[:2]) ** 2).sum(1) + (z - lamp.position[2]) ** 2)
            for key, lux in (("light", th.light_lx), ("strong_light", th.strong_lx)):
                out[key] |= d <= light_distance(lamp.candela, lux, world.ambient_light, sp.ldr_near)
    for key, lux in (("light", th.light_lx), ("strong_light", th.strong_lx)):
        if world.ambient_light >= lux:
            out[key][:] = True
    return out


def _ground_height(grid, x: float, y: float) -> float:
    """As the world builds it: the nearest heightfield cell, 0 on the plain floor."""
    if grid is None:
        return 0.0
    h, xs, ys = grid
    if not (xs[0] <= x <= xs[-1] and ys[0] <= y <= ys[-1]):
        return float(h.min()) - 0.01
    return float(h[int(np.argmin(np.abs(ys - y))), int(np.argmin(np.abs(xs - x)))])


def _obstacles(world: World, grid, pose: np.ndarray, th: Thresholds) -> np.ndarray:
    """A box within the reach of a front IR ray (:attr:`Thresholds.ir_on_m`), spanning the sensor's
    height (a 2D slab test)."""
    sp = SensorParams()
    seen = np.zeros(len(pose), bool)
    front = [sp.ir_mounts[n] for n in sp.ir_enabled if sp.ir_mounts[n].segment == "front"]
    for o in world.obstacles:
        bottom = o.z if o.z is not None else _ground_height(grid, *o.position)
        a = math.radians(o.yaw_deg)
        rot = np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])  # world -> box
        half = np.array(o.size[:2]) / 2
        for mount in front:
            z = pose[:, 2] + mount.xyz[2]
            heading = pose[:, 3] + math.radians(mount.yaw_deg)
            org = (_at(pose, mount) - o.position) @ rot.T
            d = np.stack([np.cos(heading), np.sin(heading)], axis=1) @ rot.T
            with np.errstate(divide="ignore", invalid="ignore"):
                t1, t2 = (-half - org) / d, (half - org) / d
            lo = np.where(d == 0, np.where(np.abs(org) <= half, -np.inf, np.inf), np.minimum(t1, t2))
            hi = np.where(d == 0, np.where(np.abs(org) <= half, np.inf, -np.inf), np.maximum(t1, t2))
            enter, leave = np.maximum(lo.max(1), 0.0), hi.min(1)
            seen |= (leave >= enter) & (enter <= th.ir_on_m) & (z >= bottom) & (z <= bottom + o.size[2])
    return seen


# ----- per tick -------------------------------------------------------------------------------
def near_path(xy: np.ndarray, exact: np.ndarray, radius: float, cell: float = CELL) -> np.ndarray:
    """True at the ticks whose position ``xy`` lies within ``radius`` of a position at which
    ``exact`` holds (positions compared on a grid of ``cell``)."""
    if not exact.any() or exact.all() or radius <= 0:
        return exact.copy()
    keys = np.rint(xy / cell).astype(np.int64)
    cells, where = np.unique(keys, axis=0, return_inverse=True)
    src = np.unique(keys[exact], axis=0).astype(np.float32)
    near = np.zeros(len(cells), bool)
    r2 = (radius / cell) ** 2
    for k in range(0, len(cells), 256):
        d2 = ((cells[k : k + 256, None, :].astype(np.float32) - src[None]) ** 2).sum(-1)
        near[k : k + 256] = d2.min(1) <= r2
    return near[where.ravel()] | exact


def exact_causes(
    rec: Recording, world: World, i: int = 0, th: Thresholds | None = None
) -> dict[str, np.ndarray]:
    """Every cause of :data:`CAUSES`, exactly where the robot is, at every tick of ``rec``."""
    th = th or thresholds()
    pose, feet = rec[POSE][:, i], rec[FEET][:, i]
    t = rec.time
    grid = heightmap(world.terrain) if world.terrain is not None else None
    out = _ground(world, pose[:, 0], pose[:, 3], th)
    pit = _over_pit(world, grid, feet)
    out["rough"] = out["rough"] | pit
    out["losing_contact"] = pit
    out.update(_lamps(world, pose, th))
    out[OBSTACLES] = _obstacles(world, grid, pose, th)
    out["predator"] = np.zeros(len(t), bool)
    for p in world.predators:
        out["predator"] |= (t >= p.time - 1e-9) & (t < p.time + p.duration - 1e-9)
    out["upside_down"] = feet[:, :, 2].mean(axis=1) > pose[:, 2]
    out[DEFAULT] = ~np.any([out[k] for k in CAUSES if k in out], axis=0)
    return {k: out[k] for k in CAUSES}


def causes(
    rec: Recording, world: World, i: int = 0, tolerance: float = BODY_LENGTH, th: Thresholds | None = None
) -> dict[str, np.ndarray]:
    """Every cause present at every tick of ``rec``, those of the :data:`GROUND` with the
    tolerance along the path, the others exactly."""
    xy = rec[POSE][:, i, :2]
    return {
        k: near_path(xy, v, tolerance) if k in GROUND else v
        for k, v in exact_causes(rec, world, i, th).items()
    }


def expected(exact: dict[str, np.ndarray]) -> np.ndarray:
    """The cause Table 1 answers at every tick: the highest-ranked of those ``exact`` holds."""
    out = np.full(len(exact[DEFAULT]), DEFAULT, dtype=object)
    for cause in reversed(RANK):
        out[exact[cause]] = cause
    return out


# ----- episodes against the ground truth --------------------------------------------------------
@dataclass
class Episode:
    behaviour: str
    start_s: float
    end_s: float
    x_m: float
    correct: bool
    cause_share: float  # of its ticks, those with the cause present
    seed: int | None = None


@dataclass
class Score:
    """One behaviour's episodes and cause stretches."""

    behaviour: str
    cause: str
    episodes: int = 0
    correct: int = 0
    stretches: int = 0
    found: int = 0
    due: int = 0
    due_found: int = 0
    false: list[Episode] = field(default_factory=list)

    @property
    def precision(self) -> float | None:
        return self.correct / self.episodes if self.episodes else None

    @property
    def recall(self) -> float | None:
        return self.found / self.stretches if self.stretches else None

    @property
    def due_recall(self) -> float | None:
        return self.due_found / self.due if self.due else None

    def add(self, other: Score) -> None:
        self.episodes += other.episodes
        self.correct += other.correct
        self.stretches += other.stretches
        self.found += other.found
        self.due += other.due
        self.due_found += other.due_found
        self.false += other.false


def runs(mask: np.ndarray, gap: int = 0) -> list[tuple[int, int]]:
    """The runs of True in ``mask`` as (first tick, tick after the last), those less than
    ``gap`` ticks apart joined."""
    d = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    out: list[tuple[int, int]] = []
    for a, b in zip(np.flatnonzero(d == 1).tolist(), np.flatnonzero(d == -1).tolist()):
        if out and a - out[-1][1] < gap:
            out[-1] = (out[-1][0], b)
        else:
            out.append((a, b))
    return out


def compare(
    labels: np.ndarray,
    present: dict[str, np.ndarray],
    dt: float,
    min_s: float,
    x: np.ndarray | None = None,
    due: np.ndarray | None = None,
) -> tuple[list[Episode], dict[str, Score]]:
    """Each episode of ``labels`` (at least ``min_s``, 'other' left out) judged against the causes
    ``present`` at every tick, and the score of every behaviour; ``due``: the cause that is due
    at every tick (:func:`expected`), for the due recall."""
    from .behaviour import episodes

    x = np.full(len(labels), np.nan) if x is None else x
    eps: list[Episode] = []
    scores = {label: Score(label, cause) for label, cause in CAUSE_OF.items()}
    for label, t0, t1 in episodes(labels, dt, min_s):
        if label not in CAUSE_OF:
            continue
        k0, k1 = int(round(t0 / dt)), int(round(t1 / dt))
        cause = present[CAUSE_OF[label]]
        e = Episode(label, t0, t1, float(x[k0]), bool(cause[k0]), float(cause[k0:k1].mean()))
        eps.append(e)
        s = scores[label]
        s.episodes += 1
        s.correct += e.correct
        if not e.correct:
            s.false.append(e)
    for label, s in scores.items():
        mine = [(int(round(e.start_s / dt)), int(round(e.end_s / dt))) for e in eps if e.behaviour == label]
        gap = int(round(min_s / dt))
        for a, b in runs(present[s.cause], gap):
            s.stretches += 1
            s.found += any(k0 < b and k1 > a for k0, k1 in mine)
        if due is None:
            continue
        for a, b in runs(due == s.cause, gap):
            if s.cause in TIMED or b - a >= gap:
                s.due += 1
                s.due_found += any(k0 < b and k1 > a for k0, k1 in mine)
    return eps, scores


def judge(
    rec: Recording, world: World, min_s: float, i: int = 0, seed: int | None = None
) -> tuple[list[Episode], dict[str, Score]]:
    """The behaviours of ``rec`` (:func:`~.behaviour.behaviours`) against its ground truth; the
    episodes carry ``seed``."""
    from .behaviour import behaviours

    exact = exact_causes(rec, world, i)
    xy = rec[POSE][:, i, :2]
    present = {k: near_path(xy, v, BODY_LENGTH) if k in GROUND else v for k, v in exact.items()}
    eps, scores = compare(behaviours(rec, i), present, rec.dt, min_s, xy[:, 0], expected(exact))
    for e in eps:
        e.seed = seed
    return eps, scores


def _r(v: float | None) -> float | None:
    return None if v is None else round(v, 3)


def table(scores: dict[str, Score]) -> list[dict[str, Any]]:
    """One JSON-ready row per behaviour, in Table 1's order."""
    return [
        {
            "behaviour": s.behaviour,
            "cause": s.cause,
            "episodes": s.episodes,
            "correct": s.correct,
            "precision": _r(s.precision),
            "cause_stretches": s.stretches,
            "found": s.found,
            "recall": _r(s.recall),
            "due_stretches": s.due,
            "due_found": s.due_found,
            "due_recall": _r(s.due_recall),
            "false_episodes": [
                {
                    "seed": e.seed,
                    "start_s": round(e.start_s, 1),
                    "end_s": round(e.end_s, 1),
                    "x_m": round(e.x_m, 2),
                }
                for e in s.false
            ],
        }
        for s in scores.values()
    ]


def pooled(per_run: list[dict[str, Score]]) -> dict[str, Score]:
    """The scores of several runs added up, behaviour by behaviour."""
    out = {label: Score(label, cause) for label, cause in CAUSE_OF.items()}
    for scores in per_run:
        for label, s in scores.items():
            out[label].add(s)
    return out
