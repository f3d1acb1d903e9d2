"""The motor layer (spec §5, [G]): motor neurons, the delay lines that give each leg its phase,
CTr swing gating, and the linear map from motor commands to joint angles.

Motor commands travel as one (18,) array, legs R1, R2, R3, L1, L2, L3 (front, middle, hind of
the right side, then the left) and per leg the joints TC, CTr, FTi: index 3·leg + joint, the
order the robot model uses for its 18 joint targets.
"""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, Field

from cpgflow.runtime import Block, In, Out, State, register
from cpgflow.runtime.block import MAX_ELEMENTS

LEGS = ("R1", "R2", "R3", "L1", "L2", "L3")
JOINTS = ("TC", "CTr", "FTi")
#: "R1.TC", "R1.CTr", ..., "L3.FTi": the names of the 18 entries of a motor command array
JOINT_NAMES = tuple(f"{leg}.{joint}" for leg in LEGS for joint in JOINTS)
CTR = slice(1, None, 3)  # the CTr entries of a command array


def commands(tc, ctr, fti):
    """(…, 6) arrays per joint type -> the (…, 18) command array, leg-major."""
    m = np.stack([tc, ctr, fti], axis=-1)
    return m.reshape(m.shape[:-2] + (18,))


@register
class MotorNeurons(Block):
    """Motor neurons: the TC, CTr and FTi commands of the hind legs, once per tick.

    Spec §5::

        TC_side = tanh(−2.5·VRN_side)        CTr = tanh(5·n11 − 0.5)
        FTi(middle) = tanh(5·n10 − 0.5)      FTi(front, hind) = tanh(−5·n11 − 0.5)

    The other legs read these signals through the DelayLine.
    """

    kind = "neuron"
    inputs = (
        In("n10", range=(-1.0, 1.0), doc="PSN n10 (FTi path)"),
        In("n11", range=(-1.0, 1.0), doc="PSN n11 (CTr path)"),
        In("vrn_L", range=(-1.0, 1.0), doc="left VRN output"),
        In("vrn_R", range=(-1.0, 1.0), doc="right VRN output"),
    )
    outputs = (
        Out("TC_L", state="TC_L", range=(-1.0, 1.0), doc="TC command, left side"),
        Out("TC_R", state="TC_R", range=(-1.0, 1.0), doc="TC command, right side"),
        Out("CTr", state="CTr", range=(-1.0, 1.0), doc="CTr command, every leg"),
        Out("FTi_middle", state="FTi_middle", range=(-1.0, 1.0), doc="FTi command, middle legs"),
        Out("FTi_outer", state="FTi_outer", range=(-1.0, 1.0), doc="FTi command, front and hind legs"),
    )
    states = tuple(State(p.name) for p in outputs)

    def update(self, n10, n11, vrn_L, vrn_R):
        t = self.m.tanh
        return (t(-2.5 * vrn_L), t(-2.5 * vrn_R), t(5.0 * n11 - 0.5), t(5.0 * n10 - 0.5), t(-5.0 * n11 - 0.5))


def ring_slot(k) -> int:
    """The write position of a ring buffer, from its int64 state ``k`` in either mode: every
    batch instance ticks together, so all share one position."""
    return int(np.asarray(k).reshape(-1)[0])


@register
class DelayLine(Block):
    """Leg delay lines: each leg reads the hind-leg commands at its own delay (spec §5).

    One plain ring buffer per joint type, read at

        R3 (hind) now, R2 τ ticks earlier, R1 2τ;   L3 τ_L, L2 τ_L + τ, L1 τ_L + 2τ

    TC legs read their side's signal, CTr legs the one CTr signal, FTi legs the middle or the
    front/hind signal. With T = p(2p + 1): p = 4 tripod, p = 5 tetrapod, p = 9 slow wave.
    Output ``m``: the 18 commands (order: see the module docstring). Direct feedthrough (the
    hind legs read the input of this tick).
    """

    kind = "delay"

    class Params(BaseModel):
        tau: int = Field(
            18, ge=0, le=MAX_ELEMENTS, description="delay between neighbouring legs of a side, ticks [G]"
        )
        tau_L: int = Field(90, ge=0, le=MAX_ELEMENTS, description="extra delay of the left side, ticks [G]")
        initial: float = Field(
            0.0,
            description="buffer content before the first input (what the "
            "delayed legs read during the first τ_L + 2τ ticks) [D]",
        )

    inputs = tuple(In(p.name, range=(-1.0, 1.0), doc=p.doc) for p in MotorNeurons.outputs)
    outputs = (Out("m", shape=(18,), range=(-1.0, 1.0), doc="motor commands, legs R1..L3 × TC, CTr, FTi"),)

    def configure(self):
        tau, tau_L = self.tau, self.tau_L
        self._delay = np.array([2 * tau, tau, 0, tau_L + 2 * tau, tau_L + tau, tau_L])
        self._now = self._delay == 0
        self._len = max(int(self._delay.max()), 1)
        self._tc_col = np.array([0, 0, 0, 1, 1, 1])  # buffer columns: TC_R, TC_L
        self._ctr_col = np.zeros(6, dtype=int)
        self._fti_col = np.array([1, 0, 1, 1, 0, 1])  # buffer columns: FTi_middle, FTi_outer

    def state_vars(self):
        n = self._len
        return (
            State("tc", "initial", shape=(n, 2), doc="TC_R, TC_L of the last τ_L + 2τ ticks"),
            State("ctr", "initial", shape=(n, 1), doc="CTr of the last τ_L + 2τ ticks"),
            State("fti", "initial", shape=(n, 2), doc="FTi_middle, FTi_outer of the last τ_L + 2τ ticks"),
            State("k", 0, "int64", doc="write position (holds the oldest sample)"),
        )

    def output(self, TC_L, TC_R, CTr, FTi_middle, FTi_outer, tc, ctr, fti, k):
        rows = (ring_slot(k) - self._delay) % self._len
        return commands(
            self._tap(tc, [TC_R, TC_L], rows, self._tc_col),
            self._tap(ctr, [CTr], rows, self._ctr_col),
            self._tap(fti, [FTi_middle, FTi_outer], rows, self._fti_col),
        )

    def _tap(self, buf, now, rows, cols):
        return self.m.where(self._now, self.m.stack(now)[..., cols], buf[..., rows, cols])

    def update(self, TC_L, TC_R, CTr, FTi_middle, FTi_outer, tc, ctr, fti, k):
        i = ring_slot(k)
        tc[..., i, :] = self.m.stack([TC_R, TC_L])
        ctr[..., i, :] = self.m.stack([CTr])
        fti[..., i, :] = self.m.stack([FTi_middle, FTi_outer])
        return tc, ctr, fti, (k + 1) % self._len


@register
class SwingGate(Block):
    """CTr swing gating: a falling CTr command becomes the stance command (spec §5).

    So a leg lifts only during the rising ramp of its (delayed) CTr signal. Other joints pass
    through."""

    class Params(BaseModel):
        stance: float = Field(-1.0, description="CTr command held while the signal falls (−1: leg down) [G]")

    inputs = (In("m", shape=(18,), range=(-1.0, 1.0), doc="motor commands"),)
    outputs = (Out("m", shape=(18,), range=(-1.0, 1.0), doc="motor commands, CTr gated"),)
    states = (State("ctr_last", -1.0, shape=(6,), doc="the CTr commands one tick ago"),)

    def output(self, m, ctr_last):
        ctr = m[..., CTR]
        out = m.copy()
        out[..., CTR] = self.m.where(ctr < ctr_last, self.stance, ctr)
        return out

    def update(self, m):
        return m[..., CTR].copy()


def _window(default: tuple[float, float], what: str):
    return Field(default, description=f"{what}: angles [deg] for commands −1 and +1")


@register
class JointMapping(Block):
    """Joint mapping: the 18 motor commands onto joint windows, in radians, plus the backbone.

    q = lo + (m + 1)/2·(hi − lo), m clipped to [−1, 1] (spec §5). Defaults are the AMOS II
    windows [G] in degrees, relative to the robot model's zero; the robot model decides the
    final windows [D]. The same angle means the same motion on both sides: mirroring is the
    robot model's joint axes' job.
    """

    class Params(BaseModel):
        tc_front: tuple[float, float] = _window((0.0, 50.0), "TC of the front legs")
        tc_middle: tuple[float, float] = _window((-30.0, 20.0), "TC of the middle legs")
        tc_hind: tuple[float, float] = _window((-60.0, -10.0), "TC of the hind legs")
        ctr: tuple[float, float] = _window((45.0, 75.0), "CTr of every leg")
        fti: tuple[float, float] = _window((-130.0, -120.0), "FTi of every leg")
        backbone: float = Field(0.0, description="the held backbone joint angle [deg]")

    inputs = (In("m", shape=(18,), range=(-1.0, 1.0), doc="motor commands, legs R1..L3 × TC, CTr, FTi"),)
    outputs = (
        Out("q", shape=(18,), unit="rad", doc="joint targets, legs R1..L3 × TC, CTr, FTi"),
        Out("backbone", unit="rad", doc="backbone joint target (held)"),
    )

    def configure(self):
        tc = {"1": self.tc_front, "2": self.tc_middle, "3": self.tc_hind}
        windows = np.array([[tc[leg[1]], self.ctr, self.fti] for leg in LEGS]).reshape(18, 2)
        lo, hi = np.radians(windows).T
        self._lo, self._half = lo, (hi - lo) / 2.0
        self._backbone = float(np.radians(self.backbone))

    def output(self, m):
        q = self._lo + (self.m.clip(m, -1.0, 1.0) + 1.0) * self._half
        return q, self.m.zeros_like(m[..., 0]) + self._backbone
