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


@pytest.mark.parametrize("section", ["In Python", "A gymnasium environment", "Layout"])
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
