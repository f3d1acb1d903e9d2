"""The run folder's figures: the path over the world, the period over time, the footfall diagram."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from cpgflow.blocks.motor import LEGS
from cpgflow.runtime import Recording

from ..figures import pyplot, save
from .metrics import CONTACT_N, GAIT_NAMES, contacts
from .paths import MU, PERIOD, POSE


def period_colours(periods) -> dict[int, Any]:
    """One colour per period that occurs, in the order of the periods."""
    cmap = pyplot().get_cmap("tab10")
    return {int(q): cmap(k % 10) for k, q in enumerate(sorted(set(int(x) for x in periods)))}


def draw_world(ax, world) -> None:
    """Top view of a world: terrain segments as bands, holes, obstacles, lights."""
    from matplotlib.patches import Circle, Polygon, Rectangle

    colours = {"flat": "#f2f2f2", "slope": "#e0c9a6", "rough": "#c9d8b6"}
    t = world.terrain
    if t is not None:
        x = t.x0
        for s in t.segments:
            label = s.kind if s.kind != "slope" else f"slope {s.angle_deg:+g}°"
            ax.add_patch(Rectangle((x, -t.width / 2), s.length, t.width, color=colours[s.kind], zorder=0))
            ax.text(x + s.length / 2, t.width / 2 - 0.08, label, ha="center", va="top", fontsize=7)
            x += s.length
        from cpgflow.robots.worlds import heightmap

        h, xs, ys = heightmap(t)
        # holes: well below the ground of their column (the terrain varies along x only)
        hole = h < np.median(h, axis=0) - 0.03
        if hole.any():
            ax.contourf(xs, ys, hole.astype(float), levels=[0.5, 1.5], colors=["0.35"], zorder=1)
    for o in world.obstacles:
        c, s = math.cos(math.radians(o.yaw_deg)), math.sin(math.radians(o.yaw_deg))
        hx, hy = o.size[0] / 2, o.size[1] / 2
        corners = [
            (o.position[0] + c * u - s * v, o.position[1] + s * u + c * v)
            for u, v in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))
        ]
        ax.add_patch(Polygon(corners, color="#8a6642", zorder=2))
    for lt in world.lights:
        ax.add_patch(Circle(lt.position[:2], 0.06, color="gold", ec="orange", zorder=3))


def plot_trajectory(rec: Recording, world, path: Path, i: int = 0) -> None:
    from matplotlib.lines import Line2D

    plt = pyplot()
    pose, p = rec[POSE][:, i], rec[PERIOD][:, i]
    xs = [pose[:, 0].min(), pose[:, 0].max()]
    ys = [pose[:, 1].min(), pose[:, 1].max()]
    if world.terrain is not None:
        total = sum(s.length for s in world.terrain.segments)
        xs += [world.terrain.x0, world.terrain.x0 + total]
        ys += [-world.terrain.width / 2, world.terrain.width / 2]
    span_x, span_y = max(xs) - min(xs) + 0.4, max(ys) - min(ys) + 0.4
    fig, ax = plt.subplots(figsize=(min(14, max(5, 1.3 * span_x + 1)), min(8, max(3, 1.3 * span_y + 1))))
    draw_world(ax, world)
    colours = period_colours(p)
    handles = []
    for q in colours:
        sel = p == q
        ax.plot(pose[sel, 0], pose[sel, 1], ".", ms=1.5, color=colours[q])
        handles.append(
            Line2D(
                [], [], ls="", marker="o", ms=4, color=colours[q], label=f"p = {q} ({GAIT_NAMES.get(q, '')})"
            )
        )
    ax.plot(*pose[0, :2], "o", color="black", ms=5)
    ax.plot(*pose[-1, :2], "s", color="black", ms=5)
    handles += [
        Line2D([], [], ls="", marker=m, ms=4, color="black", label=n)
        for m, n in (("o", "start"), ("s", "end"))
    ]
    ax.set_xlim(min(xs) - 0.2, max(xs) + 0.2)
    ax.set_ylim(min(ys) - 0.2, max(ys) + 0.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(handles=handles, loc="lower right", fontsize=7)
    ax.set_title(f"{world.name}: top view, {rec.ticks * rec.dt:.0f} s, coloured by period", fontsize=9)
    save(fig, path)


def plot_period(rec: Recording, path: Path, i: int = 0) -> None:
    t = rec.time
    fig, (ax, ax_mu) = pyplot().subplots(
        2, 1, figsize=(10, 4), sharex=True, gridspec_kw={"height_ratios": [2, 1]}
    )
    ax.step(t, rec[PERIOD][:, i], where="post", color="black", lw=1)
    ax.set_yticks([0, 1, 4, 5, 6, 8, 9], ["0 chaos", "1", "4", "5", "6", "8", "9"])
    ax.set_ylabel("period p")
    ax.grid(axis="y", lw=0.3)
    ax_mu.plot(t, rec[MU][:, i], color="tab:red", lw=0.8)
    ax_mu.set_ylabel("μ")
    ax_mu.set_xlabel("t (s)")
    fig.suptitle("target period chosen by the controller, and the control strength μ", fontsize=9)
    save(fig, path)


def footfall_axes(ax, on: np.ndarray, t: np.ndarray) -> None:
    """Stance as black bars, one row per leg, R1 on top (paper Fig. 3A style)."""
    ax.imshow(
        on.T,
        aspect="auto",
        cmap="Greys",
        vmin=0,
        vmax=1,
        interpolation="nearest",
        extent=(t[0], t[-1] + (t[1] - t[0] if len(t) > 1 else 1.0), len(LEGS) - 0.5, -0.5),
    )
    ax.set_yticks(range(len(LEGS)), LEGS)
    ax.tick_params(axis="y", labelsize=7)


def plot_footfall(rec: Recording, path: Path, i: int = 0) -> None:
    on, t, p = contacts(rec, i), rec.time, rec[PERIOD][:, i]
    fig, (ax_p, ax) = pyplot().subplots(
        2, 1, figsize=(12, 3.2), sharex=True, gridspec_kw={"height_ratios": [1, 5]}
    )
    ax_p.step(t, p, where="post", color="black", lw=0.8)
    ax_p.set_ylabel("p", fontsize=8)
    ax_p.tick_params(labelsize=7)
    footfall_axes(ax, on, t)
    ax.set_xlabel("t (s)")
    fig.suptitle(f"footfall diagram: black = foot on the ground (normal force > {CONTACT_N:g} N)", fontsize=9)
    save(fig, path)
