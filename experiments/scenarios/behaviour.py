"""What the robot shows at each tick, read from the recording (not from the world).

The behaviour is the one Table 1 gives for the period the selector chose, told apart by the
detector flags where the period alone does not say it; obstacle avoidance is the orienting unit
steering, and the upside-down reflex wins over everything. Table 1, its priority and the
detectors' threshold come from their one source, :mod:`cpgflow.blocks.selector`; what is written
here is only what the robot is seen to do, in the paper's words. The scenarios' figures and the
parcours (``experiments/parcours.py``) count the same behaviours.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from cpgflow.blocks.selector import DEFAULT_PERIOD, PRIORITY, STIMULI, TABLE_1, THRESHOLD
from cpgflow.runtime import Recording

from .paths import PERIOD, U_L, U_R, flag_key

#: the rows of the paper's Table 1, in its order: the stimulus (or what else the robot shows), the
#: behaviour's name and its colour in the plots
DEFAULT, OBSTACLES, OTHER = "default", "obstacles", "other"
ROWS = (
    ("level_floor", "tetrapod (level floor)", "tab:blue"),
    ("up_slope", "fast wave (upward slope)", "tab:orange"),
    ("rough", "fast wave (rough terrain)", "tab:brown"),
    ("losing_contact", "self-untrapping (chaos)", "tab:red"),
    ("down_slope", "transition gait (downward slope)", "tab:olive"),
    ("light", "tripod toward the light", "gold"),
    ("strong_light", "resting (strong light)", "tab:pink"),
    (OBSTACLES, "orienting away from obstacles", "tab:cyan"),
    ("upside_down", "standing upside-down (reflex)", "black"),
    ("predator", "tripod escape (predator)", "tab:purple"),
    (DEFAULT, "slow wave (default)", "tab:green"),
    (OTHER, "other", "0.7"),
)
LABEL = {key: label for key, label, _ in ROWS}
#: behaviours, in the order of the paper's Table 1; colours for the plots
BEHAVIOURS: dict[str, str] = {label: colour for _, label, colour in ROWS}

CHAOS, RESTING = TABLE_1["losing_contact"], TABLE_1["strong_light"]
#: the periods of Table 1 that walk: all but chaos (the control off) and resting
WALKING = tuple(sorted({DEFAULT_PERIOD, *TABLE_1.values()} - {None, CHAOS, RESTING}))
#: every period of Table 1, for the plots' axes
PERIODS = tuple(sorted({DEFAULT_PERIOD, *(p for p in TABLE_1.values() if p is not None)}))

#: the light's behaviours are shown only while the light is seen: a tripod or a standstill without
#: it (a forced p = 4 or 1) is not walking toward a light or resting in one
NEED_THE_LIGHT = ("light", "strong_light")
#: the obstacles rank just below the light: the orienting unit steers away from them only while no
#: light is seen, and a stimulus above the light overrides both
OBSTACLES_BELOW = "light"
#: the orienting unit steers (away from an obstacle) when a side's u rises above this; it is −1
#: while nothing is sensed
STEERING_U = -0.9


def needs_its_flag(stimulus: str) -> bool:
    """Whether a stimulus' behaviour is shown only while its detector is on, not from its period
    alone: one with no period of its own (upside-down), the light's, and one whose period a
    lower-ranked stimulus shares (predator and light p = 4; upward slope and rough ground p = 8:
    the contact detectors can see the foot of a slope as rough ground, so p = 8 alone is the fast
    wave on rough terrain)."""
    period = TABLE_1[stimulus]
    below = PRIORITY[PRIORITY.index(stimulus) + 1 :]
    return period is None or stimulus in NEED_THE_LIGHT or any(TABLE_1[s] == period for s in below)


def walking(p: np.ndarray) -> np.ndarray:
    """True where the period is one of Table 1's walking gaits."""
    return np.isin(p, WALKING)


def _rules(
    p: np.ndarray, on: dict[str, np.ndarray], steering: np.ndarray
) -> Iterator[tuple[str, np.ndarray]]:
    """(row, where it is shown), lowest priority first: a later row overwrites an earlier one."""
    yield DEFAULT, p == DEFAULT_PERIOD
    for stimulus in reversed(PRIORITY):
        if stimulus == OBSTACLES_BELOW:
            yield OBSTACLES, steering & walking(p)
        period = TABLE_1[stimulus]
        shown = np.ones(len(p), bool) if period is None else p == period
        yield stimulus, shown & on[stimulus] if needs_its_flag(stimulus) else shown


def behaviours(rec: Recording, i: int = 0) -> np.ndarray:
    """The behaviour shown at every tick (an array of :data:`BEHAVIOURS` names), from the period
    the selector chose and the detector flags behind it; obstacle avoidance is the orienting unit
    steering while no light is seen; the reflex wins over everything."""
    p = rec[PERIOD][:, i]
    on = {name: rec[flag_key(name)][:, i] > THRESHOLD for name in STIMULI}
    steering = (np.maximum(rec[U_L][:, i], rec[U_R][:, i]) > STEERING_U) & ~on["light"]
    out = np.full(len(p), LABEL[OTHER], dtype=object)
    for row, where in _rules(p, on, steering):
        out[where] = LABEL[row]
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
