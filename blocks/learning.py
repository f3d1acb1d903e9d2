"""Learning the sensor -> period map (spec §8, paper Methods "Learning" [P]): a summation neuron
with plastic synapses, a fixed monotone map v -> p, and the thresholded current error that
drives a modified Widrow-Hoff rule. Learned weights are state (they checkpoint with the
simulator) and persist in a small YAML file::

    weights: {IM: 0.8131, GR: -0.0042}
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any, cast

import numpy as np
from pydantic import BaseModel, Field, field_validator, model_validator

from cpgflow.runtime import Block, In, Out, State, register
from cpgflow.runtime.block import MAX_ELEMENTS, MAX_PORTS, param_error, shown
from cpgflow.runtime.errors import ParameterError
from cpgflow.runtime.files import write_atomic
from cpgflow.runtime.yamlio import dump_yaml, load_yaml

from .motor import ring_slot


@register
class CurrentError(Block):
    """Current error e = ⟨I_a − I_d⟩_Θ of the learning neuron (spec §8).

    The mean of actual minus default motor current over the last ``window`` ticks, set to 0
    when |e| < Θ. Until the window has filled, the mean is over the ticks seen so far. One
    tick of delay, like a neuron.
    """

    kind = "neuron"

    class Params(BaseModel):
        I_d: float = Field(
            description="default current: the mean total motor current of the tripod gait "
            "on flat terrain, measured on the robot model (no default: measure it)"
        )
        window: int = Field(
            540,
            ge=1,
            le=MAX_ELEMENTS,
            description="averaging window in ticks: 20 s [P] = 540 ticks at dt = 0.037 s",
        )
        theta: float = Field(0.01, ge=0.0, description="dead zone Θ: |e| below it counts as no error [P]")

    inputs = (In("I", doc="actual total motor current I_a"),)
    outputs = (Out("e", state="e", doc="thresholded mean current error"),)

    def state_vars(self):
        return (
            State("e"),
            State("excess", shape=(self.window,), doc="I_a − I_d of the last `window` ticks"),
            State("k", 0, "int64", doc="write position in `excess`"),
            State("seen", 0, "int64", doc="samples in the window so far (at most `window`)"),
        )

    def update(self, I, excess, k, seen):  # noqa: E741  (the paper's name of the current sensor)
        excess[..., ring_slot(k)] = I - self.I_d
        seen = self.m.minimum(seen + 1, self.window)
        mean = self.m.sum(excess) / seen
        e = self.m.where(self.m.abs(mean) < self.theta, 0.0, mean)
        return e, excess, (k + 1) % self.window, seen


_RESERVED_INPUTS = {"e", "w", "v", "p"}


@register
class LearningNeuron(Block):
    """Learning neuron: v = Σ ω_k s_k selects p through a fixed map; ω learns from the error.

    Spec §8::

        v = Σ_k ω_k·s_k
        p = periods[j] for thresholds[j−1] ≤ v < thresholds[j]     (a fixed monotone map)
        ω_i ← ω_i + α·e·s_i                                         (modified Widrow-Hoff)

    One input port per sensor, named by ``sensors``, plus the error ``e`` (a CurrentError).
    Learning stops by itself where e = 0, i.e. at the level of v that selects the zero-error
    gait; a weight whose sensor is uncorrelated with the error only random-walks near 0.
    v and p are states (one tick of delay): v(t+1) and ω(t+1) are computed from ω(t), s(t), e(t).
    Initial weights: ``w0``, overridden per sensor by ``weights_file`` (see ``save_weights``).
    """

    kind = "neuron"

    class Params(BaseModel):
        sensors: list[str] = Field(
            min_length=1, max_length=MAX_PORTS - 1, description="names of the sensor inputs (e.g. [IM, GR])"
        )
        alpha: float = Field(0.001, ge=0.0, description="learning rate α ≪ 1 (per tick)")
        thresholds: list[float] = Field(
            [0.2, 0.4, 0.6, 0.8],
            description="increasing levels of v at which the next period is selected [D]",
        )
        periods: list[int] = Field(
            [4, 5, 6, 8, 9],
            description="the period below the first threshold, "
            "then one above each threshold (one more than thresholds); default "
            "the walking gaits [P], fastest first [D]",
        )
        w0: list[float] | None = Field(None, description="initial weights, one per sensor (default 0)")
        weights_file: str | None = Field(
            None,
            description="YAML weight file to start from (relative to the "
            "working directory); sensors it does not name start from w0",
        )
        learn: bool = Field(True, description="false freezes the weights (replay a learned map)")
        eligibility: int = Field(
            0,
            ge=0,
            le=MAX_ELEMENTS,
            description="0: the paper's rule dω_i = α·e·s_i. N > 0: a weight "
            "learns from its sensor's minimum over the last N ticks instead, so that an "
            "averaged error is credited only to a sensor that was on throughout the "
            "average (set N to the error's window) [D]",
        )

        @field_validator("sensors")
        @classmethod
        def _names(cls, v):
            for name in v:
                if not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", name) or name in _RESERVED_INPUTS:
                    raise ValueError(
                        f"sensor name {name!r} must be an identifier other than {sorted(_RESERVED_INPUTS)}"
                    )
            if len(set(v)) != len(v):
                raise ValueError(f"sensors lists a name twice: {v}")
            return v

        @model_validator(mode="after")
        def _map(self):
            if len(self.periods) != len(self.thresholds) + 1:
                raise ValueError(
                    f"{len(self.thresholds)} thresholds need {len(self.thresholds) + 1} "
                    f"periods, got {len(self.periods)}"
                )
            if any(b <= a for a, b in zip(self.thresholds, self.thresholds[1:])):
                raise ValueError(f"thresholds must increase: {self.thresholds}")
            if self.w0 is not None and len(self.w0) != len(self.sensors):
                raise ValueError(f"w0 has {len(self.w0)} weights for {len(self.sensors)} sensors")
            return self

    def configure(self):
        # pydantic has made thresholds and w0 floats; int64 periods also where numpy's int is 32-bit
        self._thresholds = np.asarray(self.thresholds)
        self._periods = np.asarray(self.periods, dtype=np.int64)
        w = np.zeros(len(self.sensors)) if self.w0 is None else np.asarray(self.w0)
        if self.weights_file is not None:
            stored = load_weights(self.weights_file)
            unknown = sorted(set(stored) - set(self.sensors))
            if unknown:
                raise param_error(
                    f"LearningNeuron: weight file '{self.weights_file}' has weights for "
                    f"{unknown}, which are not among sensors {self.sensors}",
                    "weights_file",
                )
            w = np.array([stored.get(name, w[i]) for i, name in enumerate(self.sensors)])
        self._w_init = w

    def input_ports(self):
        return tuple(In(name, doc=f"preprocessed sensor {name}") for name in self.sensors) + (
            In("e", doc="current error (CurrentError.e)"),
        )

    def output_ports(self):
        n = len(self.sensors)
        return (
            Out("v", state="v", doc="learning neuron activity Σ ω_k s_k"),
            Out("p", "int64", state="p", doc="selected period"),
            Out("w", shape=(n,), state="w", doc=f"synaptic weights ω of {', '.join(self.sensors)}"),
        )

    def state_vars(self):
        n = len(self.sensors)
        return (
            State("v"),
            State("p", lambda b: b.period(0.0), "int64"),
            State("w", lambda b: b._w_init, shape=(n,)),
            State(
                "recent",
                shape=(max(self.eligibility, 1), n),
                doc="the sensors of the last `eligibility` ticks (unused when it is 0)",
            ),
            State("k", 0, "int64", doc="write position in `recent`"),
        )

    def period(self, v):
        """The fixed monotone map v -> p."""
        return self._periods[np.searchsorted(self._thresholds, v, side="right")]

    def update(self, e, w, recent, k, *s):
        s = self.m.stack(s)
        v = self.m.sum(w * s)
        if self.learn:
            eligible = s
            if self.eligibility:
                recent[..., ring_slot(k), :] = s
                k = (k + 1) % self.eligibility
                eligible = np.min(recent, axis=-2)
            w = w + self.alpha * self.m.asarray(e)[..., None] * eligible
        return v, self.period(v), w, recent, k


def save_weights(path: str | Path, sim: Any, block: str, instance: int = 0) -> Path:
    """Write the weights of LearningNeuron ``block`` (batch instance ``instance``) of simulator
    ``sim`` to a YAML file, atomically; ``weights_file`` loads it."""
    lrn = sim.blocks[block]
    if not isinstance(lrn, LearningNeuron):
        raise TypeError(f"block '{block}' is a {lrn.type_name}, not a LearningNeuron")
    w = sim.state[block]["w"][instance]
    path = Path(path)
    sensors = cast(LearningNeuron.Params, lrn.params).sensors
    write_atomic(path, dump_yaml({"weights": {n: float(x) for n, x in zip(sensors, w)}}))
    return path


def load_weights(path: str | Path) -> dict[str, float]:
    """The sensor -> weight mapping of a weight file written by ``save_weights``."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise param_error(f"cannot read weight file '{path}': {exc.strerror}", "weights_file") from None
    except UnicodeDecodeError as exc:
        raise param_error(
            f"weight file '{path}' is not a YAML text file (byte {exc.start} is not UTF-8)", "weights_file"
        ) from None
    data, pos = load_yaml(text, str(path))
    weights = data.get("weights") if isinstance(data, dict) else None
    if not isinstance(weights, dict):
        raise ParameterError(
            f"weight file '{path}' must hold 'weights: {{sensor: number, ...}}'", pos.at(("weights",))
        )
    for name, v in weights.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ParameterError(
                f"weight of '{name}' must be a finite number, got {shown(v)}", pos.at(("weights", name))
            )
    return {str(k): float(v) for k, v in weights.items()}
