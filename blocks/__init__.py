"""The cpgflow block library, one module per family. Importing it registers every block type."""
from . import arithmetic, delays, neurons, sources  # noqa: F401  (registration side effects)
from .arithmetic import Constant, Gain, Product, Sum
from .delays import UnitDelay
from .neurons import SigmoidNeuron, TanhNeuron
from .sources import Replay

__all__ = ["Constant", "Gain", "Sum", "Product", "UnitDelay", "TanhNeuron", "SigmoidNeuron", "Replay"]
