"""docs/results.md, as experiments/results.py writes it (the page itself takes the 485 s job to
regenerate; these check the published page against the generator without rerunning it)."""

from __future__ import annotations

import re
from pathlib import Path

from cpgflow.experiments.results import GIFS, scenarios_section, videos_section
from cpgflow.experiments.scenarios import SCENARIOS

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
