"""A scenario's figure: the top view coloured by behaviour, the period and the detector flags over
time, the footfall (``NAME.png``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from cpgflow.blocks.selector import STIMULI, THRESHOLD
from cpgflow.runtime import Recording

from ..closed_loop import contacts, draw_world, footfall_axes
from ..figures import pyplot, save
from .behaviour import BEHAVIOURS, CHAOS, PERIODS, behaviours, episodes
from .model import Run
from .paths import PERIOD, POSE, flag_key
from .runner import verdict


def behaviour_trajectory_axes(ax, rec: Recording, world, labels: np.ndarray) -> None:
    """Top view of the world with the robot's path coloured by behaviour."""
    from matplotlib.lines import Line2D

    pose = rec[POSE][:, 0]
    draw_world(ax, world)
    for text in list(ax.texts):  # the segment labels: the bands show the segments, labels crowd
        text.remove()
    shown = [b for b in BEHAVIOURS if (labels == b).any()]
    for b in shown:
        sel = labels == b
        ax.plot(pose[sel, 0], pose[sel, 1], ".", ms=2, color=BEHAVIOURS[b])
    ax.plot(*pose[0, :2], "o", color="black", ms=4)
    ax.plot(*pose[-1, :2], "s", color="black", ms=4)
    # the path, the lamps and what stands near the path (long walls only where they pass by)
    lo, hi = pose[:, :2].min(axis=0) - 0.6, pose[:, :2].max(axis=0) + 0.6
    pts = [pose[:, :2].min(axis=0), pose[:, :2].max(axis=0)]
    pts += [np.array(lt.position[:2]) for lt in world.lights]
    for o in world.obstacles:
        half = np.array(o.size[:2]) / 2
        pts += [np.clip(np.array(o.position) - half, lo, hi), np.clip(np.array(o.position) + half, lo, hi)]
    xs, ys = zip(*pts)
    pad = 0.15
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(
        handles=[Line2D([], [], ls="", marker="o", ms=4, color=BEHAVIOURS[b], label=b) for b in shown],
        loc="best",
        fontsize=6,
    )


def period_flags_axes(ax, rec: Recording, labels: np.ndarray | None = None) -> None:
    """The period over time, with the active detector flags as bars below it."""
    t, p = rec.time, rec[PERIOD][:, 0]
    ax.step(t, p, where="post", color="black", lw=1)
    ax.set_yticks(PERIODS, ["chaos" if q == CHAOS else str(q) for q in PERIODS], fontsize=7)
    for k, name in enumerate(STIMULI):
        on = rec[flag_key(name)][:, 0] > THRESHOLD
        y = -1.0 - 0.7 * k
        if on.any():
            ax.fill_between(t, y - 0.25, y + 0.25, where=on, color="tab:gray", step="post", lw=0)
        ax.text(t[-1] * 1.005 + 0.01, y, name.replace("_", " "), fontsize=6, va="center")
    if labels is not None:
        for b, t0, t1 in episodes(labels, rec.dt):
            ax.axvspan(t0, t1, ymin=0.97, ymax=1.0, color=BEHAVIOURS.get(b, "0.7"), lw=0)
    ax.set_ylim(-1.0 - 0.7 * len(STIMULI), max(PERIODS) + 0.8)
    ax.set_xlim(t[0], t[-1])
    ax.set_ylabel("period p", fontsize=8)
    ax.tick_params(axis="x", labelsize=7)
    ax.grid(axis="y", lw=0.3)


def plot_run(run: Run, path: Path, verdict_: dict[str, Any] | None = None) -> None:
    plt = pyplot()
    labels = behaviours(run.rec)
    fig = plt.figure(figsize=(11, 6.2))
    gs = fig.add_gridspec(2, 2, width_ratios=[1, 1.5], height_ratios=[3, 1.3])
    ax_top = fig.add_subplot(gs[:, 0])
    ax_p = fig.add_subplot(gs[0, 1])
    ax_f = fig.add_subplot(gs[1, 1], sharex=ax_p)
    behaviour_trajectory_axes(ax_top, run.rec, run.world, labels)
    period_flags_axes(ax_p, run.rec, labels)
    footfall_axes(ax_f, contacts(run.rec), run.rec.time)
    ax_f.set_xlabel("t (s)", fontsize=8)
    ax_f.tick_params(labelsize=7)
    v = verdict_ or verdict(run)
    fig.suptitle(
        f"{run.scenario.row} -> {run.scenario.expect}: "
        f"{'PASSED' if v['passed'] else 'FAILED'} (seed {run.seed})",
        fontsize=10,
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    save(fig, path, dpi=110)
