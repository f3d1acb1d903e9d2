"""Every dotted path by which the scenarios reach into the closed-loop graph, resolved at load.

The scenarios record the detector flags, the period, the orienting unit's outputs and the reflex's
motor commands, and read the reflex's posture: each is a path into
``graphs/amos_wd06_closed_loop.yaml`` and its subgraphs, written here and nowhere else.
:func:`check` resolves them all with :func:`cpgflow.runtime.check_paths` as
:func:`~.runner.run_scenario` loads the graph, so a renamed block fails at once, with the path,
the file and line where it breaks and the closest name, before any physics runs.
"""

from __future__ import annotations

from cpgflow.blocks.selector import STIMULI
from cpgflow.runtime import Graph, check_paths

from ..closed_loop.paths import (
    FC,
    FEET,
    MOTOR,
    PERIOD,
    POSE,
    ROBOT_BLOCK,
    TARGETS,
    UPSIDE_DOWN,
    detector,
)

#: the robot block; its resource is the robot in its physics world
ROBOT = ROBOT_BLOCK
ROBOT_UD = UPSIDE_DOWN  # the upside-down sensor, 0/1
REFLEX = MOTOR  # the 18 motor commands after the reflex
REFLEX_BLOCK = "controller.reflex.reflex"
POSTURE = f"{REFLEX_BLOCK}.posture"  # what the reflex holds while upside-down
U_L, U_R = "controller.orient.u_L", "controller.orient.u_R"  # the orienting unit's steering
#: the detector flags of preprocessing.yaml: Table 1's stimuli, by name
FLAGS = STIMULI


#: the detector flag of Table 1's stimulus ``name``, 0/1
flag_key = detector


#: every output the scenarios read from a recording (the feet: their ground truth's pits and
#: turning over, experiments/scenarios/groundtruth.py)
PORTS = (PERIOD, POSE, FEET, *FC, ROBOT_UD, TARGETS, REFLEX, U_L, U_R, *map(flag_key, FLAGS))
#: every parameter they read
PARAMS = (POSTURE,)
#: recorded besides the graph's own probes: all the scenarios read, whatever the graph files probe
EXTRA_PROBES = list(PORTS)


def check(graph: Graph) -> None:
    """Raise a located GraphError (all problems at once) unless ``graph`` has every path above."""
    check_paths(graph, ports=PORTS, params=PARAMS, purpose=__name__)
