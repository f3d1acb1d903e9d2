"""A scenario and its run: :class:`Scenario` (registered with :func:`scenario`), the :class:`Run`
its judge reads, and the :class:`Check` values the judge returns."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from cpgflow.blocks.selector import THRESHOLD
from cpgflow.runtime import Recording
from cpgflow.runtime.errors import CpgflowError

from .paths import PERIOD, POSE, flag_key


@dataclass(frozen=True)
class Check:
    """One measured value against its threshold."""

    name: str
    value: float
    op: str  # ">=", "<=", ">", "<"
    threshold: float

    @property
    def passed(self) -> bool:
        v, t = self.value, self.threshold
        if v is None or (isinstance(v, float) and math.isnan(v)):
            return False
        return bool({">=": v >= t, "<=": v <= t, ">": v > t, "<": v < t}[self.op])

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "value": rounded(self.value),
            "op": self.op,
            "threshold": self.threshold,
            "passed": self.passed,
        }


def rounded(v) -> float | None:
    """A measured value for a verdict: 4 decimals, None for none or nan."""
    if v is None:
        return None
    v = float(v)
    return None if math.isnan(v) else round(v, 4)


@dataclass(frozen=True)
class Event:
    """A scripted event the world format cannot express: ``action(robot)`` at ``time`` s."""

    time: float
    action: Callable[[Any], None]
    doc: str = ""


@dataclass(frozen=True)
class Scenario:
    name: str
    row: str  # the Table 1 row it reproduces
    world: str  # a shipped world (robots/worlds/scenario_*.yaml)
    seconds: float  # simulated
    judge: Callable[[Run], list[Check]]
    expect: str  # Table 1: period and behaviour
    events: tuple[Event, ...] = ()
    watch_obstacles: bool = False
    doc: str = ""


SCENARIOS: dict[str, Scenario] = {}


def scenario(name: str, row: str, world: str, seconds: float, expect: str, **kw):
    """Decorator: register a judge ``judge(run) -> [Check, ...]`` as a scenario."""

    def deco(judge: Callable[[Run], list[Check]]):
        SCENARIOS[name] = Scenario(
            name, row, world, seconds, judge, expect, doc=(judge.__doc__ or "").strip(), **kw
        )
        return judge

    return deco


def get(name: str) -> Scenario:
    if name not in SCENARIOS:
        raise CpgflowError(f"no scenario '{name}' (scenarios: {', '.join(SCENARIOS)})")
    return SCENARIOS[name]


@dataclass
class Run:
    """A scenario's recording and what was watched besides it."""

    scenario: Scenario
    seed: int
    rec: Recording
    world: Any
    #: per tick: True while any part of the robot touches an obstacle; the closest distance, m
    touching: np.ndarray | None = None
    clearance: np.ndarray | None = None
    #: the 18 commands the upside-down reflex holds (its posture parameter, for every leg)
    posture: np.ndarray | None = None
    wall_s: float = 0.0
    #: the robot's pose every tick (robots/render.py's Poses): what ``--video`` draws
    poses: Any = None

    @property
    def dt(self) -> float:
        return self.rec.dt

    @property
    def p(self) -> np.ndarray:
        return self.rec[PERIOD][:, 0]

    @property
    def pose(self) -> np.ndarray:
        return self.rec[POSE][:, 0]

    def flag(self, name: str) -> np.ndarray:
        """Whether the detector of Table 1's stimulus ``name`` is on, per tick."""
        return self.rec[flag_key(name)][:, 0] > THRESHOLD

    def k(self, seconds: float) -> int:
        """The tick at ``seconds`` (clipped to the run)."""
        return int(np.clip(round(seconds / self.dt), 0, self.rec.ticks - 1))


def share(condition: np.ndarray, where: np.ndarray | None = None) -> float:
    """Fraction of the ticks ``where`` (all if None) at which ``condition`` holds (nan if none)."""
    c = condition if where is None else condition[where]
    return float(c.mean()) if len(c) else float("nan")
