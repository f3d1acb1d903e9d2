"""Mutation testing of runtime/ and blocks/ with mutmut 3: the share of mutants the fast suite kills.

Run it in a venv of its own (it installs nothing; mutmut and cpgflow[test] must be there)::

    python -m venv /tmp/mutvenv && /tmp/mutvenv/bin/pip install -e '.[test]' 'mutmut>=3.3,<4'
    nice /tmp/mutvenv/bin/python benchmarks/mutation.py [--only blocks/selector.py ...] [--jobs 2]

mutmut names a mutant by its file's path and the tests import ``cpgflow.blocks.selector``, not
``blocks.selector`` (the folders are mapped onto the namespace only by the installation). So the
script stages a tree laid out as the installed namespace, ``STAGE/cpgflow/{runtime,blocks,...}``
plus ``tests/`` and the files the tests read, with ``benchmarks/mutmut.cfg`` as its setup.cfg,
and runs ``mutmut run`` there: mutmut's copy of ``cpgflow/`` comes first on ``sys.path``, ahead of
the editable install's finder, so the tests import the mutated code (the script checks that it
does: a run in which no test covers any mutant stops with mutmut's own error). Nothing in the
working tree is touched.

It prints killed / total per module and in all; a mutant that survives is listed with
``--survivors`` (``mutmut show NAME`` in STAGE prints its diff). "total" counts every mutant that
was tested (killed, survived, timed out: a time-out counts as killed, as mutmut counts it);
mutants no fast test reaches ("no tests") count as survivors; mutants outside ``--only`` are left
out. Equivalent mutants are not excluded here: the report names them with the reason.
"""

from __future__ import annotations

import argparse
import collections
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("runtime", "blocks", "graphs", "robots", "experiments")
KILLED = {"killed", "timeout", "segfault"}  # mutmut's names: the tests saw each of these fail
NOT_RUN = {"not checked"}  # outside --only: neither killed nor survived


def stage(dest: Path) -> None:
    """The tree mutmut runs in: the packages under cpgflow/, the tests and what they read."""
    if dest.exists():
        shutil.rmtree(dest)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for pkg in PACKAGES:
        shutil.copytree(ROOT / pkg, dest / "cpgflow" / pkg, ignore=ignore)
    shutil.copytree(ROOT / "tests", dest / "tests", ignore=ignore)
    shutil.copytree(ROOT / "examples", dest / "examples", ignore=ignore)
    (dest / "docs").mkdir()
    shutil.copy2(ROOT / "docs" / "controller.md", dest / "docs" / "controller.md")
    for name in ("README.md", "pyproject.toml"):  # pytest's options and markers live in pyproject
        shutil.copy2(ROOT / name, dest / name)
    shutil.copy2(ROOT / "benchmarks" / "mutmut.cfg", dest / "setup.cfg")


def results(stage_dir: Path) -> dict[str, str]:
    """mutant name -> status, from ``mutmut results --all true``."""
    out = subprocess.run(
        [sys.executable, "-m", "mutmut", "results", "--all", "true"],
        cwd=stage_dir,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    status = {}
    for line in out.splitlines():
        name, sep, state = line.strip().rpartition(": ")
        if sep:
            status[name] = state.strip()
    return status


def module_of(mutant: str) -> str:
    """cpgflow.blocks.selector.x_PeriodSelector__update__mutmut_3 -> blocks/selector.py"""
    parts = mutant.split(".")
    k = next(i for i, p in enumerate(parts) if p.startswith(("x_", "xǁ")))
    return "/".join(parts[1:k]) + ".py"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stage", type=Path, default=Path("/tmp/cpgflow-mutation"), help="staging folder")
    ap.add_argument("--only", nargs="*", default=[], help="source files to mutate, e.g. blocks/selector.py")
    ap.add_argument("--jobs", type=int, default=2, help="mutmut's --max-children")
    ap.add_argument("--report-only", action="store_true", help="print the score of the last run")
    ap.add_argument("--survivors", action="store_true", help="list the surviving mutants")
    args = ap.parse_args(argv)

    start = time.perf_counter()
    if not args.report_only:
        stage(args.stage)
        names = [f"cpgflow.{Path(f).with_suffix('').as_posix().replace('/', '.')}.*" for f in args.only]
        env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}
        cmd = [sys.executable, "-m", "mutmut", "run", "--max-children", str(args.jobs), *names]
        code = subprocess.run(cmd, cwd=args.stage, env=env).returncode
        if code:
            return code
    status = results(args.stage)
    per: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
    for name, state in status.items():
        if state not in NOT_RUN:
            per[module_of(name)][state] += 1
    total = collections.Counter()
    print(f"\n{'module':34} {'killed':>7} {'total':>6} {'score':>7}  other")
    for mod in sorted(per):
        c = per[mod]
        total.update(c)
        killed, n = sum(c[s] for s in KILLED), sum(c.values())
        other = ", ".join(f"{s} {k}" for s, k in sorted(c.items()) if s not in KILLED)
        print(f"{mod:34} {killed:7} {n:6} {killed / n:7.1%}  {other}")
    killed, n = sum(total[s] for s in KILLED), sum(total.values())
    if n:
        print(f"{'all':34} {killed:7} {n:6} {killed / n:7.1%}")
    if args.survivors:
        for name, state in sorted(status.items()):
            if state not in KILLED | NOT_RUN:
                print(f"  {state:10} {name}")
    print(f"wall time {time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
