"""Self-untrapping (paper Fig. 3D, E): a leg in a hole, the shipped controller against every
forced periodic gait.

``cpgflow experiment untrapping --out DIR`` puts the right front foot R1 in a hole at the start —
it hangs there without ground contact and cannot reach the bottom — in each of three hole shapes
(``robots/worlds/trap*.yaml``; each file says why its numbers):

- ``trap``: a square pit, 16 x 16 cm, longer than one swing of the foot;
- ``trap_slot``: a slot across the walking direction, 6 cm along it, 30 cm across;
- ``trap_trench``: a trench along the walking direction, 12 cm wide, 30 cm long.

Every hole is 10 cm deep on level floor, with no kerb: its rim is the floor's edge. Per shape and
seed the robot runs under each condition (``CONDITIONS``): ``chaos`` is the shipped controller
unchanged (graphs/amos_wd06.yaml: its gait selector turns control off, p = 0, when it detects
losing ground contact); ``4`` .. ``9`` force that periodic gait throughout; ``lc8`` is the
shipped controller with one change, the control the paper does not show: losing ground contact
selects the fast wave p = 8 instead of chaos. No other controller parameter is set. The seed sets
the sensor noise and a small offset of the start pose (±8 mm, ±2°), the same for every condition,
so each (shape, seed) is one paired comparison; the trials run seed by seed, so a stopped sweep
holds paired trials.

Escape is read from the recording (``robot.pose``, ``robot.feet``: the simulator's ground truth),
against the hole's footprint (its rectangle on the floor):

- the leg is *freed* from the first tick after the last one its foot is over the footprint;
- the robot has *escaped* at the first tick, once the leg is freed, that its base is more than
  ``AWAY_M`` = 0.36 m from the footprint: no foot reaches the hole from there (the farthest a
  foot gets from the base, any gait p = 4-9 on level floor, is 0.353 m). A freed leg alone does not
  count: the middle and hind legs walk into the same hole.

Writes ``untrapping.csv`` (one row per trial), ``untrapping.md`` (the table: per shape and
pooled), ``untrapping.png`` (foot contacts of one seed with chaos and with a periodic gait, as
Fig. 3D and E, and the escape rate per shape and condition) and ``summary.md`` (the table and the
figure, for the results page). Trials run in ``--workers`` processes of a local Dask cluster (or
on --scheduler), through the sweep engine, each trial kept as it finishes (``OUT/trials/``;
``--resume`` finishes an interrupted run).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cpgflow.blocks.motor import LEGS
from cpgflow.runtime import parse_set
from cpgflow.runtime.commands import add_set
from cpgflow.runtime.errors import CpgflowError
from cpgflow.runtime.files import write_atomic, write_csv
from cpgflow.sweep.report import paired, wilson

from .closed_loop.graph import closed_loop_graph, simulate
from .closed_loop.metrics import FALL_TILT_DEG, GAIT_NAMES, contacts, falls
from .closed_loop.paths import FEET, PERIOD, POSE, SELECTOR_PERIODS
from .closed_loop.plots import footfall_axes
from .figures import pyplot, save
from .options import add_sweep_options
from .registry import experiment

#: the hole shapes, one world each (robots/worlds/): a square pit, a slot across the walking
#: direction, a trench along it
WORLDS = ("trap", "trap_slot", "trap_trench")
WORLD = WORLDS[0]
#: the caught leg: R1, the leg of the paper's Fig. 3D
LEG = 0
#: escaped: the base this far from the hole's footprint, farther than any foot reaches (0.353 m,
#: measured over p = 4-9 on level floor)
AWAY_M = 0.36
#: start-pose offset per seed: ±8 mm in x and y, ±2° of heading (the foot stays in the hole)
JITTER_M, JITTER_DEG = 0.008, 2.0
CHAOS = "chaos"
#: condition "lcK": the shipped controller, but losing ground contact selects period K, not chaos
SWITCH = "lc"
#: chaos, every periodic gait of Table 1 forced, and the switch to the fast wave
CONDITIONS = (CHAOS, "4", "5", "6", "8", "9", "lc8")
#: the pooled rows of the table
POOLED = "all shapes"


@dataclass(frozen=True)
class Trap:
    """The hole's footprint on the floor: its centre and half-widths."""

    x: float
    y: float
    half_x: float
    half_y: float

    @classmethod
    def of(cls, world) -> Trap:
        """The first hole of ``world``'s terrain (a TrapError if it has none)."""
        holes = world.terrain.holes if world.terrain is not None else []
        if not holes:
            raise TrapError(f"world {world.name!r} has no hole (terrain.holes): it is not a trap world")
        hole = holes[0]
        return cls(hole.position[0], hole.position[1], hole.size[0] / 2, hole.size[1] / 2)

    def inside(self, xy: np.ndarray) -> np.ndarray:
        """Which points (..., 2) lie over the footprint."""
        return (np.abs(xy[..., 0] - self.x) < self.half_x) & (np.abs(xy[..., 1] - self.y) < self.half_y)

    def distance(self, xy: np.ndarray) -> np.ndarray:
        """Each point's distance from the footprint (0 over it)."""
        dx = np.maximum(np.abs(xy[..., 0] - self.x) - self.half_x, 0.0)
        dy = np.maximum(np.abs(xy[..., 1] - self.y) - self.half_y, 0.0)
        return np.hypot(dx, dy)


class TrapError(CpgflowError):
    """A world that is not a trap world, or a condition that is not one."""


def trap_world(seed: int, folder: Path, world: str = WORLD) -> Path:
    """The trap world with the start pose of ``seed``, written to ``folder``."""
    from cpgflow.robots.worlds import Start, load_world
    from cpgflow.runtime.yamlio import dump_yaml

    w = load_world(world)
    Trap.of(w)
    rng = np.random.default_rng(seed)
    dx, dy = rng.uniform(-JITTER_M, JITTER_M, 2)
    yaw = rng.uniform(-JITTER_DEG, JITTER_DEG)
    start = Start(
        position=(w.start.position[0] + float(dx), w.start.position[1] + float(dy)),
        yaw_deg=w.start.yaw_deg + float(yaw),
    )
    w = w.model_copy(update={"start": start, "name": f"{w.name}_seed{seed}"})
    path = folder / f"{w.name}.yaml"
    write_atomic(path, dump_yaml(w.model_dump(mode="json", exclude_none=True)))
    return path


# ----- one trial --------------------------------------------------------------------------------
def escape_times(rec, trap: Trap, i: int = 0) -> tuple[float | None, float | None]:
    """(leg freed, robot escaped) in s from the start, None if it did not happen."""
    inside = trap.inside(rec[FEET][:, i, LEG, :2])
    k = len(inside) - int(np.argmax(inside[::-1])) if inside.any() else 0  # first tick after the last inside
    if k >= len(inside):
        return None, None
    away = np.flatnonzero(trap.distance(rec[POSE][k:, i, :2]) > AWAY_M)
    return k * rec.dt, (float((k + away[0]) * rec.dt) if len(away) else None)


def condition_sets(condition: str) -> tuple[int | None, list[tuple[str, Any]]]:
    """The forced period and the --set overrides of ``condition`` (a TrapError if it is none)."""
    err = condition_error(condition)
    if err:
        raise TrapError(err)
    if condition.startswith(SWITCH):  # the shipped controller, a periodic gait instead of chaos
        return None, [(SELECTOR_PERIODS, {"losing_contact": int(condition[len(SWITCH) :])})]
    return (None if condition == CHAOS else int(condition)), []


def run_trial(job: tuple[str | int, int, float, str, tuple]) -> dict[str, Any]:
    """One trial: condition (``CHAOS``, a forced period, lcK), seed, seconds, world file, extra sets."""
    condition, seed, seconds, world, sets = job
    from cpgflow.robots.worlds import load_world

    trap = Trap.of(load_world(world))
    period, switch = condition_sets(str(condition))
    g = closed_loop_graph(world=world, period=period, seed=seed, sets=[*switch, *sets])
    rec = simulate(g, seconds, seed, probes=[FEET])
    freed, escaped = escape_times(rec, trap)
    p = rec[PERIOD][:, 0]
    return {
        "condition": str(condition),
        "seed": seed,
        "escaped": escaped is not None,
        "t_escape_s": escaped,
        "t_leg_freed_s": freed,
        "chaos_s": float(np.count_nonzero(p == 0) * rec.dt),
        "fell": falls(rec) > 0,
        "max_distance_m": float(trap.distance(rec[POSE][:, 0, :2]).max()),
        # traces for the figure
        "t": rec.time,
        "on": contacts(rec),
        "p": p,
        "foot_z": rec[FEET][:, 0, LEG, 2],
    }


def run_trials(
    conditions: Sequence[str],
    seeds: Sequence[int],
    seconds: float,
    out: Path,
    args: argparse.Namespace,
    sets: Sequence[tuple[str, Any]] = (),
    worlds: Sequence[str] = WORLDS,
) -> list[dict[str, Any]]:
    """Every condition in every world for every seed, seed by seed (a stopped sweep holds paired
    trials), as one sweep of ``untrapping`` runs (the sweep engine: ``args.workers``,
    ``args.scheduler``, ``args.resume``); rows in that order, with the metrics of the
    ``untrapping`` kind and their world."""
    from .trials import run_trials as sweep_trials

    for s in seeds:  # each seed's start pose, kept with the results (the trials make the same)
        for w in worlds:
            trap_world(s, Path(out) / "worlds", w)
    runs = [
        {"world": w, "condition": str(c), "seed": s, "seconds": seconds, **dict(sets)}
        for s in seeds
        for w in worlds
        for c in conditions
    ]
    rows = sweep_trials("untrapping", "untrapping", runs, out, args)
    return [dict(r, condition=str(r["condition"]), world=run["world"]) for r, run in zip(rows, runs)]


def traces(condition: str, seed: int, seconds: float, folder: Path, world: str, sets=()) -> dict[str, Any]:
    """One trial run again here with its traces (for the figure)."""
    return run_trial((condition, seed, seconds, str(trap_world(seed, folder, world)), tuple(sets)))


# ----- the table and the figure -----------------------------------------------------------------
def label(condition: str) -> str:
    if condition == CHAOS:
        return "chaos (shipped controller: losing contact → p = 0)"
    if condition.startswith(SWITCH):
        k = int(condition[len(SWITCH) :])
        return f"shipped controller, losing contact → p = {k} ({GAIT_NAMES.get(k, '')})"
    return f"periodic p = {condition} ({GAIT_NAMES.get(int(condition), '')}), forced"


def _median(xs: Sequence[float]) -> float | None:
    return float(np.median(xs)) if len(xs) else None


def table(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per shape (world) and condition, then per condition pooled over the shapes (world
    ``POOLED``): escapes/seeds with the 95 % Wilson interval, the median time to escape and to
    free the leg (over the trials where it happened), the trials where the robot fell, and the
    paired comparison with chaos (the same world and seed): the pairs only chaos escaped, those
    only this condition escaped, and the one-sided exact McNemar p of chaos escaping more often;
    the same for freeing the leg (``freed_*``: the paper's Fig. 3E claim, and the comparison a
    slow gait's speed does not decide)."""
    # finished trials (run_trials raises on a failed one), with "leg freed" as a true/false metric
    # for the sweep's paired comparison
    rows = [
        dict(r, world=r.get("world", WORLD), status="ok", freed=r["t_leg_freed_s"] is not None) for r in rows
    ]
    worlds = list(dict.fromkeys(r["world"] for r in rows))
    groups = [(w, [r for r in rows if r["world"] == w]) for w in worlds]
    if len(worlds) > 1:
        groups.append((POOLED, rows))
    out = []
    for world, rs_w in groups:
        has_chaos = any(r["condition"] == CHAOS for r in rs_w)
        vs_escaped, vs_freed = (
            paired(rs_w, m, "condition", ["world", "seed"], CHAOS) for m in ("escaped", "freed")
        )
        for c in dict.fromkeys(r["condition"] for r in rs_w):
            rs = [r for r in rs_w if r["condition"] == c]
            esc = [r["t_escape_s"] for r in rs if r["escaped"]]
            freed = [r["t_leg_freed_s"] for r in rs if r["t_leg_freed_s"] is not None]
            low, high = wilson(len(esc), len(rs))
            row = {
                "world": world,
                "condition": c,
                "escaped": len(esc),
                "seeds": len(rs),
                "low": low,
                "high": high,
                "median_escape_s": _median(esc),
                "leg_freed": len(freed),
                "median_leg_freed_s": _median(freed),
                "median_chaos_s": float(np.median([r["chaos_s"] for r in rs])),
                "fell": sum(1 for r in rs if r.get("fell")),
                "chaos_only": None,
                "this_only": None,
                "p_chaos_better": None,
                "freed_chaos_only": None,
                "freed_this_only": None,
                "freed_p_chaos_better": None,
            }
            if c != CHAOS and has_chaos:
                b, d, p = vs_escaped[c]
                row.update(chaos_only=b, this_only=d, p_chaos_better=p)
                b, d, p = vs_freed[c]
                row.update(freed_chaos_only=b, freed_this_only=d, freed_p_chaos_better=p)
            out.append(row)
    return out


def _s(x: float | None) -> str:
    return "—" if x is None else f"{x:.1f}"


def markdown_table(summary: Sequence[dict[str, Any]], seconds: float) -> str:
    lines = [
        f"| hole | controller | escaped (base > {AWAY_M:.2f} m from the hole within {seconds:.0f} s) | "
        "95 % interval | median time to escape (s) | leg freed | median time to free the leg (s) | "
        "median time in chaos (s) | fell | same seeds: only chaos escaped / only this | "
        "p (chaos escapes more often) | leg freed: only chaos / only this | p (chaos frees it more often) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for s in summary:
        paired = "—" if s["chaos_only"] is None else f"{s['chaos_only']} / {s['this_only']}"
        p = "—" if s["p_chaos_better"] is None else f"{s['p_chaos_better']:.3g}"
        fpaired = (
            "—" if s["freed_chaos_only"] is None else f"{s['freed_chaos_only']} / {s['freed_this_only']}"
        )
        fp = "—" if s["freed_p_chaos_better"] is None else f"{s['freed_p_chaos_better']:.3g}"
        hole = f"**{s['world']}**" if s["world"] == POOLED else f"`{s['world']}`"
        lines.append(
            f"| {hole} | {label(s['condition'])} | {s['escaped']}/{s['seeds']} | "
            f"{s['low']:.2f}–{s['high']:.2f} | {_s(s['median_escape_s'])} | "
            f"{s['leg_freed']}/{s['seeds']} | {_s(s['median_leg_freed_s'])} | {_s(s['median_chaos_s'])} | "
            f"{s['fell']}/{s['seeds']} | {paired} | {p} | {fpaired} | {fp} |"
        )
    return (
        "\n".join(lines)
        + "\n\n95 % interval: Wilson's score interval. p: one-sided exact McNemar test over the paired "
        f"trials (the same hole and seed). Fell: tilted beyond {FALL_TILT_DEG:g}° or upside down.\n"
    )


def plot_figure(
    chaos: dict[str, Any], periodic: dict[str, Any], summary: Sequence[dict[str, Any]], path: Path
) -> None:
    """Fig. 3D, E: the foot contacts of one seed with chaos and with a periodic gait, the period
    and the height of the caught foot; below, the escape rate (95 % Wilson interval) per hole
    shape and condition."""
    fig, axes = pyplot().subplots(
        7, 1, figsize=(11, 10.5), gridspec_kw={"height_ratios": [1, 4, 1.6, 1, 4, 1.6, 5]}
    )
    for k, (r, letter) in enumerate(((chaos, "D"), (periodic, "E"))):
        ax_p, ax_fc, ax_z = axes[3 * k : 3 * k + 3]
        t = r["t"]
        ax_p.step(t, r["p"], where="post", color="black", lw=0.8)
        ax_p.set_ylim(-0.5, 9.5)
        ax_p.set_yticks([0, 5, 9])
        ax_p.set_ylabel("p", fontsize=8)
        outcome = f"escaped at {r['t_escape_s']:.1f} s" if r["escaped"] else "did not escape"
        ax_p.set_title(
            f"{letter}: {label(r['condition'])}, hole `{r['world']}`, seed {r['seed']}: {outcome}",
            fontsize=9,
            loc="left",
        )
        footfall_axes(ax_fc, r["on"], t)
        ax_z.plot(t, 100 * r["foot_z"], color="tab:blue", lw=0.7)
        ax_z.axhline(0.0, color="tab:red", lw=0.8, ls="--")
        ax_z.set_ylim(-8, 10)
        ax_z.set_ylabel(f"{LEGS[LEG]} z\n(cm)", fontsize=8)
        for ax in (ax_p, ax_fc, ax_z):
            ax.set_xlim(t[0], t[-1])
            ax.tick_params(labelsize=7)
            for when, style in ((r["t_leg_freed_s"], ":"), (r["t_escape_s"], "-")):
                if when is not None:
                    ax.axvline(when, color="tab:green", lw=1.0, ls=style)
        ax_z.set_xlabel("t (s)", fontsize=8)
    ax = axes[-1]
    shapes = [w for w in dict.fromkeys(s["world"] for s in summary)]
    conds = list(dict.fromkeys(s["condition"] for s in summary))
    width = 0.8 / len(shapes)
    for j, w in enumerate(shapes):
        ss = {s["condition"]: s for s in summary if s["world"] == w}
        x = np.arange(len(conds)) + (j - (len(shapes) - 1) / 2) * width
        rate = np.array([ss[c]["escaped"] / ss[c]["seeds"] if c in ss else np.nan for c in conds])
        err = np.array(
            [[r - ss[c]["low"], ss[c]["high"] - r] if c in ss else [0, 0] for c, r in zip(conds, rate)]
        )
        ax.bar(x, rate, width, yerr=err.T, capsize=2, label=w)
    ax.set_xticks(np.arange(len(conds)), [c if c != CHAOS else "chaos" for c in conds], fontsize=8)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("escaped", fontsize=8)
    ax.set_title("escape rate per hole and condition (95 % Wilson intervals)", fontsize=9, loc="left")
    ax.legend(fontsize=7, ncol=len(shapes))
    fig.suptitle(
        f"{LEGS[LEG]} in a hole (black: foot on the ground; red dashed: the floor; green: leg freed "
        "(dotted), robot escaped (solid))",
        fontsize=9,
    )
    fig.tight_layout()
    save(fig, path)


def pick_pair(rows: Sequence[dict[str, Any]], periodic: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """Fig. 3D, E's pair: a trial of the shipped controller in which chaos ran and the robot
    escaped, in the median time, with the same hole and seed's trial of the ``periodic``
    condition; one whose periodic trial did not escape if there is one (the paper's figure), else
    any such; else the median escape of the shipped controller, else its first trial."""
    by_key = {(r["seed"], r["world"]): r for r in rows if r["condition"] == periodic}
    chaos = [r for r in rows if r["condition"] == CHAOS and (r["seed"], r["world"]) in by_key]
    escaped = [r for r in chaos if r["escaped"]]
    with_chaos = [r for r in escaped if (r.get("chaos_s") or 0.0) > 0.0]
    contrast = [r for r in with_chaos if not by_key[(r["seed"], r["world"])]["escaped"]]
    group = sorted(contrast or with_chaos or escaped, key=lambda r: r["t_escape_s"])
    pick = group[len(group) // 2] if group else chaos[0]
    return pick, by_key[(pick["seed"], pick["world"])]


# ----- the experiment ---------------------------------------------------------------------------
def condition_error(v: str) -> str | None:
    """Why ``v`` is not a condition (``chaos``, K: period K forced, lcK: losing contact → K), or None."""
    if v == CHAOS:
        return None
    k = v[len(SWITCH) :] if v.startswith(SWITCH) else v
    if not k.isdigit() or not 1 <= int(k) <= 12:
        return f"{v!r} is neither {CHAOS}, a period K (1-12) nor lcK"
    return None


def world_error(v: str) -> str | None:
    """Why ``v`` is not a trap world (a shipped world or a world file whose terrain has a hole), or None."""
    from cpgflow.robots.worlds import load_world

    try:
        Trap.of(load_world(v))
    except CpgflowError as exc:
        return exc.message
    return None


def _conditions(text: str) -> list[str]:
    """``--periods``: comma-separated K (a forced period) or lcK (losing contact selects K)."""
    items = [v.strip() for v in text.split(",")]
    for v in items:
        err = condition_error(v) if v != CHAOS else f"{v!r} is neither a period K (1-12) nor lcK"
        if err:
            raise argparse.ArgumentTypeError(err.replace(f"neither {CHAOS}, a", "neither a"))
    return items


def _worlds(text: str) -> list[str]:
    """``--worlds``: comma-separated trap worlds."""
    items = [v.strip() for v in text.split(",")]
    for v in items:
        err = world_error(v)
        if err:
            raise argparse.ArgumentTypeError(err)
    return items


#: simulated seconds per trial: the old 200-seed sweep (90 s trials, a kerbed pit) had chaos
#: escape at a median 37 s (90th percentile 65 s); 3 shapes x 7 conditions x 50 seeds are 1050
#: trials, and at ~0.1 s of wall time per simulated second (measured: 4.5-5.5 s per 50 s trial on
#: a quiet core) 45 s is what fits 40 minutes on 2 cores. It keeps the median, not the tail: a
#: trial that escapes later counts as not escaped (first 3 seeds: chaos escaped at 25-39 s)
SECONDS = 45.0
SEEDS = 50


def _args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--seeds", type=int, default=SEEDS, help=f"paired trials per shape, seeds 1..N (default {SEEDS})"
    )
    p.add_argument(
        "--seconds", type=float, default=SECONDS, help=f"simulated seconds per trial (default {SECONDS:g})"
    )
    p.add_argument(
        "--periods",
        type=_conditions,
        default=list(CONDITIONS[1:]),
        help="conditions compared with chaos: K forces period K throughout, lcK is the shipped "
        f"controller with period K instead of chaos on losing ground contact (default "
        f"{','.join(CONDITIONS[1:])}: every periodic gait of Table 1, and the switch to the fast wave)",
    )
    add_sweep_options(p)
    p.add_argument(
        "--worlds",
        type=_worlds,
        default=list(WORLDS),
        help=f"trap worlds (the first terrain hole of each is the hole; default {','.join(WORLDS)})",
    )
    add_set(p)  # a closed-loop graph parameter, in every run


@experiment(
    "untrapping",
    "a leg in a hole: the shipped controller (chaos) against every periodic gait (Fig. 3D, E)",
    _args,
    results=True,
)
def untrapping(args: argparse.Namespace) -> int:
    start = time.perf_counter()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    conditions = [CHAOS, *args.periods]
    sets = parse_set(args.set)
    rows = run_trials(conditions, range(1, args.seeds + 1), args.seconds, out, args, sets, args.worlds)
    keys = ["world", "condition", "seed", "escaped", "t_escape_s", "t_leg_freed_s", "chaos_s", "fell"]
    keys.append("max_distance_m")
    write_csv(out / "untrapping.csv", keys, [["" if r[k] is None else r[k] for k in keys] for r in rows])
    summary = table(rows)
    md = markdown_table(summary, args.seconds)
    write_atomic(out / "untrapping.md", md)
    # Fig. 3E's periodic gait: the tetrapod, the shipped gait on level floor, if it ran
    shown = "5" if "5" in conditions else conditions[-1]
    pair = pick_pair(rows, shown) if len(conditions) > 1 else None
    if pair:
        folder = out / "worlds"
        d, e = (
            dict(traces(r["condition"], r["seed"], args.seconds, folder, r["world"], sets), world=r["world"])
            for r in pair
        )
        plot_figure(d, e, summary, out / "untrapping.png")
    write_atomic(out / "summary.md", summary_md(args, md, bool(pair)))
    if not args.quiet:
        for s in summary:
            print(
                f"{s['world']}: {label(s['condition'])}: escaped {s['escaped']}/{s['seeds']}, median "
                f"{_s(s['median_escape_s'])} s; leg freed {s['leg_freed']}/{s['seeds']}"
            )
        print(
            f"untrapping: wrote {out / 'untrapping.md'}, {out / 'untrapping.png'} in "
            f"{time.perf_counter() - start:.1f} s"
        )
    return 0


def summary_md(args: argparse.Namespace, md: str, figure: bool) -> str:
    """The results page's section."""
    from cpgflow.robots.worlds import load_world

    holes = "; ".join(
        f"`{w}`: {100 * t.half_x * 2:.0f} x {100 * t.half_y * 2:.0f} cm, "
        f"{100 * load_world(w).terrain.holes[0].depth:.0f} cm deep"
        for w in args.worlds
        for t in [Trap.of(load_world(w))]
    )
    return (
        "## Self-untrapping (paper Fig. 3D, E)\n\n"
        f"The right front foot R1 starts in a hole without ground contact (along x x across: {holes}; "
        f"no kerb, level floor around). The shipped controller (chaos on losing ground contact) against "
        f"every forced periodic gait and the switch to the fast wave (lc8), no other parameter set; "
        f"{args.seeds} paired seeds per hole (sensor noise and a start offset of ±{1000 * JITTER_M:.0f} mm, "
        f"±{JITTER_DEG:g}°), {args.seconds:.0f} s each. Escaped: the leg freed and the base more than "
        f"{AWAY_M:.2f} m from the hole, beyond any foot's reach; a slow gait (p = 8, 9: under 1 cm/s on "
        "level floor, `cpgflow experiment gaits`) cannot walk that far in a trial, so read its 'leg "
        "freed' column.\n\n"
        + md
        + (
            "\n![foot contacts with chaos and with a periodic gait; escape rates](untrapping.png)\n\n"
            "Figures: `untrapping.png`. Data: `untrapping.csv`.\n"
            if figure
            else ""
        )
    )
