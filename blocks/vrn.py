"""The velocity regulating network of one body side (spec §4, [G]): the side's leg drive times its
steering input. The steering inputs come from the orienting unit (blocks/orienting.py)."""

from __future__ import annotations

from cpgflow.runtime import Block, In, Out, State, register

W = 1.7246  # hidden weight magnitude [G]
B = -2.48285  # hidden bias [G]


@register
class VRN(Block):
    """Velocity regulating network of one body side: out ≈ 0.70·X·Y (spec §4).

    7 tanh neurons::

        X = tanh(1.75·n11)            Y = tanh(5·u)
        h2 = tanh( W·X + W·Y + B)     h3 = tanh(−W·X − W·Y + B)
        h4 = tanh( W·X − W·Y + B)     h5 = tanh(−W·X + W·Y + B)      W = 1.7246, B = −2.48285
        out = tanh(0.5·h2 + 0.5·h3 − 0.5·h4 − 0.5·h5)               ≈ 0.70·X·Y

    The output neuron is a tanh neuron like the other six (the spec's "7 tanh neurons"; it is
    what gives out(1, 1) ≈ 0.696). The product is approximate: within 0.13 of 0.70·X·Y over
    [−1, 1]², exact in sign and antisymmetric in each input. u = −1 walks forward, u = +1
    reverses the side, |u| < 1 slows it. Three ticks from inputs to out.
    """

    kind = "neuron"
    inputs = (
        In("n11", range=(-1.0, 1.0), doc="PSN n11 (the CTr path signal)"),
        In("u", default=-1.0, range=(-1.0, 1.0), doc="steering input of this side (−1 = forward)"),
    )
    outputs = (Out("out", state="out", range=(-1.0, 1.0), doc="≈ 0.70·X·Y, drives this side's TC joints"),)
    states = tuple(State(n) for n in ("X", "Y", "h2", "h3", "h4", "h5", "out"))

    def update(self, n11, u, X, Y, h2, h3, h4, h5):
        t = self.m.tanh
        return (
            t(1.75 * n11),
            t(5.0 * u),
            t(W * X + W * Y + B),
            t(-W * X - W * Y + B),
            t(W * X - W * Y + B),
            t(-W * X + W * Y + B),
            t(0.5 * h2 + 0.5 * h3 - 0.5 * h4 - 0.5 * h5),
        )
