"""The closed loop: the simulated AMOS-WD06 driven by its neural controller (paper Fig. 1, Fig. 3),
the library every closed-loop experiment builds on.

- ``paths.py``: every path the experiments read and set in the closed-loop graphs, resolved at load;
- ``graph.py``: the closed-loop graph (:func:`closed_loop_graph`) and running it (:func:`simulate`);
- ``metrics.py``: what a run did: foot contacts, falls, speed, the run's summary;
- ``plots.py``: the run folder's figures (path over the world, period, footfall);
- ``main_job.py``: ``cpgflow run`` without a graph, the run folder;
- ``gaits.py``: ``cpgflow experiment gaits`` (Fig. 3A), and the tuning of the [D] values.

The names below are the ones the other experiments, the tests and the examples import.
"""

from __future__ import annotations

from cpgflow.blocks.motor import LEGS

from .gaits import gaits, run_gait
from .graph import (
    GRAPH,
    closed_loop_graph,
    param_value,
    robot_block,
    simulate,
    ticks_for,
    world_of,
)
from .main_job import MAIN_OUT, MAIN_SECONDS, MAIN_WORLD, main_job, write_run
from .metrics import CONTACT_N, FALL_TILT_DEG, GAIT_NAMES, contacts, cycle_ticks, falls, speed, summary
from .paths import FC, FEET, FORCE, MU, PERIOD, POSE
from .plots import draw_world, footfall_axes, period_colours, plot_footfall, plot_period, plot_trajectory

__all__ = [
    "CONTACT_N",
    "FALL_TILT_DEG",
    "FC",
    "FEET",
    "FORCE",
    "GAIT_NAMES",
    "GRAPH",
    "LEGS",
    "MAIN_OUT",
    "MAIN_SECONDS",
    "MAIN_WORLD",
    "MU",
    "PERIOD",
    "POSE",
    "closed_loop_graph",
    "contacts",
    "cycle_ticks",
    "draw_world",
    "falls",
    "footfall_axes",
    "gaits",
    "main_job",
    "param_value",
    "period_colours",
    "plot_footfall",
    "plot_period",
    "plot_trajectory",
    "robot_block",
    "run_gait",
    "simulate",
    "speed",
    "summary",
    "ticks_for",
    "world_of",
    "write_run",
]
