"""Sensor preprocessing (spec §6): scaling to the neuron range, self-connected filter neurons,
threshold detectors and the minimal recurrent controller pair for IR and LDR signals.

The templates are the group's [G]; every threshold and time constant is a parameter [D] that the
graph file documents per sensor. Neurons keep the two-phase update: output(t) = state(t).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import BaseModel, Field, model_validator

from cpgflow.runtime import Block, In, Out, State, register

from .motor import CTR, LEGS

#: the end pairs of legs, R1..L3 order (LEGS): the front and the hind pair
FRONT = np.array([leg[1] == "1" for leg in LEGS])
HIND = np.array([leg[1] == "3" for leg in LEGS])


@register
class SensorScale(Block):
    """A raw sensor reading mapped linearly onto the neuron range, clipped (spec §6).

        y = clip(lo' + (x − lo)·(hi' − lo')/(hi − lo), lo', hi')

    e.g. a foot-contact force onto s ∈ [−1, 1], or an inverted IR distance onto [0, 1].
    """

    class Params(BaseModel):
        in_range: tuple[float, float] = Field(
            (0.0, 1.0), description="raw values [lo, hi] that map to out_range (lo > hi inverts the sensor)"
        )
        out_range: tuple[float, float] = Field(
            (0.0, 1.0), description="neuron range [lo, hi], e.g. [-1, 1] for s = 2x − 1"
        )

        @model_validator(mode="after")
        def _nonempty(self):
            if self.in_range[0] == self.in_range[1]:
                raise ValueError(f"in_range {list(self.in_range)} is empty")
            return self

    inputs = (In("x", doc="raw sensor value"),)
    outputs = (Out("y", doc="scaled value, clipped to out_range"),)

    def configure(self):
        (x_lo, x_hi), (y_lo, y_hi) = self.in_range, self.out_range
        self._x_lo, self._y_lo, self._k = x_lo, y_lo, (y_hi - y_lo) / (x_hi - x_lo)
        self._min, self._max = min(y_lo, y_hi), max(y_lo, y_hi)

    def output(self, x):
        return self.m.clip(self._y_lo + (x - self._x_lo) * self._k, self._min, self._max)


@register
class HysteresisNeuron(Block):
    """Self-connected filter neuron y(t+1) = tanh(w_in·s(t) + w_self·y(t) + b) (spec §6).

    With w_self > 1 it is bistable: it switches at a higher s going up than going down.
    Defaults are the foot-contact template [G]: s = 2x − 1 (a SensorScale with out_range
    [−1, 1] in front), y(t+1) = tanh(5·s + 2·y(t)).
    """

    kind = "neuron"

    class Params(BaseModel):
        w_in: float = Field(5.0, description="input weight (foot contact: 5 [G])")
        w_self: float = Field(2.0, description="self-connection; > 1 gives hysteresis (foot contact: 2 [G])")
        b: float = Field(0.0, description="bias; shifts the switching points")
        y0: float = Field(0.0, description="initial activity")

    inputs = (In("s", range=(-1.0, 1.0), doc="scaled sensor signal"),)
    outputs = (Out("y", state="y", range=(-1.0, 1.0), doc="filtered signal"),)
    states = (State("y", init="y0"),)

    def update(self, s, y):
        return self.m.tanh(self.w_in * s + self.w_self * y + self.b)


@register
class LowPassNeuron(Block):
    """Low-pass neuron y(t+1) = w_self·y(t) + (1 − w_self)·x(t) (spec §6).

    A leaky linear neuron: time constant 1/(1 − w_self) ticks, unit gain at rest.

    With ``rectify`` it smooths |x| instead: an envelope that grows with irregular signals
    (gyro on rough ground).
    """

    kind = "neuron"

    class Params(BaseModel):
        w_self: float = Field(
            0.9,
            ge=0.0,
            lt=1.0,
            description="self weight; time constant 1/(1 − w_self) ticks (0.9: 10 ticks, "
            "smooths the pitching of a stride [D])",
        )
        rectify: bool = Field(False, description="low-pass |x| (an envelope) instead of x")
        y0: float = Field(0.0, description="initial activity")

    inputs = (In("x", doc="signal to smooth"),)
    outputs = (Out("y", state="y", doc="smoothed signal"),)
    states = (State("y", init="y0"),)

    def update(self, x, y):
        if self.rectify:
            x = self.m.abs(x)
        return self.w_self * y + (1.0 - self.w_self) * x


@register
class ThresholdDetector(Block):
    """Threshold detector with separate switch-on and switch-off levels (a Schmitt trigger), spec §6.

    It switches on when x crosses ``threshold`` and off only when x crosses back over
    ``release``, so noise near one level cannot make it chatter. ``direction: below`` detects
    low values (a foot losing contact, a downward slope). (The levels are not called on/off:
    YAML reads those words as booleans.)

    Output 1.0/0.0 (float64, what the period selector reads) or True/False (``as_bool``).
    One tick of delay, like a neuron.
    """

    kind = "neuron"

    class Params(BaseModel):
        threshold: float = Field(0.5, description="switch-on level (0.5: the middle of a 0/1 signal [D])")
        release: float | None = Field(
            None,
            description="switch-off level, on the inactive side of "
            "threshold; default = threshold (no hysteresis)",
        )
        direction: Literal["above", "below"] = Field(
            "above", description="detect x above or below the levels"
        )
        as_bool: bool = Field(False, description="output bool instead of 1.0/0.0")
        initial: bool = Field(False, description="state at tick 0")

        @model_validator(mode="after")
        def _order(self):
            release = self.threshold if self.release is None else self.release
            if (release - self.threshold) * (1 if self.direction == "above" else -1) > 0:
                raise ValueError(
                    f"release = {release} must lie on the inactive side of threshold = "
                    f"{self.threshold} (direction '{self.direction}')"
                )
            return self

    inputs = (In("x", doc="signal to watch"),)

    def configure(self):
        self._dtype = "bool" if self.as_bool else "float64"
        self._yes: bool | float
        self._no: bool | float
        self._yes, self._no = (True, False) if self.as_bool else (1.0, 0.0)
        release = self.threshold if self.release is None else self.release
        sign = 1.0 if self.direction == "above" else -1.0
        # "below" is "above" on −x, so one comparison serves both
        self._sign, self._on, self._off = sign, sign * self.threshold, sign * release

    def output_ports(self):
        return (Out("y", self._dtype, state="y", doc="1 while the condition is detected"),)

    def state_vars(self):
        return (State("y", init=lambda b: b._yes if b.initial else b._no, dtype=self._dtype),)

    def update(self, x, y):
        sx = self._sign * x
        return self.m.where(sx > self._on, self._yes, self.m.where(sx > self._off, y, self._no))


@register
class StanceContact(Block):
    """Foot contact against the stance the CPG commands, per leg: does a leg that is told to stand
    find the ground?

    A leg is told to stand while its CTr command sits at the swing gate's stance value; its stance
    is *settled* once that has lasted ``grace`` ticks (the time a foot needs to come down). Per
    leg k, over a leaky window of time constant 1/(1 − w_self) ticks:

        S_k ← w·S_k + (1 − w)·settled_k
        L_k ← w·L_k + (1 − w)·settled_k·off_k
        lost_k = L_k / S_k   (0 until S_k ≥ s_min: a leg not yet told to stand for long says nothing)

    with off_k = 1 while the leg's foot-contact neuron reads no ground (y ≤ 0). A leg that swings
    counts for nothing, so the share means the same in every gait. Two summaries of the six
    shares, for the detectors of Table 1:

    - ``single``: the largest share minus the second largest — one leg finds no ground where the
      other five do: that foot hangs in a hole. A change of the ground's grade under the stiff
      body lifts legs in pairs instead (the middle pair at the foot of a slope, the front and hind
      pairs at a crest), which leaves ``single`` low. One grade change lifts a single leg: a crest
      ahead of a body pitched nose up (it climbs: the ground falls away under a front leg) or
      behind one pitched nose down (a hind leg). So ``single`` is 0 while the leg with the largest
      share is a front leg and ``grade`` (the body's pitch, nose up +) is above ``crest``, or a
      hind leg and ``grade`` is below −``crest``: that hanging is the grade's, and the robot has
      no sensor that tells it from a hole. (It is not left out of the comparison: another leg
      hanging less than it is then not alone without ground either.)
    - ``uneven``: left and right legs finding the ground differently, in a way a stiff body
      rocking on smooth ground does not explain: with d_k = lost_Rk − lost_Lk for the front (1),
      middle (2) and hind (3) segments (0 unless both legs say), |d₁ + d₃| + |d₂|. Rough ground's
      bumps and holes differ from side to side at random. A change of grade lifts both legs of a
      pair alike (d = 0), and a body on its four corner legs rocks on a diagonal, R1 with L3 or L1
      with R3, which lifts front and hind legs of opposite sides (d₁ = −d₃): both cancel, up to
      ``rock``: a diagonal whose legs both hang longer than a rocking body's is rough ground's
      (2·(a − rock) on top, a = min(|d₁|, |d₃|) of a diagonal). With ``rocking: false``, Σ |d_k|.

    The motor commands must come from the previous tick (a UnitDelay after the controller's
    output): the preprocessing feeds the CPG that makes them.
    """

    kind = "neuron"

    class Params(BaseModel):
        w_self: float = Field(
            0.99, ge=0.0, lt=1.0, description="self weight of the windows; 1/(1 − w_self) ticks (0.99: 3.7 s)"
        )
        stance: float = Field(-1.0, description="the CTr command of a leg told to stand (SwingGate's) [G]")
        rocking: bool = Field(True, description="uneven leaves out a diagonal rocking (d1 = -d3)")
        rock: float = Field(
            0.4,
            ge=0.0,
            description="the share of stance up to which a diagonal is a body rocking; beyond it both its "
            "legs count as uneven (0.4: walking on level floor rocks by at most 0.26-0.29, 0.58 in its "
            "rarest ticks; a body straddling rough ground's dips on a diagonal, R3 with L1 for 10 s, "
            "0.7-0.85) [D]",
        )
        grace: int = Field(
            10,
            ge=0,
            description="ticks a leg told to stand has to find the ground before its missing contact "
            "counts (10 = 0.37 s: on level floor a foot lands within 2-9 ticks of its stance command) [D]",
        )
        s_min: float = Field(
            0.3,
            gt=0.0,
            le=1.0,
            description="the share of the window a leg must have been commanded to stance before its "
            "share of lost contact counts (0.3: 1.3 s of stance; with 0.1 the robot's first steps, its "
            "feet still settling, read as rough ground for 9 s) [D]",
        )
        crest: float = Field(
            0.04,
            ge=0.0,
            description="rad of body pitch (input grade) beyond which a front leg's hanging (nose up) or a "
            "hind leg's (nose down) is the grade's, and single is 0 while it hangs most (0.04 rad = 2.3°, "
            "the slope detectors' release. In 6 parcours runs every one-leg hang was at a crest, none "
            "over a pit: a front leg at +0.065 rad or more, the 4° incline's crest and the 10° slope's "
            "top, or a hind leg at −0.15 at the down slope's; a front foot in the trap's pit tips the "
            "nose down, to −0.07 rad, never up past +0.01) [D]",
        )

    def input_ports(self):
        return (
            In("m", shape=(18,), range=(-1.0, 1.0), doc="motor commands of the previous tick"),
            *(In(leg, doc=f"foot-contact neuron of {leg}: > 0 = on the ground") for leg in LEGS),
            In("grade", default=0.0, unit="rad", doc="body pitch, nose up + (a slow low-pass): the grade"),
        )

    outputs = (
        Out("lost", shape=(6,), range=(0.0, 1.0), doc="per leg R1..L3: share of stance without ground"),
        Out("single", range=(-1.0, 1.0), doc="largest share minus the second: one leg alone without ground"),
        Out("uneven", range=(0.0, 3.0), doc="right against left shares that no rocking explains"),
    )
    states = (
        State("S", 0.0, shape=(6,), doc="windowed share of settled stance"),
        State("L", 0.0, shape=(6,), doc="windowed share of settled stance without contact"),
        State("age", 0.0, shape=(6,), doc="ticks each leg has been told to stand, 0 in swing"),
    )

    def output(self, S, L, age, grade):
        known = S >= self.s_min  # told to stand long enough to say (not the delayed legs' first ticks)
        lost = np.where(known, L / np.maximum(S, self.s_min), 0.0)
        top = np.sort(lost, axis=-1)
        first = np.argmax(lost, axis=-1)  # the leg with the largest share
        grade_lifts = ((grade > self.crest) & FRONT[first]) | ((grade < -self.crest) & HIND[first])
        single = np.where(grade_lifts, 0.0, top[..., -1] - top[..., -2])
        d = np.where(known[..., :3] & known[..., 3:], lost[..., :3] - lost[..., 3:], 0.0)
        if self.rocking:
            # the part of the end pairs' difference a diagonal explains, and how far it exceeds a rocking
            front, hind = d[..., 0], d[..., 2]
            diagonal = np.where(front * hind < 0.0, np.minimum(np.abs(front), np.abs(hind)), 0.0)
            beyond = 2.0 * np.maximum(diagonal - self.rock, 0.0)
            uneven = np.abs(front + hind) + np.abs(d[..., 1]) + beyond
        else:
            uneven = np.sum(np.abs(d), axis=-1)
        return lost, single, uneven

    def update(self, m, R1, R2, R3, L1, L2, L3, S, L, age):
        told = m[..., CTR] <= self.stance + 1e-9
        age = np.where(told, age + 1.0, 0.0)
        settled = (age > self.grace).astype(float)  # time enough for the foot to come down
        off = (np.stack([R1, R2, R3, L1, L2, L3], axis=-1) <= 0.0).astype(float)
        w = self.w_self
        return w * S + (1.0 - w) * settled, w * L + (1.0 - w) * settled * off, age


@register
class MinimalRecurrentController(Block):
    """Minimal recurrent controller: a cross-inhibiting left/right neuron pair (spec §6).

    For an IR obstacle or LDR light sensor pair, AMOS II values [G]::

        y_L(t+1) = tanh(g·x_L(t) + w_self·y_L(t) + w_cross·y_R(t))
        y_R(t+1) = tanh(g·x_R(t) + w_self·y_R(t) + w_cross·y_L(t))

    Self weight > 1 holds a detection (hysteresis); cross inhibition lets the stronger side
    win, so a stimulus a little off-centre still yields one turning direction (only a strong
    stimulus on both sides turns both on). Inputs scaled to [−1, 1] (−1 = nothing sensed);
    outputs > 0 mean "sensed on this side".
    """

    kind = "neuron"

    class Params(BaseModel):
        g: float = Field(4.7, description="input gain")
        w_self: float = Field(2.4, description="self-connection of each neuron")
        w_cross: float = Field(-3.5, description="cross-connection between the two neurons")
        y0: float = Field(-1.0, description="initial activity of both neurons (−1 = nothing sensed)")

    inputs = (
        In("x_L", range=(-1.0, 1.0), doc="left sensor, scaled to [−1, 1]"),
        In("x_R", range=(-1.0, 1.0), doc="right sensor, scaled to [−1, 1]"),
    )
    outputs = (
        Out("y_L", state="y_L", range=(-1.0, 1.0), doc="left detection"),
        Out("y_R", state="y_R", range=(-1.0, 1.0), doc="right detection"),
    )
    states = (State("y_L", init="y0"), State("y_R", init="y0"))

    def update(self, x_L, x_R, y_L, y_R):
        t = self.m.tanh
        return (
            t(self.g * x_L + self.w_self * y_L + self.w_cross * y_R),
            t(self.g * x_R + self.w_self * y_R + self.w_cross * y_L),
        )
