"""The twelve judges of Table 1, each with its thresholds as named parameters.

A judge reads a :class:`~.model.Run` and returns its :class:`~.model.Check` values, chosen to
test the behaviour rather than the noise (every threshold has the measured margin next to it in
``docs/results.md``).
"""

from __future__ import annotations

import math

import numpy as np

from cpgflow.blocks.selector import DEFAULT_PERIOD, TABLE_1

from ..closed_loop import LEGS, contacts, cycle_ticks, speed
from .behaviour import WALKING, walking
from .events import turn_back, turn_over
from .model import Check, Event, Run, scenario, share
from .paths import REFLEX, ROBOT_UD, TARGETS


def _phases(on: np.ndarray, period_ticks: int) -> np.ndarray:
    """Phase (cycles, 0..1) of each leg's stance signal at the stride frequency 1/T."""
    t = np.arange(len(on))
    z = ((on - on.mean(axis=0)) * np.exp(-2j * np.pi * t / period_ticks)[:, None]).sum(axis=0)
    return (np.angle(z) / (2 * np.pi)) % 1.0


def _apart(a: float, b: float) -> float:
    """Distance of two phases in cycles (0..0.5)."""
    return abs((a - b + 0.5) % 1.0 - 0.5)


# Level floor ---------------------------------------------------------------------------------
LEVEL = dict(
    settle_s=8.0, min_share=0.95, gait_from_s=12.0, max_pair_lag=0.1, max_spacing_error=0.1, min_forward_m=0.3
)


@scenario(
    "level_floor", "Level floor", "scenario_level", 40.0, f"p = {TABLE_1['level_floor']}, tetrapod gait"
)
def judge_level_floor(run: Run, t=LEVEL):
    """Walking on level floor: the selector settles on p = 5 and the footfall (the foot contact
    sensors, not the commands) is a tetrapod: three diagonal pairs R3+L2, R2+L1, R1+L3, each
    stepping together, a third of a stride after each other."""
    p = TABLE_1["level_floor"]
    on_p = share(run.p[run.k(t["settle_s"]) :] == p)
    on = contacts(run.rec)[run.k(t["gait_from_s"]) :].astype(float)
    ph = dict(zip(LEGS, _phases(on, cycle_ticks(p))))
    pairs = (("R3", "L2"), ("R2", "L1"), ("R1", "L3"))
    pair_lag = max(_apart(ph[a], ph[b]) for a, b in pairs)
    mid = sorted(((ph[a] + ph[b] + (1.0 if abs(ph[a] - ph[b]) > 0.5 else 0.0)) / 2) % 1.0 for a, b in pairs)
    gaps = [(mid[1] - mid[0]), (mid[2] - mid[1]), (1.0 + mid[0] - mid[2])]
    spacing = max(abs(g - 1 / 3) for g in gaps)
    return [
        Check(f"share of p = {p} after settling", on_p, ">=", t["min_share"]),
        Check("diagonal pairs: largest phase lag (cycles)", pair_lag, "<=", t["max_pair_lag"]),
        Check(
            "pairs a third of a stride apart: largest error (cycles)", spacing, "<=", t["max_spacing_error"]
        ),
        Check("forward (m)", speed(run.rec, t["settle_s"])["forward_m"], ">=", t["min_forward_m"]),
    ]


# Slopes ---------------------------------------------------------------------------------------
def _segment_x(world, index: int) -> tuple[float, float]:
    """x where terrain segment ``index`` starts and ends."""
    t = world.terrain
    x0 = t.x0 + sum(s.length for s in t.segments[:index])
    return x0, x0 + t.segments[index].length


#: the feet reach 0.15 m behind the base and 0.3 m ahead of it: the robot stands wholly on a
#: segment while its base is this far inside it, its hind feet 10 cm in (the contact detectors
#: need a few seconds to forget the transition)
HIND_REACH, FRONT_REACH = 0.25, 0.3


def _wholly_on(run: Run, index: int) -> np.ndarray:
    x0, x1 = _segment_x(run.world, index)
    x = run.pose[:, 0]
    return (x > x0 + HIND_REACH) & (x < x1 - FRONT_REACH)


SLOPE = dict(min_share=0.9, min_seconds_on=20.0, min_height_m=0.03)


@scenario(
    "up_slope", "Upward slope", "scenario_slope_up", 110.0, f"p = {TABLE_1['up_slope']}, fast wave gait"
)
def judge_up_slope(run: Run, t=SLOPE):
    """Walking onto a 10° upward slope: while the robot stands wholly on the slope the period is 8,
    and it climbs. (At the foot of the slope the middle legs hang in the air: the contact
    detectors see rough ground, which also gives p = 8.)"""
    p = TABLE_1["up_slope"]
    on = _wholly_on(run, 1)
    z = run.pose[:, 2]
    rise = float(z[on][-1] - z[on][0]) if on.any() else 0.0
    return [
        Check("seconds wholly on the slope", on.sum() * run.dt, ">=", t["min_seconds_on"]),
        Check(f"share of p = {p} on the slope", share(run.p == p, on), ">=", t["min_share"]),
        Check("climbed on the slope (m)", rise, ">=", t["min_height_m"]),
    ]


@scenario(
    "down_slope",
    "Downward slope",
    "scenario_slope_down",
    80.0,
    f"p = {TABLE_1['down_slope']}, transition gait",
)
def judge_down_slope(run: Run, t=SLOPE):
    """Walking down a 10° slope: while the robot stands wholly on the slope the period is 6, and
    it walks down. (At the crest the front and hind legs hang in the air: rough ground for the
    contact detectors, or for a few seconds even lost ground contact.)"""
    p = TABLE_1["down_slope"]
    on = _wholly_on(run, 1)
    z = run.pose[:, 2]
    descent = float(z[on][0] - z[on][-1]) if on.any() else 0.0
    return [
        Check("seconds wholly on the slope", on.sum() * run.dt, ">=", t["min_seconds_on"]),
        Check(f"share of p = {p} on the slope", share(run.p == p, on), ">=", t["min_share"]),
        Check("descended on the slope (m)", descent, ">=", t["min_height_m"]),
    ]


# Rough terrain ---------------------------------------------------------------------------------
ROUGH = dict(min_share=0.8, min_seconds_on=40.0, max_level_share=0.05)


@scenario(
    "rough", "Rough terrain (hole areas)", "scenario_rough", 110.0, f"p = {TABLE_1['rough']}, fast wave gait"
)
def judge_rough(run: Run, t=ROUGH):
    """Rough ground with holes: while the robot stands wholly on it the period is 8 (chaos, when
    the feet lose the ground, is Table 1's answer to a trap and allowed), and the tetrapod of level
    floor does not come back."""
    p, level = TABLE_1["rough"], TABLE_1["level_floor"]
    on = _wholly_on(run, 1)
    return [
        Check("seconds wholly on rough ground", on.sum() * run.dt, ">=", t["min_seconds_on"]),
        Check(f"share of p = {p} on rough ground", share(run.p == p, on), ">=", t["min_share"]),
        Check(f"share of p = {level} on rough ground", share(run.p == level, on), "<=", t["max_level_share"]),
    ]


# Losing ground contact -------------------------------------------------------------------------
TRAP = dict(max_onset_s=25.0, min_chaos_s=3.0, max_freed_s=60.0, last_s=15.0, min_periodic_share=0.9)


@scenario("losing_contact", "Losing ground contact", "trap", 120.0, "chaos (control off), self-untrapping")
def judge_losing_contact(run: Run, t=TRAP):
    """A leg in a hole (paper Fig. 3D, E): the right front foot starts hanging in a square pit
    without ground contact (``robots/worlds/trap.yaml``). The leg told to stand finds no ground
    where the other legs do: the control goes off (chaos); the leg comes out of the pit and stays
    out, and the robot walks on with a periodic gait."""
    from ..untrapping import Trap, escape_times

    chaos = run.p == TABLE_1["losing_contact"]
    onset = float(np.argmax(chaos) * run.dt) if chaos.any() else float("nan")
    freed, _ = escape_times(run.rec, Trap.of(run.world))
    last = slice(run.rec.ticks - run.k(t["last_s"]), None)
    return [
        Check("control off (chaos) after (s)", onset, "<=", t["max_onset_s"]),
        Check("seconds of chaos", chaos.sum() * run.dt, ">=", t["min_chaos_s"]),
        Check(
            "caught leg out of the pit for good after (s)",
            float("nan") if freed is None else freed,
            "<=",
            t["max_freed_s"],
        ),
        Check(
            f"share of periodic gaits in the last {t['last_s']:g} s",
            share(walking(run.p[last])),
            ">=",
            t["min_periodic_share"],
        ),
    ]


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


@scenario(
    "light",
    "Light stimuli",
    "scenario_light",
    70.0,
    f"p = {TABLE_1['light']}, tripod gait and orienting toward the light",
)
def judge_light(run: Run, t=LIGHT):
    """A lamp 1.5 m away, 35° to the left: while the light is seen (and before it is strong) the
    period is 4, the heading turns toward the lamp (it faces the lamp when 0.8 m away), and the
    robot walks up to it (its LDRs within 0.5 m, where the light is strong and the robot rests)."""
    dist, bearing = _lamp_geometry(run)
    lit = run.flag("light") & ~run.flag("strong_light")
    k_near = int(np.argmax(dist < t["approach_m"])) if (dist < t["approach_m"]).any() else run.rec.ticks - 1
    turned = abs(bearing[0]) - abs(bearing[: k_near + 1]).min()
    p = TABLE_1["light"]
    return [
        Check(f"share of p = {p} while light is seen", share(run.p == p, lit), ">=", t["min_share"]),
        Check("bearing error reduced by (deg)", turned, ">=", t["min_turn_deg"]),
        Check(
            f"bearing error {t['approach_m']:g} m from the lamp (deg)",
            abs(bearing[k_near]),
            "<=",
            t["max_bearing_deg"],
        ),
        Check("closest distance of the LDRs to the lamp (m)", dist.min(), "<=", t["reach_m"]),
    ]


STRONG = dict(min_share=0.95, still_s=10.0, max_still_m=0.01)


@scenario(
    "strong_light",
    "Strong light stimuli",
    "scenario_strong_light",
    45.0,
    f"p = {TABLE_1['strong_light']}, resting",
)
def judge_strong_light(run: Run, t=STRONG):
    """A strong lamp ahead: the robot walks toward it (light), and where the light is strong the
    period is 1 and the robot stops."""
    p = TABLE_1["strong_light"]
    strong = run.flag("strong_light")
    k0 = int(np.argmax(strong)) if strong.any() else run.rec.ticks
    after = slice(min(k0 + run.k(1.0), run.rec.ticks), None)
    last = run.pose[-run.k(t["still_s"]) :, :2]
    moved = float(np.hypot(*(last[-1] - last[0]))) if len(last) else float("nan")
    return [
        Check("seconds of strong light", strong.sum() * run.dt, ">=", t["still_s"] + 5.0),
        Check(f"share of p = {p} in strong light", share(run.p[after] == p), ">=", t["min_share"]),
        Check(f"moved in the last {t['still_s']:g} s (m)", moved, "<=", t["max_still_m"]),
    ]


# Obstacles --------------------------------------------------------------------------------------
OBST = dict(min_turn_deg=30.0, min_clearance_m=0.0, past_m=0.3)


@scenario(
    "obstacles",
    "Obstacles",
    "scenario_obstacles",
    90.0,
    f"any of p = {', '.join(map(str, WALKING))}; orienting away",
    watch_obstacles=True,
)
def judge_obstacles(run: Run, t=OBST):
    """A box ahead and walls to the sides: the robot turns away from what its front IR sensors see,
    walks past the box, and never touches an obstacle (any part of the robot, every tick)."""
    yaw = np.unwrap(run.pose[:, 3])
    box = run.world.obstacles[0]
    return [
        Check("ticks touching an obstacle", float(np.sum(run.touching)), "<=", 0.0),
        Check("closest approach (m)", float(np.min(run.clearance)), ">", t["min_clearance_m"]),
        Check("largest heading change (deg)", float(np.degrees(np.ptp(yaw))), ">=", t["min_turn_deg"]),
        Check(
            "base beyond the first box (m)", float(run.pose[:, 0].max() - box.position[0]), ">=", t["past_m"]
        ),
        Check("share of walking periods", share(walking(run.p)), ">=", 0.95),
    ]


# Upside-down ------------------------------------------------------------------------------------
UD = dict(turn_over_s=10.0, turn_back_s=22.0, max_moved_m=0.03, walk_s=12.0, min_walk_m=0.1)


@scenario(
    "upside_down",
    "Turned upside-down",
    "scenario_level",
    36.0,
    "any period; standing upside-down (reflex)",
    events=(
        Event(UD["turn_over_s"], turn_over, "turned over"),
        Event(UD["turn_back_s"], turn_back, "turned back"),
    ),
)
def judge_upside_down(run: Run, t=UD):
    """Turned on its back after 10 s and back on its feet at 22 s: while the upside-down detector is
    on, the reflex holds the protective posture (every command constant, nothing thrashes, the
    period in use is kept), and walking resumes once it is righted."""
    ud = run.rec[ROBOT_UD][:, 0] > 0.5
    held = np.zeros_like(ud)
    held[2:] = ud[2:] & ud[1:-1] & ud[:-2]  # the detector and the reflex each take a tick
    m = run.rec[REFLEX][:, 0]
    posture_err = float(np.abs(m[held] - run.posture).max()) if held.any() else float("nan")
    targets = run.rec[TARGETS][:, 0]
    change = np.abs(np.diff(targets, axis=0)).max(axis=1)
    thrash = float(change[held[1:] & held[:-1]].max()) if held.any() else float("nan")
    xy = run.pose[held, :2]
    moved = float(np.hypot(*(xy[-1] - xy[0]))) if held.any() else float("nan")
    p_held = run.p[held]
    kept = float(np.all(p_held == run.p[max(int(np.argmax(ud)) - 1, 0)])) if held.any() else 0.0
    k_back = run.k(t["turn_back_s"] + 1.0)
    k_walked = min(k_back + run.k(t["walk_s"]), run.rec.ticks - 1)
    walked = float(np.hypot(*(run.pose[k_walked, :2] - run.pose[k_back, :2])))
    return [
        Check("seconds upside-down", held.sum() * run.dt, ">=", 8.0),
        Check("posture error while upside-down", posture_err, "<=", 1e-9),
        Check("largest joint target change per tick while upside-down (rad)", thrash, "<=", 1e-9),
        Check("moved while upside-down (m)", moved, "<=", t["max_moved_m"]),
        Check("period kept while upside-down", kept, ">=", 1.0),
        Check(f"walked in {t['walk_s']:g} s after righting (m)", walked, ">=", t["min_walk_m"]),
    ]


# Predator -----------------------------------------------------------------------------------------
PRED = dict(min_share=0.95, min_speedup=1.3, min_away_m=0.1)


def _judge_predator(run: Run, t=PRED):
    attack = run.world.predators[0]
    k0 = run.k(attack.time)
    p = TABLE_1["predator"]
    escaping = run.p[k0:] == p
    if escaping.any():  # the escape starts ...
        k0 += int(np.argmax(escaping))
        rest = run.p[k0:] == p
        k1 = k0 + (int(np.argmin(rest)) if not rest.all() else len(rest))  # ... and ends
    else:
        k1 = k0 + 1
    kb = max(0, k0 - (k1 - k0))  # as long, before it

    def pace(a: int, b: int) -> float:
        xy = run.pose[[a, b], :2]
        return float(np.hypot(*(xy[1] - xy[0]))) / max((b - a) * run.dt, 1e-9)

    # where the attack came from: 0.5 m from the robot's base, at the attack's bearing at onset
    yaw0 = run.pose[k0, 3] + math.radians(attack.bearing_deg)
    src = run.pose[k0, :2] + 0.5 * np.array([math.cos(yaw0), math.sin(yaw0)])
    away = float(np.hypot(*(run.pose[k1 - 1, :2] - src)) - np.hypot(*(run.pose[k0, :2] - src)))
    active = slice(k0 + run.k(0.5), run.k(attack.time + attack.duration))
    return [
        Check(f"share of p = {p} during the attack", share(run.p[active] == p), ">=", t["min_share"]),
        Check("seconds of escape", (k1 - k0) * run.dt, ">=", attack.duration),
        Check(
            "speed while escaping / before the attack",
            pace(k0, k1 - 1) / max(pace(kb, k0), 1e-9),
            ">=",
            t["min_speedup"],
        ),
        Check("moved away from the attack (m)", away, ">=", t["min_away_m"]),
    ]


@scenario(
    "predator_aw",
    "Attack of a predator (auditory-wind)",
    "scenario_predator",
    32.0,
    f"p = {TABLE_1['predator']}, tripod escape",
)
def judge_predator_aw(run: Run):
    """A predator attacks from behind at 12 s (the auditory-wind detector, 2 s): the period is 4
    during the attack and for seconds after it, and while it escapes the robot moves away from
    the attack faster than it walked before (the tetrapod of level floor)."""
    return _judge_predator(run)


@scenario(
    "predator_ir7",
    "Attack of a predator (rear infra-red)",
    "scenario_predator_ir7",
    32.0,
    f"p = {TABLE_1['predator']}, tripod escape",
)
def judge_predator_ir7(run: Run):
    """Something appears 0.3 m behind the robot at 12 s (seen only by the rear IR7 sensor; the
    auditory-wind detector stays silent): as for the auditory attack."""
    return _judge_predator(run)


# Default -----------------------------------------------------------------------------------------
DEFAULT = dict(settle_s=10.0, min_share=0.95, min_forward_m=0.1)


@scenario(
    "default",
    "Default (no specific input)",
    "scenario_default",
    40.0,
    f"p = {DEFAULT_PERIOD}, slow wave gait",
)
def judge_default(run: Run, t=DEFAULT):
    """A gentle 4° incline in the dark: not level floor (released above 2.9°), not a slope
    (released below 5.2°), nothing else sensed: the default period 9, the slow wave, walks up it."""
    p = DEFAULT_PERIOD
    return [
        Check(
            f"share of p = {p} after settling",
            share(run.p[run.k(t["settle_s"]) :] == p),
            ">=",
            t["min_share"],
        ),
        Check("forward (m)", speed(run.rec, t["settle_s"])["forward_m"], ">=", t["min_forward_m"]),
    ]
