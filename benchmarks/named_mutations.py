"""The deliberate single-line bugs of issue 11, item 7: each is put into a scratch copy of the
code, the fast suite runs against it, and the bug must make the suite fail.

Run it in a worktree of your own (it edits the source files there and puts them back)::

    git worktree add /tmp/mut HEAD && python -m venv /tmp/mutvenv
    /tmp/mutvenv/bin/pip install -e '/tmp/mut[test]'
    cd /tmp/mut && nice /tmp/mutvenv/bin/python benchmarks/named_mutations.py [--tests DIR]

``--tests DIR`` runs another copy of the tests (e.g. ``git archive`` of an older commit's tests/,
to show which bugs it let through). Prints one line per bug: killed or SURVIVED, and the first
failing test.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: (name, file, the line as it is, the line with the bug)
BUGS = (
    (
        "foot contact mirrored left/right",
        "robots/sensors.py",
        'out[f"FC{k + 1}"] = fc[k]',
        'out[f"FC{k + 1}"] = fc[(k + 3) % 6]',
    ),
    (
        "selector priority: strong light and light swapped",
        "blocks/selector.py",
        '    "strong_light",\n    "light",\n    "up_slope",',
        '    "light",\n    "strong_light",\n    "up_slope",',
    ),
    (
        "selector priority: losing contact and predator swapped",
        "blocks/selector.py",
        '    "losing_contact",\n    "predator",\n    "strong_light",',
        '    "predator",\n    "losing_contact",\n    "strong_light",',
    ),
    (
        "lock tolerance unsquared (ChaosCPG)",
        "blocks/cpg.py",
        "self._tol2 = self.lock_tol**2",
        "self._tol2 = self.lock_tol",
    ),
    (
        "periodicity tolerance unsquared (Fig. 2C)",
        "experiments/fig2.py",
        "return np.all(dist2 < tol * tol, axis=0)",
        "return np.all(dist2 < tol, axis=0)",
    ),
    (
        "Graph.save rounds floats",
        "runtime/graph.py",
        "    if isinstance(value, np.generic):\n        return value.item()\n    return value\n",
        "    if isinstance(value, np.generic):\n        return value.item()\n"
        "    return round(value, 9) if isinstance(value, float) else value\n",
    ),
    (
        "selector threshold >= instead of >",
        "blocks/selector.py",
        "self.m.where(x[i] > threshold,",
        "self.m.where(x[i] >= threshold,",
    ),
    (
        "threshold detector >= instead of >",
        "blocks/preprocessing.py",
        "self.m.where(sx > self._on, self._yes,",
        "self.m.where(sx >= self._on, self._yes,",
    ),
    (
        "reflex threshold >= instead of >",
        "blocks/reflex.py",
        "self.m.asarray(UD)[..., None] > self.threshold",
        "self.m.asarray(UD)[..., None] >= self.threshold",
    ),
    (
        "chaos control removed",
        "blocks/cpg.py",
        "control = (n == p) & (p > 0)",
        "control = (n == p) & (p < 0)",
    ),
    (
        "judge loosened: level floor share 0.95 -> 0.5",
        "experiments/scenarios/judges.py",
        "settle_s=8.0, min_share=0.95,",
        "settle_s=8.0, min_share=0.5,",
    ),
    (
        "judge loosened: the caught leg's time to leave the pit ignored",
        "experiments/scenarios/judges.py",
        '            "<=",\n            t["max_freed_s"],',
        '            "<=",\n            t["max_freed_s"] + 60.0,',
    ),
    (
        "judge loosened: default share counted from the start",
        "experiments/scenarios/judges.py",
        'share(run.p[run.k(t["settle_s"]) :] == p),\n            ">=",',
        'share(run.p[run.k(0.0) :] == p),\n            ">=",',
    ),
)


def run_suite(tests: Path) -> tuple[bool, str]:
    cmd = [sys.executable, "-m", "pytest", "-q", "-x", "-n", "2", "-m", "not slow and not fuzz"]
    cmd += ["-p", "no:cacheprovider", "--ignore", str(tests / "runtime" / "test_hostile.py"), str(tests)]
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    failed = next((ln.split(" - ")[0] for ln in out.stdout.splitlines() if ln.startswith("FAILED")), "")
    return out.returncode != 0, failed


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tests", type=Path, default=ROOT / "tests", help="the tests to run")
    args = ap.parse_args(argv)
    survived = 0
    for name, file, old, new in BUGS:
        path = ROOT / file
        text = path.read_text(encoding="utf-8")
        assert text.count(old) == 1, f"{file}: the line of '{name}' is not there exactly once"
        path.write_text(text.replace(old, new), encoding="utf-8")
        try:
            killed, failed = run_suite(args.tests.resolve())
        finally:
            path.write_text(text, encoding="utf-8")
        survived += not killed
        print(f"{'killed  ' if killed else 'SURVIVED'} {name:55} {failed}", flush=True)
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
