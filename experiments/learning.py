"""Learning the sensor -> gait map in closed loop (paper Fig. 4; spec §8).

``cpgflow experiment learning --out DIR`` runs both examples of the paper with the learning
neuron in the controller, each twice, as in Fig. 4B: experiment 1 learns from scratch and saves
the weights; the robot is placed back at the start; experiment 2 loads the weights and meets the
same situation again.

- **slope** (``graphs/amos_wd06_learning_closed_loop.yaml``, world ``learn_slope``): the robot
  walks from level floor onto an energy-hungry slope of loose soil. The error is the current
  error e = ⟨I_a − I_d⟩_Θ. Before learning, the default current I_d is measured (the tripod on
  level floor) and the mean current of every gait on the slope (the learning controller with
  frozen weights that select that gait on the slope), so the result can be checked against the
  error's rule (:func:`stopping_gait`): the slope weight grows while e > 0, so learning steps
  through the map v -> p in its order and stops at the first gait whose slope current is within
  the dead zone Θ of I_d; that need not be the gait closest to I_d.
- **escape** (``graphs/amos_wd06_learning_escape_closed_loop.yaml``, world ``learn_escape``): a
  predator attacks from behind and chases the robot; the error is pain, the predator close behind
  (rear infra-red IR7). The map v -> p starts at the default slow wave, and learning stops at the
  first gait that outruns the predator.

Experiment 1 ends once learning has converged: the error has been 0 for ``settle`` seconds of
learning-sensor time with one gait, and then ``after`` seconds more (green). Writes
``currents.csv`` (I_d and the per-gait slope currents), ``learning.csv`` (one row per example and
experiment), ``learning.md`` and ``summary.md`` (tables for a results page), the weight files
``weights_slope.yaml`` and ``weights_escape.yaml``, and the Fig. 4B plots ``learning_slope.png``
and ``learning_escape.png``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cpgflow.runtime import Recording, parse_set
from cpgflow.runtime.commands import add_set
from cpgflow.runtime.files import write_atomic, write_csv

from .closed_loop import paths as P
from .closed_loop.gaits import run_gait
from .closed_loop.graph import closed_loop_graph, param_value, simulate, ticks_for
from .closed_loop.metrics import GAIT_NAMES
from .closed_loop.paths import CURRENT, ERROR, LEARNER_BLOCK, MOTOR, PERIOD, WEIGHTS, V
from .figures import pyplot, save
from .options import add_sweep_options
from .registry import experiment
from .trials import run_trials

#: seconds per chunk of a learning run (convergence is checked between chunks)
CHUNK_S = 5.0


@dataclass(frozen=True)
class Task:
    """One learning example: its graph (and the paths the experiment reaches into it by), world,
    the probes of its sensors and of its cost."""

    name: str
    title: str
    graph: str
    paths: tuple[P.Paths, ...]
    world: str
    sensor: str  # the learned sensor s (0/1 here), its weight is w[0]
    other: str  # the uncorrelated sensor (the gyro), weight w[1]
    cost: str  # what the error averages: the current (A) or the pain
    cost_label: str
    max_seconds: float  # experiment 1 stops here if it has not converged
    settle: float  # converged: e = 0 for this long while the sensor is on, one gait
    after: float  # experiment 1 goes on this long after convergence
    reload_seconds: float  # experiment 2

    @property
    def probes(self) -> list[str]:
        return [self.sensor, self.other, self.cost]


SLOPE = Task(
    "slope",
    "energy-hungry slope: the current error",
    "amos_wd06_learning_closed_loop.yaml",
    P.LEARNING_SLOPE,
    "learn_slope",
    P.SLOPE_SENSOR,
    P.GYRO_SENSOR,
    CURRENT,
    "motor current I_a (A)",
    max_seconds=600.0,
    settle=30.0,
    after=20.0,
    reload_seconds=70.0,
)
ESCAPE = Task(
    "escape",
    "predator: the pain error",
    "amos_wd06_learning_escape_closed_loop.yaml",
    P.LEARNING_ESCAPE,
    "learn_escape",
    P.PREDATOR,
    P.GYRO_SENSOR,
    P.PAIN,
    "pain (predator close behind)",
    max_seconds=360.0,
    settle=20.0,
    after=20.0,
    reload_seconds=45.0,
)
TASKS = {t.name: t for t in (SLOPE, ESCAPE)}


def learning_graph(task: Task, seed: int = 0, sets: Sequence[tuple[str, Any]] = ()):
    return closed_loop_graph(world=task.world, seed=seed, sets=sets, path=task.graph, paths=task.paths)


def learner_map(task: Task) -> tuple[list[float], list[int]]:
    """The learning neuron's fixed map v -> p: its thresholds, and the period of each band."""
    g = learning_graph(task)
    thresholds, periods = (param_value(g, path) for path in P.LEARNER_MAP)
    return list(thresholds), list(periods)


def band_centre(task: Task, period: int) -> float:
    """A learning-neuron activity v that selects ``period`` through the task's fixed map."""
    thresholds, periods = learner_map(task)
    k = periods.index(period)
    edges = [thresholds[0] - 0.2, *thresholds, thresholds[-1] + 0.2]
    return (edges[k] + edges[k + 1]) / 2


def current_scale(task: Task = SLOPE) -> float:
    """A per fraction of the current sensor's full scale (the error's unit)."""
    lo, hi = param_value(learning_graph(task), P.CURRENT_RANGE)
    return float(hi - lo)


def dead_zone(task: Task = SLOPE) -> float:
    """Θ in A: the current error's dead zone (a fraction of the sensor's full scale)."""
    return float(param_value(learning_graph(task), P.DEAD_ZONE)) * current_scale(task)


def stopping_gait(I_d: float, currents: dict[int, float], order: Sequence[int], theta: float) -> int | None:
    """The gait slope learning must stop at, from I_d and each gait's slope current (A): the error
    e = ⟨I_a − I_d⟩_Θ is > 0 while the selected gait costs more than I_d + Θ, so the weight grows
    and v steps through the map in its ``order``; it stops growing in the first band whose gait
    has |I_a − I_d| < Θ. None when there is no such gait, or a gait before it costs less than
    I_d − Θ (e < 0 there pushes v back: learning does not settle)."""
    for p in order:
        excess = currents[p] - I_d
        if abs(excess) < theta:
            return p
        if not excess > theta:  # below I_d − Θ, or a current that was not measured (nan)
            return None
    return None


# ----- measurements -----------------------------------------------------------------------------
def default_current(seconds: float = 30.0, warmup: float = 8.0, seed: int = 0) -> float:
    """I_d: the mean current of the tripod on level floor (the gaits experiment's run)."""
    row, _ = run_gait(4, seconds, warmup, world="flat", seed=seed)
    return row["mean_current_A"]


def slope_current(job: tuple[int, float, int]) -> dict[str, Any]:
    """The mean current of one gait on the slope: the learning controller with frozen weights
    (v = the gait's band on the slope, 0 and the tripod on level floor) walks onto the slope;
    measured from 5 s after the gait is first selected to the end."""
    period, seconds, seed = job
    g = learning_graph(SLOPE, seed, sets=[(P.W0, [band_centre(SLOPE, period), 0.0]), (P.LEARN, False)])
    rec = simulate(g, seconds, seed, probes=[SLOPE.sensor])
    p, on = rec[PERIOD][:, 0], rec[SLOPE.sensor][:, 0] > 0.5
    k = np.flatnonzero(on)
    sel = np.zeros(rec.ticks, bool)
    if len(k):
        sel[k[0] + ticks_for(rec.dt, 5.0) :] = True
    sel &= (p == period) & on
    return {
        "period": period,
        "gait": GAIT_NAMES.get(period, ""),
        "mean_current_A": float(rec[CURRENT][sel, 0].mean()) if sel.any() else float("nan"),
        "seconds_on_slope": float(sel.sum() * rec.dt),
        "pitch_deg": float(np.degrees(np.median(rec[P.INCLINE][sel, 0, 0]))) if sel.any() else float("nan"),
    }


def average_runs(runs: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per gait: the means over its runs, weighted by the seconds measured."""
    rows = []
    for period in dict.fromkeys(r["period"] for r in runs):
        rs = [r for r in runs if r["period"] == period and r["seconds_on_slope"] > 0]
        sec = np.array([r["seconds_on_slope"] for r in rs])

        def mean(key: str, rs=rs, sec=sec) -> float:
            return float(np.average([r[key] for r in rs], weights=sec)) if rs else float("nan")

        rows.append(
            {
                "period": period,
                "gait": GAIT_NAMES.get(period, ""),
                "mean_current_A": mean("mean_current_A"),
                "per_run_A": [r["mean_current_A"] for r in rs],
                "seconds_on_slope": float(sec.sum()),
                "pitch_deg": mean("pitch_deg"),
            }
        )
    return rows


# ----- learning runs ----------------------------------------------------------------------------
def converged_at(rec: Recording, task: Task) -> float | None:
    """The start of the first stretch of ``settle`` s of learning-sensor time with e = 0 and one
    gait throughout (ticks with the sensor off are skipped), or None."""
    on = np.flatnonzero(rec[task.sensor][:, 0] > 0.5)
    if not len(on):
        return None
    zero = rec[ERROR][on, 0] == 0.0
    p = rec[PERIOD][on, 0]
    need = ticks_for(rec.dt, task.settle)
    run = 0
    for j in range(len(on)):
        run = run + 1 if zero[j] and (run == 0 or p[j] == p[j - 1]) else (1 if zero[j] else 0)
        if run >= need:
            return float(rec.t[on[j - need + 1]] * rec.dt)
    return None


def run_experiment(
    task: Task, seconds: float, stop_when_converged: bool, sets: Sequence[tuple[str, Any]], seed: int = 0
) -> tuple[Recording, float | None, Any]:
    """Experiment 1 (``stop_when_converged``: up to ``seconds``, ending ``after`` s past
    convergence) or 2 (``seconds`` exactly); returns the recording, the convergence time and the
    simulator (its robot closed, its states kept)."""
    parts, t_c = [], None
    with learning_graph(task, seed, sets).build(seed=seed, probes=task.probes) as sim:
        chunk, total = ticks_for(sim.dt, CHUNK_S), ticks_for(sim.dt, seconds)
        while sim.t < total:
            parts.append(sim.run(min(chunk, total - sim.t)))
            if stop_when_converged:
                t_c = converged_at(Recording.concat(parts), task)
                if t_c is not None and sim.t * sim.dt >= t_c + task.settle + task.after:
                    break
    rec = Recording.concat(parts)
    if not stop_when_converged:
        t_c = converged_at(rec, task)
    return rec, t_c, sim


def learn_and_reload(job: tuple[Task, Path, tuple, int]) -> dict[str, Any]:
    """Experiment 1, the weights saved (atomically), experiment 2 from the saved weights."""
    from cpgflow.blocks.learning import save_weights

    task, folder, sets, seed = job
    rec1, t_c, sim1 = run_experiment(task, task.max_seconds, True, sets, seed)
    path = save_weights(folder / f"weights_{task.name}.yaml", sim1, LEARNER_BLOCK)
    rec2, _, sim2 = run_experiment(
        task, task.reload_seconds, False, [*sets, (P.WEIGHTS_FILE, str(path))], seed + 1
    )
    return {
        "task": task.name,
        "rec1": rec1,
        "rec2": rec2,
        "t_converged": t_c,
        "w1": learned_weights(sim1),
        "w2": learned_weights(sim2),
        "weights_file": path.name,
    }


def learned_weights(sim) -> np.ndarray:
    """The learning neuron's weights (sensor, gyro) of instance 0 at the simulator's tick."""
    return sim.state[LEARNER_BLOCK]["w"][0].copy()


def steady(on: np.ndarray) -> np.ndarray:
    """The ticks whose period follows from the sensor being on: the learner reads the sensor a
    tick late, and p follows v a tick later, so every sensor-on tick whose two predecessors were
    on too."""
    return on & np.r_[False, on[:-1]] & np.r_[False, False, on[:-2]]


def outcome(task: Task, rec1: Recording, rec2: Recording, t_c: float | None, w1, w2) -> dict[str, Any]:
    """What the two experiments show: the gait learned, when, the weights, and whether the
    reload selected the learned gait at once, without learning."""
    thresholds, periods = learner_map(task)
    learned = int(periods[int(np.searchsorted(thresholds, w1[0], side="right"))])
    on2 = rec2[task.sensor][:, 0] > 0.5
    k = np.flatnonzero(steady(on2))
    p2 = rec2[PERIOD][:, 0]
    at_once = bool(len(k) and np.all(p2[k] == learned))
    first = float(rec2.t[np.argmax(on2)] * rec2.dt) if on2.any() else None
    w_loaded = rec2[WEIGHTS][0, 0]
    return {
        "task": task.name,
        "learned_period": learned,
        "learned_gait": GAIT_NAMES.get(learned, ""),
        "converged_s": t_c,
        "w_sensor": float(w1[0]),
        "w_gyro": float(w1[1]),
        "reload_sensor_on_s": first,
        "reload_selects_at_once": at_once,
        "reload_periods_while_on": sorted({int(x) for x in p2[k]}),
        "reload_weight_change": float(np.abs(w2 - w_loaded).max()),
        "reload_error_max": float(np.abs(rec2[ERROR][on2, 0]).max()) if on2.any() else 0.0,
    }


# ----- the figure (Fig. 4B) ---------------------------------------------------------------------
def plot_fig4b(
    task: Task, rec1: Recording, rec2: Recording, t_c: float | None, I_d: float | None, path: Path
) -> None:
    gap = 8.0  # s of grey between the experiments: the robot placed back at the start
    t1, t2 = rec1.time, rec2.time + rec1.time[-1] + gap
    thresholds, periods = learner_map(task)
    rows = [
        ("m", "TC R1"),
        ("s", "sensors"),
        ("w", "weights ω"),
        ("v", "v"),
        ("p", "period p"),
        ("e", "error e"),
        ("c", task.cost_label),
    ]
    fig, axes = pyplot().subplots(
        len(rows),
        1,
        figsize=(12, 10),
        sharex=True,
        gridspec_kw={"height_ratios": [1, 1, 1.3, 1.3, 1.2, 1, 1.3]},
    )
    for t, rec, learning in ((t1, rec1, True), (t2, rec2, False)):
        on = rec[task.sensor][:, 0] > 0.5
        for ax in axes:  # yellow: no stimulus; red: stimulus while learning; green: after learning
            after = (t >= (t_c if t_c is not None else np.inf)) if learning else np.ones_like(on)
            for mask, colour in ((~on, "#fff4c2"), (on & ~after, "#f6c9c4"), (on & after, "#cdeccd")):
                ax.fill_between(
                    t, 0, 1, where=mask, transform=ax.get_xaxis_transform(), color=colour, lw=0, step="post"
                )
        ax_m, ax_s, ax_w, ax_v, ax_p, ax_e, ax_c = axes
        ax_m.plot(t, rec[MOTOR][:, 0, 0], color="0.3", lw=0.5)  # column 0: R1's TC joint
        ax_s.plot(
            t,
            rec[task.sensor][:, 0],
            color="tab:red",
            lw=0.8,
            label="s (learned sensor)" if learning else None,
        )
        ax_s.plot(
            t, rec[task.other][:, 0], color="tab:blue", lw=0.6, label="s_g (gyro)" if learning else None
        )
        ax_w.plot(t, rec[WEIGHTS][:, 0, 0], color="tab:red", lw=1.0, label="ω_s" if learning else None)
        ax_w.plot(t, rec[WEIGHTS][:, 0, 1], color="tab:blue", lw=1.0, label="ω_g" if learning else None)
        ax_v.plot(t, rec[V][:, 0], color="black", lw=0.8)
        ax_p.step(t, rec[PERIOD][:, 0], where="post", color="black", lw=0.8)
        ax_e.plot(t, rec[ERROR][:, 0], color="tab:purple", lw=0.8)
        ax_c.plot(t, rec[task.cost][:, 0], color="0.5", lw=0.3)
        win = max(1, ticks_for(rec.dt, 5.0))
        smooth = np.convolve(rec[task.cost][:, 0], np.ones(win) / win, mode="same")
        ax_c.plot(t, smooth, color="black", lw=0.8, label="5 s mean" if learning else None)
    ax_m, ax_s, ax_w, ax_v, ax_p, ax_e, ax_c = axes
    for ax in axes:
        ax.axvspan(t1[-1], t2[0], color="0.85", lw=0)
        ax.tick_params(labelsize=7)
    for th in thresholds:
        ax_v.axhline(th, color="0.5", lw=0.5, ls="--")
    ax_p.set_yticks(sorted(set(periods)))
    if I_d is not None:
        ax_c.axhline(I_d, color="tab:red", lw=0.8, ls="--", label=f"I_d = {I_d:.2f} A")
    for ax, (_, name) in zip(axes, rows):
        ax.set_ylabel(name, fontsize=8)
    for ax in (ax_s, ax_w, ax_c):
        ax.legend(fontsize=7, loc="upper left", ncol=3)
    ax_c.set_xlabel("t (s): experiment 1 (learning), grey: placed back, experiment 2 (stored weights)")
    fig.suptitle(
        f"Fig. 4B, {task.title}. Yellow: stimulus off; red: stimulus, learning; green: after learning",
        fontsize=9,
    )
    save(fig, path, dpi=110)


# ----- the experiment ---------------------------------------------------------------------------
def _examples(text: str) -> list[str]:
    names = [v.strip() for v in text.split(",")]
    unknown = [n for n in names if n not in TASKS]
    if unknown:
        raise argparse.ArgumentTypeError(f"unknown example(s) {unknown}; choose from {sorted(TASKS)}")
    return names


def _args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--examples", type=_examples, default=["slope", "escape"], help="slope, escape or both (default)"
    )
    p.add_argument(
        "--measure-seconds",
        type=float,
        default=150.0,
        help="simulated seconds of each gait's slope-current run (default 150)",
    )
    p.add_argument(
        "--measure-seeds",
        type=int,
        default=2,
        help="runs per gait for its slope current, seeds 0..N-1, averaged (default 2)",
    )
    add_sweep_options(p)
    p.add_argument("--seed", type=int, default=0)
    add_set(p)  # a closed-loop graph parameter, in every run


def learn_all(
    examples: Sequence[str], sets: dict[str, tuple], out: Path, args: argparse.Namespace
) -> list[dict[str, Any]]:
    """:func:`learn_and_reload` for every example, as a sweep of ``learning`` runs (the sweep
    engine): each writes its weights and its two recordings into ``out``; read back here."""
    runs = [
        {"example": n, "seed": args.seed, "folder": str(out.resolve()), **dict(sets[n])} for n in examples
    ]
    rows = run_trials("learning", "learning", runs, out, args)
    return [
        {
            "task": r["example"],
            "rec1": Recording.load(out / r["recordings"][0]),
            "rec2": Recording.load(out / r["recordings"][1]),
            "t_converged": r["t_converged"],
            "w1": np.array(r["w1"]),
            "w2": np.array(r["w2"]),
            "weights_file": r["weights_file"],
        }
        for r in rows
    ]


@experiment(
    "learning",
    "the learning neuron on an energy-hungry slope and against a predator (Fig. 4)",
    _args,
    results=True,
)
def learning(args: argparse.Namespace) -> int:
    start = time.perf_counter()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sets = parse_set(args.set)
    I_d = None
    slope_rows: list[dict[str, Any]] = []
    jobs_sets = {n: tuple(sets) for n in args.examples}
    if "slope" in args.examples:
        I_d = default_current(seed=args.seed)
        jobs_sets["slope"] = (*sets, (P.DEFAULT_CURRENT, I_d / current_scale()))
    measure = (
        [(p, args.measure_seconds, s) for p in learner_map(SLOPE)[1] for s in range(args.measure_seeds)]
        if "slope" in args.examples
        else []
    )
    results = learn_all(args.examples, jobs_sets, out, args)
    currents = (
        run_trials(
            "currents",
            "slope_current",
            [{"period": p, "seconds": sec, "seed": s} for p, sec, s in measure],
            out,
            args,
        )
        if measure
        else []
    )
    if currents:
        slope_rows = average_runs(currents)

    lines, rows = [], []
    if slope_rows:
        write_csv(
            out / "currents.csv",
            [
                "condition",
                "period",
                "gait",
                "mean_current_A",
                "excess_A",
                "per_run_A",
                "seconds_measured",
                "pitch_deg",
            ],
            [["level floor (I_d)", 4, GAIT_NAMES[4], I_d, 0.0, "", 30.0, 0.0]]
            + [
                [
                    "slope",
                    r["period"],
                    r["gait"],
                    r["mean_current_A"],
                    r["mean_current_A"] - I_d,
                    " ".join(f"{x:.3f}" for x in r["per_run_A"]),
                    r["seconds_on_slope"],
                    r["pitch_deg"],
                ]
                for r in slope_rows
            ],
        )
        theta = dead_zone()
        order = learner_map(SLOPE)[1]
        predicted = stopping_gait(I_d, {r["period"]: r["mean_current_A"] for r in slope_rows}, order, theta)
        closest = min(slope_rows, key=lambda r: abs(r["mean_current_A"] - I_d))["period"]
        lines += [
            "### The energy-hungry slope: mean current of every gait",
            "",
            f"Default current I_d (the tripod on level floor, measured): **{I_d:.2f} A**; the error's "
            f"dead zone Θ = {theta / current_scale():g} of the current sensor's {current_scale():.0f} A "
            f"full scale = {theta:.2f} A.",
            "",
            "| gait on the slope | mean current (A) | minus I_d (A) | runs (A) | measured over (s) |",
            "|---|---|---|---|---|",
        ]
        lines += [
            f"| p = {r['period']} ({r['gait']}) | {r['mean_current_A']:.2f} | "
            f"{r['mean_current_A'] - I_d:+.2f} | {', '.join(f'{x:.2f}' for x in r['per_run_A'])} | "
            f"{r['seconds_on_slope']:.0f} |"
            for r in slope_rows
        ]
        order_text = " → ".join(f"p = {p}" for p in order)
        lines += [
            "",
            f"Learning steps through the map in its order ({order_text}) while e > 0 and must stop at "
            "the first gait within Θ of I_d: "
            + (
                f"**p = {predicted} ({GAIT_NAMES.get(predicted, '')})**"
                if predicted is not None
                else "none (no gait is within Θ, or one before it costs less than I_d − Θ): "
                "learning does not settle"
            )
            + f". Closest to I_d: p = {closest} ({GAIT_NAMES.get(closest, '')}).",
            "",
        ]
    reload_notes = []
    lines += [
        "### Learning and reloading",
        "",
        "| example | gait learned | converged after (s) | ω_s | ω_g (gyro) | "
        "reload: gait while the stimulus is on | reload: weight change | weights |",
        "|---|---|---|---|---|---|---|---|",
    ]
    summary = {}
    for res in results:
        task = TASKS[res["task"]]
        o = outcome(task, res["rec1"], res["rec2"], res["t_converged"], res["w1"], res["w2"])
        if task is SLOPE and slope_rows:
            o["predicted_period"] = predicted
        summary[task.name] = o
        rows.append(o)
        plot_fig4b(
            task,
            res["rec1"],
            res["rec2"],
            res["t_converged"],
            I_d if task is SLOPE else None,
            out / f"learning_{task.name}.png",
        )
        conv = "—" if o["converged_s"] is None else f"{o['converged_s']:.0f}"
        lines.append(
            f"| {task.name} | p = {o['learned_period']} ({o['learned_gait']}) | {conv} | "
            f"{o['w_sensor']:.3f} | {o['w_gyro']:.4f} | "
            f"{', '.join(f'p = {q}' for q in o['reload_periods_while_on'])}"
            f"{' (at once)' if o['reload_selects_at_once'] else ''} | {o['reload_weight_change']:.4f} | "
            f"`{res['weights_file']}` |"
        )
        if o["reload_selects_at_once"]:
            reload_notes.append(
                f"{task.name}: the stored weights select p = {o['learned_period']} from the first tick the "
                f"stimulus is sensed (at {o['reload_sensor_on_s']:.0f} s); ω_s then changes by "
                f"{o['reload_weight_change']:.3f} "
                f"({100 * o['reload_weight_change'] / max(abs(o['w_sensor']), 1e-12):.1f} % of its learned "
                "value)."
            )
    keys = [
        "task",
        "learned_period",
        "learned_gait",
        "predicted_period",
        "converged_s",
        "w_sensor",
        "w_gyro",
        "reload_sensor_on_s",
        "reload_selects_at_once",
        "reload_weight_change",
        "reload_error_max",
    ]
    lines += [""] + [f"- {n}" for n in reload_notes]
    write_csv(out / "learning.csv", keys, [["" if r.get(k) is None else r[k] for k in keys] for r in rows])
    md = "\n".join(lines) + "\n"
    write_atomic(out / "learning.md", md)
    figs = [f"learning_{n}.png" for n in summary]
    write_atomic(
        out / "summary.md",
        "## Learning the gait (paper Fig. 4)\n\n"
        "The learning neuron in the closed loop: experiment 1 learns from scratch and stores the "
        "weights, experiment 2 loads them. The slope example's world is `learn_slope` (level floor, "
        "then a 12° slope of loose soil); which gait saves energy there is measured, not assumed: the "
        "paper's robot found the slow wave (p = 9) on its slope; on this one the learning must stop at "
        "the first gait of its map whose slope current is within the error's dead zone Θ of I_d, "
        "which follows from the servo current model (`cpgflow experiment current` predicts it from "
        "its own runs). I_d and every current below are measured in this experiment's runs.\n\n"
        + md
        + "\n"
        + "".join(f"![{n}]({n})\n\n" for n in figs)
        + f"Figures: {', '.join(f'`{n}`' for n in figs)}. Data: `learning.csv`"
        + (", `currents.csv`" if slope_rows else "")
        + ".\n",
    )
    if not args.quiet:
        print(md)
        print(f"learning: wrote {out / 'learning.md'} in {time.perf_counter() - start:.1f} s")
    slope = summary.get("slope")
    if slope and "predicted_period" in slope and slope["learned_period"] != slope["predicted_period"]:
        expected = slope["predicted_period"]
        print(
            f"learning: WARNING learned p = {slope['learned_period']}, but the error's rule predicts "
            + (
                f"p = {expected} (the first gait of the map within Θ of I_d on the slope)"
                if expected is not None
                else "no gait (none within Θ of I_d on the slope)"
            )
        )
    return 0
