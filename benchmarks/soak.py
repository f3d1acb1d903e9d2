"""Soak: 10**7 ticks of the README's 5-block loop without recording; the memory must stay flat.

    python benchmarks/soak.py [--ticks N] [--every M]

Prints the resident set size every M ticks (the run goes on between prints: one simulator, runs
of M ticks, record=False). A run without recording keeps nothing per tick, so the RSS after the
first interval should not grow; the last line gives the growth from the first print to the last.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from bench_scheduler import loop_graph


def rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=10**7)
    ap.add_argument("--every", type=int, default=10**6)
    args = ap.parse_args()
    sim = loop_graph(0).probe("neuron.y", "sum.y").build()  # probes the run must not keep
    start = time.perf_counter()
    first = None
    while sim.t < args.ticks:
        sim.run(min(args.every, args.ticks - sim.t), record=False)
        now = rss_mb()
        first = now if first is None else first
        print(f"tick {sim.t:>12,}  RSS {now:8.1f} MB  {time.perf_counter() - start:7.1f} s", flush=True)
    print(f"RSS growth after the first {args.every:,} ticks: {rss_mb() - first:+.1f} MB")


if __name__ == "__main__":
    main()
