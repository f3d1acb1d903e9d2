"""Validation cost: `cpgflow validate` (load, flatten, compile) of generated graphs of 1k-100k blocks.

    python benchmarks/bench_validate.py [--sizes 1000,10000,100000] [--repeats 3] [--shapes chain,dag]

Each measurement runs in a fresh subprocess (so its peak RSS is its own): it writes a graph file
of N blocks, then times ``Graph.load`` + ``flatten`` + ``compile_plan``, which is what
``cpgflow validate`` does. Two shapes:

- ``chain``: a Constant, then Gain blocks each reading the previous one;
- ``dag``: a Constant, then two-input Sum blocks (a third of them UnitDelays), each reading two
  random earlier blocks (a random DAG with state).

Reports the median seconds and the median peak RSS (MB) of the repeats. The target of the
reliability issue: 10,000 blocks in <= 10 s and <= 1 GB.
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def graph_text(n: int, shape: str, seed: int = 0) -> str:
    """A graph file of ``n`` blocks of the given shape (written by hand, not by yaml.dump: fast)."""
    rng = random.Random(seed)
    lines = ["name: generated", "blocks:", "  b0: {type: Constant, params: {value: 1.0}}"]
    for i in range(1, n):
        if shape == "chain":
            lines.append(f"  b{i}: {{type: Gain, params: {{k: 0.5}}, inputs: {{u: b{i - 1}.y}}}}")
        elif i % 3 == 0:
            lines.append(f"  b{i}: {{type: UnitDelay, inputs: {{u: b{rng.randrange(i)}.y}}}}")
        else:
            a, b = rng.randrange(i), rng.randrange(i)
            lines.append(f"  b{i}: {{type: Sum, inputs: {{in0: b{a}.y, in1: b{b}.y}}}}")
    lines.append("outputs:")
    lines.append(f"  y: b{n - 1}.y")
    return "\n".join(lines) + "\n"


def _measure(path: str) -> None:
    """In the child: validate ``path`` as the CLI does; print seconds and peak RSS as JSON."""
    import resource

    t = time.perf_counter()
    from cpgflow.runtime.compiler import compile_plan
    from cpgflow.runtime.graph import Graph

    flat = Graph.load(path).validate()
    compile_plan(flat)
    seconds = time.perf_counter() - t
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps({"seconds": seconds, "peak_mb": peak_mb, "blocks": len(flat.blocks)}))


def measure(n: int, shape: str, repeats: int) -> tuple[float, float]:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{shape}_{n}.yaml"
        path.write_text(graph_text(n, shape))
        runs = []
        for _ in range(repeats):
            out = subprocess.run(
                [sys.executable, __file__, "--child", str(path)], capture_output=True, text=True, check=True
            )
            got = json.loads(out.stdout.strip().splitlines()[-1])
            assert got["blocks"] == n, got
            runs.append(got)
    return statistics.median(r["seconds"] for r in runs), statistics.median(r["peak_mb"] for r in runs)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", default="1000,10000,100000")
    p.add_argument("--shapes", default="chain,dag")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--child", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.child:
        _measure(args.child)
        return
    print(f"{'shape':<6} {'blocks':>8} {'median s':>9} {'peak MB':>8}  ({args.repeats} runs each)")
    for shape in args.shapes.split(","):
        for n in (int(s) for s in args.sizes.split(",")):
            seconds, mb = measure(n, shape, args.repeats)
            print(f"{shape:<6} {n:>8} {seconds:>9.2f} {mb:>8.0f}", flush=True)


if __name__ == "__main__":
    main()
