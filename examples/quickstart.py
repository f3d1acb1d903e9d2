"""Build a graph in code, run a batch of instances, swap a block between runs, save and draw.

    python examples/quickstart.py [--out DIR]

Writes ``quickstart.png`` (both runs), ``quickstart.yaml`` (the graph) and ``quickstart.svg`` (its
wiring) into DIR (default runs/quickstart).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from cpgflow.runtime import Graph  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("runs/quickstart"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    # a self-exciting neuron driven by a graph input, one drive per batch instance
    g = Graph("quickstart", dt=0.037)
    from cpgflow.runtime.fileformat import InputSpec

    g.inputs["drive"] = InputSpec(dtype="float64", doc="external drive")
    g.add("sum", "Sum", {"n": 2, "weights": [1.0, 1.2]}, inputs={"in0": "inputs.drive", "in1": "neuron.y"})
    g.add("neuron", "TanhNeuron", {"w": 2.0}, inputs={"x": "sum.y"})
    g.probe("neuron.y")

    drives = np.linspace(-1.0, 1.0, 9)
    sim = g.build(batch=len(drives))
    first = sim.run(100, inputs={"drive": np.broadcast_to(drives, (100, len(drives)))})
    sim.replace("neuron", "SigmoidNeuron", {"w": 2.0})  # sum keeps its connection and state
    second = sim.run(100, inputs={"drive": np.broadcast_to(drives, (100, len(drives)))})

    fig, ax = plt.subplots(figsize=(8, 3.5))
    for i, d in enumerate(drives):
        ax.plot(
            np.r_[first.time, second.time],
            np.r_[first["neuron.y"][:, i], second["neuron.y"][:, i]],
            lw=1,
            label=f"drive {d:+.2f}",
        )
    ax.axvline(second.time[0], color="k", ls=":", lw=1)
    ax.set(xlabel="time [s]", ylabel="neuron.y", title="tanh neuron, then swapped for a sigmoid neuron")
    ax.legend(fontsize=6, ncol=3)
    fig.tight_layout()
    fig.savefig(args.out / "quickstart.png", dpi=120)
    g.save(args.out / "quickstart.yaml")
    g.draw(args.out / "quickstart.svg")
    print(f"wrote {args.out}/quickstart.png, quickstart.yaml, quickstart.svg")


if __name__ == "__main__":
    main()
