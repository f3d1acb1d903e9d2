"""Self-untrapping (paper Fig. 3D, E): the right front foot R1 starts in a hole of one of three
shapes; the shipped controller (chaos) against every forced periodic gait and the switch to the
fast wave. Real pybullet only for a second or two; the escape rule and the table on recordings
and rows made here."""

import csv
import math

import numpy as np
import pytest

from cpgflow.experiments.closed_loop.graph import closed_loop_graph, simulate
from cpgflow.experiments.closed_loop.paths import FC, FEET, POSE
from cpgflow.experiments.untrapping import (
    AWAY_M,
    CHAOS,
    CONDITIONS,
    LEG,
    POOLED,
    WORLDS,
    Trap,
    TrapError,
    condition_sets,
    escape_times,
    table,
)
from cpgflow.robots.model import HexapodParams
from cpgflow.robots.worlds import load_world
from cpgflow.runtime.cli import main
from cpgflow.runtime.recording import Recording
from cpgflow.sweep.report import mcnemar_p, wilson

DT = 0.1


def test_three_hole_shapes_one_world_each_with_a_hole_under_r1_and_no_kerb():
    assert len(WORLDS) >= 3
    for name in WORLDS:
        w = load_world(name)
        assert not w.obstacles and w.doc  # the rim is the floor's edge; the file says why its numbers
        assert all(s.kind == "flat" for s in w.terrain.segments)  # level floor to walk away on
    sizes = {tuple(load_world(n).terrain.holes[0].size) for n in WORLDS}
    assert len(sizes) == len(WORLDS)


@pytest.mark.parametrize("world", WORLDS)
def test_r1_starts_hanging_in_the_hole_without_ground_contact_and_never_finds_its_bottom(world):
    """The shipped controller, one second: R1's foot stays over the hole, FC1 reads no contact,
    and the foot, commanded down in stance, stays far above the hole's floor."""
    rec = simulate(closed_loop_graph(world=world), 1.0, probes=[FEET])
    w = load_world(world)
    trap, hole = Trap.of(w), w.terrain.holes[0]
    foot = rec[FEET][:, 0, LEG]
    assert trap.inside(foot[:, :2]).all()
    assert rec[FC[LEG]][:, 0].max() < 1.0  # N: no ground under it
    assert rec[POSE][:, 0, 2].min() > 0.14  # the body stands on the other legs (0.16 m at the start)
    foot_radius = HexapodParams().leg.foot_radius
    assert foot[:, 2].min() < foot_radius  # pushed down in stance below where the floor would hold it ...
    assert foot[:, 2].min() - foot_radius > -hole.depth + 0.05  # ... yet 5 cm and more above the bottom


def recording(foot_xy, base_xy) -> Recording:
    """A recording with R1's foot and the base along the given (ticks, 2) tracks."""
    foot_xy, base_xy = np.asarray(foot_xy, float), np.asarray(base_xy, float)
    n = len(foot_xy)
    feet = np.zeros((n, 1, 6, 3))
    feet[:, 0, LEG, :2] = foot_xy
    pose = np.zeros((n, 1, 4))
    pose[:, 0, :2] = base_xy
    return Recording(np.arange(n), {FEET: feet, POSE: pose}, dt=DT)


TRENCH = Trap(x=0.3, y=-0.15, half_x=0.15, half_y=0.06)  # 30 x 12 cm


def test_the_leg_is_freed_after_its_last_tick_over_the_footprint_and_escape_comes_after():
    n = 100
    foot = np.tile([0.3, -0.15], (n, 1))
    foot[40:] = [0.3, -0.25]  # out sideways at tick 40 ...
    foot[55] = [0.44, -0.14]  # ... in again, inside the far end, at tick 55: freed at 56
    base = np.zeros((n, 2))
    base[:, 0] = np.linspace(0.0, 1.2, n)  # walks on along x
    freed, escaped = escape_times(recording(foot, base), TRENCH)
    assert freed == pytest.approx(5.6)
    # measured from the trench's far end (x 0.45) and side (0.09 m off the base's track), not its centre
    first_far = np.flatnonzero(np.hypot(np.maximum(base[:, 0] - 0.45, 0.0), 0.09) > AWAY_M)[0]
    assert escaped == pytest.approx(first_far * DT)


def test_a_robot_far_away_with_its_leg_still_over_the_hole_has_not_escaped():
    n = 50
    base = np.tile([2.0, 2.0], (n, 1))
    assert escape_times(recording(np.tile([0.3, -0.15], (n, 1)), base), TRENCH) == (None, None)
    foot = np.tile([0.3, -0.25], (n, 1))  # freed from the start, but standing beside the trench
    freed, escaped = escape_times(recording(foot, np.tile([0.3, 0.0], (n, 1))), TRENCH)
    assert freed == 0.0 and escaped is None


def test_the_footprint_distance_is_zero_over_the_hole_and_euclidean_beyond_a_corner():
    d = TRENCH.distance(np.array([[0.3, -0.15], [0.3, 0.0], [0.45 + 0.3, -0.21 - 0.4]]))
    assert d == pytest.approx([0.0, 0.09, 0.5])


def rows_of(spec):
    """Rows for ``table`` from (world, condition, seed, escaped)."""
    return [
        {
            "world": w,
            "condition": c,
            "seed": s,
            "escaped": e,
            "t_escape_s": 10.0 * s if e else None,
            "t_leg_freed_s": 1.0 if e else None,
            "chaos_s": 0.0,
        }
        for w, c, s, e in spec
    ]


def test_the_table_gives_wilson_intervals_and_paired_mcnemar_per_shape_and_pooled():
    assert mcnemar_p(6, 0) == pytest.approx(1 / 64) and mcnemar_p(0, 0) == 1.0
    assert mcnemar_p(8, 2) == pytest.approx(sum(math.comb(10, k) for k in (8, 9, 10)) / 1024)
    spec = [(w, CHAOS, s, True) for w in ("a", "b") for s in range(1, 5)]
    spec += [("a", "5", s, s == 1) for s in range(1, 5)]  # chaos alone: seeds 2, 3, 4
    spec += [("b", "5", s, s in (1, 2)) for s in range(1, 5)]  # chaos alone: 3, 4
    by = {(r["world"], r["condition"]): r for r in table(rows_of(spec))}
    assert set(by) == {(w, c) for w in ("a", "b", POOLED) for c in (CHAOS, "5")}
    a5, b5, all5 = by["a", "5"], by["b", "5"], by[POOLED, "5"]
    assert (a5["escaped"], a5["seeds"], a5["chaos_only"], a5["this_only"]) == (1, 4, 3, 0)
    assert a5["p_chaos_better"] == pytest.approx(1 / 8) and b5["p_chaos_better"] == pytest.approx(1 / 4)
    # pooled: pairs are (shape, seed), so the same seed in two shapes is two pairs
    assert (all5["escaped"], all5["seeds"], all5["chaos_only"], all5["this_only"]) == (3, 8, 5, 0)
    assert all5["p_chaos_better"] == pytest.approx(1 / 32)
    assert (all5["low"], all5["high"]) == pytest.approx(wilson(3, 8))
    assert by["a", CHAOS]["median_escape_s"] == 25.0 and by["a", CHAOS]["p_chaos_better"] is None


def test_freeing_the_leg_is_compared_in_pairs_too_whatever_the_escape():
    spec = [("a", CHAOS, s, False) for s in range(1, 6)] + [("a", "9", s, False) for s in range(1, 6)]
    rows = rows_of(spec)
    for r in rows:  # chaos frees the leg in every pair, the slow wave in none; neither escapes
        r["t_leg_freed_s"] = 3.0 if r["condition"] == CHAOS else None
    r9 = table(rows)[1]
    assert (r9["chaos_only"], r9["this_only"], r9["p_chaos_better"]) == (0, 0, 1.0)
    assert (r9["freed_chaos_only"], r9["freed_this_only"]) == (5, 0)
    assert r9["freed_p_chaos_better"] == pytest.approx(1 / 32)


def test_conditions_are_chaos_every_periodic_gait_and_the_switch_with_no_other_parameter():
    assert CONDITIONS == (CHAOS, "4", "5", "6", "8", "9", "lc8")
    assert condition_sets(CHAOS) == (None, [])  # the shipped controller, unchanged
    assert condition_sets("9") == (9, [])
    (period, sets) = condition_sets("lc8")
    assert period is None and len(sets) == 1 and sets[0][1] == {"losing_contact": 8}
    with pytest.raises(TrapError, match="'p5' is neither chaos, a period K"):
        condition_sets("p5")


def refused(argv, capsys) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return err


def test_a_bad_shape_or_condition_is_a_located_error(tmp_path, capsys):
    run = ["experiment", "untrapping", "--out", str(tmp_path / "o")]
    err = refused([*run, "--worlds", "trap,pit"], capsys)
    assert "command line: --worlds trap,pit: no world 'pit'" in err and "trap_slot" in err
    err = refused([*run, "--worlds", "flat"], capsys)
    assert "--worlds flat: world 'flat' has no hole" in err
    assert "--periods 5,x: 'x' is neither a period K" in refused([*run, "--periods", "5,x"], capsys)
    sweep = tmp_path / "s.yaml"
    sweep.write_text("name: u\nrun: untrapping\naxes:\n  world: [trap, flat]\n  condition: [chaos, '5']\n")
    assert f"{sweep}:4:3: world: world 'flat' has no hole" in refused(
        ["sweep", str(sweep), "--out", str(tmp_path / "s"), "--dry-run"], capsys
    )
    sweep.write_text("name: u\nrun: untrapping\naxes:\n  condition: [chaos, p5]\n")
    assert "'p5' is neither chaos" in refused(["sweep", str(sweep), "--out", str(tmp_path / "s")], capsys)


def test_the_experiment_writes_per_shape_rows_the_table_the_figure_and_a_summary(tmp_path):
    """End to end, small: one seed, chaos and the tetrapod, two shapes, 4 s."""
    out = tmp_path / "u"
    argv = ["experiment", "untrapping", "--out", str(out), "--seeds", "1", "--seconds", "4"]
    assert main([*argv, "--periods", "5", "--worlds", "trap,trap_slot", "--workers", "1", "--quiet"]) == 0
    with open(out / "untrapping.csv") as f:
        rows = list(csv.DictReader(f))
    assert all(r["fell"] in ("True", "False") for r in rows)
    assert [(r["seed"], r["world"], r["condition"]) for r in rows] == [
        ("1", w, c) for w in ("trap", "trap_slot") for c in (CHAOS, "5")
    ]  # seed-major
    md = (out / "untrapping.md").read_text()
    assert "| `trap_slot` | periodic p = 5 (tetrapod), forced | " in md and f"| **{POOLED}** |" in md
    summary = (out / "summary.md").read_text()
    assert summary.startswith("## Self-untrapping") and "untrapping.png" in summary and md in summary
    assert (out / "untrapping.png").stat().st_size > 10_000
    assert {p.name for p in (out / "worlds").glob("*.yaml")} == {"trap_seed1.yaml", "trap_slot_seed1.yaml"}


def test_the_figure_shows_a_trial_in_which_chaos_ran_and_escaped_where_the_periodic_gait_did_not():
    from cpgflow.experiments.untrapping import pick_pair

    def row(condition, seed, escaped, chaos_s=0.0, t=30.0):
        return {
            "condition": condition,
            "seed": seed,
            "world": "trap",
            "escaped": escaped,
            "chaos_s": chaos_s,
            "t_escape_s": t if escaped else None,
        }

    rows = [
        row("chaos", 1, True, chaos_s=0.0, t=20.0),  # escaped by walking: chaos never ran
        row("chaos", 2, True, chaos_s=5.0, t=35.0),  # chaos ran, and the tetrapod failed here
        row("chaos", 3, True, chaos_s=4.0, t=25.0),  # chaos ran, but the tetrapod escaped too
        row("5", 1, False),
        row("5", 2, False),
        row("5", 3, True),
    ]
    d, e = pick_pair(rows, "5")
    assert (d["seed"], d["condition"], e["seed"], e["condition"]) == (2, "chaos", 2, "5")
    rows[3]["escaped"] = True  # no contrast left: the median of the trials in which chaos ran
    assert pick_pair(rows, "5")[0]["seed"] in (2, 3)
