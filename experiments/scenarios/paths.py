"""Every dotted path by which the scenarios reach into the closed-loop graph."""
from __future__ import annotations

from cpgflow.blocks.selector import STIMULI

from ..closed_loop import PERIOD, POSE  # noqa: F401  (the closed loop's own paths, read here too)

#: the detector flags of preprocessing.yaml: Table 1's stimuli, by name
FLAGS = STIMULI
FEET_OFF = "controller.pre.feet_off_slow.y"
REFLEX, REFLEX_BLOCK = "controller.reflex.m", "controller.reflex.reflex"
U_L, U_R = "controller.orient.u_L", "controller.orient.u_R"
ROBOT_UD = "robot.UD"
TARGETS = "actuators.targets"


def flag_key(name: str) -> str:
    return f"controller.pre.{name}.y"


#: recorded besides the closed-loop graph's probes
EXTRA_PROBES = [flag_key(n) for n in FLAGS] + [FEET_OFF]
