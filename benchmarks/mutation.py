"""Mutation testing of runtime/ and blocks/ with mutmut 3: the share of mutants the fast suite kills.

Run it in a venv of its own (it installs nothing; mutmut and cpgflow[test] must be there)::

    python -m venv /tmp/mutvenv && /tmp/mutvenv/bin/pip install -e '.[test]' 'mutmut>=3.10,<4'

A sampled score (what the README quotes; the ~9,700 mutants take many hours on two cores, a
sample of 300 about 20 minutes)::

    nice -n 10 /tmp/mutvenv/bin/python benchmarks/mutation.py --sample 300 --seed 0 --jobs 2 --survivors

generates every mutant and mutmut's test-coverage stats once (``mutmut run`` with a name that
matches no mutant: mutmut mutates every file and runs the suite under its trampolines, saves both,
then stops at its "nothing matches" check), lists every mutant from mutmut's meta files (the
population), draws a uniform sample of N (the N smallest of sha256("SEED:NAME"): the same mutants
again for the same seed wherever their code is unchanged), runs exactly those (``mutmut run
--max-children JOBS NAME...``) and prints killed / n with a 95 % Wilson interval per package
(runtime/, blocks/), per module and in all, the population size and the wall time. Each sample's
results go to ``--results`` (default /tmp/cpgflow-mutation-results/seedS.json).

- ``--seed 0 1`` draws one sample per seed and runs them in one go (the stats once), each scored
  on its own. A fresh seed is the unbiased figure; a sample whose survivors tests were written
  against is biased upward when run again (say which one a figure is).
- ``--sample-from RESULTS.json...`` runs the samples of earlier runs again (those of their mutants
  that still exist), e.g. to see the same sample after new tests; ``--keep-kills`` then runs only
  what that run did not kill (a kill in a function whose source changed is run again): the tests
  only grew, so a kill stays a kill.
- Without ``--sample`` every mutant runs (``--only FILE...``: of some source files).
- ``--report-only`` prints the score of the last run again; ``--survivors`` lists the mutants not
  killed (``mutmut show NAME`` in STAGE prints a mutant's diff).

mutmut names a mutant by its file's path and the tests import ``cpgflow.blocks.selector``, not
``blocks.selector`` (the folders are mapped onto the namespace only by the installation). So the
script stages a tree laid out as the installed namespace, ``STAGE/cpgflow/{runtime,blocks,...}``
plus ``tests/`` and the files the tests read, exported from a commit (``--rev``, default HEAD;
``--rev WORKTREE``: the working tree) each run (the old stage, its mutants and stats are deleted
first), with ``benchmarks/mutmut.cfg`` as its
setup.cfg, and runs ``mutmut run`` there: mutmut's copy of ``cpgflow/`` comes first on
``sys.path``, ahead of the editable install's finder, so the tests import the mutated code (a run
in which no test covers any mutant stops with mutmut's own error). Nothing in the working tree is
touched.

Counting: killed, timed out and segfaulted mutants are killed (mutmut's convention: the tests saw
each fail); survivors and mutants no fast test reaches ("no tests") are not. A mutant listed in
EQUIVALENT (it cannot change behaviour; the reason says why) is left out of the numerator and the
denominator, and the report says how many were left out. A function called only while a module
is imported (a port declared in a class body) has no test in mutmut's stats, so mutmut marks its
mutants "no tests" without running them; the script then runs the whole fast suite against each
such mutant of the sample (the trampolines read the active mutant when they are imported, so the
class bodies see it): killed if a test fails or collection breaks, else a survivor.
"""

from __future__ import annotations

import argparse
import collections
import hashlib
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("runtime", "blocks", "graphs", "robots", "experiments")
MUTATED = ("runtime", "blocks")  # benchmarks/mutmut.cfg's source_paths, the packages scored
KILLED = {1, 3, 36, -24, 24, 152, 255, -11, -9}  # mutmut's exit codes for killed, timeout, segfault
NO_MATCH = "cpgflow.__generate_mutants_and_stats_only__"  # a mutant name that matches nothing

# mutant name -> (mutmut's hash of the mutated function when it was judged, why the mutant cannot
# change what any caller observes). Left out of the score while the function is unchanged; after
# an edit of the function the numbering may differ, so the entry is ignored (and reported stale).
EQUIVALENT: dict[str, tuple[str, str]] = {
    "cpgflow.blocks.sources.x__samples__mutmut_29": (
        "ea572fbbfce2",
        'kind not in "iuf" -> not in "XXiufXX": a dtype kind is one letter, and no kind is X',
    ),
    "cpgflow.runtime.flatten.x__const_port__mutmut_14": (
        "8eb3b4e24f07",
        'kind in "iu" -> in "XXiuXX": a dtype kind is one letter, and no kind is X',
    ),
    "cpgflow.runtime.flatten.x__const_port__mutmut_25": (
        "8eb3b4e24f07",
        'Port("const") -> Port("CONST"): the port only carries the dtype and shape of a probed '
        "constant; nothing reads its name",
    ),
    "cpgflow.blocks.sources.x__samples__mutmut_67": (
        "a731e6ca2c7a",
        "first.item() if isinstance(first, np.generic) or True: the branch sees only non-empty "
        "arrays of a non-number kind, whose first element is always a numpy scalar",
    ),
    "cpgflow.blocks.cpg.xǁChaosCPGǁ_on_change__mutmut_58": (
        "354650993bff",
        "p + 0 -> p - 0: both are the copy of p the comment asks for",
    ),
    "cpgflow.runtime.paths.x_port_path__mutmut_25": (
        "f3d041992870",
        "get_close_matches(n=1) -> n=2: only close[0], the best match, is used",
    ),
    "cpgflow.runtime.paths.x__walk__mutmut_36": (
        "ea7ed7202f14",
        "get_close_matches(n=1) -> n=3 (the default): only close[0], the best match, is used",
    ),
    "cpgflow.blocks.learning.xǁLearningNeuronǁconfigure__mutmut_19": (
        "853dbc711209",
        "np.asarray(w0, dtype=float) -> np.asarray(w0): w0 is list[float], pydantic made each a float",
    ),
    "cpgflow.blocks.sources.x__samples__mutmut_64": (
        "ea572fbbfce2",
        "astype(float) -> astype(None): numpy's None dtype is float64",
    ),
    "cpgflow.runtime.cli.x_build_parser__mutmut_42": (
        "294144e7cc2c",
        "subparsers dest 'command' -> 'COMMAND': args.command is read nowhere (set_defaults dispatches)",
    ),
    "cpgflow.runtime.cliargs.xǁParserǁ_get_value__mutmut_11": (
        "cbbb1d0157f0",
        "max(option_strings, key=len) -> max(option_strings): no option with a type has two spellings",
    ),
    "cpgflow.runtime.commands.x__blocks__mutmut_74": (
        "9c1cd9413384",
        "json.dumps(allow_nan=False) -> allow_nan=None: json tests it for truth, None is false",
    ),
    "cpgflow.runtime.commands.x__given__mutmut_7": (
        "d3dead0c0991",
        "getattr(args, dest, default) -> getattr(args, dest): every dest checked is an option of run",
    ),
    "cpgflow.runtime.commands.x_load_inputs__mutmut_76": (
        "e21f439fd402",
        "get_close_matches(n=1) -> n=3 (the default): only close[0], the best match, is used",
    ),
    "cpgflow.runtime.nonfinite.x_first_bad__mutmut_45": (
        "3e9172dc3ec8",
        "arr[idx] if idx else arr -> arr[idx]: idx is () only for a 0-d array, and arr[()] is its value",
    ),
    "cpgflow.runtime.nonfinite.x_first_bad_tick__mutmut_15": (
        "5bae3ca38586",
        "reshape(len(arr), -1) -> reshape(len(arr), -2): numpy reads any negative size as 'the rest'",
    ),
    "cpgflow.runtime.recording.xǁRecordingǁconcat__mutmut_8": (
        "141ca444cb59",
        "np.zeros(0, np.int64) -> np.zeros(0, None): Recording() converts t to int64 itself",
    ),
    "cpgflow.runtime.recording.xǁRecordingWriterǁclose__mutmut_22": (
        "d79f1cb077da",
        "np.zeros(0, np.int64) -> np.zeros(0, None): Recording() converts t to int64 itself",
    ),
    "cpgflow.runtime.yamlio.xǁ_Builderǁ_size__mutmut_40": (
        "b96a1c7ddb9a",
        "sizing.discard(id(node)) -> discard(None): the node is memoised in sizes next, and a memoised "
        "node returns before the recursion check",
    ),
}


_CHILDREN_IMPORT_THE_MUTANTS = """

# appended by benchmarks/mutation.py in its stage only
import os as _os  # noqa: E402
from pathlib import Path as _Path  # noqa: E402

_os.environ["PYTHONPATH"] = _os.pathsep.join(
    p for p in (str(_Path(__file__).resolve().parents[1]), _os.environ.get("PYTHONPATH")) if p
)
"""


def stage(dest: Path, rev: str | None) -> None:
    """The tree mutmut runs in: the packages under cpgflow/, the tests and what they read, from
    commit ``rev`` (``git archive``: what was committed, whatever the working tree holds), or
    from the working tree when ``rev`` is None."""
    if dest.exists():
        shutil.rmtree(dest)
    src = ROOT
    if rev is not None:
        src = dest.with_name(dest.name + "-src")
        shutil.rmtree(src, ignore_errors=True)
        src.mkdir(parents=True)
        archive = subprocess.run(["git", "archive", rev], cwd=ROOT, capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", str(src)], input=archive, check=True)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for pkg in PACKAGES:
        shutil.copytree(src / pkg, dest / "cpgflow" / pkg, ignore=ignore)
    shutil.copytree(src / "tests", dest / "tests", ignore=ignore)
    # tests that run a command on a shipped graph as a user would (the shipped diagrams') read
    # graphs/ where the repository has it too
    shutil.copytree(src / "graphs", dest / "graphs", ignore=ignore)
    shutil.copytree(src / "examples", dest / "examples", ignore=ignore)
    shutil.copytree(src / "docs", dest / "docs", ignore=ignore)
    for name in ("README.md", "pyproject.toml"):  # pytest's options and markers live in pyproject
        shutil.copy2(src / name, dest / name)
    shutil.copy2(src / "benchmarks" / "mutmut.cfg", dest / "setup.cfg")
    # A test that runs ``cpgflow`` in a subprocess must import the mutated code too (mutmut's
    # trampolines read the active mutant from MUTANT_UNDER_TEST, which the child inherits): the
    # staged conftest puts mutmut's copy (tests/../, the mutants folder) on the children's
    # PYTHONPATH. Not mutmut's own environment: a PYTHONPATH entry that does not exist yet when
    # mutmut starts is cached by the import system as a dead path, and nothing would be mutated.
    with (dest / "tests" / "conftest.py").open("a", encoding="utf-8") as f:
        f.write(_CHILDREN_IMPORT_THE_MUTANTS)


def mutmut(stage_dir: Path, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}
    # started in the background by a shell (``cmd &``), SIGINT is ignored and the child would
    # inherit that: the tests of Ctrl-C handling need it delivered
    restore = lambda: signal.signal(signal.SIGINT, signal.SIG_DFL)  # noqa: E731
    cmd = [sys.executable, "-m", "mutmut", *args]
    return subprocess.run(cmd, cwd=stage_dir, env=env, preexec_fn=restore)


def import_time(stage_dir: Path, name: str) -> int:
    """Run the whole fast suite against a mutant mutmut found no test for: a function called only
    while a module is imported (a port declared in a class body) is in no test's stats, yet the
    tests see the mutant, since the active mutant is read when the trampolines are imported.
    pytest's exit code: 0 survived, 1 (a test failed), 2 (collection failed: the import broke)
    and 3 killed; 5 (nothing collected) stays "no tests"."""
    cfg = (stage_dir / "setup.cfg").read_text(encoding="utf-8")
    selection = cfg.split("pytest_add_cli_args_test_selection =", 1)[1].split("pytest_add_cli_args =")[0]
    args = [ln.strip() for ln in selection.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    mutants = stage_dir / "mutants"
    env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1", "PYTHONPATH": str(mutants)}
    env["MUTANT_UNDER_TEST"] = name
    cmd = [sys.executable, "-m", "pytest", "--rootdir=.", "-x", "-q", "-p", "no:randomly", "-p", "no:xdist"]
    try:
        code = subprocess.run(
            [*cmd, "--timeout", "300", *args], cwd=mutants, env=env, capture_output=True, timeout=1800
        ).returncode
    except subprocess.TimeoutExpired:
        return 36  # mutmut's code for a timeout: killed
    return {0: 0, 1: 1, 2: 1, 3: 1}.get(code, 33)


def exit_codes(stage_dir: Path) -> dict[str, int | None]:
    """mutant name -> mutmut's exit code (None: not run), from mutmut's meta file of each source file."""
    codes: dict[str, int | None] = {}
    for meta in sorted((stage_dir / "mutants" / "cpgflow").rglob("*.py.meta")):
        codes.update(json.loads(meta.read_text(encoding="utf-8"))["exit_code_by_key"])
    return codes


def generate(stage_dir: Path, jobs: int) -> dict[str, int | None]:
    """Every mutant and the coverage stats, without running any mutant."""
    mutmut(stage_dir, "run", "--max-children", str(jobs), NO_MATCH)  # fails at "nothing matches"
    codes = exit_codes(stage_dir)
    if not codes or not (stage_dir / "mutants" / "mutmut-stats.json").is_file():
        sys.exit("mutmut made no mutants or no stats: see its output above")
    return codes


def draw(names: Iterable[str], n: int, seed: int) -> list[str]:
    """A uniform random sample of ``n`` names: the ``n`` smallest keyed hashes. A name keeps its key
    when other code changes, so a seed draws the same mutants again wherever their code is as it
    was (``random.sample`` over the sorted names would shift with every mutant added elsewhere)."""
    key = lambda m: hashlib.sha256(f"{seed}:{m}".encode()).digest()  # noqa: E731
    return sorted(sorted(names, key=key)[:n])


def function_hashes(stage_dir: Path) -> dict[str, str]:
    """mutated function -> mutmut's hash of its source, from its stats."""
    stats = json.loads((stage_dir / "mutants" / "mutmut-stats.json").read_text(encoding="utf-8"))
    return stats["function_hashes"]


def kept_kills(last: Path, chosen: list[str], hashes: dict[str, str]) -> dict[str, int]:
    """The mutants of ``chosen`` the last run of the same seed killed, in functions whose source is
    unchanged since: the same mutant, and tests were only added, so it is killed again."""
    if not last.is_file():
        return {}
    old = json.loads(last.read_text(encoding="utf-8"))
    kept = {}
    for m in chosen:
        fn = m.partition("__mutmut_")[0]
        if old["codes"].get(m) in KILLED and fn in hashes and old["hashes"].get(fn) == hashes[fn]:
            kept[m] = old["codes"][m]
    return kept


def save_results(folder: Path, seed: int, population: int, codes: dict, hashes: dict[str, str]) -> None:
    """A sample's results, kept outside the stage (which the next run deletes) for --keep-kills."""
    folder.mkdir(parents=True, exist_ok=True)
    record = {"seed": seed, "population": population, "codes": codes, "hashes": hashes}
    (folder / f"seed{seed}.json").write_text(json.dumps(record), encoding="utf-8")


def module_of(mutant: str) -> str:
    """cpgflow.blocks.selector.x_PeriodSelector__update__mutmut_3 -> blocks/selector.py"""
    parts = mutant.split(".")
    k = next(i for i, p in enumerate(parts) if p.startswith(("x_", "xǁ")))
    return "/".join(parts[1:k]) + ".py"


def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion k / n."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def equivalent(hashes: dict[str, str]) -> dict[str, str]:
    """The entries of EQUIVALENT whose function is unchanged since they were judged: name -> why."""
    return {m: why for m, (h, why) in EQUIVALENT.items() if hashes.get(m.partition("__mutmut_")[0]) == h}


def report(codes: dict[str, int | None], population: int, survivors: bool, hashes: dict[str, str]) -> None:
    """killed / total with its interval per package, per module and in all."""
    same = equivalent(hashes)
    stale = sorted(m for m in EQUIVALENT if m not in same and m in codes)
    scored = {m: c for m, c in codes.items() if m not in same and c is not None}
    groups: dict[str, list[bool]] = collections.defaultdict(list)
    for name, code in scored.items():
        mod = module_of(name)
        groups[mod.split("/")[0] + "/"].append(code in KILLED)
        groups["  " + mod].append(code in KILLED)
        groups["all"].append(code in KILLED)
    print(f"\npopulation {population} mutants; scored {len(scored)}", end="")
    left = sum(1 for m in codes if m in same)
    print(f" ({left} equivalent left out)" if left else "")
    print(f"{'':34} {'killed':>7} {'n':>5} {'score':>7}  95 % Wilson interval")
    order = sorted(groups, key=lambda g: (g == "all", g.strip().split("/")[0], g.startswith("  "), g))
    for g in order:
        k, n = sum(groups[g]), len(groups[g])
        lo, hi = wilson(k, n)
        print(f"{g:34} {k:7} {n:5} {k / n:7.1%}  [{lo:.1%}, {hi:.1%}]")
    if survivors:
        for name, code in sorted(scored.items()):
            if code not in KILLED:
                print(f"  survived ({code}) {name}")
    for name in sorted(m for m in codes if m in same):
        print(f"  equivalent {name}: {same[name]}")
    for name in stale:
        print(f"  stale EQUIVALENT entry (its function changed; scored): {name}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stage", type=Path, default=Path("/tmp/cpgflow-mutation"), help="staging folder")
    ap.add_argument("--only", nargs="*", default=[], help="source files to mutate, e.g. blocks/selector.py")
    ap.add_argument("--sample", type=int, help="run a uniform random sample of this many mutants")
    ap.add_argument("--seed", type=int, nargs="*", default=[0], help="seeds of the samples (one each)")
    ap.add_argument(
        "--keep-kills",
        action="store_true",
        help="do not run again the mutants the last run of this seed killed in unchanged functions",
    )
    ap.add_argument(
        "--results", type=Path, default=Path("/tmp/cpgflow-mutation-results"), help="sample results"
    )
    ap.add_argument(
        "--sample-from", type=Path, nargs="*", default=[], help="also run the samples of these results files"
    )
    ap.add_argument(
        "--rev", default="HEAD", help="the commit to score (git archive), or WORKTREE for the working tree"
    )
    ap.add_argument("--jobs", type=int, default=2, help="mutmut's --max-children")
    ap.add_argument("--report-only", action="store_true", help="print the score of the last run")
    ap.add_argument("--survivors", action="store_true", help="list the surviving mutants")
    args = ap.parse_args(argv)

    start = time.perf_counter()
    sample_file = args.stage / "sample.json"
    if args.report_only:
        codes = exit_codes(args.stage)
        population = len(codes)
        if sample_file.is_file():
            sample = json.loads(sample_file.read_text(encoding="utf-8"))
            last = args.results / f"seed{sample['seed']}.json"
            kept = json.loads(last.read_text(encoding="utf-8"))["codes"] if last.is_file() else {}
            codes = {m: kept.get(m) if codes[m] is None else codes[m] for m in sample["mutants"]}
            save_results(args.results, sample["seed"], population, codes, function_hashes(args.stage))
    elif args.sample or args.sample_from:
        stage(args.stage, None if args.rev == "WORKTREE" else args.rev)
        codes = generate(args.stage, args.jobs)
        population = len(codes)
        t_generate = time.perf_counter() - start
        hashes = function_hashes(args.stage)
        seeds = args.seed if args.sample else []
        chosen: dict[str, list[str]] = {f"seed {s}": draw(codes, args.sample, s) for s in seeds}
        again: dict[str, Path] = {}
        for path in args.sample_from:  # the mutants of an earlier sample that still exist
            last = json.loads(path.read_text(encoding="utf-8"))
            names = [m for m in last["codes"] if m in codes]
            print(f"{len(last['codes']) - len(names)} mutants of {path} are gone (their code changed)")
            chosen[f"the sample of {path}"] = names
            again[f"the sample of {path}"] = path
        kept: dict[str, int] = {}
        if args.keep_kills:
            for label, names in chosen.items():
                last_run = again.get(label, args.results / f"{label.replace(' ', '')}.json")
                kept.update(kept_kills(last_run, names, hashes))
        todo = sorted({m for names in chosen.values() for m in names} - set(kept))
        if todo:  # one run for every seed: the stats are collected once
            mutmut(args.stage, "run", "--max-children", str(args.jobs), *todo)
        now = {**exit_codes(args.stage), **kept}
        no_tests = [m for m in todo if now[m] == 33]
        for i, m in enumerate(no_tests, 1):  # the import-time ones: the whole suite, one by one
            now[m] = import_time(args.stage, m)
            print(f"import-time mutant {i}/{len(no_tests)} {m}: {'killed' if now[m] in KILLED else 'not'}")
        print(f"\nmutants and stats in {t_generate:.0f} s; {len(kept)} kills kept, {len(todo)} mutants run")
        for label, names in chosen.items():
            codes = {m: now[m] for m in names}
            if label in again:  # kept as "PATH.again.json" next to the results it repeats
                seed = json.loads(again[label].read_text(encoding="utf-8"))["seed"]
                record = {"seed": seed, "population": population, "codes": codes, "hashes": hashes}
                again[label].with_suffix(".again.json").write_text(json.dumps(record), encoding="utf-8")
            else:
                seed = int(label.split()[1])
                sample_file.write_text(json.dumps({"seed": seed, "mutants": names}), encoding="utf-8")
                save_results(args.results, seed, population, codes, hashes)
            print(f"\n== {label}: {len(names)} mutants")
            report(codes, population, args.survivors, hashes)
        print(f"wall time {time.perf_counter() - start:.0f} s")
        return 0
    else:
        stage(args.stage, None if args.rev == "WORKTREE" else args.rev)
        names = [f"cpgflow.{Path(f).with_suffix('').as_posix().replace('/', '.')}.*" for f in args.only]
        code = mutmut(args.stage, "run", "--max-children", str(args.jobs), *names).returncode
        if code:
            return code
        codes = exit_codes(args.stage)
        population = len(codes)
        if args.only:
            codes = {m: c for m, c in codes.items() if module_of(m) in args.only}
    report(codes, population, args.survivors, function_hashes(args.stage))
    print(f"wall time {time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
