"""Self-untrapping (paper Fig. 3D, E) in the trap world: a leg caught in a pit is freed by chaos,
not by a periodic gait. Three seeds, 45 simulated seconds each (the full experiment: twenty, 90 s)."""

import csv
import math

import numpy as np
import pytest

from cpgflow.experiments.closed_loop.graph import closed_loop_graph, simulate
from cpgflow.experiments.closed_loop.paths import FC, FEET
from cpgflow.experiments.untrapping import CHAOS, LEG, Trap, mcnemar_p, table
from cpgflow.robots.worlds import load_world
from cpgflow.runtime.cli import main

SEEDS = 3


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("untrapping")
    assert (
        main(
            [
                "experiment",
                "untrapping",
                "--out",
                str(out),
                "--seeds",
                str(SEEDS),
                "--seconds",
                "45",
                "--periods",
                "5",
                "--workers",
                "1",
                "--quiet",
            ]
        )
        == 0
    )
    with open(out / "untrapping.csv") as f:
        rows = list(csv.DictReader(f))
    return out, rows


@pytest.mark.slow
def test_the_trap_catches_the_right_front_foot_without_ground_contact():
    rec = simulate(closed_loop_graph(world="trap", period=5), 2.0, probes=[FEET])
    trap, foot = Trap.of(load_world("trap")), rec[FEET][:, 0, LEG]
    assert np.all(np.abs(foot[:, 0] - trap.x) < trap.half_x) and np.all(
        np.abs(foot[:, 1] - trap.y) < trap.half_y
    )
    assert np.median(rec[FC[LEG]][:, 0]) < 1.0  # it hangs in the pit: no ground contact


@pytest.mark.slow
def test_chaos_escapes_from_the_trap_and_a_periodic_gait_does_not(run):
    _, rows = run
    chaos = [r for r in rows if r["condition"] == "chaos"]
    periodic = [r for r in rows if r["condition"] == "5"]
    assert len(chaos) == len(periodic) == SEEDS
    assert sum(r["escaped"] == "True" for r in chaos) >= 2, chaos
    assert not any(r["escaped"] == "True" for r in periodic), periodic
    assert all(float(r["chaos_s"]) > 0 for r in chaos)  # it did switch to chaos
    assert all(r["t_leg_freed_s"] for r in chaos)  # the caught leg came out ...
    assert not any(r["t_leg_freed_s"] for r in periodic)  # ... and stays caught without chaos
    assert max(float(r["max_distance_m"]) for r in periodic) < 0.35  # circling the pit on the caught leg


@pytest.mark.slow
def test_the_experiment_writes_the_table_the_plot_and_a_summary_section(run):
    out, _ = run
    table = (out / "untrapping.md").read_text()
    assert "| chaos (normal controller" in table and f"/{SEEDS} |" in table
    summary = (out / "summary.md").read_text()
    assert summary.startswith("## Self-untrapping") and "untrapping.png" in summary and table in summary
    assert (out / "untrapping.png").stat().st_size > 10_000
    assert len(list((out / "worlds").glob("trap_seed*.yaml"))) == SEEDS  # the start pose of each seed


def test_the_paired_comparison_counts_discordant_seeds_and_its_exact_p():
    assert mcnemar_p(6, 0) == pytest.approx(1 / 64) and mcnemar_p(0, 0) == 1.0
    assert mcnemar_p(8, 2) == pytest.approx(sum(math.comb(10, k) for k in (8, 9, 10)) / 1024)
    rows = [
        {
            "condition": c,
            "seed": s,
            "escaped": e,
            "t_escape_s": 1.0 if e else None,
            "t_leg_freed_s": None,
            "chaos_s": 0.0,
        }
        for c, s, e in [
            (CHAOS, 1, True),
            (CHAOS, 2, True),
            (CHAOS, 3, False),
            ("5", 1, False),
            ("5", 2, True),
            ("5", 3, True),
        ]
    ]
    chaos, periodic = table(rows)
    assert chaos["chaos_only"] is None
    assert (periodic["chaos_only"], periodic["this_only"]) == (1, 1) and periodic["p_chaos_better"] == 0.75
