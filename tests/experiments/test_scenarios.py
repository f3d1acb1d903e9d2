"""Table 1 of the paper in the closed loop: every scenario (experiments/scenarios/) passes its
judge with the default seed and a second one, and the parcours shows at least eight behaviours in
one run. Each scenario runs 32-150 s of simulated time (2-10 s of wall time); the parcours 540 s."""

import itertools
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from conftest import interrupt_cli

import cpgflow.graphs
from cpgflow.blocks.selector import DEFAULT_PERIOD, PRIORITY, STIMULI, period_for
from cpgflow.experiments.closed_loop import GRAPH, PERIOD
from cpgflow.experiments.parcours import SECONDS, distinct, run_parcours, shown
from cpgflow.experiments.scenarios import SCENARIOS, behaviours, episodes, run_scenario
from cpgflow.experiments.scenarios.behaviour import LABEL
from cpgflow.experiments.scenarios.paths import U_L, U_R, flag_key
from cpgflow.runtime import Graph, GraphError, Recording
from cpgflow.runtime.cli import main

SEEDS = (0, 1)


@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", list(SCENARIOS))
def test_scenario_passes_its_judge(name, seed, tmp_path, capsys):
    code = main(["scenario", name, "--seed", str(seed), "--out", str(tmp_path), "-q"])
    printed = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    stem = name if seed == 0 else f"{name}_seed{seed}"
    verdict = json.loads((tmp_path / f"{stem}.json").read_text())
    failed = [c for c in verdict["checks"] if not c["passed"]]
    assert code == 0 and verdict["passed"] and printed["passed"], failed
    assert printed["scenario"] == name and printed["measured"] == verdict["measured"]
    assert (tmp_path / f"{stem}.png").stat().st_size > 0


def test_scenario_list_names_every_table_1_row(capsys):
    assert main(["scenario", "--list"]) == 0
    out = capsys.readouterr().out
    rows = {
        "Level floor",
        "Upward slope",
        "Rough terrain",
        "Losing ground contact",
        "Downward slope",
        "Light stimuli",
        "Strong light stimuli",
        "Obstacles",
        "Turned upside-down",
        "Attack of a predator",
        "Default",
    }
    assert all(row in out for row in rows)
    assert all(name in out for name in SCENARIOS)


def test_unknown_scenario_is_an_error_that_lists_them(capsys):
    assert main(["scenario", "levelfloor"]) == 2
    assert "level_floor" in capsys.readouterr().err


def test_a_renamed_detector_fails_at_load_with_its_path_and_line(tmp_path, monkeypatch):
    """The light detector renamed in a copy of the closed loop's files: running a scenario on it
    is a GraphError naming the path the scenarios read, where it breaks and the closest name,
    in well under a second and before any simulator is built."""
    shipped = Path(cpgflow.graphs.__file__).parent
    for name in (GRAPH, "amos_wd06.yaml"):
        shutil.copy(shipped / name, tmp_path / name)
    pre = (shipped / "preprocessing.yaml").read_text(encoding="utf-8")
    renamed = (
        pre.replace("\n  light:\n", "\n  lamp:\n")
        .replace("light: light.y", "light: lamp.y")
        .replace(" light.y,", " lamp.y,")
    )
    assert renamed.count("lamp") - pre.count("lamp") == 3  # the block, the output, the probe
    (tmp_path / "preprocessing.yaml").write_text(renamed, encoding="utf-8")
    Graph.load(tmp_path / GRAPH).validate()  # a good graph: only the path the scenarios read broke

    def no_build(*args, **kw):
        raise AssertionError("a simulator was built")

    monkeypatch.setattr(Graph, "build", no_build)
    with pytest.raises(GraphError) as err:
        run_scenario("light", graph=tmp_path / GRAPH)
    message = str(err.value)
    assert "cpgflow.experiments.scenarios.paths reads" in message and "'controller.pre.light.y'" in message
    assert "no block 'light'" in message and "did you mean" in message
    assert f"{tmp_path / 'amos_wd06.yaml'}:" in message, message


def test_episodes_split_a_behaviour_sequence_and_drop_short_ones():
    labels = np.array(["a"] * 10 + ["b"] * 2 + ["a"] * 5, dtype=object)
    assert episodes(labels, 0.5) == [("a", 0.0, 5.0), ("b", 5.0, 6.0), ("a", 6.0, 8.5)]
    assert episodes(labels, 0.5, min_s=2.0) == [("a", 0.0, 5.0), ("a", 6.0, 8.5)]


def _recording(periods, sensed=(), steering=False) -> Recording:
    """One tick per period in ``periods``, the stimuli ``sensed`` on throughout, the orienting unit
    steering or not."""
    n = len(periods)
    data = {
        PERIOD: np.asarray(periods, dtype=np.int64).reshape(n, 1),
        U_L: np.full((n, 1), -0.5 if steering else -1.0),
        U_R: np.full((n, 1), -1.0),
    }
    data.update({flag_key(s): np.full((n, 1), float(s in sensed)) for s in STIMULI})
    return Recording(np.arange(n), data, 1 / 27)


@pytest.mark.parametrize("sensed", [c for k in (0, 1, 2) for c in itertools.combinations(STIMULI, k)])
def test_the_behaviour_shown_is_the_table_1_row_the_selector_chose(sensed):
    """One or two stimuli sensed, the period the selector chooses for them: the behaviour is the
    row of the one ranked first (upside-down keeps the period in use, here the default)."""
    p = period_for(dict.fromkeys(sensed, True))
    shown_ = behaviours(_recording([DEFAULT_PERIOD if p is None else p], sensed))[0]
    first = min(sensed, key=PRIORITY.index) if sensed else "default"
    assert shown_ == LABEL[first]


def test_obstacles_are_avoided_below_the_light_and_above_the_terrain():
    walking = behaviours(_recording([5], {"level_floor"}, steering=True))[0]
    lit = behaviours(_recording([4], {"light"}, steering=True))[0]
    assert (walking, lit) == ("orienting away from obstacles", "tripod toward the light")


@pytest.mark.slow
def test_parcours_shows_at_least_eight_behaviours_in_one_run():
    rec, world, _ = run_parcours(seed=0, seconds=SECONDS)
    eps = shown(rec)
    kinds = distinct(eps)
    assert len(kinds) >= 8, eps
    # in the parcours' order: level floor first, the incline before the slope, the lamp last
    first = {k: next(t0 for b, t0, _ in eps if b == k) for k in kinds}
    assert kinds[0] == "tetrapod (level floor)"
    assert (
        first["slow wave (default)"]
        < first["fast wave (upward slope)"]
        < first["transition gait (downward slope)"]
        < first["tripod toward the light"]
        < first["resting (strong light)"]
    )


@pytest.mark.parametrize("argv", [["scenario", "light", "-q"], ["experiment", "learning", "-q"]])
def test_an_unwritable_out_folder_is_an_error_before_any_simulation(argv, tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    out = blocker / "runs"
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"command line: --out {out}: ") and err.count("\n") == 1, err
    assert not out.exists()  # refused before anything was simulated or written


@pytest.mark.slow
def test_scenario_recording_is_written_and_an_interrupted_run_keeps_it(tmp_path):
    """--recording writes NAME.npz; Ctrl-C mid-run exits 130 and keeps what was recorded."""
    assert main(["scenario", "predator_aw", "--seed", "1", "--recording", "--out", str(tmp_path), "-q"]) == 0
    full = Recording.load(tmp_path / "predator_aw_seed1.npz")
    assert full.ticks * full.dt == pytest.approx(SCENARIOS["predator_aw"].seconds, abs=full.dt)
    assert full[PERIOD].shape[0] == full.ticks

    out = tmp_path / "interrupted"
    code, err = interrupt_cli(["scenario", "rough", "--recording", "--out", str(out)], "rough [")
    assert code == 130, err
    part = Recording.load(out / "rough.npz")
    assert 0 < part.ticks * part.dt < SCENARIOS["rough"].seconds
    assert not (out / "rough.json").exists()  # no verdict for a run that did not finish
