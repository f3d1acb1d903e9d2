"""Period selection: Table 1 of the paper [P] with a configurable priority order [D] (spec §7)."""
from __future__ import annotations

from pydantic import BaseModel, Field, field_validator, model_validator

from cpgflow.runtime import Block, In, Out, State, register

#: Table 1 [P]: stimulus -> target period; 0 = chaos (control off), None = keep the current period.
TABLE_1: dict[str, int | None] = {
    "upside_down": None,     # "any": the reflex holds the posture, the gait in use is kept [D]
    "losing_contact": 0,     # self-untrapping
    "predator": 4,           # tripod escape
    "strong_light": 1,       # resting
    "light": 4,              # tripod, orienting toward the light
    "up_slope": 8,           # fast wave
    "down_slope": 6,         # transition / mixture gait
    "rough": 8,              # fast wave
    "level_floor": 5,        # tetrapod
}
STIMULI = tuple(TABLE_1)
#: the default priority [D], highest first: protect the robot, then escape, then the terrain
PRIORITY = ("upside_down", "losing_contact", "predator", "strong_light", "light",
            "up_slope", "down_slope", "rough", "level_floor")


def _known(names, what: str):
    unknown = [n for n in names if n not in TABLE_1]
    if unknown:
        raise ValueError(f"{what}: unknown stimuli {unknown}; known: {list(STIMULI)}")
    return names


@register
class PeriodSelector(Block):
    """Period selector: p of the highest-priority active stimulus of Table 1 (spec §7).

    Each input is a preprocessed detector signal (a 0/1 flag or a graded value); it is active
    while it exceeds its threshold. Periods: level floor 5, upward slope 8, rough terrain 8,
    losing ground contact 0 (chaos: control off), downward slope 6, light 4, strong light 1,
    predator 4, default 9. Turned upside-down keeps the current period (Table 1 says "any"; the
    reflex holds the posture meanwhile), so the gait resumes unchanged when the robot is
    turned back. Obstacles do not change the period (the orienting unit steers away).

    p is the selector's state (one tick of delay, like a neuron): it changes only on the tick
    after the decision changes, and each change resets the CPG's control.

    ``force`` pins p to one value from tick 0 on, whatever the stimuli (open-loop gait runs,
    ``--set gait.selector.force=5``).
    """

    kind = "neuron"

    class Params(BaseModel):
        periods: dict[str, int | None] = Field(default_factory=dict,
                                               description="overrides of Table 1 (stimulus -> period; 0 = chaos, "
                                               "null = keep the current period)")
        thresholds: dict[str, float] = Field(default_factory=dict,
                                             description="per stimulus: active while the input exceeds it "
                                             "(default 0.5 for every stimulus)")
        priority: list[str] = Field(list(PRIORITY), description="stimuli, highest priority first; a stimulus "
                                    "left out is ignored")
        default_period: int = Field(9, ge=0, description="period without any active stimulus (slow wave)")
        p0: int = Field(9, ge=0, description="period at tick 0")
        force: int | None = Field(None, ge=0, description="if set, p is this period at every tick "
                                  "(0 = chaos), and the stimuli are ignored")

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

    inputs = tuple(In(name, default=0.0, doc=f"detector signal; Table 1 period {p if p is not None else 'kept'}")
                   for name, p in TABLE_1.items())
    outputs = (Out("p", "int64", state="p", doc="target period (0 = chaos, control off)"),)
    states = (State("p", init=lambda b: b.p0 if b.force is None else b.force, dtype="int64"),)

    def configure(self):
        periods = {**TABLE_1, **self.periods}
        thresholds = {name: self.thresholds.get(name, 0.5) for name in STIMULI}
        # lowest priority first: each higher-priority stimulus overrides what is below it
        self._rules = [(STIMULI.index(n), thresholds[n], periods[n]) for n in reversed(self.priority)]

    def update(self, upside_down, losing_contact, predator, strong_light, light, up_slope,
               down_slope, rough, level_floor, p):
        if self.force is not None:
            return p * 0 + self.force  # keeps the batch axis in batched mode
        x = (upside_down, losing_contact, predator, strong_light, light, up_slope, down_slope,
             rough, level_floor)
        decision = self.default_period
        for i, threshold, period in self._rules:
            decision = self.m.where(x[i] > threshold, p if period is None else period, decision)
        return decision
