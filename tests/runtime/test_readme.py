"""The README's Python examples run as written (from any folder: they load nothing from the
repository)."""

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


def _python_blocks(section: str) -> list[str]:
    text = README.read_text()
    start = text.index(f"## {section}")
    end = text.index("\n## ", start + 1)
    return re.findall(r"```python\n(.*?)```", text[start:end], re.S)


SECTIONS = ["In Python", "The AMOS-WD06 controller", "A gymnasium environment", "Layout"]


@pytest.mark.parametrize("section", SECTIONS)
def test_readme_python_examples_run(section, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    blocks = _python_blocks(section)
    assert blocks
    for code in blocks:
        exec(compile(code, f"README.md ({section})", "exec"), {"__name__": "readme"})


def test_readme_plan_is_the_plan_the_compiler_writes():
    from cpgflow.runtime import Graph

    text = README.read_text()
    example = _python_blocks("In Python")[0]
    graph = Graph.from_yaml(example.split('Graph.from_yaml("""')[1].split('""")')[0])
    marker = "The compiled plan of the loop above (`cpgflow validate GRAPH --plan`):\n\n```\n"
    shown = text[text.index(marker) + len(marker) :].split("```")[0]
    assert shown == graph.build().source()


def test_every_python_example_of_the_readme_is_run():
    text = README.read_text()
    tested = sum(len(_python_blocks(section)) for section in SECTIONS)
    assert tested == len(re.findall(r"```python\n", text))


def test_readme_input_recipe_makes_the_file_that_run_reads(tmp_path, monkeypatch, capsys):
    from cpgflow.runtime import Recording
    from cpgflow.runtime.cli import main

    monkeypatch.chdir(tmp_path)
    (recipe,) = _python_blocks("The AMOS-WD06 controller")
    exec(compile(recipe, "README.md (--input recipe)", "exec"), {"__name__": "readme"})
    command = "cpgflow run amos_wd06.yaml --ticks 2000 --input sensors.npz --record out.npz"
    assert command in README.read_text()
    assert main(command.split()[1:] + ["--quiet"]) == 0
    p = Recording.load("out.npz")["gait.p"][:, 0]
    assert set(p[100:1000]) == {5} and set(p[1100:]) == {4}  # level floor, then the lamp


def test_readme_links_stay_in_the_repository_and_images_are_absolute():
    """On a package index a relative link or image breaks; inside a clone a link must lead to a
    file of the repository, never out of it."""
    root = README.parent
    for image in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README.read_text()):
        assert image.startswith("https://"), f"relative image {image}: breaks on a package index"
    for target in re.findall(r"(?<!!)\[[^\]]*\]\(([^)]+)\)", README.read_text()):
        if target.startswith(("https://", "http://", "#")):
            continue
        path = (root / target.split("#")[0]).resolve()
        assert path.is_relative_to(root) and path.exists(), f"link {target}: no such file in the repository"
