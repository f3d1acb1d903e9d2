"""``cpgflow experiment gaits``: the period forced to each gait on flat ground, speeds and footfall
diagrams in the style of the paper's Fig. 3A.

The [D] values of the closed loop, and why (``cpgflow experiment gaits``, 30 s per gait, speed
over the whole strides in that window):

=====================  ========  ========  ========  ========  ========  ========
                       p = 1     p = 4     p = 5     p = 6     p = 8     p = 9
=====================  ========  ========  ========  ========  ========  ========
first try (cm/s) [*]   0.22      6.60      4.22      1.52      1.42      1.13
defaults (cm/s)        0.00      6.84      2.65      1.32      0.89      0.77
=====================  ========  ========  ========  ========  ========  ========

- [*] measured over 10..30 s. First try: the model's windows as they are (FTi 0..20°), servo gain
  0.3, 50 solver iterations. Speeds fell, but the FTi neurons swing the foot 1 cm up and down out
  of step with CTr (lowest at lift-off, highest at touch-down): the hind legs were off the ground 75 % of the
  tripod cycle, p = 1 stood on four legs, the robot turned up to 50° in 30 s, and the foot
  contacts read three of six feet off on level floor. FTi is now held at its neutral 10°; a 10°
  window (AMOS II's width) still left 2.7 feet off.
- a standing robot crept (1.6 mm/s at 50 solver iterations, 5 mm/s at 20): pybullet's friction
  anchor on the feet stops it (robots/model.py ``Leg.friction_anchor``).
- leg servo position gain 0.1 instead of 0.3 (a 40 ms instead of 14 ms time constant): compliant
  legs share the load; the tetrapod walks 40 % faster.
- 20 solver iterations: the real-time factor goes from 16 (50) to 22 on flat ground, and the
  controller side stays below 15 % of the physics (at 10 it is 15.4 %, the physics being
  cheaper). p = 8 and p = 9 are the closest pair (only the stride time ratio 171/136 = 1.26
  separates them, and p = 8 slips more per stride): 16 % apart at 20 iterations, 25 % at 10,
  4 % at 50.
- the delay lines start at −1 (legs down and back) instead of 0, so the left legs do not hang
  half lifted for the 4.7 s before their first command arrives.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cpgflow.runtime import Recording, parse_set
from cpgflow.runtime.commands import add_set
from cpgflow.runtime.files import write_csv
from cpgflow.runtime.progress import Progress

from ..figures import pyplot, save
from ..options import int_list
from ..registry import experiment
from .graph import closed_loop_graph, simulate, ticks_for
from .metrics import GAIT_NAMES, contacts, cycle_ticks, falls, speed
from .paths import CURRENT
from .plots import footfall_axes

CSV_COLUMNS = [
    "period",
    "gait",
    "strides",
    "seconds",
    "speed_m_s",
    "forward_m",
    "sideways_m",
    "turn_deg",
    "mean_current_A",
    "duty_factor",
    "falls",
]


def run_gait(
    period: int,
    seconds: float,
    warmup: float,
    world: str = "flat",
    seed: int = 0,
    sets: Sequence[tuple[str, Any]] = (),
) -> tuple[dict[str, Any], Recording]:
    """One forced-period run of ``warmup + seconds``; returns its measures and the recording.

    The speed is measured over the whole strides that fit in the last ``seconds`` (a slow wave
    stride takes 6.3 s and the body does not move evenly within it)."""
    rec = simulate(
        closed_loop_graph(world=world, period=period, seed=seed, sets=sets), warmup + seconds, seed
    )
    cycle = cycle_ticks(period)
    cycles = ticks_for(rec.dt, seconds) // cycle
    k0 = rec.ticks - cycles * cycle
    row = {
        "period": period,
        "gait": GAIT_NAMES.get(period, ""),
        "strides": cycles if period >= 2 else 0,
        **speed(rec, k0 * rec.dt),
        "mean_current_A": float(rec[CURRENT][k0:, 0].mean()),
        "duty_factor": float(contacts(rec)[k0:].mean()),
        "falls": falls(rec),
    }
    return row, rec


def plot_gaits(
    rows: Sequence[dict[str, Any]], recs: dict[int, Recording], warmup: float, show: float, path: Path
) -> None:
    """One footfall diagram per gait: ``show`` seconds from the end of the warm-up."""
    fig, axes = pyplot().subplots(len(rows), 1, figsize=(8, 1.25 * len(rows) + 0.6), squeeze=False)
    for ax, r in zip(axes[:, 0], rows):
        rec = recs[r["period"]]
        k0 = ticks_for(rec.dt, warmup)
        k1 = min(rec.ticks, k0 + ticks_for(rec.dt, show))
        footfall_axes(ax, contacts(rec)[k0:k1], rec.time[k0:k1] - rec.time[k0])
        ax.set_title(
            f"p = {r['period']} {r['gait']}: {100 * r['speed_m_s']:.1f} cm/s", fontsize=8, loc="left"
        )
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle("footfall diagrams on flat ground (black: stance)", fontsize=9)
    save(fig, path)


def _args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--periods",
        type=int_list,
        default=[1, 4, 5, 6, 8, 9],
        help="forced periods (default 1,4,5,6,8,9)",
    )
    p.add_argument(
        "--seconds", type=float, default=30.0, help="measured simulated seconds per gait (default 30)"
    )
    p.add_argument(
        "--warmup",
        type=float,
        default=8.0,
        help="simulated seconds before the measurement: the delay lines fill (τ_L + 2τ = "
        "126 ticks) and the CPG locks (default 8)",
    )
    p.add_argument("--show", type=float, default=12.0, help="seconds shown per footfall diagram (default 12)")
    p.add_argument("--world", default="flat")
    p.add_argument("--seed", type=int, default=0)
    add_set(p)  # a closed-loop graph parameter, in every run


@experiment("gaits", "forced gaits on flat ground: speeds and footfall diagrams (Fig. 3A)", _args)
def gaits(args: argparse.Namespace) -> int:
    start = time.perf_counter()
    sets = parse_set(args.set)
    bar = Progress(len(args.periods), "gaits", enabled=not args.quiet)
    rows, recs = [], {}
    for k, p in enumerate(args.periods):
        row, recs[p] = run_gait(p, args.seconds, args.warmup, args.world, args.seed, sets)
        rows.append(row)
        bar.update(k + 1)
    bar.close()
    out = Path(args.out)
    write_csv(out / "gaits.csv", CSV_COLUMNS, [[r[k] for k in CSV_COLUMNS] for r in rows])
    plot_gaits(rows, recs, args.warmup, args.show, out / "gaits.png")

    walking = sorted((r for r in rows if r["period"] > 1), key=lambda r: r["period"])
    falling = all(a["speed_m_s"] > b["speed_m_s"] for a, b in zip(walking, walking[1:]))
    for r in rows:
        print(
            f"p = {r['period']} ({r['gait']}): {100 * r['speed_m_s']:.2f} cm/s, forward "
            f"{100 * r['forward_m']:.1f} cm, turned {r['turn_deg']:+.0f}°, {r['mean_current_A']:.2f} A"
        )
    if not falling:
        print("gaits: WARNING the speeds do not fall with the period")
    print(f"gaits: wrote {out / 'gaits.csv'}, {out / 'gaits.png'} in {time.perf_counter() - start:.1f} s")
    return 0
