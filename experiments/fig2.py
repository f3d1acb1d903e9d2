"""Fig. 2 of the paper: control of unstable periodic orbits in the chaotic CPG (spec §1).

- ``fig2a``: orbits without control and for p ∈ {1, 4, 5, 8, 9}, t ∈ [600, 630];
- ``fig2b``: switching the target period every 2500 ticks, with chaos in between at first;
- ``fig2c``: fraction of correctly controlled runs over adaptation rate × period.

Every experiment runs the :class:`~cpgflow.blocks.cpg.ChaosCPG` block through the framework's
batched execution, one batch instance per run.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from cpgflow.runtime import Graph
from cpgflow.runtime.fileformat import InputSpec
from cpgflow.runtime.files import write_csv
from cpgflow.runtime.progress import Progress

from .figures import pyplot, save
from .options import float_list, int_list
from .registry import experiment

X_PROBES = ["cpg.x1", "cpg.x2"]


# ----- running the CPG ----------------------------------------------------------------------------
def cpg_graph(**params) -> Graph:
    """The graph every Fig. 2 experiment runs: ``inputs.p`` drives one ChaosCPG ``cpg``."""
    g = Graph("fig2", doc="chaos-controlled CPG (spec §1), target period from the graph input")
    g.inputs["p"] = InputSpec(dtype="int64", doc="target period per tick and instance; 0 = chaos")
    g.add("cpg", "ChaosCPG", params=params, inputs={"p": "inputs.p"})
    return g


def run_cpg(
    graph: Graph, p: np.ndarray, ticks: int, record_from: int, probes: list[str], bar: Progress
) -> dict[str, np.ndarray]:
    """Run ``ticks`` ticks of ``graph`` batched, one instance per column of ``p``.

    ``p`` is the target period, shape (B,) (constant) or (ticks, B). Only ticks
    ``[record_from, ticks)`` are recorded: the transient runs in a simulator without probes and
    hands its state over, so memory grows with the recorded window, not with the run.
    """
    batch = p.shape[-1]

    def periods(t0: int, n: int) -> np.ndarray:
        return np.broadcast_to(p, (n, batch)) if p.ndim == 1 else p[t0 : t0 + n]

    step = max(1, ticks // 100)
    rec_sim = graph.build(batch=batch, mode="batched", probes=probes)
    if record_from > 0:
        sim = graph.build(batch=batch, mode="batched")
        for t0 in range(0, record_from, step):
            n = min(step, record_from - t0)
            sim.run(n, inputs={"p": periods(t0, n)})
            bar.update(t0 + n)
        rec_sim.set_state(sim.state)
    out: dict[str, np.ndarray] = {}
    for t0 in range(record_from, ticks, step):
        n = min(step, ticks - t0)
        rec = rec_sim.run(n, inputs={"p": periods(t0, n)})
        for key in probes:
            if key not in out:
                out[key] = np.empty((ticks - record_from, batch), rec[key].dtype)
            out[key][t0 - record_from : t0 - record_from + n] = rec[key]
        bar.update(t0 + n)
    return out


def periodic(x1: np.ndarray, x2: np.ndarray, d: int, window: int, tol: float) -> np.ndarray:
    """Per instance: ‖x(t) − x(t−d)‖₂ < tol at every tick t of the last ``window`` ticks."""
    dist2 = (x1[-window:] - x1[-window - d : -d]) ** 2 + (x2[-window:] - x2[-window - d : -d]) ** 2
    return np.all(dist2 < tol * tol, axis=0)


def correctly_controlled(
    x1: np.ndarray, x2: np.ndarray, p: np.ndarray, window: int, tol: float
) -> np.ndarray:
    """Spec §1 "correctly controlled to period p", per instance.

    Over the last ``window`` ticks the orbit repeats with period p (‖x(t) − x(t−p)‖₂ < ``tol`` at
    every tick) and with no shorter period: for no proper divisor d of p does it repeat with d
    (so a period-2 orbit, which also satisfies x(t) = x(t−6), does not count for p = 6).
    ``x1``, ``x2`` have shape (≥ window + max p, B).
    """
    ok = np.zeros(p.shape, bool)
    for period in np.unique(p):
        cols = p == period
        a, b = x1[:, cols], x2[:, cols]
        good = periodic(a, b, period, window, tol)
        for d in range(1, period):
            if period % d == 0:
                good &= ~periodic(a, b, d, window, tol)
        ok[cols] = good
    return ok


# ----- output -------------------------------------------------------------------------------------
def _done(name: str, start: float, files: list[Path]) -> int:
    print(f"{name}: wrote {', '.join(str(f) for f in files)} in {time.perf_counter() - start:.1f} s")
    return 0


# ----- Fig. 2A --------------------------------------------------------------------------------
def _args_2a(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--periods",
        type=int_list,
        default=[0, 1, 4, 5, 8, 9],
        help="target periods, 0 = uncontrolled (default 0,1,4,5,8,9)",
    )
    p.add_argument("--lam", type=float, default=0.05, help="adaptation rate λ (default 0.05)")
    p.add_argument("--t-start", type=int, default=600, help="first tick shown (default 600)")
    p.add_argument("--t-end", type=int, default=630, help="last tick shown (default 630)")


@experiment("fig2a", "CPG orbits without control and for p = 1, 4, 5, 8, 9 (Fig. 2A)", _args_2a)
def fig2a(args: argparse.Namespace) -> int:
    """x1, x2 and x_av = (x1 + x2)/2 over t ∈ [t_start, t_end], every run from x = (0, 0)."""
    start = time.perf_counter()
    periods = np.array(args.periods, dtype=np.int64)
    ticks = args.t_end + 1
    bar = Progress(ticks, "fig2a", enabled=not args.quiet)
    rec = run_cpg(cpg_graph(lam=args.lam), periods, ticks, args.t_start, X_PROBES, bar)
    bar.close()
    x1, x2 = rec["cpg.x1"], rec["cpg.x2"]
    t = np.arange(args.t_start, ticks)
    rows = [
        (int(tk), int(p), x1[k, i], x2[k, i], (x1[k, i] + x2[k, i]) / 2)
        for i, p in enumerate(periods)
        for k, tk in enumerate(t)
    ]
    out = Path(args.out)
    write_csv(out / "fig2a.csv", ["t", "period", "x1", "x2", "x_av"], rows)

    fig, axes = pyplot().subplots(
        len(periods), 1, figsize=(7, 1.5 * len(periods)), sharex=True, squeeze=False
    )
    for i, (p, ax) in enumerate(zip(periods, axes[:, 0])):
        ax.plot(t, x1[:, i], "-o", color="red", ms=3, lw=1, label="$x_1$")
        ax.plot(t, x2[:, i], "-o", color="green", ms=3, lw=1, label="$x_2$")
        ax.plot(t, (x1[:, i] + x2[:, i]) / 2, "-o", color="blue", ms=3, lw=1, label="$x_{av}$")
        ax.set_ylim(-0.05, 1.05)
        ax.set_ylabel("chaos" if p == 0 else f"p = {p}")
    axes[0, 0].legend(loc="upper right", ncol=3, fontsize=8)
    axes[-1, 0].set_xlabel("t (ticks)")
    fig.suptitle(f"Fig. 2A: chaotic CPG without and with control (λ = {args.lam})")
    save(fig, out / "fig2a.png")
    return _done("fig2a", start, [out / "fig2a.csv", out / "fig2a.png"])


# ----- Fig. 2B --------------------------------------------------------------------------------
def _args_2b(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--targets",
        type=int_list,
        default=[1, 2, 4, 5, 6, 8, 9, 11, 12, 16, 20, 30],
        help="target periods in order (default 1,2,4,5,6,8,9,11,12,16,20,30)",
    )
    p.add_argument(
        "--chaos-targets",
        type=int,
        default=5,
        help="for this many first targets control is switched off part of the time (default 5)",
    )
    p.add_argument("--ticks-per-target", type=int, default=2500, help="default 2500")
    p.add_argument(
        "--off-ticks",
        type=int,
        default=1000,
        help="control off (p = 0, chaos) for the last this many ticks of each of the "
        "first targets (default 1000)",
    )
    p.add_argument("--lam", type=float, default=0.05, help="adaptation rate λ (default 0.05)")


@experiment("fig2b", "switching between periodic orbits and chaos (Fig. 2B)", _args_2b)
def fig2b(args: argparse.Namespace) -> int:
    """A new target period every ``ticks_per_target`` ticks (each change resets μ to −1).

    One row per target: whether it was locked when its control interval ended, the ticks from
    the change of target until ``locked`` held for good (empty if never), and μ at that end.
    """
    start = time.perf_counter()
    span, targets = args.ticks_per_target, args.targets
    on = [span - args.off_ticks if i < args.chaos_targets else span for i in range(len(targets))]
    p = np.zeros((span * len(targets), 1), np.int64)
    for i, (target, n_on) in enumerate(zip(targets, on)):
        p[i * span : i * span + n_on] = target
    ticks = len(p)
    bar = Progress(ticks, "fig2b", enabled=not args.quiet)
    probes = X_PROBES + ["cpg.mu", "cpg.locked", "cpg.control"]
    rec = {k: v[:, 0] for k, v in run_cpg(cpg_graph(lam=args.lam), p, ticks, 0, probes, bar).items()}
    bar.close()

    rows = []
    for i, (target, n_on) in enumerate(zip(targets, on)):
        # outputs show state: tick t + 1 shows the effect of the update at tick t
        lo, hi = i * span + 1, min(i * span + n_on + 1, ticks)
        locked = rec["cpg.locked"][lo:hi]
        if locked[-1]:
            unlocked = np.flatnonzero(~locked)
            ticks_to_lock = int(unlocked[-1] + 2) if len(unlocked) else 1
        else:
            ticks_to_lock = ""
        rows.append((target, bool(locked[-1]), ticks_to_lock, rec["cpg.mu"][hi - 1]))
    out = Path(args.out)
    write_csv(out / "fig2b.csv", ["period", "locked", "ticks_to_lock", "final_mu"], rows)

    t = np.arange(ticks)
    x_av = (rec["cpg.x1"] + rec["cpg.x2"]) / 2
    controlled = p[:, 0] > 0
    fig, (ax, ax_on) = pyplot().subplots(
        2, 1, figsize=(12, 5), sharex=True, gridspec_kw={"height_ratios": [4, 1]}
    )
    ax.plot(t, x_av, ",", color="black", alpha=0.5)
    ax.set_ylabel("$x_{av}$")
    ax.set_ylim(0, 1)
    ax_mu = ax.twinx()
    ax_mu.plot(t, np.where(controlled, rec["cpg.mu"], np.nan), ".", color="tab:red", ms=2)
    ax_mu.set_ylabel("μ", color="tab:red")
    for i, (target, n_on) in enumerate(zip(targets, on)):
        ax.axvline(i * span, color="gray", lw=0.5)
        ax.text(
            i * span + n_on / 2,
            1.02,
            str(target),
            ha="center",
            va="bottom",
            transform=ax.get_xaxis_transform(),
            fontsize=9,
        )
        if n_on < span:
            ax.text(
                i * span + n_on + (span - n_on) / 2,
                1.02,
                "c",
                ha="center",
                va="bottom",
                transform=ax.get_xaxis_transform(),
                fontsize=9,
                style="italic",
            )
    ax_on.fill_between(t, controlled, step="post", color="black", lw=0)
    ax_on.set_yticks([0, 1], ["off", "on"])
    ax_on.set_ylabel("control")
    ax_on.set_xlabel("t (ticks)")
    ax_on.set_xlim(0, ticks)
    fig.suptitle(f"Fig. 2B: switching target periods every {span} ticks (λ = {args.lam})", y=1.0)
    save(fig, out / "fig2b.png")
    return _done("fig2b", start, [out / "fig2b.csv", out / "fig2b.png"])


# ----- Fig. 2C --------------------------------------------------------------------------------
NEG_LOG10_LAMBDAS = [round(1.2 + 0.3 * k, 1) for k in range(18)]  # 1.2, 1.5, ..., 6.3


def _args_2c(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--periods", type=int_list, default=list(range(1, 21)), help="target periods (default 1-20)"
    )
    p.add_argument(
        "--lambdas",
        type=float_list,
        default=NEG_LOG10_LAMBDAS,
        help="values of −log10 λ, comma separated (default 1.2,1.5,…,6.3)",
    )
    p.add_argument(
        "--initial-conditions",
        type=int,
        default=121,
        help="random initial states per (λ, p), uniform in [0,1]² (default 121)",
    )
    p.add_argument("--ticks", type=int, default=2500, help="ticks per run (default 2500)")
    p.add_argument(
        "--window", type=int, default=500, help="the check covers the last this many ticks (default 500)"
    )
    p.add_argument(
        "--tol", type=float, default=1e-3, help="periodicity tolerance on ‖x(t) − x(t−p)‖₂ (default 1e-3)"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the initial conditions (default 0)")


def fig2c_grid(neg_log10_lambdas: list[float], periods: list[int], n_ic: int, seed: int):
    """One instance per (λ, p, initial condition), in that order; the same initial states are
    used for every (λ, p), so cells differ only by λ and p."""
    x0 = np.random.default_rng(seed).uniform(0.0, 1.0, size=(n_ic, 2))
    n_l, n_p = len(neg_log10_lambdas), len(periods)
    lam = np.repeat(10.0 ** -np.asarray(neg_log10_lambdas, float), n_p * n_ic)
    p = np.tile(np.repeat(np.asarray(periods, np.int64), n_ic), n_l)
    return lam, p, np.tile(x0, (n_l * n_p, 1))


@experiment("fig2c", "fraction of correctly controlled runs over λ × period (Fig. 2C)", _args_2c)
def fig2c(args: argparse.Namespace) -> int:
    """Each run starts from its own initial state with μ = −1 and lasts ``ticks`` ticks; it is
    correctly controlled when, over its last ``window`` ticks, ‖x(t) − x(t−p)‖₂ < ``tol`` at every
    tick and the orbit's minimal period is exactly p (:func:`correctly_controlled`)."""
    start = time.perf_counter()
    if args.ticks < args.window + max(args.periods):
        raise SystemExit(
            f"fig2c: --ticks must be at least --window + the largest period "
            f"({args.window + max(args.periods)})"
        )
    lam, p, x0 = fig2c_grid(args.lambdas, args.periods, args.initial_conditions, args.seed)
    bar = Progress(args.ticks, f"fig2c ({len(p)} runs)", enabled=not args.quiet)
    record_from = args.ticks - args.window - max(args.periods)
    rec = run_cpg(cpg_graph(lam=lam, x0=x0), p, args.ticks, record_from, X_PROBES, bar)
    bar.close()
    ok = correctly_controlled(rec["cpg.x1"], rec["cpg.x2"], p, args.window, args.tol)
    fraction = ok.reshape(len(args.lambdas), len(args.periods), args.initial_conditions).mean(axis=2)
    out = Path(args.out)
    write_csv(
        out / "fig2c.csv",
        ["neg_log10_lambda", "period", "fraction"],
        [
            (nl, per, fraction[i, j])
            for i, nl in enumerate(args.lambdas)
            for j, per in enumerate(args.periods)
        ],
    )

    fig, ax = pyplot().subplots(figsize=(7, 5))
    img = ax.imshow(
        fraction, cmap="Greys", vmin=0, vmax=1, origin="lower", aspect="auto", interpolation="nearest"
    )
    ax.set_xticks(range(len(args.periods)), args.periods)
    ax.set_yticks(range(len(args.lambdas)), [f"{v:g}" for v in args.lambdas])
    ax.set_xlabel("period p")
    ax.set_ylabel("−log$_{10}$ λ")
    fig.colorbar(img, ax=ax, label="fraction correctly controlled")
    ax.set_title(
        f"Fig. 2C: {args.initial_conditions} initial conditions, {args.ticks} ticks, "
        f"check over the last {args.window}",
        fontsize=9,
    )
    save(fig, out / "fig2c.png")
    return _done("fig2c", start, [out / "fig2c.csv", out / "fig2c.png"])
