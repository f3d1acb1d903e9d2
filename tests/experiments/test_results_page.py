"""docs/results.md, as experiments/results.py writes it (the page itself takes the 485 s job to
regenerate; these check the published page against the generator without rerunning it)."""

from __future__ import annotations

import re
from pathlib import Path

from cpgflow.experiments.parcours import Target, targets
from cpgflow.experiments.results import GIFS, parcours_section, scenarios_section, videos_section
from cpgflow.experiments.scenarios import SCENARIOS
from cpgflow.experiments.scenarios import groundtruth as gt
from cpgflow.experiments.scenarios.behaviour import LABEL

DOCS = Path(__file__).resolve().parents[2] / "docs"
PAGE = (DOCS / "results.md").read_text()


def github_anchor(heading: str) -> str:
    """A heading's anchor as GitHub makes it: lower case, punctuation but ``-`` and ``_`` dropped,
    spaces as ``-`` (mkdocs' default slug agrees on the headings of this page)."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def test_every_link_within_the_page_finds_its_heading():
    anchors = {github_anchor(h) for h in re.findall(r"^#+ (.+)$", PAGE, re.M)}
    links = re.findall(r"\]\(#([^)]+)\)", PAGE)
    assert len(links) >= len(SCENARIOS)
    assert set(links) <= anchors, set(links) - anchors
    assert "level_floor" in links  # an underscore stays one (it became a hyphen once, a dead link)


def test_the_generator_links_each_scenario_as_the_page_does():
    verdict = {"passed": True, "wall_s": 1.0, "checks": [], "time_in_period_s": {}}
    names = list(SCENARIOS)
    table = scenarios_section({(n, 0): verdict for n in names}, names, [0])
    for n in names:
        link = f"| [`{n}`](#{n}) |"
        assert link in table and link in PAGE, n


def test_the_page_shows_the_gifs_the_generator_shows():
    section = videos_section(DOCS)
    assert section and section in PAGE  # the hand-inserted section is the generated one
    for name, _, _ in GIFS:
        assert f"({name})" in section
        assert (DOCS / name).read_bytes()[:6] in (b"GIF87a", b"GIF89a")


def test_no_gif_section_where_the_gifs_are_not(tmp_path):
    assert videos_section(tmp_path) == ""


# ----- the parcours section: synthetic runs (the physics is not the point) ------------------------
ESCAPE, WALK = LABEL["predator"], LABEL["level_floor"]


def seed_run(seed: int, shown: int, false: list[tuple[str, float, float]] = ()):
    """One seed's parcours result (as parcours.write_parcours returns it, ``shown`` distinct
    behaviours) and its scores: one correct escape in one stretch, two correct walks in three
    stretches, plus the episodes ``false`` (behaviour, start s, x m), each outside its cause."""
    scores = {label: gt.Score(label, cause) for label, cause in gt.CAUSE_OF.items()}
    scores[ESCAPE].episodes = scores[ESCAPE].correct = 1
    scores[ESCAPE].stretches = scores[ESCAPE].found = 1
    scores[WALK].episodes = scores[WALK].correct = 2
    scores[WALK].stretches, scores[WALK].found = 3, 2
    for behaviour, t0, x in false:
        s = scores[behaviour]
        s.episodes += 1
        s.false.append(gt.Episode(behaviour, t0, t0 + 5.0, x, False, 0.0, seed))
    kinds = list(gt.CAUSE_OF)[:shown]
    result = {
        "seed": seed,
        "min_episode_s": gt.MIN_EPISODE_S,
        "behaviours_shown": shown,
        "behaviours": kinds,
        "episodes": [
            {"behaviour": k, "start_s": 10.0 * i, "end_s": 10.0 * i + 9} for i, k in enumerate(kinds)
        ],
    }
    return result, scores


def parcours_page(*runs) -> tuple[str, list[Target]]:
    results = [r for r, _ in runs]
    rows = gt.table(gt.pooled([s for _, s in runs]))
    return parcours_section(results, rows, 540.0), targets(results, rows)


def row_of(section: str, behaviour: str) -> list[str]:
    """The ground-truth table's row of ``behaviour``: its cells."""
    line = next(
        x for x in section.splitlines() if x.startswith(f"| {behaviour} | {gt.CAUSE_OF[behaviour]} |")
    )
    return [c.strip() for c in line.strip("|").split("|")]


def test_the_parcours_table_is_pooled_over_the_seeds():
    section, _ = parcours_page(seed_run(0, 10), seed_run(1, 9, [(ESCAPE, 322.0, 4.1)]), seed_run(2, 11))
    # escape: 3 correct of 4 episodes, 3 of 3 stretches; walk: 6 of 6, 6 of 9 stretches
    assert row_of(section, ESCAPE)[2:8] == ["4", "3", "0.75", "3", "3", "1.00"]
    assert row_of(section, WALK)[2:8] == ["6", "6", "1.00", "9", "6", "0.67"]
    assert "seeds 0, 1, 2" in section
    assert "| 1 | 9 |" in section  # seed 1 showed 9 distinct behaviours
    assert f"| {ESCAPE} | 1 | 322–327 s | 4.10 |" in section  # the false escape: seed, time, x
    assert "![parcours](results/parcours/seed0/parcours.png)" in section  # the first seed's figure


def test_the_targets_are_marked_met_or_not_next_to_what_was_measured():
    section, met = parcours_page(seed_run(0, 9), seed_run(1, 10), seed_run(2, 12))
    assert [t.met for t in met] == [True, True, True]
    assert section.count("✓ met") == 3 and "not met" not in section
    assert "| >= 9 distinct behaviours in each seed | seed 0: 9, seed 1: 10, seed 2: 12 | ✓ met |" in section

    section, met = parcours_page(
        seed_run(0, 10), seed_run(1, 8, [(WALK, 100.0, 2.0)]), seed_run(2, 10, [(ESCAPE, 322.0, 4.1)])
    )
    assert [t.met for t in met] == [False, False, False]  # seed 1 shows 8; two outside; one escape
    assert [t.measured for t in met][1:] == ["2 outside", "1 false"]
    assert section.count("✗ not met") == 3


def test_the_page_runs_the_scenarios_for_seeds_0_to_4_and_the_parcours_for_3_seeds(tmp_path, monkeypatch):
    from cpgflow.experiments import parcours, results
    from cpgflow.runtime.cli import main

    called = {}

    def scenarios(names, seeds, fig_dir, args):
        called["scenarios"] = seeds
        verdict = {"passed": True, "wall_s": 1.0, "checks": [], "time_in_period_s": {}}
        return {(n, s): dict(verdict, passed=(n, s) != ("level_floor", 3)) for n in names for s in seeds}

    def seeds_run(out, seeds, seconds, world=parcours.WORLD, quiet=True, args=None):
        called["parcours"] = (seeds, seconds)
        runs = [seed_run(s, 9) for s in seeds]
        return [r for r, _ in runs], gt.table(gt.pooled([s for _, s in runs]))

    monkeypatch.setattr(results, "run_scenarios", scenarios)
    monkeypatch.setattr(parcours, "run_seeds", seeds_run)
    argv = [
        "experiment",
        "results",
        "--out",
        str(tmp_path),
        "--no-others",
        "--scenarios",
        "level_floor,rough",
    ]
    assert main([*argv, "-q"]) == 1  # a scenario failed
    assert called == {"scenarios": [0, 1, 2, 3, 4], "parcours": ([0, 1, 2], parcours.SECONDS)}
    page = (tmp_path / "results.md").read_text()
    assert "| [`level_floor`](#level_floor) |" in page and "| **4/5** | **seed 3** |" in page
    assert "| [`rough`](#rough) |" in page and "| 5/5 | – |" in page
    assert "seeds 0, 1, 2" in page and "✓ met" in page
    assert "9 of 10 scenario runs passed; failed: level_floor (seed 3)." in page
    assert "The parcours (seeds 0–2) meets 3 of 3 targets." in page

    assert main([*argv, "--seeds", "0,1", "--parcours-seeds", "3-7", "--parcours-seconds", "20", "-q"]) == 0
    assert called == {"scenarios": [0, 1], "parcours": ([3, 4, 5, 6, 7], 20.0)}


# ----- the learning outcome the current model implies ------------------------------------------
def test_the_current_model_section_says_where_slope_learning_stops_and_why(monkeypatch):
    from cpgflow.experiments import current_model as C

    monkeypatch.setattr(C, "mean_current", lambda run, model: run["I"])  # currents given, not computed
    learner = C.Learner(order=(4, 5, 6, 8, 9), theta=0.2)

    def runs(slope: dict[int, float]) -> list[dict]:
        return [{"period": 4, "ground": "level", "I": 1.5}] + [
            {"period": p, "ground": "slope", "I": i} for p, i in slope.items()
        ]

    # the tripod and the tetrapod cost more than I_d + Θ on the slope; the transition gait is the
    # first within Θ: learning stops there, though the fast wave is closer to I_d
    slope = {4: 2.0, 5: 1.8, 6: 1.65, 8: 1.5, 9: 1.9}
    text = "\n".join(C.learning_lines(runs(slope), list(slope), learner))
    assert C.learned(runs(slope)[0], runs(slope)[1:], None, learner) == (1.5, 6)
    assert "**1.500 A**" in text and "So learning settles on **p = 6 (transition)**" in text
    assert "| p = 5 (tetrapod) | 1.800 | +0.300 | > 0: steps on |" in text
    assert "| p = 6 (transition) | 1.650 | +0.150 | 0: **stops here** |" in text
    assert "p = 8 (fast wave) |" not in text  # the map's later gaits do not matter

    slope[5] = 1.2  # below I_d − Θ: e < 0 pushes v back before any gait is within Θ
    text = "\n".join(C.learning_lines(runs(slope), list(slope), learner))
    assert "< 0: pushes back" in text and "no gait: it does not settle" in text
    del slope[5]
    text = "\n".join(C.learning_lines(runs(slope), list(slope), learner))
    assert "no gait: a gait of the map was not measured on the slope" in text
