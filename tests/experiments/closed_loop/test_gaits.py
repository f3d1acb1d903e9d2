"""Forced gaits on flat ground in real pybullet physics (paper Fig. 3A): the tripod walks, the
resting period stands, and ``cpgflow experiment gaits`` orders the gaits by speed."""

import pytest

from cpgflow.experiments.closed_loop import paths as P
from cpgflow.experiments.closed_loop.graph import closed_loop_graph, simulate, ticks_for
from cpgflow.experiments.closed_loop.metrics import contacts, speed
from cpgflow.runtime.cli import main

pytestmark = pytest.mark.slow


def test_forced_tripod_walks_forward():
    rec = simulate(closed_loop_graph(world="flat", period=4), 12.0)
    # from 4 s on: the left legs get their first commands after τ_L + 2τ = 126 ticks (4.7 s)
    s = speed(rec, t_from=4.0)
    assert s["forward_m"] > 0.3, s  # 5-7 cm/s
    assert abs(s["sideways_m"]) < 0.5 * s["forward_m"]
    assert (rec[P.PERIOD] == 4).all()
    assert rec[P.POSE][:, 0, 2].min() > 0.1  # the body never touched the ground
    on = contacts(rec)[ticks_for(rec.dt, 4.0) :]
    a, b = on[:, [0, 2, 4]], on[:, [1, 3, 5]]  # tripods R1 R3 L2 | R2 L1 L3
    assert ((~a).all(axis=1) & (~b).all(axis=1)).mean() < 0.02  # (almost) never both in the air
    assert (~a).all(axis=1).mean() > 0.05 and (~b).all(axis=1).mean() > 0.05


def test_resting_period_stands_still_on_six_feet():
    rec = simulate(closed_loop_graph(world="flat", period=1), 8.0)
    s = speed(rec, t_from=5.5)  # every leg has its (constant) command by 4.7 s
    assert s["distance_m"] < 0.002 and abs(s["turn_deg"]) < 0.5, s
    assert contacts(rec)[-30:].all()


def test_every_forced_gait_walks_forward_in_20_s_tripod_fastest_slow_wave_slowest(tmp_path):
    assert (
        main(
            [
                "experiment",
                "gaits",
                "--periods",
                "4,5,6,8,9",
                "--seconds",
                "20",
                "--out",
                str(tmp_path),
                "--quiet",
            ]
        )
        == 0
    )
    rows = (tmp_path / "gaits.csv").read_text().splitlines()
    assert rows[0].startswith("period,gait,strides,seconds,speed_m_s,forward_m")
    cols = {int(r.split(",")[0]): r.split(",") for r in rows[1:]}
    speeds = {p: float(c[4]) for p, c in cols.items()}
    assert all(float(c[5]) > 0.1 for c in cols.values()), cols  # > 10 cm forward each
    assert speeds[4] > speeds[5] > speeds[6] > speeds[8] > speeds[9] > 0.005, speeds
    assert (tmp_path / "gaits.png").stat().st_size > 0
