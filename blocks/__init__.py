"""The cpgflow block library, one module per family. Importing it registers every block type."""
from . import arithmetic, delays, neurons, sources  # noqa: F401  (registration side effects)
from . import cpg  # noqa: F401
from .arithmetic import Constant, Gain, Product, Sum
from .cpg import ChaosCPG, SO2Oscillator
from .delays import UnitDelay
from .neurons import SigmoidNeuron, TanhNeuron
from .sources import Replay

__all__ = ["Constant", "Gain", "Sum", "Product", "UnitDelay", "TanhNeuron", "SigmoidNeuron", "Replay"]
__all__ += ["ChaosCPG", "SO2Oscillator"]
