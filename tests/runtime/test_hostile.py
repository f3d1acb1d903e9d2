"""The hostile corpus (``tests/hostile/``): bad input a user can give cpgflow, each case with the
exact first line of what it must print. Every case exits with 2, prints no traceback, and names
where the fault is (file:line:col, or ``command line: --option``).

Two kinds of case, both data, no code:

- ``files/NAME.EXT`` with ``files/NAME.expected`` (the first line of stderr): by default
  ``cpgflow validate NAME.EXT`` run in ``files/``; a ``files/NAME.args`` file gives another
  command line instead (one line, shell-quoted; ``{file}`` stands for ``NAME.EXT``).
- ``cli/*.yaml``: a list of ``{id, args, expect[, code]}``, ``args`` one shell-quoted line run in
  ``files/`` (so a case can name the corpus's files).
"""

from __future__ import annotations

import shlex
from pathlib import Path

import pytest
import yaml

from cpgflow.runtime.cli import main

HOSTILE = Path(__file__).parents[1] / "hostile"
FILES = HOSTILE / "files"
_SIDE = {".expected", ".args"}


def _file_cases() -> list[tuple[str, list[str], str, int]]:
    cases = []
    for f in sorted(FILES.iterdir()):
        if f.suffix in _SIDE or f.name.startswith(".") or f.is_dir():
            continue
        expected = f.with_suffix(".expected")
        if not expected.exists():
            continue  # a file other cases include; it is no case of its own
        args_file = f.with_suffix(".args")
        if args_file.exists():
            args = shlex.split(args_file.read_text().strip().replace("{file}", shlex.quote(f.name)))
        else:
            args = ["validate", f.name]
        cases.append((f"files/{f.name}", args, expected.read_text().splitlines()[0], 2))
    return cases


def _cli_cases() -> list[tuple[str, list[str], str, int]]:
    cases = []
    for f in sorted((HOSTILE / "cli").glob("*.yaml")):
        for case in yaml.safe_load(f.read_text()) or []:
            cases.append(
                (f"cli/{f.stem}/{case['id']}", shlex.split(case["args"]), case["expect"], case.get("code", 2))
            )
    return cases


CASES = _file_cases() + _cli_cases()


@pytest.mark.parametrize("case_id, args, expect, code", CASES, ids=[c[0] for c in CASES])
def test_hostile_input_is_a_located_error(case_id, args, expect, code, monkeypatch, capsys):
    monkeypatch.chdir(FILES)
    got = main(args)
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    assert got == code, f"cpgflow {shlex.join(args)} exited {got}:\n{err}"
    first = err.splitlines()[0] if err else ""
    assert first == expect, f"cpgflow {shlex.join(args)}:\n{err}"


def test_the_corpus_is_large():
    assert len(CASES) >= 150, len(CASES)


def test_every_expected_file_belongs_to_a_case():
    stems = {f.stem for f in FILES.iterdir() if f.suffix not in _SIDE}
    orphans = [f.name for f in FILES.glob("*.expected") if f.stem not in stems]
    assert not orphans
