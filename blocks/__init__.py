"""The cpgflow block library, one module per family. Importing it registers every block type
(each module registers its blocks as it is imported)."""

from .arithmetic import Constant, Gain, Product, Sum
from .cpg import ChaosCPG, SO2Oscillator
from .delays import UnitDelay
from .learning import CurrentError, LearningNeuron
from .motor import DelayLine, JointMapping, MotorNeurons, SwingGate
from .neurons import SigmoidNeuron, TanhNeuron
from .orienting import Orienting
from .postprocessing import PostHysteresis, PostIntegrator
from .preprocessing import (
    HysteresisNeuron,
    LowPassNeuron,
    MinimalRecurrentController,
    SensorScale,
    StanceContact,
    ThresholdDetector,
)
from .psn import PSN
from .reflex import UpsideDownReflex
from .selector import PeriodSelector
from .sources import Replay
from .vectors import Concat, Norm, Pick
from .vrn import VRN

__all__ = [
    "Constant",
    "Gain",
    "Sum",
    "Product",
    "UnitDelay",
    "TanhNeuron",
    "SigmoidNeuron",
    "Replay",
    "ChaosCPG",
    "SO2Oscillator",
    "Pick",
    "Norm",
    "Concat",
    "SensorScale",
    "HysteresisNeuron",
    "LowPassNeuron",
    "StanceContact",
    "ThresholdDetector",
    "MinimalRecurrentController",
    "PeriodSelector",
    "PostHysteresis",
    "PostIntegrator",
    "PSN",
    "VRN",
    "Orienting",
    "MotorNeurons",
    "DelayLine",
    "SwingGate",
    "JointMapping",
    "UpsideDownReflex",
    "CurrentError",
    "LearningNeuron",
]
