"""Scheduler overhead: µs per tick of a 5-block recurrent loop, of the same loop with 20 extra
gains in series, and of a hand-written Python loop of the same maths.

    python benchmarks/bench_scheduler.py [--ticks N] [--repeats R]

Targets (issue 2, one core): (a) <= 2 µs/tick, <= 0.4 µs per extra block. Medians of R runs,
all measured in one process so the ratios are fair on a noisy machine.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

from cpgflow.runtime import Graph


def loop_graph(extra: int) -> Graph:
    """const(0.5) -> sum -> tanh -> unit delay -> gain(1.5) [-> extra gains] -> back into the sum."""
    g = Graph(f"loop+{extra}")
    last = "gain.y" if extra == 0 else f"g{extra - 1}.y"
    g.add("drive", "Constant", {"value": 0.5})
    g.add("sum", "Sum", {"n": 2}, inputs={"in0": "drive.y", "in1": last})
    g.add("neuron", "TanhNeuron", inputs={"x": "sum.y"})
    g.add("delay", "UnitDelay", inputs={"u": "neuron.y"})
    g.add("gain", "Gain", {"k": 1.5}, inputs={"u": "delay.y"})
    prev = "gain.y"
    for i in range(extra):
        g.add(f"g{i}", "Gain", {"k": 1.0}, inputs={"u": prev})
        prev = f"g{i}.y"
    return g


def hand_loop(ticks: int) -> float:
    y = d = 0.0
    tanh = math.tanh
    for _ in range(ticks):
        s = 0.5 + 1.5 * d
        y, d = tanh(s), y
    return y


def median_us(fn, ticks: int, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn(ticks)
        times.append(time.perf_counter() - t)
    return statistics.median(times) / ticks * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=200_000)
    ap.add_argument("--repeats", type=int, default=9)
    args = ap.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # one core, as the targets say
    sim_a = loop_graph(0).build()
    sim_b = loop_graph(20).build()
    a = median_us(sim_a.run, args.ticks, args.repeats)
    b = median_us(sim_b.run, args.ticks, args.repeats)
    c = median_us(hand_loop, args.ticks, args.repeats)
    per_block = (b - a) / 20
    print(f"(a) 5-block loop            {a:6.3f} us/tick   (target <= 2)")
    print(f"(b) + 20 gains in series    {b:6.3f} us/tick")
    print(f"    per extra block         {per_block:6.3f} us     (target <= 0.4)")
    print(f"(c) hand-written Python     {c:6.3f} us/tick")
    print(f"    ratio (a)/(c)           {a / c:6.2f}")
    print(f"medians of {args.repeats} runs of {args.ticks} ticks, one core")


if __name__ == "__main__":
    main()
