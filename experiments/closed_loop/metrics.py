"""What a closed-loop run did, read from its recording: foot contacts, falls, speed, the summary."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from cpgflow.runtime import Recording

from .paths import CURRENT, FC, INCLINE, PERIOD, POSE, UPSIDE_DOWN

#: a foot is on the ground above this normal force (half the sensor interface's 0..2 N scale)
CONTACT_N = 1.0
#: a fall: the body tilted beyond this (pitch or roll), or the upside-down detector on
FALL_TILT_DEG = 60.0
#: the gaits by their period p (0: control off, chaos)
GAIT_NAMES = {
    0: "chaos",
    1: "resting",
    4: "tripod",
    5: "tetrapod",
    6: "transition",
    8: "fast wave",
    9: "slow wave",
}


def cycle_ticks(period: int) -> int:
    """Ticks per stride of a gait: T = p(2p + 1) (spec §2); 1 for p < 2 (no stride)."""
    return period * (2 * period + 1) if period >= 2 else 1


def contacts(rec: Recording, i: int = 0) -> np.ndarray:
    """(ticks, 6) bool: foot R1..L3 on the ground."""
    return np.stack([rec[k][:, i] > CONTACT_N for k in FC], axis=1)


def falls(rec: Recording, i: int = 0) -> int:
    """How many times the robot fell: tilt beyond FALL_TILT_DEG or upside down (rising edges)."""
    tilt = np.degrees(np.abs(rec[INCLINE][:, i])).max(axis=1)
    down = (tilt > FALL_TILT_DEG) | (rec[UPSIDE_DOWN][:, i] > 0.5)
    return int(np.count_nonzero(down[1:] & ~down[:-1]) + bool(len(down) and down[0]))


def speed(rec: Recording, t_from: float = 0.0, i: int = 0) -> dict[str, float]:
    """Net displacement of the base over [t_from, end] and its speed, forward and sideways
    relative to the heading at t_from, and the change of heading."""
    pose = rec[POSE][:, i]
    k = min(int(round(t_from / rec.dt)), len(pose) - 1)
    d = pose[-1, :2] - pose[k, :2]
    yaw = pose[k, 3]
    seconds = (len(pose) - 1 - k) * rec.dt
    fwd = d[0] * math.cos(yaw) + d[1] * math.sin(yaw)
    side = -d[0] * math.sin(yaw) + d[1] * math.cos(yaw)
    turn = math.degrees(math.remainder(pose[-1, 3] - yaw, 2 * math.pi))
    return {
        "seconds": seconds,
        "distance_m": float(np.hypot(*d)),
        "speed_m_s": float(np.hypot(*d) / seconds) if seconds > 0 else 0.0,
        "forward_m": float(fwd),
        "sideways_m": float(side),
        "turn_deg": float(turn),
    }


def summary(rec: Recording, i: int = 0) -> dict[str, Any]:
    """The main job's summary.json: distance, speed, current, time in each period, falls."""
    pose, p = rec[POSE][:, i], rec[PERIOD][:, i]
    seconds = rec.ticks * rec.dt
    step = np.diff(pose[:, :2], axis=0)
    periods, counts = np.unique(p, return_counts=True)
    return {
        "simulated_s": seconds,
        "ticks": rec.ticks,
        "dt_s": rec.dt,
        "distance_m": float(np.hypot(*(pose[-1, :2] - pose[0, :2]))),
        "path_length_m": float(np.hypot(step[:, 0], step[:, 1]).sum()),
        "forward_x_m": float(pose[-1, 0] - pose[0, 0]),
        "mean_speed_m_s": float(np.hypot(*(pose[-1, :2] - pose[0, :2])) / seconds) if seconds else 0.0,
        "mean_current_A": float(rec[CURRENT][:, i].mean()),
        "time_in_period_s": {
            f"{int(q)} ({GAIT_NAMES.get(int(q), 'period ' + str(int(q)))})": float(c * rec.dt)
            for q, c in zip(periods, counts)
        },
        "period_changes": int(np.count_nonzero(np.diff(p))),
        "falls": falls(rec, i),
        "final_pose": {
            "x_m": float(pose[-1, 0]),
            "y_m": float(pose[-1, 1]),
            "z_m": float(pose[-1, 2]),
            "yaw_deg": float(np.degrees(pose[-1, 3])),
        },
    }
