"""The row keys of the closed-loop sweep kinds (experiments/sweep_kinds.py): a rerun with --resume
takes an old row only while what the controller, the worlds and the robot say is unchanged."""

import shutil

import pytest

import cpgflow.blocks
from cpgflow.experiments import sweep_kinds
from cpgflow.experiments.sweep_kinds import _content, _shipped_files_sha


@pytest.fixture
def fresh_sha():
    _shipped_files_sha.cache_clear()
    yield _shipped_files_sha
    _shipped_files_sha.cache_clear()


def test_a_comment_or_the_layout_does_not_change_what_a_file_says(tmp_path):
    def said(name: str, text: str) -> bytes:
        (tmp_path / name).write_text(text)
        return _content(tmp_path / name)

    assert said("a.yaml", "x: 1   # one\ny: [1, 2]\n") == said("b.yaml", "# a note\ny:\n  - 1\n  - 2\nx: 1\n")
    assert said("a.yaml", "x: 1\n") != said("b.yaml", "x: 2\n")
    assert said("a.py", "def f():\n    return 1  # one\n") == said("b.py", "def f():\n\n    return 1\n")
    assert said("a.py", "def f():\n    return 1\n") != said("b.py", "def f():\n    return 2\n")


def test_a_changed_block_equation_gives_new_row_keys(tmp_path, monkeypatch, fresh_sha):
    shipped = fresh_sha()
    copy = tmp_path / "blocks"
    shutil.copytree(cpgflow.blocks.__path__[0], copy)
    monkeypatch.setattr(cpgflow.blocks, "__path__", [str(copy)])
    fresh_sha.cache_clear()
    assert fresh_sha() == shipped  # the same code elsewhere: the same keys
    cpg = copy / "cpg.py"
    cpg.write_text(cpg.read_text() + "\n# a comment\n")
    fresh_sha.cache_clear()
    assert fresh_sha() == shipped
    cpg.write_text(cpg.read_text() + "\nSOMETHING_NEW = 1.5\n")
    fresh_sha.cache_clear()
    assert fresh_sha() != shipped
    assert sweep_kinds.MainKind().fingerprint({}) == fresh_sha()
