"""Swap the CPG of a running graph: the chaotic CPG (spec §1) for the SO(2) oscillator of AMOS II.

One graph, target period p -> cpg -> average of x1 and x2. It runs with the chaos-controlled
ChaosCPG, then ``Simulator.replace`` puts an SO2Oscillator in its place (same ports, so every
connection stays) and the same simulator runs on. Both outputs are plotted into one PNG.

    python examples/swap_cpg.py --out swap_cpg.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from cpgflow.runtime import Graph  # noqa: E402
from cpgflow.runtime.fileformat import InputSpec  # noqa: E402


def build_graph() -> Graph:
    g = Graph("swap_cpg", doc="target period -> CPG -> mean output")
    g.inputs["p"] = InputSpec(dtype="int64", doc="target period of the chaotic CPG")
    g.add("cpg", "ChaosCPG", inputs={"p": "inputs.p"})
    g.add("mean", "Sum", params={"n": 2, "weights": [0.5, 0.5]}, inputs={"in0": "cpg.x1", "in1": "cpg.x2"})
    g.probe("cpg.x1", "cpg.x2", "mean.y")
    return g


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("swap_cpg.png"), help="PNG to write")
    ap.add_argument("--period", type=int, default=4, help="target period of the chaotic CPG")
    ap.add_argument("--ticks", type=int, default=120, help="ticks shown per CPG")
    ap.add_argument("--phi", type=float, default=2 * np.pi / 20, help="SO(2) rotation per tick")
    args = ap.parse_args(argv)

    sim = build_graph().build()
    sim.run(1000, inputs={"p": args.period})  # transient: μ adapts until the orbit locks
    chaos = sim.run(args.ticks, inputs={"p": args.period})
    sim.replace("cpg", "SO2Oscillator", {"phi": args.phi})
    so2 = sim.run(args.ticks, inputs={"p": args.period})

    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=False)
    for ax, rec, title in (
        (axes[0], chaos, f"ChaosCPG, p = {args.period}"),
        (axes[1], so2, f"SO2Oscillator, φ = {args.phi:.3f} rad/tick"),
    ):
        ax.plot(rec.t, rec["cpg.x1"][:, 0], "-o", ms=2, lw=1, color="red", label="$x_1$")
        ax.plot(rec.t, rec["cpg.x2"][:, 0], "-o", ms=2, lw=1, color="green", label="$x_2$")
        ax.plot(rec.t, rec["mean.y"][:, 0], lw=1, color="blue", label="mean")
        ax.set_title(title, fontsize=10)
        ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8)
    axes[-1].set_xlabel("t (ticks)")
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
