"""Table 1 of the paper as scenarios: a world, a start pose, stimuli and a judge (``cpgflow scenario``).

A scenario runs the closed loop (:func:`~cpgflow.experiments.closed_loop.closed_loop_graph`) in
one of the worlds ``robots/worlds/scenario_*.yaml`` (the world holds the start pose, the lamps,
the obstacles and the scripted predator attacks), applies the scripted events the world format
cannot express (turning the robot over and back), and judges the recording: each judge is a list
of :class:`Check` values against named thresholds, chosen to test the behaviour rather than the
noise (every threshold has the measured margin next to it in ``docs/results.md``)::

    cpgflow scenario --list
    cpgflow scenario level_floor --seed 1 --out runs/scenarios

prints the verdict as JSON, ``{"scenario": ..., "passed": ..., "measured": {...}, ...}``, and
writes ``NAME.png`` (top view coloured by behaviour, the period and the detector flags over
time, the footfall) and ``NAME.json`` into ``--out``.

The behaviour shown at each tick is read from the recording, not from the world
(:func:`behaviours`): the period the selector chose plus the detector flags behind it, the
orienting outputs and the upside-down reflex. The parcours (``experiments/parcours.py``) counts
the same behaviours over one long run.

"Default (no stimulus) -> p = 9" and "level floor -> p = 5" need two different conditions: a robot
on level floor in the dark *is* on level floor. The detector for level floor is a low-passed
|pitch| below 2.9° (preprocessing.yaml ``level_floor``; all FC normal is the priority's part:
rough terrain and losing ground contact rank above it), the slopes start at 6.9° (and hold
down to 5.2°). The default scenario is a gentle 4° incline: neither level floor nor a slope, and
nothing else is sensed.
"""
from __future__ import annotations

import argparse
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from cpgflow.runtime import Recording
from cpgflow.runtime.errors import CpgflowError

from .closed_loop import (LEGS, PERIOD, POSE, _pyplot, close_robot, closed_loop_graph, contacts, cycle_ticks,
                          draw_world, footfall_axes, speed, ticks_for, world_of)

#: the detector flags of preprocessing.yaml, as recorded in the closed loop
FLAGS = ("upside_down", "losing_contact", "predator", "strong_light", "light", "up_slope",
         "down_slope", "rough", "level_floor")
FEET_OFF = "controller.pre.feet_off_slow.y"
REFLEX, REFLEX_BLOCK = "controller.reflex.m", "controller.reflex.reflex"
U_L, U_R = "controller.orient.u_L", "controller.orient.u_R"


def flag_key(name: str) -> str:
    return f"controller.pre.{name}.y"


# ----- what the robot shows ------------------------------------------------------------------
#: behaviours, in the order of the paper's Table 1; colours for the plots
BEHAVIOURS: dict[str, str] = {
    "tetrapod (level floor)": "tab:blue",
    "fast wave (upward slope)": "tab:orange",
    "fast wave (rough terrain)": "tab:brown",
    "self-untrapping (chaos)": "tab:red",
    "transition gait (downward slope)": "tab:olive",
    "tripod toward the light": "gold",
    "resting (strong light)": "tab:pink",
    "orienting away from obstacles": "tab:cyan",
    "standing upside-down (reflex)": "black",
    "tripod escape (predator)": "tab:purple",
    "slow wave (default)": "tab:green",
    "other": "0.7",
}
#: the orienting unit steers (away from an obstacle) when a side's u rises above this; it is −1
#: while nothing is sensed
STEERING_U = -0.9


def behaviours(rec: Recording, i: int = 0) -> np.ndarray:
    """The behaviour shown at every tick (an array of :data:`BEHAVIOURS` names), from the period
    the selector chose and the detector flag that chose it; obstacle avoidance is the orienting
    unit steering while no light is seen; the reflex wins over everything."""
    p = rec[PERIOD][:, i]
    f = {name: rec[flag_key(name)][:, i] > 0.5 for name in FLAGS}
    steering = (np.maximum(rec[U_L][:, i], rec[U_R][:, i]) > STEERING_U) & ~f["light"]
    out = np.full(len(p), "other", dtype=object)
    rules = [  # lowest priority first: later rules overwrite
        (p == 9, "slow wave (default)"),
        (p == 5, "tetrapod (level floor)"),
        (p == 6, "transition gait (downward slope)"),
        (p == 8, "fast wave (rough terrain)"),
        ((p == 8) & f["up_slope"], "fast wave (upward slope)"),
        (steering & (p > 1), "orienting away from obstacles"),
        ((p == 4) & f["light"], "tripod toward the light"),
        ((p == 1) & f["strong_light"], "resting (strong light)"),
        ((p == 4) & f["predator"], "tripod escape (predator)"),
        (p == 0, "self-untrapping (chaos)"),
        (f["upside_down"], "standing upside-down (reflex)"),
    ]
    for mask, name in rules:
        out[mask] = name
    return out


def episodes(labels: np.ndarray, dt: float, min_s: float = 0.0) -> list[tuple[str, float, float]]:
    """Consecutive runs of the same label as (label, start s, end s), those shorter than ``min_s``
    left out."""
    out, k0 = [], 0
    for k in range(1, len(labels) + 1):
        if k == len(labels) or labels[k] != labels[k0]:
            if (k - k0) * dt >= min_s:
                out.append((str(labels[k0]), k0 * dt, k * dt))
            k0 = k
    return out


# ----- a run and its judge -------------------------------------------------------------------
@dataclass(frozen=True)
class Check:
    """One measured value against its threshold."""

    name: str
    value: float
    op: str           # ">=", "<=", ">", "<"
    threshold: float

    @property
    def passed(self) -> bool:
        v, t = self.value, self.threshold
        if v is None or (isinstance(v, float) and math.isnan(v)):
            return False
        return bool({">=": v >= t, "<=": v <= t, ">": v > t, "<": v < t}[self.op])

    def as_dict(self) -> dict[str, Any]:
        return {"name": self.name, "value": _num(self.value), "op": self.op,
                "threshold": self.threshold, "passed": self.passed}


def _num(v):
    if v is None:
        return None
    v = float(v)
    return None if math.isnan(v) else round(v, 4)


@dataclass
class Run:
    """A scenario's recording and what was watched besides it."""

    scenario: "Scenario"
    seed: int
    rec: Recording
    world: Any
    #: per tick: True while any part of the robot touches an obstacle; the closest distance, m
    touching: np.ndarray | None = None
    clearance: np.ndarray | None = None
    #: the 18 commands the upside-down reflex holds (the controller's reflex block as built)
    posture: np.ndarray | None = None
    wall_s: float = 0.0

    @property
    def dt(self) -> float:
        return self.rec.dt

    @property
    def p(self) -> np.ndarray:
        return self.rec[PERIOD][:, 0]

    @property
    def pose(self) -> np.ndarray:
        return self.rec[POSE][:, 0]

    def flag(self, name: str) -> np.ndarray:
        return self.rec[flag_key(name)][:, 0] > 0.5

    def k(self, seconds: float) -> int:
        """The tick at ``seconds`` (clipped to the run)."""
        return int(np.clip(round(seconds / self.dt), 0, self.rec.ticks - 1))


def share(condition: np.ndarray, where: np.ndarray | None = None) -> float:
    """Fraction of the ticks ``where`` (all if None) at which ``condition`` holds (nan if none)."""
    c = condition if where is None else condition[where]
    return float(c.mean()) if len(c) else float("nan")


# ----- scripted events -----------------------------------------------------------------------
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


@dataclass(frozen=True)
class Event:
    time: float
    action: Callable[[Any], None]
    doc: str = ""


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


# ----- scenarios -----------------------------------------------------------------------------
@dataclass(frozen=True)
class Scenario:
    name: str
    row: str                    # the Table 1 row it reproduces
    world: str                  # a shipped world (robots/worlds/scenario_*.yaml)
    seconds: float              # simulated
    judge: Callable[[Run], list[Check]]
    expect: str                 # Table 1: period and behaviour
    events: tuple[Event, ...] = ()
    watch_obstacles: bool = False
    doc: str = ""


SCENARIOS: dict[str, Scenario] = {}


def scenario(name: str, row: str, world: str, seconds: float, expect: str, **kw):
    """Decorator: register a judge ``judge(run) -> [Check, ...]`` as a scenario."""
    def deco(judge: Callable[[Run], list[Check]]):
        SCENARIOS[name] = Scenario(name, row, world, seconds, judge, expect,
                                   doc=(judge.__doc__ or "").strip(), **kw)
        return judge
    return deco


def _phases(on: np.ndarray, period_ticks: int) -> np.ndarray:
    """Phase (cycles, 0..1) of each leg's stance signal at the stride frequency 1/T."""
    t = np.arange(len(on))
    z = ((on - on.mean(axis=0)) * np.exp(-2j * np.pi * t / period_ticks)[:, None]).sum(axis=0)
    return (np.angle(z) / (2 * np.pi)) % 1.0


def _apart(a: float, b: float) -> float:
    """Distance of two phases in cycles (0..0.5)."""
    return abs((a - b + 0.5) % 1.0 - 0.5)


# Level floor ---------------------------------------------------------------------------------
LEVEL = dict(settle_s=8.0, min_share=0.95, gait_from_s=12.0, max_pair_lag=0.1, max_spacing_error=0.1,
             min_forward_m=0.3)


@scenario("level_floor", "Level floor", "scenario_level", 40.0, "p = 5, tetrapod gait")
def judge_level_floor(run: Run, t=LEVEL):
    """Walking on level floor: the selector settles on p = 5 and the footfall (the foot contact
    sensors, not the commands) is a tetrapod: three diagonal pairs R3+L2, R2+L1, R1+L3, each
    stepping together, a third of a stride after each other."""
    p5 = share(run.p[run.k(t["settle_s"]):] == 5)
    on = contacts(run.rec)[run.k(t["gait_from_s"]):].astype(float)
    ph = dict(zip(LEGS, _phases(on, cycle_ticks(5))))
    pairs = (("R3", "L2"), ("R2", "L1"), ("R1", "L3"))
    pair_lag = max(_apart(ph[a], ph[b]) for a, b in pairs)
    mid = sorted(((ph[a] + ph[b] + (1.0 if abs(ph[a] - ph[b]) > 0.5 else 0.0)) / 2) % 1.0 for a, b in pairs)
    gaps = [(mid[1] - mid[0]), (mid[2] - mid[1]), (1.0 + mid[0] - mid[2])]
    spacing = max(abs(g - 1 / 3) for g in gaps)
    return [Check("share of p = 5 after settling", p5, ">=", t["min_share"]),
            Check("diagonal pairs: largest phase lag (cycles)", pair_lag, "<=", t["max_pair_lag"]),
            Check("pairs a third of a stride apart: largest error (cycles)", spacing, "<=", t["max_spacing_error"]),
            Check("forward (m)", speed(run.rec, t["settle_s"])["forward_m"], ">=", t["min_forward_m"])]


# Slopes ---------------------------------------------------------------------------------------
def _segment_x(world, index: int) -> tuple[float, float]:
    """x where terrain segment ``index`` starts and ends."""
    t = world.terrain
    x0 = t.x0 + sum(s.length for s in t.segments[:index])
    return x0, x0 + t.segments[index].length


#: the feet reach 0.15 m behind the base and 0.3 m ahead of it: the robot stands wholly on a
#: segment while its base is this far inside it, its hind feet 10 cm in (the feet-off detectors
#: need a few seconds to forget the transition)
HIND_REACH, FRONT_REACH = 0.25, 0.3


def _wholly_on(run: Run, index: int) -> np.ndarray:
    x0, x1 = _segment_x(run.world, index)
    x = run.pose[:, 0]
    return (x > x0 + HIND_REACH) & (x < x1 - FRONT_REACH)


SLOPE = dict(min_share=0.9, min_seconds_on=20.0, min_height_m=0.03)


@scenario("up_slope", "Upward slope", "scenario_slope_up", 110.0, "p = 8, fast wave gait")
def judge_up_slope(run: Run, t=SLOPE):
    """Walking onto a 10° upward slope: while the robot stands wholly on the slope the period is 8,
    and it climbs. (At the foot of the slope the middle legs hang in the air: the feet-off
    detectors see rough ground, which also gives p = 8.)"""
    on = _wholly_on(run, 1)
    z = run.pose[:, 2]
    rise = float(z[on][-1] - z[on][0]) if on.any() else 0.0
    return [Check("seconds wholly on the slope", on.sum() * run.dt, ">=", t["min_seconds_on"]),
            Check("share of p = 8 on the slope", share(run.p == 8, on), ">=", t["min_share"]),
            Check("climbed on the slope (m)", rise, ">=", t["min_height_m"])]


@scenario("down_slope", "Downward slope", "scenario_slope_down", 80.0, "p = 6, transition gait")
def judge_down_slope(run: Run, t=SLOPE):
    """Walking down a 10° slope: while the robot stands wholly on the slope the period is 6, and
    it walks down. (At the crest the front and hind legs hang in the air: rough ground for the
    feet-off detectors, or for a few seconds even lost ground contact.)"""
    on = _wholly_on(run, 1)
    z = run.pose[:, 2]
    descent = float(z[on][0] - z[on][-1]) if on.any() else 0.0
    return [Check("seconds wholly on the slope", on.sum() * run.dt, ">=", t["min_seconds_on"]),
            Check("share of p = 6 on the slope", share(run.p == 6, on), ">=", t["min_share"]),
            Check("descended on the slope (m)", descent, ">=", t["min_height_m"])]


# Rough terrain ---------------------------------------------------------------------------------
ROUGH = dict(min_share=0.8, min_seconds_on=40.0, max_level_share=0.05)


@scenario("rough", "Rough terrain (hole areas)", "scenario_rough", 110.0, "p = 8, fast wave gait")
def judge_rough(run: Run, t=ROUGH):
    """Rough ground with holes: while the robot stands wholly on it the period is 8 (chaos, when
    the feet lose the ground, is Table 1's answer to a trap and allowed), and the tetrapod of level
    floor does not come back."""
    on = _wholly_on(run, 1)
    return [Check("seconds wholly on rough ground", on.sum() * run.dt, ">=", t["min_seconds_on"]),
            Check("share of p = 8 on rough ground", share(run.p == 8, on), ">=", t["min_share"]),
            Check("share of p = 5 on rough ground", share(run.p == 5, on), "<=", t["max_level_share"])]


# Losing ground contact -------------------------------------------------------------------------
TRAP = dict(max_onset_s=15.0, min_chaos_s=3.0, beyond_m=0.15, last_s=15.0, min_periodic_share=0.9,
            max_feet_off=2.0)


@scenario("losing_contact", "Losing ground contact", "scenario_trap", 120.0, "chaos (control off), self-untrapping")
def judge_losing_contact(run: Run, t=TRAP):
    """Stranded on a stone: the robot starts on a ridge with its front and hind legs over the
    flanks. Several feet off for seconds switch the control off; chaos moves the legs until they
    find the flanks, the robot climbs down and gets out: it ends past the ridge, walking with a
    periodic gait on its feet again."""
    chaos = run.p == 0
    onset = float(np.argmax(chaos) * run.dt) if chaos.any() else float("nan")
    ridge_start, _ = _segment_x(run.world, 1)
    _, ridge_end = _segment_x(run.world, 3)
    x = float(run.pose[-1, 0])
    off_ridge = max(ridge_start - x, x - ridge_end)   # either way down
    last = slice(run.rec.ticks - run.k(t["last_s"]), None)
    return [Check("control off (chaos) after (s)", onset, "<=", t["max_onset_s"]),
            Check("seconds of chaos", chaos.sum() * run.dt, ">=", t["min_chaos_s"]),
            Check("base off the ridge at the end (m)", off_ridge, ">=", t["beyond_m"]),
            Check(f"share of periodic gaits in the last {t['last_s']:g} s", share(run.p[last] > 1), ">=", t["min_periodic_share"]),
            Check("feet off the ground at the end (3.7 s mean)", float(run.rec[FEET_OFF][-1, 0]), "<=", t["max_feet_off"])]


# Light ------------------------------------------------------------------------------------------
#: the LDRs sit this far ahead of the base (front segment, 0.12 m ahead of the backbone joint)
LDR_AHEAD_M = 0.24


def _lamp_geometry(run: Run):
    """Per tick: horizontal distance from the LDRs to the first lamp, and the lamp's bearing from
    the heading, seen from the base (deg, + left)."""
    lamp = np.array(run.world.lights[0].position[:2])
    yaw = run.pose[:, 3]
    front = run.pose[:, :2] + LDR_AHEAD_M * np.stack([np.cos(yaw), np.sin(yaw)], axis=1)
    dist = np.hypot(*(lamp[None, :] - front).T)
    d = lamp[None, :] - run.pose[:, :2]
    bearing = np.degrees(np.remainder(np.arctan2(d[:, 1], d[:, 0]) - yaw + np.pi, 2 * np.pi) - np.pi)
    return dist, bearing


LIGHT = dict(min_share=0.9, min_turn_deg=15.0, approach_m=0.8, max_bearing_deg=20.0, reach_m=0.5)


@scenario("light", "Light stimuli", "scenario_light", 70.0, "p = 4, tripod gait and orienting toward the light")
def judge_light(run: Run, t=LIGHT):
    """A lamp 1.5 m away, 35° to the left: while the light is seen (and before it is strong) the
    period is 4, the heading turns toward the lamp (it faces the lamp when 0.8 m away), and the
    robot walks up to it (its LDRs within 0.5 m, where the light is strong and the robot rests)."""
    dist, bearing = _lamp_geometry(run)
    lit = run.flag("light") & ~run.flag("strong_light")
    k_near = int(np.argmax(dist < t["approach_m"])) if (dist < t["approach_m"]).any() else run.rec.ticks - 1
    turned = abs(bearing[0]) - abs(bearing[:k_near + 1]).min()
    return [Check("share of p = 4 while light is seen", share(run.p == 4, lit), ">=", t["min_share"]),
            Check("bearing error reduced by (deg)", turned, ">=", t["min_turn_deg"]),
            Check(f"bearing error {t['approach_m']:g} m from the lamp (deg)", abs(bearing[k_near]), "<=", t["max_bearing_deg"]),
            Check("closest distance of the LDRs to the lamp (m)", dist.min(), "<=", t["reach_m"])]


STRONG = dict(min_share=0.95, still_s=10.0, max_still_m=0.01)


@scenario("strong_light", "Strong light stimuli", "scenario_strong_light", 45.0, "p = 1, resting")
def judge_strong_light(run: Run, t=STRONG):
    """A strong lamp ahead: the robot walks toward it (light), and where the light is strong the
    period is 1 and the robot stops."""
    strong = run.flag("strong_light")
    k0 = int(np.argmax(strong)) if strong.any() else run.rec.ticks
    after = slice(min(k0 + run.k(1.0), run.rec.ticks), None)
    last = run.pose[-run.k(t["still_s"]):, :2]
    moved = float(np.hypot(*(last[-1] - last[0]))) if len(last) else float("nan")
    return [Check("seconds of strong light", strong.sum() * run.dt, ">=", t["still_s"] + 5.0),
            Check("share of p = 1 in strong light", share(run.p[after] == 1), ">=", t["min_share"]),
            Check(f"moved in the last {t['still_s']:g} s (m)", moved, "<=", t["max_still_m"])]


# Obstacles --------------------------------------------------------------------------------------
OBST = dict(min_turn_deg=30.0, min_clearance_m=0.0, past_m=0.3)


@scenario("obstacles", "Obstacles", "scenario_obstacles", 90.0, "any of p = 4, 5, 6, 8, 9; orienting away",
          watch_obstacles=True)
def judge_obstacles(run: Run, t=OBST):
    """A box ahead and walls to the sides: the robot turns away from what its front IR sensors see,
    walks past the box, and never touches an obstacle (any part of the robot, every tick)."""
    yaw = np.unwrap(run.pose[:, 3])
    box = run.world.obstacles[0]
    return [Check("ticks touching an obstacle", float(np.sum(run.touching)), "<=", 0.0),
            Check("closest approach (m)", float(np.min(run.clearance)), ">", t["min_clearance_m"]),
            Check("largest heading change (deg)", float(np.degrees(np.ptp(yaw))), ">=", t["min_turn_deg"]),
            Check("base beyond the first box (m)", float(run.pose[:, 0].max() - box.position[0]), ">=", t["past_m"]),
            Check("share of walking periods", share(np.isin(run.p, (4, 5, 6, 8, 9))), ">=", 0.95)]


# Upside-down ------------------------------------------------------------------------------------
UD = dict(turn_over_s=10.0, turn_back_s=22.0, max_moved_m=0.03, walk_s=12.0, min_walk_m=0.1)


@scenario("upside_down", "Turned upside-down", "scenario_level", 36.0, "any period; standing upside-down (reflex)",
          events=(Event(UD["turn_over_s"], turn_over, "turned over"), Event(UD["turn_back_s"], turn_back, "turned back")))
def judge_upside_down(run: Run, t=UD):
    """Turned on its back after 10 s and back on its feet at 22 s: while the upside-down detector is
    on, the reflex holds the protective posture (every command constant, nothing thrashes, the
    period in use is kept), and walking resumes once it is righted."""
    ud = run.rec["robot.UD"][:, 0] > 0.5
    held = np.zeros_like(ud)
    held[2:] = ud[2:] & ud[1:-1] & ud[:-2]   # the detector and the reflex each take a tick
    m = run.rec[REFLEX][:, 0]
    posture_err = float(np.abs(m[held] - run.posture).max()) if held.any() else float("nan")
    targets = run.rec["targets.y"][:, 0]
    change = np.abs(np.diff(targets, axis=0)).max(axis=1)
    thrash = float(change[held[1:] & held[:-1]].max()) if held.any() else float("nan")
    xy = run.pose[held, :2]
    moved = float(np.hypot(*(xy[-1] - xy[0]))) if held.any() else float("nan")
    p_held = run.p[held]
    kept = float(np.all(p_held == run.p[max(int(np.argmax(ud)) - 1, 0)])) if held.any() else 0.0
    k_back = run.k(t["turn_back_s"] + 1.0)
    walked = float(np.hypot(*(run.pose[min(k_back + run.k(t["walk_s"]), run.rec.ticks - 1), :2] - run.pose[k_back, :2])))
    return [Check("seconds upside-down", held.sum() * run.dt, ">=", 8.0),
            Check("posture error while upside-down", posture_err, "<=", 1e-9),
            Check("largest joint target change per tick while upside-down (rad)", thrash, "<=", 1e-9),
            Check("moved while upside-down (m)", moved, "<=", t["max_moved_m"]),
            Check("period kept while upside-down", kept, ">=", 1.0),
            Check(f"walked in {t['walk_s']:g} s after righting (m)", walked, ">=", t["min_walk_m"])]


# Predator -----------------------------------------------------------------------------------------
PRED = dict(min_share=0.95, min_speedup=1.3, min_away_m=0.1)


def _judge_predator(run: Run, t=PRED):
    attack = run.world.predators[0]
    k0 = run.k(attack.time)
    escaping = run.p[k0:] == 4
    if escaping.any():                                                 # the escape starts ...
        k0 += int(np.argmax(escaping))
        rest = run.p[k0:] == 4
        k1 = k0 + (int(np.argmin(rest)) if not rest.all() else len(rest))   # ... and ends
    else:
        k1 = k0 + 1
    kb = max(0, k0 - (k1 - k0))                                        # as long, before it

    def pace(a: int, b: int) -> float:
        xy = run.pose[[a, b], :2]
        return float(np.hypot(*(xy[1] - xy[0]))) / max((b - a) * run.dt, 1e-9)
    # where the attack came from: 0.5 m from the robot's base, at the attack's bearing at onset
    yaw0 = run.pose[k0, 3] + math.radians(attack.bearing_deg)
    src = run.pose[k0, :2] + 0.5 * np.array([math.cos(yaw0), math.sin(yaw0)])
    away = float(np.hypot(*(run.pose[k1 - 1, :2] - src)) - np.hypot(*(run.pose[k0, :2] - src)))
    active = slice(k0 + run.k(0.5), run.k(attack.time + attack.duration))
    return [Check("share of p = 4 during the attack", share(run.p[active] == 4), ">=", t["min_share"]),
            Check("seconds of escape", (k1 - k0) * run.dt, ">=", attack.duration),
            Check("speed while escaping / before the attack", pace(k0, k1 - 1) / max(pace(kb, k0), 1e-9), ">=", t["min_speedup"]),
            Check("moved away from the attack (m)", away, ">=", t["min_away_m"])]


@scenario("predator_aw", "Attack of a predator (auditory-wind)", "scenario_predator", 32.0, "p = 4, tripod escape")
def judge_predator_aw(run: Run):
    """A predator attacks from behind at 12 s (the auditory-wind detector, 2 s): the period is 4
    during the attack and for seconds after it, and while it escapes the robot moves away from
    the attack faster than it walked before (the tetrapod of level floor)."""
    return _judge_predator(run)


@scenario("predator_ir7", "Attack of a predator (rear infra-red)", "scenario_predator_ir7", 32.0, "p = 4, tripod escape")
def judge_predator_ir7(run: Run):
    """Something appears 0.3 m behind the robot at 12 s (seen only by the rear IR7 sensor; the
    auditory-wind detector stays silent): as for the auditory attack."""
    return _judge_predator(run)


# Default -----------------------------------------------------------------------------------------
DEFAULT = dict(settle_s=10.0, min_share=0.95, min_forward_m=0.1)


@scenario("default", "Default (no specific input)", "scenario_default", 40.0, "p = 9, slow wave gait")
def judge_default(run: Run, t=DEFAULT):
    """A gentle 4° incline in the dark: not level floor (released above 2.9°), not a slope
    (released below 5.2°), nothing else sensed: the default period 9, the slow wave, walks up it."""
    return [Check("share of p = 9 after settling", share(run.p[run.k(t["settle_s"]):] == 9), ">=", t["min_share"]),
            Check("forward (m)", speed(run.rec, t["settle_s"])["forward_m"], ">=", t["min_forward_m"])]


# ----- running a scenario ----------------------------------------------------------------------
#: recorded besides the closed-loop graph's probes
EXTRA_PROBES = [flag_key(n) for n in FLAGS] + [FEET_OFF]


def run_scenario(name: str, seed: int = 0, sets: Sequence[tuple[str, Any]] = (), progress: bool = False,
                 keep_partial: Path | None = None) -> Run:
    """Run scenario ``name`` in the closed loop. ``keep_partial``: if the run fails or is
    interrupted, what it recorded so far is saved there (``.npz``) before the error propagates."""
    sc = get(name)
    g = closed_loop_graph(world=sc.world, seed=seed, sets=sets)
    probes = list(dict.fromkeys([*g.probes, *EXTRA_PROBES]))
    sim = g.build(seed=seed, probes=probes)
    robot = sim.blocks["robot"]._robots[0]
    watch = ObstacleWatch(robot) if sc.watch_obstacles else None
    ticks = ticks_for(g.dt, sc.seconds)
    cuts = sorted({min(ticks, ticks_for(g.dt, e.time)) for e in sc.events} | {ticks})
    events = {ticks_for(g.dt, e.time): e for e in sc.events}
    start, parts, t = time.perf_counter(), [], 0
    try:
        for cut in cuts:
            if t in events:
                events[t].action(robot)
            if cut > t:
                parts.append(sim.run(cut - t, progress=f"{name}" if progress else False))
                t = cut
    except BaseException:
        if keep_partial is not None:
            if sim.partial is not None and sim.partial.ticks:
                parts.append(sim.partial)
            if parts:
                Recording.concat(parts).save(keep_partial)
        raise
    finally:
        close_robot(sim)
    rec = Recording.concat(parts)
    posture = np.resize(np.asarray(sim.blocks[REFLEX_BLOCK].posture, dtype=float), 18)
    run = Run(sc, seed, rec, world_of(g), posture=posture, wall_s=time.perf_counter() - start)
    if watch is not None:
        run.touching, run.clearance = np.array(watch.touching), np.array(watch.clearance)
    return run


def verdict(run: Run) -> dict[str, Any]:
    checks = run.scenario.judge(run)
    labels = behaviours(run.rec)
    names, counts = np.unique(labels, return_counts=True)
    return {"scenario": run.scenario.name, "row": run.scenario.row, "expect": run.scenario.expect,
            "seed": run.seed, "passed": all(c.passed for c in checks),
            "measured": {c.name: _num(c.value) for c in checks},
            "checks": [c.as_dict() for c in checks],
            "world": run.scenario.world, "simulated_s": round(run.rec.ticks * run.dt, 3),
            "wall_s": round(run.wall_s, 2),
            "time_in_period_s": {str(int(q)): round(float(c * run.dt), 2)
                                 for q, c in zip(*np.unique(run.p, return_counts=True))},
            "behaviours_s": {str(n): round(float(c * run.dt), 2) for n, c in zip(names, counts)}}


def get(name: str) -> Scenario:
    if name not in SCENARIOS:
        raise CpgflowError(f"no scenario '{name}' (scenarios: {', '.join(SCENARIOS)})")
    return SCENARIOS[name]


# ----- plots -------------------------------------------------------------------------------------
def behaviour_trajectory_axes(ax, rec: Recording, world, labels: np.ndarray) -> None:
    """Top view of the world with the robot's path coloured by behaviour."""
    from matplotlib.lines import Line2D

    pose = rec[POSE][:, 0]
    draw_world(ax, world)
    for text in list(ax.texts):   # the segment labels: the bands show the segments, labels crowd
        text.remove()
    shown = [b for b in BEHAVIOURS if (labels == b).any()]
    for b in shown:
        sel = labels == b
        ax.plot(pose[sel, 0], pose[sel, 1], ".", ms=2, color=BEHAVIOURS[b])
    ax.plot(*pose[0, :2], "o", color="black", ms=4)
    ax.plot(*pose[-1, :2], "s", color="black", ms=4)
    # the path, the lamps and what stands near the path (long walls only where they pass by)
    lo, hi = pose[:, :2].min(axis=0) - 0.6, pose[:, :2].max(axis=0) + 0.6
    pts = [pose[:, :2].min(axis=0), pose[:, :2].max(axis=0)] + [np.array(lt.position[:2]) for lt in world.lights]
    for o in world.obstacles:
        half = np.array(o.size[:2]) / 2
        pts += [np.clip(np.array(o.position) - half, lo, hi), np.clip(np.array(o.position) + half, lo, hi)]
    xs, ys = zip(*pts)
    pad = 0.15
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(handles=[Line2D([], [], ls="", marker="o", ms=4, color=BEHAVIOURS[b], label=b) for b in shown],
              loc="best", fontsize=6)


def period_flags_axes(ax, rec: Recording, labels: np.ndarray | None = None) -> None:
    """The period over time, with the active detector flags as bars below it."""
    t, p = rec.time, rec[PERIOD][:, 0]
    ax.step(t, p, where="post", color="black", lw=1)
    ax.set_yticks([0, 1, 4, 5, 6, 8, 9], ["chaos", "1", "4", "5", "6", "8", "9"], fontsize=7)
    for k, name in enumerate(FLAGS):
        on = rec[flag_key(name)][:, 0] > 0.5
        y = -1.0 - 0.7 * k
        if on.any():
            ax.fill_between(t, y - 0.25, y + 0.25, where=on, color="tab:gray", step="post", lw=0)
        ax.text(t[-1] * 1.005 + 0.01, y, name.replace("_", " "), fontsize=6, va="center")
    if labels is not None:
        for b, t0, t1 in episodes(labels, rec.dt):
            ax.axvspan(t0, t1, ymin=0.97, ymax=1.0, color=BEHAVIOURS.get(b, "0.7"), lw=0)
    ax.set_ylim(-1.0 - 0.7 * len(FLAGS), 9.8)
    ax.set_xlim(t[0], t[-1])
    ax.set_ylabel("period p", fontsize=8)
    ax.tick_params(axis="x", labelsize=7)
    ax.grid(axis="y", lw=0.3)


def plot_run(run: Run, path: Path, verdict_: dict[str, Any] | None = None) -> None:
    plt = _pyplot()
    labels = behaviours(run.rec)
    fig = plt.figure(figsize=(11, 6.2))
    gs = fig.add_gridspec(2, 2, width_ratios=[1, 1.5], height_ratios=[3, 1.3])
    ax_top = fig.add_subplot(gs[:, 0])
    ax_p = fig.add_subplot(gs[0, 1])
    ax_f = fig.add_subplot(gs[1, 1], sharex=ax_p)
    behaviour_trajectory_axes(ax_top, run.rec, run.world, labels)
    period_flags_axes(ax_p, run.rec, labels)
    footfall_axes(ax_f, contacts(run.rec), run.rec.time)
    ax_f.set_xlabel("t (s)", fontsize=8)
    ax_f.tick_params(labelsize=7)
    v = verdict_ or verdict(run)
    fig.suptitle(f"{run.scenario.row} -> {run.scenario.expect}: "
                 f"{'PASSED' if v['passed'] else 'FAILED'} (seed {run.seed})", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ----- the command line: cpgflow scenario --------------------------------------------------------
def add_arguments(sp: argparse.ArgumentParser) -> None:
    sp.add_argument("name", nargs="?", help="the scenario (see --list)")
    sp.add_argument("--list", action="store_true", help="list the scenarios and exit")
    sp.add_argument("--seed", type=int, default=0, help="sensor-noise seed (default 0)")
    sp.add_argument("--out", type=Path, default=Path("runs") / "scenarios",
                    help="folder for NAME.png, NAME.json (and NAME.npz) (default runs/scenarios)")
    sp.add_argument("--set", action="append", default=[], metavar="BLOCK.PARAM=VALUE",
                    help="override a closed-loop graph parameter (repeatable)")
    sp.add_argument("--recording", action="store_true",
                    help="also write the run's recording, NAME.npz (kept if the run fails or is interrupted)")
    sp.add_argument("--gui", action="store_true", help="show the pybullet window")
    sp.add_argument("--quiet", "-q", action="store_true", help="no progress bar")


def main(args: argparse.Namespace) -> int:
    """``cpgflow scenario``: exit 0 if the scenario passed, 1 if it failed."""
    if args.list or not args.name:
        width = max(map(len, SCENARIOS))
        for sc in SCENARIOS.values():
            print(f"{sc.name:{width}s}  {sc.row}: {sc.expect} ({sc.world}, {sc.seconds:g} s)")
        return 0
    from cpgflow.runtime import parse_set
    from cpgflow.runtime.files import write_atomic
    args.out.mkdir(parents=True, exist_ok=True)      # before the run: a bad --out fails at once
    stem = f"{args.name}" if args.seed == 0 else f"{args.name}_seed{args.seed}"
    sets = [*parse_set(args.set), *((("robot.gui", True),) if args.gui else ())]
    npz = args.out / f"{stem}.npz" if args.recording else None
    run = run_scenario(args.name, args.seed, sets, progress=not args.quiet, keep_partial=npz)
    if npz is not None:
        run.rec.save(npz)
    v = verdict(run)
    write_atomic(args.out / f"{stem}.json", json.dumps(v, indent=2) + "\n")
    plot_run(run, args.out / f"{stem}.png", v)
    print(json.dumps({k: v[k] for k in ("scenario", "passed", "measured", "seed")}))
    return 0 if v["passed"] else 1
