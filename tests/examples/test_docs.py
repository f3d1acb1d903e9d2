"""The documentation site's generated pages and its examples (docs/hooks.py, docs/site/*.md);
`mkdocs build --strict` itself runs in .ci/run."""

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

from cpgflow.runtime.fileformat import BlockSpec, GraphSpec, InputSpec
from cpgflow.runtime.registry import registered

DOCS = Path(__file__).resolve().parents[2] / "docs"


@pytest.fixture(scope="module")
def hooks():
    spec = importlib.util.spec_from_file_location("cpgflow_docs_hooks", DOCS / "hooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _section(markdown: str, heading: str) -> str:
    start = markdown.index(heading)
    end = markdown.find("\n### ", start + 1)
    return markdown[start : end if end > 0 else None]


def test_block_library_page_has_every_registered_block_with_its_parameters(hooks):
    page = hooks.blocks_markdown(hooks._cli("blocks", "--json"))
    types = registered()
    assert f"{len(types)} block types" in page
    for name, cls in types.items():
        section = _section(page, f"### {name} {{#{name}}}")
        assert f"`{cls.__module__}`" in section
        for param in cls.Params.model_fields:
            assert f"| `{param}` |" in section, (name, param)
    chaos = _section(page, "### ChaosCPG {#ChaosCPG}")
    assert "Control schedule" in chaos  # the whole docstring, not its first line
    assert "| `lam` | `float \\| list[float]` | `0.05` |" in chaos  # a pipe in a cell is escaped
    assert "| `p` | `int64` |  | [0, 1000] |" in chaos
    assert ":class:" not in page and not re.search(r"::$", page, re.M)  # reST made Markdown


def test_graph_format_reference_has_every_key_of_the_schema(hooks):
    page = hooks.schema_markdown(hooks._cli("schema"))
    for model in (GraphSpec, BlockSpec, InputSpec):
        for key in model.model_fields:
            assert re.search(rf"^\| `{key}` \|", page, re.M), (model.__name__, key)
    assert "### BlockSpec {#blockspec}" in page and "[BlockSpec](#blockspec)" in page
    assert "| `rate` | integer (≥ 1) or null | `null` |" in page
    assert '"$schema"' in page  # the raw schema, folded


@pytest.mark.parametrize("page", sorted(p.name for p in (DOCS / "site").glob("*.md")))
def test_docs_python_examples_run(page, tmp_path):
    code = re.findall(r"```python\n(.*?)```", (DOCS / "site" / page).read_text(), re.S)
    if not code:
        return
    # a fresh interpreter per page: its examples register block types of their own
    done = subprocess.run(
        [sys.executable, "-c", "\n".join(code)], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr


def test_api_reference_lists_every_module_of_the_block_library(hooks):
    entries = hooks.modules_markdown("cpgflow.blocks").split("\n\n")
    package = Path(importlib.util.find_spec("cpgflow.blocks").origin).parent  # wherever it is installed
    modules = sorted(p.stem for p in package.glob("[!_]*.py"))
    assert entries == [f"::: cpgflow.blocks.{name}" for name in modules]
    assert "<!-- cpgflow: modules cpgflow.blocks -->" in (DOCS / "site" / "api" / "blocks.md").read_text()
