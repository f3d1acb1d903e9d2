"""Every dotted path by which the experiments reach into the closed-loop graphs, written once.

A path names an output to record (``controller.gait.p``) or a parameter to set
(``controller.gait.selector.force``) inside ``graphs/amos_wd06_closed_loop.yaml``, its learning
variants and their subgraphs. The paths come in groups, one per part of the graphs that holds
them; a graph's :class:`Paths` list is what the experiments read and set in it, and the graph
factory (:func:`~cpgflow.experiments.closed_loop.graph.closed_loop_graph`) resolves the whole
list with :func:`cpgflow.runtime.check_paths` as it loads the file. A renamed block fails there,
naming the path, the file and line where it breaks and the closest name, before any physics runs.

Leg and sensor names come from their one source: ``cpgflow.blocks.motor.LEGS`` and the robot's
channel names (``cpgflow.robots.channels.CHANNEL_NAMES``).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from cpgflow.blocks.motor import LEGS
from cpgflow.robots.channels import CHANNEL_NAMES
from cpgflow.runtime import GraphError, check_paths
from cpgflow.runtime.errors import CpgflowError, ErrorList


@dataclass(frozen=True)
class Paths:
    """A group of paths into a graph: outputs the experiments record, parameters they set."""

    name: str
    ports: tuple[str, ...] = ()
    params: tuple[str, ...] = ()

    @property
    def purpose(self) -> str:
        return f"{__name__}.{self.name}"


def check(graph, groups: Iterable[Paths]) -> None:
    """Raise one located GraphError listing every path of ``groups`` that ``graph`` lacks."""
    errors: list[CpgflowError] = []
    for group in groups:
        try:
            check_paths(graph, ports=group.ports, params=group.params, purpose=group.purpose)
        except ErrorList as exc:
            errors += exc.errors
        except GraphError as exc:
            errors.append(exc)
    if errors:
        raise errors[0] if len(errors) == 1 else ErrorList(errors)


# ----- the robot block (every closed-loop graph) -----------------------------------------------
ROBOT_BLOCK = "robot"
POSE = f"{ROBOT_BLOCK}.pose"  # ground truth: base x, y, z, yaw
FEET = f"{ROBOT_BLOCK}.feet"  # ground truth: the feet R1..L3, x, y, z
INCLINE = f"{ROBOT_BLOCK}.IM"  # inclinometer: pitch, roll
UPSIDE_DOWN = f"{ROBOT_BLOCK}.UD"
CURRENT = f"{ROBOT_BLOCK}.I"  # total motor current, A
#: the foot contacts FC1..FC6 of the legs R1..L3, normal force in N
FC = tuple(f"{ROBOT_BLOCK}.{name}" for name in CHANNEL_NAMES if name.startswith("FC"))
assert len(FC) == len(LEGS)
WORLD, SEED, GUI = (f"{ROBOT_BLOCK}.{p}" for p in ("world", "seed", "gui"))
TARGETS = "actuators.targets"  # the robot's 19 joint targets, rad

ROBOT = Paths(
    "ROBOT", ports=(POSE, FEET, INCLINE, UPSIDE_DOWN, CURRENT, *FC, TARGETS), params=(WORLD, SEED, GUI)
)

# ----- the AMOS-WD06 controller (with the fixed selector or the learning neuron) ---------------
PERIOD = "controller.gait.p"  # the CPG's target period, 0 = chaos
MU = "controller.cpg.mu"  # the control strength
MOTOR = "controller.reflex.m"  # the 18 motor commands, after the upside-down reflex
PRE = "controller.pre"  # the preprocessing: Table 1's detectors (preprocessing.yaml)


def detector(name: str) -> str:
    """The flag of the detector ``name`` of preprocessing.yaml, 0/1 (e.g. 'predator')."""
    return f"{PRE}.{name}.y"


PREDATOR = detector("predator")

CONTROLLER = Paths("CONTROLLER", ports=(PERIOD, MU, MOTOR, PREDATOR))

# ----- the fixed gait selector (amos_wd06_closed_loop.yaml) -----------------------------------
SELECTOR_BLOCK = "controller.gait.selector"
FORCE = f"{SELECTOR_BLOCK}.force"  # an int pins the period (open-loop gait runs)
SELECTOR_PERIODS = f"{SELECTOR_BLOCK}.periods"  # {detector: period}: Table 1 overridden

SELECTOR = Paths("SELECTOR", params=(FORCE, SELECTOR_PERIODS))

# ----- the learning neuron (amos_wd06_learning*_closed_loop.yaml) -----------------------------
LEARNER_BLOCK = "controller.gait.learner"
WEIGHTS, V, ERROR = f"{LEARNER_BLOCK}.w", "controller.gait.v", "controller.gait.e"
GYRO_SENSOR = "controller.gait.s_GR.y"  # the uncorrelated sensor s_g, weight w[1]
W0, LEARN, WEIGHTS_FILE = (f"{LEARNER_BLOCK}.{p}" for p in ("w0", "learn", "weights_file"))
LEARNER_MAP = tuple(f"{LEARNER_BLOCK}.{p}" for p in ("thresholds", "periods"))  # the map v -> p

LEARNER = Paths(
    "LEARNER", ports=(WEIGHTS, V, ERROR, GYRO_SENSOR), params=(W0, LEARN, WEIGHTS_FILE, *LEARNER_MAP)
)

# the slope example: the inclinometer learns against the current error
SLOPE_SENSOR = "controller.gait.s_IM.y"
CURRENT_RANGE = "controller.gait.current.in_range"  # the current sensor's full scale, A
DEFAULT_CURRENT = "controller.gait.error.I_d"  # I_d, a fraction of that full scale
DEAD_ZONE = "controller.gait.error.theta"  # the error's dead zone Θ, a fraction of that full scale

SLOPE_LEARNING = Paths(
    "SLOPE_LEARNING", ports=(SLOPE_SENSOR,), params=(CURRENT_RANGE, DEFAULT_CURRENT, DEAD_ZONE)
)

# the escape example: the predator detector learns against pain
PAIN = "controller.gait.pain.y"

ESCAPE_LEARNING = Paths("ESCAPE_LEARNING", ports=(PAIN,))

# ----- what each closed-loop graph must hold ---------------------------------------------------
CLOSED_LOOP = (ROBOT, CONTROLLER, SELECTOR)
LEARNING_SLOPE = (ROBOT, CONTROLLER, LEARNER, SLOPE_LEARNING)
LEARNING_ESCAPE = (ROBOT, CONTROLLER, LEARNER, ESCAPE_LEARNING)
