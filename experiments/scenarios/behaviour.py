"""What the robot shows at each tick, read from the recording (not from the world).

The period the selector chose plus the detector flags behind it, the orienting outputs and the
upside-down reflex. The scenarios' figures and the parcours (``experiments/parcours.py``) count
the same behaviours.
"""
from __future__ import annotations

import numpy as np

from cpgflow.runtime import Recording

from .paths import FLAGS, PERIOD, U_L, U_R, flag_key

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
