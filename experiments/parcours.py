"""The walking parcours of the paper's Fig. 3B, C: one continuous run through every kind of ground.

``cpgflow experiment parcours --out DIR`` runs the closed loop in ``robots/worlds/parcours.yaml``
(between barriers: level floor with a predator attack, a gentle incline, an upward slope, rough
ground with holes, a downward slope, a lamp) and reads the behaviour shown at each tick from the recording
(:func:`~cpgflow.experiments.scenarios.behaviours`: the chosen period and the detector flags behind
it, the orienting unit, the reflex). It writes the main job's run folder (``recording.npz``,
``summary.json``, ``trajectory.png``, ``period.png``, ``footfall.png``) plus

- ``parcours.png``: the path over the world coloured by behaviour (Fig. 3B), the period over
  time, and the CTr motor signals of the six legs (Fig. 3C);
- ``behaviours.csv``: the episodes, one row each (behaviour, start, end, x at the start, whether
  its cause was present at its start and the share of its ticks with the cause present);
- ``parcours.json``: the behaviours shown, in order of first appearance, and how many, and the
  per-behaviour comparison with the ground truth (``groundtruth``);

and, over the seeds of ``--seeds`` (one run folder ``OUT/seedN`` each when there are several),
``groundtruth.csv`` and ``groundtruth.md``: per behaviour, its episodes against the ground truth
of where the robot was and what was near it (:mod:`~cpgflow.experiments.scenarios.groundtruth`):
precision (episodes whose cause was present at their start, within the robot's body length),
recall (stretches of the cause in which the behaviour was shown), and the false episodes with
their seed, time and x; ``groundtruth.md`` ends with the issue's targets (:func:`targets`: at
least ``MIN_BEHAVIOURS`` distinct behaviours in each seed, no episode outside its cause, no false
predator escape), each with what was measured and whether it is met.

A behaviour counts as shown once it lasts ``MIN_EPISODE_S`` without a break.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cpgflow.blocks.motor import CTR, LEGS
from cpgflow.runtime import Recording
from cpgflow.runtime.files import write_atomic, write_csv

from .closed_loop.graph import closed_loop_graph, simulate, world_of
from .closed_loop.main_job import write_run
from .closed_loop.paths import MOTOR
from .figures import pyplot, save
from .options import int_list
from .registry import experiment
from .scenarios import EXTRA_PROBES, behaviour_trajectory_axes, behaviours, episodes, period_flags_axes
from .scenarios import groundtruth as gt
from .scenarios.behaviour import LABEL

WORLD = "parcours"
#: 540 s: the robot rests at the lamp from 465-475 s on (seeds 0 and 1)
SECONDS = 540.0
#: an episode this long shows its behaviour (shorter ones are transitions between two)
MIN_EPISODE_S = gt.MIN_EPISODE_S


def run_parcours(seed: int = 0, seconds: float = SECONDS, world: str = WORLD, progress: bool = False):
    """One run through ``world``: its recording (with the scenarios' detector flags), the world,
    and the wall time."""
    g = closed_loop_graph(world=world, seed=seed)
    start = time.perf_counter()
    rec = simulate(g, seconds, seed, probes=EXTRA_PROBES, progress="parcours" if progress else False)
    return rec, world_of(g), time.perf_counter() - start


def shown(rec: Recording, min_s: float = MIN_EPISODE_S) -> list[tuple[str, float, float]]:
    """The episodes of at least ``min_s`` (behaviour, start s, end s), in time order."""
    return [e for e in episodes(behaviours(rec), rec.dt, min_s) if e[0] != "other"]


def distinct(eps: list[tuple[str, float, float]]) -> list[str]:
    """The behaviours among ``eps``, in order of first appearance."""
    return list(dict.fromkeys(b for b, _, _ in eps))


def plot_parcours(rec: Recording, world, path: Path) -> None:
    labels = behaviours(rec)
    fig = pyplot().figure(figsize=(13, 8.5))
    gs = fig.add_gridspec(3, 1, height_ratios=[2.3, 2.2, 1.1])
    ax_top = fig.add_subplot(gs[0])
    ax_p = fig.add_subplot(gs[1])
    ax_c = fig.add_subplot(gs[2], sharex=ax_p)
    behaviour_trajectory_axes(ax_top, rec, world, labels)
    ax_top.set_title(
        "B: the parcours from above, the path coloured by the behaviour shown", fontsize=9, loc="left"
    )
    period_flags_axes(ax_p, rec, labels)
    ax_p.set_title(
        "the period chosen, the detector flags behind it, the behaviour (colour band)", fontsize=9, loc="left"
    )
    ctr = rec[MOTOR][:, 0][:, CTR]  # the CTr commands, −1 = leg down (stance)
    t = rec.time
    ax_c.imshow(
        (ctr.T < -0.99).astype(float),
        aspect="auto",
        cmap="Greys",
        vmin=0,
        vmax=1,
        interpolation="nearest",
        extent=(t[0], t[-1] + rec.dt, len(LEGS) - 0.5, -0.5),
    )
    ax_c.set_yticks(range(len(LEGS)), LEGS, fontsize=7)
    ax_c.set_xlabel("t (s)", fontsize=8)
    ax_c.set_title("C: CTr motor signals (black: leg down, stance)", fontsize=9, loc="left")
    path.parent.mkdir(parents=True, exist_ok=True)
    save(fig, path, dpi=110)


def _args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--seconds", type=float, default=SECONDS, help=f"simulated seconds (default {SECONDS:g})")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--seeds",
        type=int_list,
        default=None,
        help="several runs, e.g. 0-2 (default: --seed alone): each in OUT/seedN, the ground truth pooled",
    )
    p.add_argument("--world", default=WORLD, help="a shipped world or a world YAML file (default parcours)")


def write_parcours(out: Path, rec: Recording, world, seed: int, judged=None) -> dict[str, Any]:
    """The parcours' behaviours (``behaviours.csv``, ``parcours.json``, with the ground-truth
    comparison ``judged``: :func:`~.scenarios.groundtruth.judge` of the run, computed if not
    given) and figure (``parcours.png``)."""
    out.mkdir(parents=True, exist_ok=True)
    eps = shown(rec)
    judged, scores = judged or gt.judge(rec, world, MIN_EPISODE_S, seed=seed)
    assert [(e.behaviour, e.start_s) for e in judged] == [(b, t0) for b, t0, _ in eps]
    write_csv(
        out / "behaviours.csv",
        ["behaviour", "start_s", "end_s", "x_m", "cause_at_start", "cause_share"],
        [
            [
                e.behaviour,
                round(e.start_s, 2),
                round(e.end_s, 2),
                round(e.x_m, 3),
                e.correct,
                round(e.cause_share, 3),
            ]
            for e in judged
        ],
    )
    kinds = distinct(eps)
    result = {
        "world": world.name,
        "seed": seed,
        "simulated_s": rec.ticks * rec.dt,
        "min_episode_s": MIN_EPISODE_S,
        "behaviours_shown": len(kinds),
        "behaviours": kinds,
        "episodes": [{"behaviour": b, "start_s": round(t0, 2), "end_s": round(t1, 2)} for b, t0, t1 in eps],
        "groundtruth": gt.table(scores),
    }
    write_atomic(out / "parcours.json", json.dumps(result, indent=2) + "\n")
    plot_parcours(rec, world, out / "parcours.png")
    return result


GROUNDTRUTH_COLUMNS = [
    "behaviour",
    "cause",
    "episodes",
    "correct",
    "precision",
    "cause_stretches",
    "found",
    "recall",
    "due_stretches",
    "due_found",
    "due_recall",
]


#: the issue's targets for the parcours over its seeds: distinct behaviours in each seed
MIN_BEHAVIOURS = 9
#: the behaviour that must never fire without a predator
ESCAPE = LABEL["predator"]


@dataclass(frozen=True)
class Target:
    """One of the parcours' targets, what was measured, and whether it holds."""

    target: str
    measured: str
    met: bool


def false_episodes(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Every episode outside its cause (with the tolerance) in the pooled table ``rows``, with
    its behaviour, in seed and time order."""
    eps = [{"behaviour": r["behaviour"], **e} for r in rows for e in r["false_episodes"]]
    return sorted(eps, key=lambda e: (e["seed"] if e["seed"] is not None else -1, e["start_s"]))


def targets(results: list[dict[str, Any]], rows: list[dict[str, Any]]) -> list[Target]:
    """The parcours' targets (issue 12) against the runs ``results`` (one
    :func:`write_parcours` result per seed) and their pooled ground-truth table ``rows``."""
    shown = {r["seed"]: r["behaviours_shown"] for r in results}
    false = false_episodes(rows)
    escapes = [e for e in false if e["behaviour"] == ESCAPE]
    return [
        Target(
            f">= {MIN_BEHAVIOURS} distinct behaviours in each seed",
            ", ".join(f"seed {s}: {n}" for s, n in shown.items()),
            bool(shown) and min(shown.values()) >= MIN_BEHAVIOURS,
        ),
        Target(
            "no episode outside its cause's segment (tolerance: the body length)",
            f"{len(false)} outside",
            not false,
        ),
        Target("zero false predator escapes", f"{len(escapes)} false", not escapes),
    ]


def targets_markdown(results: list[dict[str, Any]], rows: list[dict[str, Any]]) -> str:
    """The targets with their measured values and a mark each, as a markdown table."""
    lines = ["| target | measured | |", "|---|---|---|"]
    lines += [
        f"| {t.target} | {t.measured} | {'✓ met' if t.met else '✗ not met'} |" for t in targets(results, rows)
    ]
    return "\n".join(lines) + "\n"


def groundtruth_markdown(rows: list[dict[str, Any]], seeds: list[int]) -> str:
    """The per-behaviour table (rows of :func:`~.scenarios.groundtruth.table`) as markdown, the
    episodes outside their cause (behaviour, seed, time, x) listed under it."""

    def num(v: float | None) -> str:
        return "–" if v is None else f"{v:.2f}"

    lines = [
        f"Behaviour episodes against the ground truth, seeds {', '.join(map(str, seeds))} "
        f"(an episode of {MIN_EPISODE_S:g} s or more is correct if its cause is present at its start, "
        f"within the robot's body length, {gt.BODY_LENGTH:.2f} m, on the ground; recall: the cause's "
        "stretches in which the behaviour was shown; due: those in which Table 1's priority ranks "
        "the cause first):",
        "",
        "| behaviour | cause | episodes | correct | precision | cause stretches | found | recall "
        "| due | found | due recall |",
        "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['behaviour']} | {r['cause']} | {r['episodes']} | {r['correct']} | {num(r['precision'])} | "
            f"{r['cause_stretches']} | {r['found']} | {num(r['recall'])} | {r['due_stretches']} | "
            f"{r['due_found']} | {num(r['due_recall'])} |"
        )
    false = false_episodes(rows)
    lines += ["", "Episodes outside their cause:" if false else "No episode outside its cause."]
    if false:
        lines += ["", "| behaviour | seed | time | x (m) |", "|---|--:|---|--:|"]
        lines += [
            f"| {e['behaviour']} | {e['seed']} | {e['start_s']:.0f}–{e['end_s']:.0f} s | {e['x_m']:.2f} |"
            for e in false
        ]
    return "\n".join(lines) + "\n"


def write_groundtruth(
    out: Path, rows: list[dict[str, Any]], seeds: list[int], results: list[dict[str, Any]] | None = None
) -> None:
    """``groundtruth.csv`` (one row per behaviour, the false episodes as 'seed:start_s@x_m') and
    ``groundtruth.md`` (with the targets against the runs ``results``, if given)."""
    write_csv(
        out / "groundtruth.csv",
        [*GROUNDTRUTH_COLUMNS, "false_episodes"],
        [
            [
                *(r[c] for c in GROUNDTRUTH_COLUMNS),
                " ".join(f"{e['seed']}:{e['start_s']}@{e['x_m']}" for e in r["false_episodes"]),
            ]
            for r in rows
        ],
    )
    md = groundtruth_markdown(rows, seeds)
    write_atomic(out / "groundtruth.md", md + ("\n" + targets_markdown(results, rows) if results else ""))


def seed_folder(out: Path, seed: int, seeds: list[int]) -> Path:
    """Where the run of ``seed`` goes: ``out`` itself when it is the only seed, else ``out/seedN``."""
    return out if len(seeds) == 1 else out / f"seed{seed}"


def run_seeds(
    out: Path,
    seeds: list[int],
    seconds: float,
    world: str = WORLD,
    quiet: bool = True,
    args: argparse.Namespace | None = None,
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """One parcours run per seed (into :func:`seed_folder`): each run's :func:`write_parcours`
    result (with the main job's run folder too when ``args``, the command's options, are given),
    and the ground-truth table pooled over the seeds, written to ``out`` (:func:`write_groundtruth`)."""
    results, per_seed = [], []
    for seed in seeds:
        rec, w, wall = run_parcours(seed, seconds, world, progress=not quiet)
        folder = seed_folder(out, seed, seeds)
        if args is not None:
            write_run(folder, rec, w, args, "completed", wall)  # the main job's run folder
        judged = gt.judge(rec, w, MIN_EPISODE_S, seed=seed)
        results.append(write_parcours(folder, rec, w, seed, judged))
        per_seed.append(judged[1])
        if not quiet:
            r = results[-1]
            print(
                f"parcours, seed {seed}: {r['behaviours_shown']} behaviours shown: "
                + " -> ".join(r["behaviours"])
            )
    rows = gt.table(gt.pooled(per_seed))
    write_groundtruth(out, rows, seeds, results)
    return results, rows


@experiment("parcours", "the walking parcours, its behaviours in sequence (Fig. 3B, C)", _args)
def parcours(args: argparse.Namespace) -> int:
    out = Path(args.out)
    run_seeds(out, args.seeds or [args.seed], args.seconds, args.world, args.quiet, args)
    if not args.quiet:
        print((out / "groundtruth.md").read_text(), end="")
    return 0
