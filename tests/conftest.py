import signal
import subprocess
import sys
from pathlib import Path

import pytest

from cpgflow.runtime import Graph

GRAPHS = Path(__file__).parent / "graphs"


def readme_loop(k: float = 1.5) -> Graph:
    """The README's 5-block loop, const -> sum -> tanh -> delay -> gain -> sum (nothing probed)."""
    g = Graph("loop")
    g.add("drive", "Constant", {"value": 0.5})
    g.add("sum", "Sum", {"n": 2}, inputs={"in0": "drive.y", "in1": "gain.y"})
    g.add("neuron", "TanhNeuron", inputs={"x": "sum.y"})
    g.add("delay", "UnitDelay", inputs={"u": "neuron.y"})
    g.add("gain", "Gain", {"k": k}, inputs={"u": "delay.y"})
    return g


@pytest.fixture(params=["single", "batched"])
def mode(request):
    """Run a test against both execution modes (after Nengo's simulator fixture)."""
    return request.param


def interrupt_cli(args: list[str], running: str, timeout: float = 60.0) -> tuple[int, str]:
    """Run ``cpgflow ARGS`` in a subprocess, press Ctrl-C once its stderr shows ``running`` (its
    progress bar), and return its exit code and the rest of its stderr."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "cpgflow.runtime.cli", *args],
        stderr=subprocess.PIPE,
        text=True,
        # a shell that starts this suite in the background ignores SIGINT in its
        # children; the run must see Ctrl-C as an interactive user's would
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    seen = ""
    while running not in seen:
        ch = proc.stderr.read(1)
        assert ch, f"cpgflow {' '.join(args)} ended before it ran: {seen}"
        seen += ch
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=timeout)
    return proc.returncode, err
