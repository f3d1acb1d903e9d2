"""The leg delay lines (spec §5): R3 reads the hind-leg commands now, R2 τ ticks earlier, R1 2τ;
L3 τ_L, L2 τ_L + τ, L1 τ_L + 2τ; ``initial`` before the first input. TC legs read their side's
signal, CTr legs the one CTr signal, FTi legs the middle (R2, L2) or the outer signal. Expected
commands are written from that table, tick by tick."""

from __future__ import annotations

import numpy as np
import pytest

from cpgflow.runtime import Graph
from cpgflow.runtime.fileformat import InputSpec

PORTS = ("TC_L", "TC_R", "CTr", "FTi_middle", "FTi_outer")
LEGS = ("R1", "R2", "R3", "L1", "L2", "L3")


def signal(port: str, t: int) -> float:
    """A distinct value per port and tick: TC_L 0.1 + t/100, TC_R 0.2 + t/100, ..."""
    return 0.1 * (PORTS.index(port) + 1) + t / 100


def expected(t: int, tau: int, tau_L: int, initial: float) -> list[float]:
    delay = {"R1": 2 * tau, "R2": tau, "R3": 0, "L1": tau_L + 2 * tau, "L2": tau_L + tau, "L3": tau_L}
    row = []
    for leg in LEGS:
        past = t - delay[leg]
        tc = "TC_R" if leg[0] == "R" else "TC_L"
        fti = "FTi_middle" if leg[1] == "2" else "FTi_outer"
        row += [signal(port, past) if past >= 0 else initial for port in (tc, "CTr", fti)]
    return row


@pytest.mark.parametrize(
    "tau, tau_L, initial", [(1, 2, 0.5), (2, 1, -0.25), (0, 3, 0.0), (0, 0, 0.75), (3, 0, 0.0)]
)
def test_each_leg_reads_the_hind_leg_commands_at_its_own_delay(tau, tau_L, initial, mode):
    batch = 1 if mode == "single" else 2
    g = Graph()
    for port in PORTS:
        g.inputs[port] = InputSpec(dtype="float64")
    g.add(
        "dl",
        "DelayLine",
        {"tau": tau, "tau_L": tau_L, "initial": initial},
        inputs={p: f"inputs.{p}" for p in PORTS},
    )
    g.probe("dl.m")
    ticks = 2 * (tau_L + 2 * tau) + 3  # through the buffer twice
    inputs = {}
    for port in PORTS:
        x = np.array([signal(port, t) for t in range(ticks)])
        inputs[port] = x if batch == 1 else np.stack([x] * batch, axis=1)
    m = g.build(batch=batch, mode=mode).run(ticks, inputs=inputs)["dl.m"]
    assert m.shape == (ticks, batch, 18)
    for t in range(ticks):
        for i in range(batch):
            np.testing.assert_allclose(
                m[t, i], expected(t, tau, tau_L, initial), rtol=0, atol=1e-15, err_msg=f"tick {t}"
            )
