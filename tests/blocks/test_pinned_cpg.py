"""The CPGs' initial state ``x0`` (spec §1): one pair for every instance, or one pair per instance;
the first update by hand from each network's equation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cpgflow.runtime import Graph, ParameterError


def sigmoid(a: float) -> float:
    return 1.0 / (1.0 + math.exp(-a))


def chaos_step(x1: float, x2: float) -> tuple[float, float]:
    """Paper eq. 1 with the default weights and biases, no control (p = 0)."""
    return sigmoid(-3.4 - 22.0 * x1 + 5.9 * x2), sigmoid(3.8 - 6.6 * x1 + 0.0 * x2)


def so2_step(x1: float, x2: float) -> tuple[float, float]:
    """x(t+1) = tanh(W x(t)), W = α·[[cos φ, sin φ], [−sin φ, cos φ]] at α = 1.5, φ = π/3."""
    a, b = 1.5 * 0.5, 1.5 * math.sqrt(3) / 2
    return math.tanh(a * x1 + b * x2), math.tanh(-b * x1 + a * x2)


CASES = [("ChaosCPG", {}, chaos_step), ("SO2Oscillator", {"alpha": 1.5, "phi": math.pi / 3}, so2_step)]


@pytest.mark.parametrize("block, params, step", CASES)
def test_one_x0_pair_per_instance_starts_each_instance_from_its_own(block, params, step):
    pairs = [(0.5, 0.25), (0, 1), (0.125, -0.5)]  # an int pair is a pair of reals
    g = Graph()
    g.add("cpg", block, {**params, "x0": [list(p) for p in pairs]})
    g.probe("cpg.x1", "cpg.x2")
    rec = g.build(batch=3, mode="batched").run(2)
    for i, (x1, x2) in enumerate(pairs):
        assert rec["cpg.x1"][0, i] == x1 and rec["cpg.x2"][0, i] == x2
        assert (rec["cpg.x1"][1, i], rec["cpg.x2"][1, i]) == pytest.approx(step(x1, x2), rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("block, params, step", CASES)
def test_one_x0_pair_starts_every_instance_from_it(block, params, step, mode):
    batch = 1 if mode == "single" else 2
    g = Graph()
    g.add("cpg", block, {**params, "x0": [0.5, 0.25]})
    g.probe("cpg.x1", "cpg.x2")
    rec = g.build(batch=batch, mode=mode).run(2)
    assert rec["cpg.x1"].dtype == np.float64
    expected = step(0.5, 0.25)
    for i in range(batch):
        assert (rec["cpg.x1"][0, i], rec["cpg.x2"][0, i]) == (0.5, 0.25)
        assert (rec["cpg.x1"][1, i], rec["cpg.x2"][1, i]) == pytest.approx(expected, rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("block", ["ChaosCPG", "SO2Oscillator"])
@pytest.mark.parametrize("pairs, batch", [(2, 3), (1, 2), (3, 1)])
def test_per_instance_x0_pairs_must_match_the_batch(block, pairs, batch):
    g = Graph()
    g.add("cpg", block, {"x0": [[0.1, 0.2]] * pairs})
    with pytest.raises(ParameterError) as info:
        g.build(batch=batch)
    assert str(info.value) == f"{block}: x0 has {pairs} pairs for a batch of {batch}"
