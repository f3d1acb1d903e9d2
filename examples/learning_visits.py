"""Visit the energy-hungry slope again and again with the stored weights (paper Fig. 4, extended).

Experiment 1 learns from scratch on ``learn_slope`` (as ``cpgflow experiment learning``) and
stores the weights; every further visit starts from the robot's start pose with the weights the
previous visit stored, learning still on, and stores them again. The paper shows one such reload
("without further learning"); this example shows what repeated reloads do in this model: the
20 s mean of the current error still holds the cost of climbing onto the soil for the first
20 s on the slope, so the slope weight moves a little on every visit.

    python examples/learning_visits.py --visits 5 --out runs/visits
    python examples/learning_visits.py --set controller.gait.learner.eligibility=0   # the paper's bare rule
"""

from __future__ import annotations

import argparse
from pathlib import Path

from cpgflow.blocks.learning import save_weights
from cpgflow.experiments import learning as L
from cpgflow.experiments.closed_loop.paths import (
    DEFAULT_CURRENT,
    LEARNER_BLOCK,
    PERIOD,
    WEIGHTS,
    WEIGHTS_FILE,
)
from cpgflow.runtime import parse_set


def visits(n: int, folder: Path, seed: int = 0, extra_sets: tuple = ()) -> list[dict]:
    """``n`` visits: the first learns from ω = 0, each later one loads the previous weights."""
    folder.mkdir(parents=True, exist_ok=True)
    I_d = L.default_current(seed=seed)
    sets = ((DEFAULT_CURRENT, I_d / L.current_scale()), *extra_sets)
    weights = folder / "weights_slope.yaml"
    rows = []
    for visit in range(1, n + 1):
        if visit == 1:
            rec, t_c, sim = L.run_experiment(L.SLOPE, L.SLOPE.max_seconds, True, sets, seed)
        else:
            rec, t_c, sim = L.run_experiment(
                L.SLOPE,
                L.SLOPE.reload_seconds,
                False,
                [*sets, (WEIGHTS_FILE, str(weights))],
                seed + visit - 1,
            )
        w0 = rec[WEIGHTS][0, 0]
        save_weights(weights, sim, LEARNER_BLOCK)
        w = L.learned_weights(sim)
        on = rec[L.SLOPE.sensor][:, 0] > 0.5
        rows.append(
            {
                "visit": visit,
                "w_start": float(w0[0]),
                "w_end": float(w[0]),
                "w_gyro": float(w[1]),
                "periods_on_slope": sorted({int(p) for p in rec[PERIOD][L.steady(on), 0]}),
            }
        )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--visits", type=int, default=5, help="visits to the slope, the first one learning (default 5)"
    )
    ap.add_argument("--out", type=Path, default=Path("runs") / "visits", help="folder for the weight file")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="BLOCK.PARAM=VALUE",
        help="override a learning closed-loop graph parameter (repeatable)",
    )
    args = ap.parse_args()
    print("| visit | ω_s at the start | ω_s at the end | ω_g | gaits while the slope is sensed |")
    print("|---|---|---|---|---|")
    for r in visits(args.visits, args.out, args.seed, tuple(parse_set(args.set))):
        print(
            f"| {r['visit']} | {r['w_start']:.3f} | {r['w_end']:.3f} | {r['w_gyro']:.4f} | "
            f"{', '.join(f'p = {p}' for p in r['periods_on_slope'])} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
