"""``cpgflow experiment current``: what each gait costs under the servo current model
(robots/channels.py ``ServoCurrent``), on level floor and on the learning slope, and how the
cheapest climber depends on the model's uncertain parameters (issue 12, item 4).

The current does not act on the physics, so each gait is simulated once, its per-joint torques
and speeds recorded every tick (``recordings.npz``), and the current of any parameter set is
computed from them offline:

- level floor: the period forced from the start (world ``flat``), ``--warmup`` s, then
  ``--level-seconds`` measured, as ``cpgflow experiment gaits`` measures a gait;
- the slope: the learning controller with frozen weights that select the gait on the slope (the
  tripod on level floor), world ``learn_slope``, measured from 5 s after the slope sensor first
  fires while the gait is selected, as ``cpgflow experiment learning`` measures its slope currents.

The sensitivity study varies the parameters pairwise over their stated ranges (the field
descriptions of ``ServoCurrent``) and marks which gait is the cheapest on the slope in each cell,
and which gait slope learning settles on there (:func:`learned`: the error's rule,
:func:`~.learning.stopping_gait`, with I_d the tripod's level-floor current under the cell's
model); the summary says which gait learning settles on at the defaults, and why.

Writes ``current_gaits.csv`` (per gait and ground: speed and mean current at the defaults, and the
sensor's own mean as a check), ``current_sensitivity.csv`` (every grid cell: the parameters, each
gait's slope current, the cheapest, the gait learning settles on), ``current.png`` (the bars and
the heat maps) and ``summary.md``. ``--recordings FILE`` recomputes everything from an earlier run's
``recordings.npz`` without simulating.
"""

from __future__ import annotations

import argparse
import io
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cpgflow.robots.channels import ServoCurrent
from cpgflow.runtime import Graph, parse_set
from cpgflow.runtime.commands import add_set
from cpgflow.runtime.files import write_atomic, write_csv

from .closed_loop import paths as P
from .closed_loop.graph import closed_loop_graph, ticks_for
from .closed_loop.metrics import GAIT_NAMES
from .figures import pyplot, save
from .options import add_sweep_options, int_list
from .registry import experiment
from .trials import run_trials

GROUNDS = ("level", "slope")
#: seconds after the slope sensor first fires before the slope current is measured (as learning)
SLOPE_SETTLE_S = 5.0
#: the pairs of parameters of the heat maps, each over its stated range (ServoCurrent's fields)
GRID = (
    ("gear_efficiency", (0.5, 0.9), "backdrive_efficiency", (0.0, 0.9)),
    ("no_load_current", (0.05, 0.3), "resistance", (1.0, 4.5)),
    ("torque_constant", (0.7, 1.3), "holding_speed", (0.01, 0.2)),
)


# ----- recording ---------------------------------------------------------------------------------
def _slope_graph(period: int, seed: int, sets: Sequence[tuple[str, Any]]) -> Graph:
    from .learning import SLOPE, band_centre, learning_graph  # learning imports this registry too

    frozen = [(P.W0, [band_centre(SLOPE, period), 0.0]), (P.LEARN, False)]
    return learning_graph(SLOPE, seed, sets=[*sets, *frozen])


def record_gait(job: tuple[int, str, float, float, int, tuple]) -> dict[str, Any]:
    """One gait on one ground: the per-joint torque (N·m) and speed (rad/s) of the measured ticks,
    the sensor's current over them, and the distance walked."""
    period, ground, seconds, warmup, seed, sets = job
    if ground == "level":
        g = closed_loop_graph(world="flat", period=period, seed=seed, sets=sets)
        probes: list[str] = []
    else:
        g = _slope_graph(period, seed, sets)
        probes = [P.SLOPE_SENSOR]
    with g.build(seed=seed, probes=probes or None) as sim:
        robot = sim.resource(P.ROBOT_BLOCK)[0]
        _, vel0, tau0 = robot.joint_states()
        vel, tau = [vel0], [tau0]  # row k: the state the robot block outputs at tick k

        def observe(r) -> None:
            _, v, t = r.joint_states()
            vel.append(v)
            tau.append(t)

        robot.add_observer(observe)
        total = seconds if ground == "slope" else warmup + seconds
        rec = sim.run(ticks_for(sim.dt, total))
    omega, torque = np.array(vel[: rec.ticks]), np.array(tau[: rec.ticks])
    sel = np.zeros(rec.ticks, bool)
    if ground == "level":
        sel[ticks_for(rec.dt, warmup) :] = True
    else:
        on = rec[P.SLOPE_SENSOR][:, 0] > 0.5
        k = np.flatnonzero(on)
        if len(k):
            sel[k[0] + ticks_for(rec.dt, SLOPE_SETTLE_S) :] = True
        sel &= (rec[P.PERIOD][:, 0] == period) & on
    x = rec[P.POSE][:, 0, 0]
    k = np.flatnonzero(sel)
    return {
        "period": period,
        "ground": ground,
        "tau": torque[sel],
        "omega": omega[sel],
        "sensor_A": rec[P.CURRENT][sel, 0],
        "seconds": float(sel.sum() * rec.dt),
        "distance_m": float(x[k[-1]] - x[k[0]]) if len(k) > 1 else 0.0,
    }


def save_gait(folder: Path, run: dict[str, Any], seed: int) -> str:
    """One :func:`record_gait` run as ``folder/GROUND_PERIOD_seedS.npz``; its file name."""
    name = f"{run['ground']}_{run['period']}_seed{seed}.npz"
    folder.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    np.savez_compressed(
        buf,
        **{n: run[n] for n in ("tau", "omega", "sensor_A")},
        meta=np.array([run["seconds"], run["distance_m"]]),
    )
    write_atomic(folder / name, buf.getvalue())
    return name


def load_gait(path: Path) -> dict[str, Any]:
    """A run :func:`save_gait` wrote."""
    ground, period, _ = path.stem.split("_")
    with np.load(path) as data:
        seconds, distance = data["meta"]
        arrays = {n: data[n] for n in ("tau", "omega", "sensor_A")}
    return {
        "period": int(period),
        "ground": ground,
        **arrays,
        "seconds": float(seconds),
        "distance_m": float(distance),
    }


def pool(runs: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One run per gait and ground: the measured ticks of its seeds together."""
    out: dict[tuple[int, str], dict[str, Any]] = {}
    for r in runs:
        key = (r["period"], r["ground"])
        if key not in out:
            out[key] = dict(r)
            continue
        o = out[key]
        for n in ("tau", "omega", "sensor_A"):
            o[n] = np.concatenate([o[n], r[n]])
        o["seconds"] += r["seconds"]
        o["distance_m"] += r["distance_m"]
    return list(out.values())


def save_recordings(path: Path, runs: Sequence[dict[str, Any]]) -> None:
    arrays = {}
    for r in runs:
        key = f"{r['ground']}_{r['period']}"
        arrays |= {f"{key}_{n}": r[n] for n in ("tau", "omega", "sensor_A")}
        arrays[f"{key}_meta"] = np.array([r["seconds"], r["distance_m"]])
    np.savez_compressed(path, **arrays)


def load_recordings(path: Path) -> list[dict[str, Any]]:
    data = np.load(path)
    runs = []
    for key in sorted({k.rsplit("_", 1)[0] for k in data.files if k.endswith("_meta")}):
        ground, period = key.split("_")
        seconds, distance = data[f"{key}_meta"]
        runs.append(
            {
                "period": int(period),
                "ground": ground,
                **{n: data[f"{key}_{n}"] for n in ("tau", "omega", "sensor_A")},
                "seconds": float(seconds),
                "distance_m": float(distance),
            }
        )
    return runs


# ----- the model offline -------------------------------------------------------------------------
def mean_current(run: dict[str, Any], model: ServoCurrent) -> float:
    """The mean of channel I over a run's measured ticks under ``model``."""
    if not len(run["tau"]):
        return float("nan")
    return float(np.mean(model.total(run["tau"], run["omega"])))


def cheapest(slope: Sequence[dict[str, Any]], model: ServoCurrent) -> tuple[int, list[float]]:
    """The gait of the lowest mean slope current (0: no gait reached the slope), and every gait's."""
    currents = [mean_current(r, model) for r in slope]
    if np.isnan(currents).all():
        return 0, currents
    return slope[int(np.nanargmin(currents))]["period"], currents


@dataclass(frozen=True)
class Learner:
    """What slope learning's outcome depends on besides the currents: the order of the learning
    neuron's map v -> p, and the error's dead zone Θ (A)."""

    order: tuple[int, ...]
    theta: float

    @classmethod
    def shipped(cls) -> Learner:
        """The slope-learning graph's map and Θ."""
        from .learning import SLOPE, dead_zone, learner_map  # learning imports this registry too

        return cls(tuple(learner_map(SLOPE)[1]), dead_zone())


def learned(
    level: dict[str, Any] | None, slope: Sequence[dict[str, Any]], model: ServoCurrent, learner: Learner
) -> tuple[float, int | None]:
    """I_d (the tripod on level floor, ``level``) and the gait slope learning settles on under
    ``model`` (:func:`~.learning.stopping_gait`: the first gait of the map within Θ of I_d; None:
    learning does not settle, or the tripod on level floor was not measured)."""
    from .learning import stopping_gait

    if level is None:
        return float("nan"), None
    I_d = mean_current(level, model)
    currents = {r["period"]: mean_current(r, model) for r in slope}
    return I_d, stopping_gait(
        I_d, {p: currents.get(p, np.nan) for p in learner.order}, learner.order, learner.theta
    )


def sweep(
    slope: Sequence[dict[str, Any]],
    n: int,
    level: dict[str, Any] | None = None,
    learner: Learner | None = None,
) -> list[dict[str, Any]]:
    """Every heat-map cell: the pair's values, each gait's slope current, the cheapest gait, and
    (given the tripod on level floor and the ``learner``) the gait slope learning settles on."""
    rows = []
    for a, (a0, a1), b, (b0, b1) in GRID:
        for va in np.linspace(a0, a1, n):
            for vb in np.linspace(b0, b1, n):
                model = ServoCurrent(**{a: float(va), b: float(vb)})
                p, currents = cheapest(slope, model)
                q = learned(level, slope, model, learner)[1] if learner else None
                rows.append(
                    {
                        "x": a,
                        "x_value": va,
                        "y": b,
                        "y_value": vb,
                        "cheapest": p,
                        "learned": q,
                        "currents": currents,
                    }
                )
    return rows


# ----- report ------------------------------------------------------------------------------------
SLOW_WAVE = 9
#: the gait I_d is measured with, on level floor (as ``cpgflow experiment learning`` does)
TRIPOD = 4


def margin(row: dict[str, Any], periods: Sequence[int]) -> float:
    """A cell's slow-wave margin: its slope current minus the cheapest other gait's, A (< 0: the
    slow wave is the cheapest climber)."""
    cur = dict(zip(periods, row["currents"]))
    return cur[SLOW_WAVE] - min(c for p, c in cur.items() if p != SLOW_WAVE)


def plot(runs: Sequence[dict[str, Any]], rows: Sequence[dict[str, Any]], periods: Sequence[int], path: Path):
    """Per-gait bars (level floor, slope) at the defaults; per parameter pair a heat map of the
    slow wave's margin, its zero contour the border of the region where it is the cheapest."""
    plt = pyplot()
    model = ServoCurrent()
    fig, axes = plt.subplots(1, 1 + len(GRID), figsize=(4.3 * (1 + len(GRID)), 3.9))
    ax = axes[0]
    w = 0.38
    for k, ground in enumerate(GROUNDS):
        ys = [mean_current(_run(runs, p, ground), model) for p in periods]
        ax.bar(np.arange(len(periods)) + (k - 0.5) * w, ys, w, label=f"{ground}")
    ax.set_xticks(range(len(periods)), [f"p={p}\n{GAIT_NAMES.get(p, '')}" for p in periods], fontsize=7)
    ax.set_ylabel("mean current I (A)")
    ax.set_title("per gait, the model's defaults", fontsize=9)
    ax.legend(fontsize=8)
    if SLOW_WAVE not in periods:
        axes[1].set_title("(no slow wave measured)")
    else:
        grids = []
        for a, _, b, _ in GRID:
            cells = [r for r in rows if r["x"] == a and r["y"] == b]
            xs, ys = sorted({r["x_value"] for r in cells}), sorted({r["y_value"] for r in cells})
            g = np.full((len(ys), len(xs)), np.nan)
            for r in cells:
                g[ys.index(r["y_value"]), xs.index(r["x_value"])] = margin(r, periods)
            grids.append((xs, ys, g))
        lim = max(np.nanmax(np.abs(g)) for *_, g in grids)
        for ax, (a, _, b, _), (xs, ys, g) in zip(axes[1:], GRID, grids):
            mesh = ax.pcolormesh(xs, ys, g, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="nearest")
            if np.nanmin(g) < 0 < np.nanmax(g):
                ax.contour(xs, ys, g, levels=[0.0], colors="k", linewidths=1.2)
            ax.plot(*_default_point(model, a, b), "k*", ms=10)
            ax.set_xlabel(a, fontsize=8)
            ax.set_ylabel(b, fontsize=8)
            ax.set_title("slope: slow wave − cheapest other (A)", fontsize=9)
        fig.colorbar(mesh, ax=axes[-1], label="A (blue: the slow wave is cheapest)")
    save(fig, path)


def _default_point(model: ServoCurrent, a: str, b: str) -> tuple[float, float]:
    def value(name: str) -> float:
        return model.eta_b if name == "backdrive_efficiency" else getattr(model, name)

    return value(a), value(b)


def _run(runs: Sequence[dict[str, Any]], period: int, ground: str) -> dict[str, Any]:
    return next(r for r in runs if r["period"] == period and r["ground"] == ground)


def gait_rows(runs: Sequence[dict[str, Any]], model: ServoCurrent) -> list[dict[str, Any]]:
    return [
        {
            "period": r["period"],
            "gait": GAIT_NAMES.get(r["period"], ""),
            "ground": r["ground"],
            "seconds": r["seconds"],
            "distance_m": r["distance_m"],
            "speed_cm_s": 100 * r["distance_m"] / r["seconds"] if r["seconds"] else float("nan"),
            "mean_current_A": mean_current(r, model),
            "sensor_mean_A": float(np.mean(r["sensor_A"])) if len(r["sensor_A"]) else float("nan"),
            **load_measures(r),
        }
        for r in runs
    ]


def load_measures(run: dict[str, Any]) -> dict[str, float]:
    """What any current model is made of, summed over the joints and averaged over the ticks: the
    torques Σ|τ| (N·m), their squares Σ τ² (what copper losses grow with), and the mechanical power
    the motors deliver, Σ max(τω, 0) (W)."""
    t, w = run["tau"], run["omega"]
    if not len(t):
        return dict.fromkeys(("sum_abs_tau_Nm", "sum_tau2_N2m2", "motoring_power_W"), float("nan"))
    return {
        "sum_abs_tau_Nm": float(np.abs(t).sum(axis=1).mean()),
        "sum_tau2_N2m2": float((t * t).sum(axis=1).mean()),
        "motoring_power_W": float(np.clip(t * w, 0.0, None).sum(axis=1).mean()),
    }


def _tripod_level(runs: Sequence[dict[str, Any]]) -> dict[str, Any] | None:
    """The run I_d is measured from, the tripod on level floor (None if not measured)."""
    return next((r for r in runs if r["period"] == TRIPOD and r["ground"] == "level"), None)


def learning_lines(runs: Sequence[dict[str, Any]], periods: Sequence[int], learner: Learner) -> list[str]:
    """The learning outcome the model implies at its defaults, and why: each gait of the map's
    slope current against I_d ± Θ."""
    model = ServoCurrent()
    slope = [_run(runs, p, "slope") for p in periods]
    I_d, gait = learned(_tripod_level(runs), slope, model, learner)
    if np.isnan(I_d):
        return [
            "",
            f"(The tripod, p = {TRIPOD}, was not measured on level floor: no I_d, no learning outcome.)",
        ]
    current = {r["period"]: mean_current(r, model) for r in slope}
    lines = [
        "",
        "### The learning outcome the model implies",
        "",
        f"Slope learning (`cpgflow experiment learning`) takes I_d from the tripod on level floor, here "
        f"**{I_d:.3f} A**; its error e = ⟨I_a − I_d⟩_Θ, Θ = {learner.theta:.2f} A, is > 0 while the "
        "gait selected on the slope costs more than I_d + Θ, so the weight grows and v steps through "
        f"the map in its order ({' → '.join(f'p = {p}' for p in learner.order)}); it stops at the first "
        "gait within Θ of I_d (`experiments.learning.stopping_gait`), and a gait below I_d − Θ pushes "
        "v back:",
        "",
        "| gait (map order) | slope current (A) | minus I_d (A) | error e |",
        "|---|--:|--:|---|",
    ]
    for p in learner.order:
        c = current.get(p, float("nan"))
        excess = c - I_d
        if np.isnan(c):
            what = "not measured"
        elif excess > learner.theta:
            what = "> 0: steps on"
        elif abs(excess) < learner.theta:
            what = "0: **stops here**"
        else:
            what = "< 0: pushes back"
        lines.append(f"| p = {p} ({GAIT_NAMES.get(p, '')}) | {c:.3f} | {excess:+.3f} | {what} |")
        if not excess > learner.theta:
            break
    lines += [
        "",
        "So learning settles on **"
        + (
            f"p = {gait} ({GAIT_NAMES.get(gait, '')})"
            if gait is not None
            else "no gait: a gait of the map was not measured on the slope"
            if np.isnan(c)
            else "no gait: it does not settle"
        )
        + "** under the model's defaults"
        + (
            "; the paper's robot settled on the slow wave (p = 9), which would need every gait before it "
            "in the map to cost more than I_d + Θ on the slope and the slow wave within Θ of I_d."
            if gait != SLOW_WAVE
            else ", as the paper's robot did."
        ),
    ]
    return lines


def summary(runs, rows, periods, n_grid: int, seeds: int, learner: Learner | None = None) -> str:
    model = ServoCurrent()
    slope = [_run(runs, p, "slope") for p in periods]
    best, _ = cheapest(slope, model)
    table = {(r["period"], r["ground"]): r for r in gait_rows(runs, model)}
    lines = [
        "## The current model: what each gait costs (issue 12, item 4)",
        "",
        "Each servo a geared DC motor behind an H-bridge on the 7.4 V servo battery (robots/channels.py "
        "`ServoCurrent`: the equations and every parameter's source). Mean current I at the model's "
        f"defaults ({seeds} seed{'s' if seeds > 1 else ''} per gait; level floor: the period forced; "
        "slope: `learn_slope`, the learning controller's frozen weights selecting the gait, as "
        "`cpgflow experiment learning` measures it):",
        "",
        "| gait | level floor (A) | slope (A) | slope − level (A) | speed level / slope (cm/s) "
        "| slope: A·s per m | slope: Σ abs(τ) (N·m), Σ τ² (N²m²), Σ max(τω, 0) (W) |",
        "|---|---|---|---|---|---|---|",
    ]
    for p in periods:
        lv, sl = table[p, "level"], table[p, "slope"]
        per_m = sl["mean_current_A"] / (sl["speed_cm_s"] / 100) if sl["speed_cm_s"] > 0.05 else float("nan")
        lines.append(
            f"| p = {p} ({GAIT_NAMES.get(p, '')}) | {lv['mean_current_A']:.3f} | {sl['mean_current_A']:.3f} "
            f"| {sl['mean_current_A'] - lv['mean_current_A']:+.3f} | {lv['speed_cm_s']:.2f} / "
            f"{sl['speed_cm_s']:.2f} | {per_m:.0f} | {sl['sum_abs_tau_Nm']:.2f}, {sl['sum_tau2_N2m2']:.2f}, "
            f"{sl['motoring_power_W']:.2f} |"
        )
    lines += [
        "",
        "The last column is what any current model is made of (joint torques, their squares, the "
        "motors' mechanical power, averaged over the ticks): a gait that is larger in all three "
        "draws more under every model that grows with torque and power, whatever its parameters.",
        "",
        f"Cheapest climber at the defaults: **p = {best} ({GAIT_NAMES.get(best, '')})**. Over each "
        f"parameter pair's stated range ({n_grid}×{n_grid} cells, the other parameters at their "
        "defaults), the cheapest climber and the slow wave's margin (its slope current minus the "
        "cheapest other gait's; negative: the slow wave is cheapest):",
        "",
    ]
    for a, (a0, a1), b, (b0, b1) in GRID:
        cells = [r for r in rows if r["x"] == a and r["y"] == b]
        counts = {p: sum(r["cheapest"] == p for r in cells) for p in periods}
        share = ", ".join(f"p = {p} {100 * c / len(cells):.0f} %" for p, c in counts.items() if c)
        text = f"- {a} {a0:g}..{a1:g} × {b} {b0:g}..{b1:g}: {share}"
        if SLOW_WAVE in periods:
            ms = [margin(r, periods) for r in cells]
            text += f"; slow-wave margin {min(ms):+.3f} .. {max(ms):+.3f} A"
        if learner is not None:
            outcomes = [r["learned"] for r in cells]
            text += "; learning settles on " + ", ".join(
                f"{'none' if q is None else f'p = {q}'} {100 * outcomes.count(q) / len(cells):.0f} %"
                for q in dict.fromkeys(outcomes)
            )
        lines.append(text)
    figure = "![current per gait and the slow wave's margin over the model's parameters](current.png)"
    lines += ["", figure]
    if learner is not None:
        lines += learning_lines(runs, periods, learner)
    lines += [""]
    return "\n".join(lines)


def _args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--periods", type=int_list, default=[4, 5, 6, 8, 9], help="gaits to measure (default 4,5,6,8,9)"
    )
    p.add_argument("--level-seconds", type=float, default=30.0, help="measured on level floor (default 30)")
    p.add_argument(
        "--warmup", type=float, default=8.0, help="level floor: seconds before measuring (default 8)"
    )
    p.add_argument(
        "--slope-seconds",
        type=float,
        default=100.0,
        help="each slope run's simulated seconds, the walk to the slope included (default 100)",
    )
    p.add_argument("--grid", type=int, default=15, help="heat-map cells per parameter (default 15)")
    p.add_argument(
        "--seeds", type=int, default=1, help="runs per gait and ground, seeds 0..N-1, pooled (default 1)"
    )
    add_sweep_options(p)
    p.add_argument("--recordings", type=Path, help="recompute from this recordings.npz instead of simulating")
    add_set(p)  # a closed-loop graph parameter, in every run


@experiment(
    "current",
    "the servo current model: each gait's current on level floor and on the slope, and its sensitivity",
    _args,
    results=True,
)
def current(args: argparse.Namespace) -> int:
    start = time.perf_counter()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    periods = list(args.periods)
    if args.recordings:
        runs = load_recordings(args.recordings)
    else:
        sets = dict(parse_set(args.set))
        trials = [
            {
                "period": p,
                "ground": ground,
                "seconds": args.slope_seconds if ground == "slope" else args.level_seconds,
                "warmup": args.warmup,
                "seed": seed,
                "folder": str((out / "gaits").resolve()),
                **sets,
            }
            for ground in GROUNDS
            for p in periods
            for seed in range(args.seeds)
        ]
        rows = run_trials("gaits", "gait_current", trials, out, args)
        runs = pool([load_gait(out / "gaits" / r["file"]) for r in rows])
        save_recordings(out / "recordings.npz", runs)
    gaits = gait_rows(runs, ServoCurrent())
    write_csv(out / "current_gaits.csv", list(gaits[0]), [list(r.values()) for r in gaits])
    slope = [_run(runs, p, "slope") for p in periods]
    learner = Learner.shipped()
    rows = sweep(slope, args.grid, _tripod_level(runs), learner)
    write_csv(
        out / "current_sensitivity.csv",
        ["x", "x_value", "y", "y_value", "cheapest", "learned", *(f"slope_A_p{p}" for p in periods)],
        [
            [r["x"], r["x_value"], r["y"], r["y_value"], r["cheapest"], r["learned"] or "", *r["currents"]]
            for r in rows
        ],
    )
    plot(runs, rows, periods, out / "current.png")
    md = summary(runs, rows, periods, args.grid, args.seeds, learner)
    write_atomic(out / "summary.md", md)
    if not args.quiet:
        print(md)
        print(f"current: {time.perf_counter() - start:.0f} s -> {out}")
    return 0
