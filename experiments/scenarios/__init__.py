"""Table 1 of the paper as scenarios: a world, a start pose, stimuli and a judge (``cpgflow scenario``).

A scenario runs the closed loop (:func:`~cpgflow.experiments.closed_loop.closed_loop_graph`) in
one of the worlds ``robots/worlds/scenario_*.yaml`` (the world holds the start pose, the lamps,
the obstacles and the scripted predator attacks), applies the scripted events the world format
cannot express (turning the robot over and back), and judges the recording: each judge is a list
of :class:`Check` values against named thresholds, chosen to test the behaviour rather than the
noise (every threshold has the measured margin next to it in ``docs/results.md``)::

    cpgflow scenario --list
    cpgflow scenario level_floor --seed 1 --out runs/scenarios

prints the verdict as JSON, ``{"scenario": ..., "passed": ..., "measured": {...}, ...}``, and
writes ``NAME.png`` (top view coloured by behaviour, the period and the detector flags over
time, the footfall) and ``NAME.json`` into ``--out``; with ``--video`` (and ``--gif``) also
``NAME.mp4`` (``NAME.gif``), drawn after the run from the poses :class:`Run` keeps
(experiments/video.py), its line on stderr.

The behaviour shown at each tick is read from the recording, not from the world
(:func:`behaviours`): the period the selector chose plus the detector flags behind it, the
orienting outputs and the upside-down reflex. The parcours (``experiments/parcours.py``) counts
the same behaviours over one long run.

"Default (no stimulus) -> p = 9" and "level floor -> p = 5" need two different conditions: a robot
on level floor in the dark *is* on level floor. The detector for level floor is a low-passed
|pitch| below 2.9° (preprocessing.yaml ``level_floor``; all FC normal is the priority's part:
rough terrain and losing ground contact rank above it), the slopes start at 6.9° (and hold
down to 5.2°). The default scenario is a gentle 4° incline: neither level floor nor a slope, and
nothing else is sensed.

One idea per module, each importing only those above it:

- ``paths.py``: every dotted path into the closed-loop graph the scenarios read, resolved when
  :func:`run_scenario` loads the graph;
- ``behaviour.py``: the behaviour shown at each tick, and its episodes;
- ``groundtruth.py``: which causes of Table 1 were where the robot was at each tick, and each
  episode judged against them (precision and recall per behaviour);
- ``model.py``: :class:`Scenario`, its registry (:func:`scenario`, :data:`SCENARIOS`), the
  :class:`Run` a judge reads and the :class:`Check` values it returns;
- ``events.py``: the scripted events (turned over and back) and the obstacle watch;
- ``judges.py``: the twelve judges with their thresholds (importing it registers them);
- ``runner.py``: :func:`run_scenario` and :func:`verdict`;
- ``plots.py``: a run's figure;
- ``cli.py``: ``cpgflow scenario`` (:func:`add_arguments`, :func:`main`).
"""

from __future__ import annotations

from . import judges  # noqa: F401  (registers the scenarios)
from .behaviour import BEHAVIOURS, STEERING_U, behaviours, episodes
from .cli import add_arguments, main
from .events import ObstacleWatch, turn_back, turn_over
from .groundtruth import CAUSE_OF, causes, judge
from .model import SCENARIOS, Check, Event, Run, Scenario, get, rounded, scenario, share
from .paths import EXTRA_PROBES, FLAGS, REFLEX, REFLEX_BLOCK, U_L, U_R, flag_key
from .plots import behaviour_trajectory_axes, period_flags_axes, plot_run
from .runner import run_scenario, verdict

__all__ = [
    "BEHAVIOURS",
    "CAUSE_OF",
    "EXTRA_PROBES",
    "FLAGS",
    "REFLEX",
    "REFLEX_BLOCK",
    "SCENARIOS",
    "STEERING_U",
    "U_L",
    "U_R",
    "Check",
    "Event",
    "ObstacleWatch",
    "Run",
    "Scenario",
    "add_arguments",
    "behaviour_trajectory_axes",
    "behaviours",
    "causes",
    "episodes",
    "flag_key",
    "get",
    "judge",
    "main",
    "period_flags_axes",
    "plot_run",
    "rounded",
    "run_scenario",
    "scenario",
    "share",
    "turn_back",
    "turn_over",
    "verdict",
]
