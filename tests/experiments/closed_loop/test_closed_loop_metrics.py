"""What a run did, read from a recording: contacts, falls and speed on synthetic recordings (no
physics)."""

import math

import numpy as np
import pytest

from cpgflow.experiments.closed_loop import paths as P
from cpgflow.experiments.closed_loop.metrics import CONTACT_N, contacts, falls, speed, summary
from cpgflow.runtime import Recording

DT = 0.1


def recording(pose: np.ndarray, **extra) -> Recording:
    n = len(pose)
    data = {
        P.POSE: pose[:, None],
        P.INCLINE: np.zeros((n, 1, 2)),
        P.UPSIDE_DOWN: np.zeros((n, 1)),
        P.CURRENT: np.full((n, 1), 3.0),
        P.PERIOD: np.full((n, 1), 5),
        **{fc: np.full((n, 1), 2 * CONTACT_N) for fc in P.FC},
    }
    data.update(extra)
    return Recording(np.arange(n), data, DT)


def straight(n: int, heading: float, v: float = 0.1) -> np.ndarray:
    s = np.arange(n) * v * DT
    return np.stack(
        [s * math.cos(heading), s * math.sin(heading), np.full(n, 0.15), np.full(n, heading)], axis=1
    )


def test_speed_is_forward_along_the_heading_at_the_start():
    rec = recording(straight(101, math.radians(30)))
    s = speed(rec)
    assert s["seconds"] == pytest.approx(10.0) and s["speed_m_s"] == pytest.approx(0.1)
    assert s["forward_m"] == pytest.approx(1.0) and s["sideways_m"] == pytest.approx(0.0, abs=1e-12)
    assert s["turn_deg"] == pytest.approx(0.0)


def test_a_foot_is_on_the_ground_above_the_contact_force():
    lifted = np.full((11, 1), 0.5 * CONTACT_N)
    on = contacts(recording(straight(11, 0.0), **{P.FC[2]: lifted}))
    assert on.shape == (11, 6) and on[:, 2].sum() == 0 and on[:, [0, 1, 3, 4, 5]].all()


def test_falls_count_each_time_the_robot_tips_over_or_turns_upside_down():
    im = np.zeros((30, 1, 2))
    im[5:8, 0, 0] = math.radians(70)  # tipped forward
    ud = np.zeros((30, 1))
    ud[20:25] = 1.0  # upside down
    rec = recording(straight(30, 0.0), **{P.INCLINE: im, P.UPSIDE_DOWN: ud})
    assert falls(rec) == 2
    assert summary(rec)["falls"] == 2 and summary(rec)["time_in_period_s"] == {
        "5 (tetrapod)": pytest.approx(3.0)
    }
