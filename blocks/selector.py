"""Period selection: Table 1 of the paper [P] with a configurable priority order [D] (spec §7).

The one place Table 1, its priority and the selector's thresholds are written: PeriodSelector
takes them as its defaults (graphs/gait_selection.yaml sets none of them), and a reader of a
recording classifies behaviour with :func:`period_for` instead of restating them.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from pydantic import BaseModel, Field, field_validator, model_validator

from cpgflow.runtime import Block, In, Out, State, register

#: Table 1 [P]: stimulus -> target period; 0 = chaos (control off), None = keep the current period.
TABLE_1: dict[str, int | None] = {
    "upside_down": None,  # "any": the reflex holds the posture, the gait in use is kept [D]
    "losing_contact": 0,  # self-untrapping
    "predator": 4,  # tripod escape
    "strong_light": 1,  # resting
    "light": 4,  # tripod, orienting toward the light
    "up_slope": 8,  # fast wave
    "down_slope": 6,  # transition / mixture gait
    "rough": 8,  # fast wave
    "level_floor": 5,  # tetrapod
}
STIMULI = tuple(TABLE_1)
#: Table 1 [P]: the period without any specific input, the slow wave gait
DEFAULT_PERIOD = 9
#: PeriodSelector's default priority [D], highest first: protect the robot, then escape, then
#: the light, then the terrain. Rough ground ranks above the downward slope (spec §7 suggests it
#: below): a foot in a hole tips the body 7-9° nose down for a second, and a downward-slope
#: detection there switched the fast wave off on rough ground; on a real slope the feet find the
#: ground again within seconds of its crest, rough clears and the transition gait follows.
PRIORITY = (
    "upside_down",
    "losing_contact",
    "predator",
    "strong_light",
    "light",
    "up_slope",
    "rough",
    "down_slope",
    "level_floor",
)
#: a stimulus is active while its detector signal exceeds this [D] (the detectors are 0/1 flags)
THRESHOLD = 0.5


def period_for(active: Mapping[str, bool]) -> int | None:
    """The period PeriodSelector (with its defaults) chooses while the stimuli ``active`` maps to
    True are sensed: the Table 1 period of the highest-priority one, DEFAULT_PERIOD if none is,
    None if that one keeps the current period (upside-down)."""
    _known(active, "period_for")
    return next((TABLE_1[name] for name in PRIORITY if active.get(name, False)), DEFAULT_PERIOD)


def _known(names: Iterable[str], what: str) -> None:
    unknown = [n for n in names if n not in TABLE_1]
    if unknown:
        raise ValueError(f"{what}: unknown stimuli {unknown}; known: {list(STIMULI)}")


@register
class PeriodSelector(Block):
    """Period selector: p of the highest-priority active stimulus of Table 1 (spec §7).

    Each input is a preprocessed detector signal (a 0/1 flag or a graded value); it is active
    while it exceeds its threshold. By default p is the :data:`TABLE_1` period of the active
    stimulus first in :data:`PRIORITY`, :data:`DEFAULT_PERIOD` without any (as
    :func:`period_for` computes it). Turned upside-down keeps the current period (Table 1 says
    "any"; the reflex holds the posture meanwhile), so the gait resumes unchanged when the robot
    is turned back. Obstacles do not change the period (the orienting unit steers away).

    p is the selector's state (one tick of delay, like a neuron): it changes only on the tick
    after the decision changes, and each change resets the CPG's control.

    ``force`` pins p to one value from tick 0 on, whatever the stimuli (open-loop gait runs,
    ``--set gait.selector.force=5``).
    """

    kind = "neuron"

    class Params(BaseModel):
        periods: dict[str, int | None] = Field(
            default_factory=dict,
            description="overrides of Table 1 (stimulus -> period; "
            "0 = chaos, null = keep the current period)",
        )
        thresholds: dict[str, float] = Field(
            default_factory=dict,
            description="per stimulus: active while the input exceeds it "
            f"(default {THRESHOLD} for every stimulus)",
        )
        priority: list[str] = Field(
            list(PRIORITY), description="stimuli, highest priority first; a stimulus left out is ignored"
        )
        default_period: int = Field(
            DEFAULT_PERIOD, ge=0, description="period without any active stimulus (slow wave)"
        )
        p0: int = Field(
            DEFAULT_PERIOD, ge=0, description="period at tick 0 (the default gait until the first decision)"
        )
        force: int | None = Field(
            None,
            ge=0,
            description="if set, p is this period at every tick (0 = chaos), and the stimuli are ignored",
        )

        @field_validator("periods", "thresholds")
        @classmethod
        def _keys(cls, v, info):
            _known(v, info.field_name)
            return v

        @model_validator(mode="after")
        def _priority(self):
            _known(self.priority, "priority")
            if len(set(self.priority)) != len(self.priority):
                raise ValueError(f"priority lists a stimulus twice: {self.priority}")
            bad = {k: p for k, p in self.periods.items() if p is not None and p < 0}
            if bad:
                raise ValueError(f"periods must be >= 0 (0 = chaos) or null, got {bad}")
            return self

    inputs = tuple(
        In(name, default=0.0, doc="detector signal; Table 1 period " + ("kept" if p is None else str(p)))
        for name, p in TABLE_1.items()
    )
    outputs = (Out("p", "int64", state="p", doc="target period (0 = chaos, control off)"),)
    states = (State("p", init=lambda b: b.p0 if b.force is None else b.force, dtype="int64"),)

    def configure(self):
        periods = {**TABLE_1, **self.periods}
        thresholds = {name: self.thresholds.get(name, THRESHOLD) for name in STIMULI}
        # lowest priority first: each higher-priority stimulus overrides what is below it
        self._rules = [(STIMULI.index(n), thresholds[n], periods[n]) for n in reversed(self.priority)]

    def update(
        self,
        upside_down,
        losing_contact,
        predator,
        strong_light,
        light,
        up_slope,
        down_slope,
        rough,
        level_floor,
        p,
    ):
        if self.force is not None:
            return p * 0 + self.force  # keeps the batch axis in batched mode
        x = (
            upside_down,
            losing_contact,
            predator,
            strong_light,
            light,
            up_slope,
            down_slope,
            rough,
            level_floor,
        )
        decision = self.default_period
        for i, threshold, period in self._rules:
            decision = self.m.where(x[i] > threshold, p if period is None else period, decision)
        return decision
