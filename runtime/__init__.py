"""cpgflow.runtime: blocks and ports, graphs and their YAML files, the scheduler, recordings."""

from .block import Block, In, NoParams, Out, PerInstanceFloat, Port, State
from .errors import CpgflowError, GraphError, ParameterError, RunError
from .graph import Graph
from .paths import check_paths
from .recording import Recording
from .registry import register, registered, resolve
from .sets import apply_sets, parse_set
from .simulator import Simulator

__all__ = [
    "Block",
    "In",
    "Out",
    "Port",
    "State",
    "NoParams",
    "PerInstanceFloat",
    "Graph",
    "Simulator",
    "Recording",
    "register",
    "registered",
    "resolve",
    "CpgflowError",
    "GraphError",
    "ParameterError",
    "RunError",
    "parse_set",
    "apply_sets",
    "check_paths",
]
