"""The gaits of the AMOS-WD06 controller open-loop, like the paper's Fig. 3A: the full controller
graph with its period forced to each of 1, 4, 5, 6, 8, 9, no robot, and the CTr commands of
the six legs per gait (shaded: the leg is down, stance; white: lifted, swing).

    python examples/open_loop_gaits.py --out runs/open_loop_gaits.png

The same runs from the command line, one per period:

    cpgflow run amos_wd06.yaml --set gait.selector.force=5 --ticks 3000 --record p5.npz
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from cpgflow.blocks.motor import CTR, LEGS  # noqa: E402
from cpgflow.runtime import Graph  # noqa: E402

GAITS = {1: "resting", 4: "tripod", 5: "tetrapod", 6: "mixture", 8: "fast wave", 9: "slow wave"}


def ctr_commands(graph: Graph, p: int, transient: int, ticks: int) -> np.ndarray:
    """The six legs' CTr commands (ticks, 6) at forced period p, after a transient."""
    graph.set_param("gait.selector.force", p)
    sim = graph.build()
    sim.run(transient, record=False)
    return sim.run(ticks)["reflex.m"][:, 0, CTR]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("runs/open_loop_gaits.png"), help="PNG to write")
    ap.add_argument("--graph", default="amos_wd06.yaml", help="controller graph (shipped or a path)")
    ap.add_argument("--transient", type=int, default=2000, help="ticks until the CPG has locked")
    ap.add_argument("--seconds", type=float, default=12.0, help="time shown per gait")
    args = ap.parse_args()

    graph = Graph.load(args.graph)
    dt = graph.dt or 1.0
    ticks = int(round(args.seconds / dt))
    t = np.arange(ticks) * dt
    fig, axes = plt.subplots(len(GAITS), 1, figsize=(9, 2.0 * len(GAITS)), sharex=True)
    for ax, (p, name) in zip(axes, GAITS.items()):
        ctr = ctr_commands(graph, p, args.transient, ticks)
        for row in range(len(LEGS)):
            y0 = len(LEGS) - 1 - row  # R1 on top, L3 at the bottom
            down = ctr[:, row] < -0.95  # stance: the swing gate holds −1 (leg down)
            ax.fill_between(t, y0 - 0.42, y0 + 0.42, where=down, color="#bcd4f0", lw=0, step="mid")
            ax.plot(t, y0 + 0.4 * ctr[:, row], color="#1f3f73", lw=0.9)
        ax.set_yticks(range(len(LEGS)), LEGS[::-1])
        ax.set_ylim(-0.6, len(LEGS) - 0.4)
        period = f"T = {p * (2 * p + 1)} ticks" if p > 1 else "constant"
        ax.set_title(f"p = {p}: {name} ({period})", fontsize=10, loc="left")
    axes[-1].set_xlabel("time [s]" if graph.dt else "ticks")
    fig.suptitle("CTr motor commands per gait, open loop (cf. Steingrube et al. 2010, Fig. 3A)", fontsize=11)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
