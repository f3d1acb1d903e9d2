"""The phase switching network (spec §3, [G]): 12 tanh neurons that route the two post-processed
CPG signals to the FTi and CTr paths, crossed over when the switch is on (sideways walking)."""

from __future__ import annotations

from cpgflow.runtime import Block, In, Out, State, register


@register
class PSN(Block):
    """Phase switching network: routes c_A, c_B to the CTr and FTi paths, swapped when s = 1.

    12 tanh neurons updated synchronously (spec §3)::

        n0 = tanh(−s + 1)             n1 = tanh(s)
        n2 = tanh(0.5·c_A − 5·n0)     n3 = tanh(0.5·c_B − 5·n1)
        n4 = tanh(0.5·c_B − 5·n0)     n5 = tanh(0.5·c_A − 5·n1)
        n6..n9 = tanh(0.5·n2..n5 + 0.5)
        n10 = tanh(3·(n6 + n7) − 1.35)   → FTi path
        n11 = tanh(3·(n8 + n9) − 1.35)   → CTr path and VRN input

    Every line reads the previous tick's activities, so c_A reaches n10/n11 three ticks later.
    s = 0: n10 follows c_B, n11 follows c_A; s = 1 swaps them (the switch neuron n0 or n1
    inhibits one branch of each pair).
    """

    kind = "neuron"
    inputs = (
        In("c_A", range=(-1.0, 1.0), doc="post-processed CPG signal A (published: post1)"),
        In("c_B", range=(-1.0, 1.0), doc="post-processed CPG signal B (published: post2)"),
        In("s", default=0.0, range=(0.0, 1.0), doc="switch: 0 = normal, 1 = swapped (sideways)"),
    )
    outputs = (
        Out("n10", state="n10", range=(-1.0, 1.0), doc="FTi path"),
        Out("n11", state="n11", range=(-1.0, 1.0), doc="CTr path and VRN input"),
    )
    states = tuple(State(f"n{i}") for i in range(12))

    def update(self, c_A, c_B, s, n0, n1, n2, n3, n4, n5, n6, n7, n8, n9):
        t = self.m.tanh
        return (
            t(-s + 1.0),
            t(s),
            t(0.5 * c_A - 5.0 * n0),
            t(0.5 * c_B - 5.0 * n1),
            t(0.5 * c_B - 5.0 * n0),
            t(0.5 * c_A - 5.0 * n1),
            t(0.5 * n2 + 0.5),
            t(0.5 * n3 + 0.5),
            t(0.5 * n4 + 0.5),
            t(0.5 * n5 + 0.5),
            t(3.0 * (n6 + n7) - 1.35),
            t(3.0 * (n8 + n9) - 1.35),
        )
