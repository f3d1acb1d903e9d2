"""Central pattern generators: the chaotic two-neuron CPG with adaptive chaos control (spec §1)
and, as a drop-in periodic alternative, the SO(2) oscillator of AMOS II."""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, Field, field_validator

from cpgflow.runtime import Block, In, Out, PerInstanceFloat, State, register
from cpgflow.runtime.errors import ParameterError

Pair = tuple[float, float]


def _any(a) -> bool:
    """True if any instance is True (a Python bool in single mode, an array in batched mode)."""
    return bool(a.any()) if isinstance(a, np.ndarray) else bool(a)


def _plain(v):
    return v.tolist() if isinstance(v, np.ndarray) else v


def _initial_pairs(block: Block, x0) -> np.ndarray:
    """``x0`` (floats: pydantic has checked its pairs) as an array of shape (2,) or (batch, 2)."""
    arr = np.asarray(x0)
    if arr.ndim == 2 and len(arr) != block.batch:
        raise ParameterError(f"{block.type_name}: x0 has {len(arr)} pairs for a batch of {block.batch}")
    return arr


def _period_input(doc: str):
    return In("p", "int64", default=0, range=(0, 1000), doc=doc)


@register
class ChaosCPG(Block):
    """Chaotic two-neuron CPG, controlled to period p by adaptive chaos control (spec §1).

    Network (paper eq. 1, Methods)::

        x_i(t+1) = σ(θ_i + Σ_j w_ij x_j(t) + c_i(t))

    Control schedule (spec §1, as the published code runs it): a counter n runs 0..p. On the p
    ordinary ticks c = 0. On the (p+1)-th tick (n == p, then n ← 0)::

        Δ = x(now) − x_ref           x_ref: the state just after the previous control tick
        c = μ·W·Δ                    (paper eqs. 2, 3); the network updates once with c,
        μ ← μ + λ·(Δ1² + Δ2²)/p      and only then μ adapts (paper eq. 4)

    p = 0 means "no control", the chaotic ground state (λ = 0 with p > 0 keeps μ = −1, under
    which a control tick maps x_ref as the free network would: still chaos, but counted as
    control ticks). On every change of p: μ ← −1, n ← 0 and
    the state is re-initialised to ``x_reset`` (null keeps the state) before this tick's update.
    The period in force at tick 0 is no change: a run starts from its own initial state ``x0``.

    The outputs show state (no feedthrough): ``control`` says the update into this tick applied
    control, ``locked`` that ‖Δ‖₂ < ``lock_tol`` at the last control tick.
    """

    kind = "neuron"

    class Params(BaseModel):
        theta1: float = Field(-3.4, description="bias θ1 of neuron 1 [P]")
        theta2: float = Field(3.8, description="bias θ2 of neuron 2 [P]")
        w11: float = Field(-22.0, description="weight neuron 1 -> 1 [P]")
        w12: float = Field(5.9, description="weight neuron 2 -> 1 [P]")
        w21: float = Field(-6.6, description="weight neuron 1 -> 2 [P]")
        w22: float = Field(0.0, description="weight neuron 2 -> 2 [P]")
        lam: PerInstanceFloat = Field(0.05, description="adaptation rate λ of the control strength μ [P]")
        x0: Pair | list[Pair] = Field(
            (0.0, 0.0), description="initial state (x1, x2), or one pair per batch instance [G]"
        )
        x_reset: Pair | None = Field(
            (0.0, 0.0),
            description="state set on every change of p, so "
            "each gait comes out the same every time [G]; null keeps the state",
        )
        lock_tol: float = Field(1e-3, gt=0, description="'locked' when ‖Δ‖₂ < lock_tol at a control tick [D]")

        _arrays = field_validator("x0", mode="before")(_plain)

    inputs = (_period_input("target period; 0 = no control (chaos)"),)
    outputs = (
        Out("x1", state="x1", range=(0.0, 1.0), doc="activity of neuron 1"),
        Out("x2", state="x2", range=(0.0, 1.0), doc="activity of neuron 2"),
        Out("mu", state="mu", doc="control strength μ"),
        Out("control", "bool", state="control", doc="the update into this tick applied control"),
        Out("locked", "bool", state="locked", doc="‖Δ‖₂ < lock_tol at the last control tick"),
    )
    states = (
        State("x1", init=lambda b: _initial_pairs(b, b.x0)[..., 0]),
        State("x2", init=lambda b: _initial_pairs(b, b.x0)[..., 1]),
        State("r1", init=lambda b: _initial_pairs(b, b.x0)[..., 0], doc="x1 after the last control tick"),
        State("r2", init=lambda b: _initial_pairs(b, b.x0)[..., 1], doc="x2 after the last control tick"),
        State("mu", init=-1.0),
        State("n", init=0, dtype="int64", doc="ticks since the last control tick"),
        State("period", init=-1, dtype="int64", doc="p of the previous tick; −1 before the first"),
        State("control", init=False, dtype="bool"),
        State("locked", init=False, dtype="bool"),
    )

    def configure(self):
        self._tol2 = self.lock_tol**2

    def update(self, p, x1, x2, r1, r2, mu, n, period, locked):
        m = self.m
        if _any(p != period):
            x1, x2, r1, r2, mu, n, locked, period = self._on_change(p, period, x1, x2, r1, r2, mu, n, locked)
        control = (n == p) & (p > 0)
        d1, d2 = x1 - r1, x2 - r2  # Δ = x(now) − x(p ticks earlier)
        gain = m.where(control, mu, 0.0)  # c = μ·W·Δ on control ticks, 0 otherwise
        c1 = gain * (self.w11 * d1 + self.w12 * d2)
        c2 = gain * (self.w21 * d1 + self.w22 * d2)
        y1 = m.sigmoid(self.theta1 + self.w11 * x1 + self.w12 * x2 + c1)
        y2 = m.sigmoid(self.theta2 + self.w21 * x1 + self.w22 * x2 + c2)
        dd = d1 * d1 + d2 * d2
        # only after the control update does μ adapt (the 1 spares a division by p = 0)
        mu = m.where(control, mu + self.lam * dd / m.where(control, p, 1), mu)
        return (
            y1,
            y2,
            m.where(control, y1, r1),
            m.where(control, y2, r2),
            mu,
            m.where(control, 0, n + 1),
            period,
            control,
            m.where(control, dd < self._tol2, locked),
        )

    def _on_change(self, p, period, x1, x2, r1, r2, mu, n, locked):
        """Spec §1, on every change of p: μ ← −1, n ← 0, state ← x_reset."""
        m = self.m
        changed = (p != period) & (period >= 0)  # the period in force at tick 0 is no change
        if self.x_reset is not None:
            x1 = m.where(changed, self.x_reset[0], x1)
            x2 = m.where(changed, self.x_reset[1], x2)
        # p + 0 is a copy: in batched mode p may be a view of a buffer the caller refills
        return (
            x1,
            x2,
            m.where(changed, x1, r1),
            m.where(changed, x2, r2),
            m.where(changed, -1.0, mu),
            m.where(changed, 0, n),
            m.where(changed, False, locked),
            p + 0,
        )


@register
class SO2Oscillator(Block):
    """Periodic two-neuron CPG of AMOS II (SO(2) network): a drop-in for :class:`ChaosCPG`.

        x(t+1) = tanh(W·x(t)),   W = α·[[cos φ, sin φ], [−sin φ, cos φ]]

    With α slightly above 1 the network oscillates on a quasi-sinusoidal limit cycle of about
    2π/φ ticks. It takes ChaosCPG's input ``p`` so that ``Graph.replace`` keeps the wiring, and
    ignores it: φ alone sets the frequency.
    """

    kind = "neuron"

    class Params(BaseModel):
        alpha: float = Field(1.01, gt=0, description="gain α; > 1 for a stable oscillation")
        phi: float = Field(0.1 * math.pi, gt=0, lt=math.pi, description="rotation angle φ per tick (rad)")
        x0: Pair | list[Pair] = Field(
            (0.2, 0.2),
            description="initial state (x1, x2), or one pair per batch instance; (0, 0) is a fixed point",
        )

        _arrays = field_validator("x0", mode="before")(_plain)

    inputs = (_period_input("ignored: accepted so that it can replace ChaosCPG"),)
    outputs = (
        Out("x1", state="x1", range=(-1.0, 1.0), doc="activity of neuron 1"),
        Out("x2", state="x2", range=(-1.0, 1.0), doc="activity of neuron 2"),
    )
    states = (
        State("x1", init=lambda b: _initial_pairs(b, b.x0)[..., 0]),
        State("x2", init=lambda b: _initial_pairs(b, b.x0)[..., 1]),
    )

    def configure(self):
        self._w = (self.alpha * math.cos(self.phi), self.alpha * math.sin(self.phi))

    def update(self, x1, x2):
        a, b = self._w
        return self.m.tanh(a * x1 + b * x2), self.m.tanh(-b * x1 + a * x2)
