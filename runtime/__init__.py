"""cpgflow.runtime: blocks and ports, graphs and their YAML files, the scheduler, recordings."""

from .block import Block, In, NoParams, Out, PerInstanceFloat, Port, State
from .errors import CpgflowError, GraphError, ParameterError, RunError
from .files import OutputError
from .graph import Graph
from .nonfinite import NonFiniteError, NonFiniteWarning
from .paths import check_paths
from .recording import Recording, RecordingWriter
from .registry import register, registered, resolve
from .sets import apply_sets, parse_set
from .simulator import MemoryLimitError, Simulator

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
    "RecordingWriter",
    "register",
    "registered",
    "resolve",
    "CpgflowError",
    "GraphError",
    "ParameterError",
    "RunError",
    "NonFiniteError",
    "NonFiniteWarning",
    "OutputError",
    "MemoryLimitError",
    "parse_set",
    "apply_sets",
    "check_paths",
]
