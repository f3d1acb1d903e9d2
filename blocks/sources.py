"""Sources that replay recorded or synthetic signals into a graph."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pydantic import BaseModel, Field, model_validator

from cpgflow.runtime import Block, Out, State, register
from cpgflow.runtime.errors import ParameterError


@register
class Replay(Block):
    """y(t) = data[t]: replays an array (``data``) or one key of a ``.npz`` recording.

    Data of shape ``(T, *shape)`` feed every instance; a recording's ``(T, B, *shape)`` arrays feed
    instance i from column i (or column 0 to all when B = 1). After the end it holds the last value
    (``after_end: hold``), repeats (``cycle``) or outputs zeros (``zero``).
    """

    kind = "source"

    class Params(BaseModel):
        data: list | None = Field(None, description="the samples, first axis = time")
        file: str | None = Field(None, description="a .npz recording to read instead of data")
        key: str | None = Field(None, description="which array of the file ('block.port')")
        after_end: str = Field("hold", pattern="^(hold|cycle|zero)$", description="hold | cycle | zero")

        @model_validator(mode="after")
        def _one_source(self):
            if (self.data is None) == (self.file is None):
                raise ValueError("give exactly one of 'data' or 'file'")
            if self.file is not None and self.key is None:
                raise ValueError("'file' needs 'key', the recorded array to replay")
            return self

    states = (State("k", init=0, dtype="int64", doc="samples played so far"),)

    def configure(self):
        if self.file is not None:
            path = Path(self.file)
            try:
                with np.load(path) as z:
                    if self.key not in z.files:
                        raise ParameterError(
                            f"Replay: '{path}' has no array '{self.key}' (it has {', '.join(z.files)})"
                        )
                    arr = np.asarray(z[self.key], dtype=float)
            except OSError as exc:
                raise ParameterError(f"Replay: cannot read '{path}': {exc}") from None
            per_instance = True
        else:
            arr = np.asarray(self.data, dtype=float)
            per_instance = False
        if arr.ndim == 0 or len(arr) == 0:
            raise ParameterError("Replay: data needs at least one sample along its first axis")
        if per_instance:
            if arr.ndim < 2:
                raise ParameterError("Replay: a recording array needs shape (T, batch, ...)")
            self._shape = arr.shape[2:]
            cols = arr.shape[1]
            if cols not in (1, self.batch):
                raise ParameterError(f"Replay: recording has {cols} instances for a batch of {self.batch}")
            arr = np.broadcast_to(arr, (arr.shape[0], self.batch, *self._shape))
        else:
            self._shape = arr.shape[1:]
            arr = np.broadcast_to(arr[:, None], (arr.shape[0], self.batch, *self._shape))
        if self.after_end == "zero":
            arr = np.concatenate([arr, np.zeros((1, *arr.shape[1:]))])
        self._n = len(arr) - (1 if self.after_end == "zero" else 0)
        self._table = np.ascontiguousarray(arr)
        self._rows = arr[:, 0].tolist() if not self._shape else None

    def output_ports(self):
        return (Out("y", shape=self._shape, doc="the replayed sample"),)

    def _index(self, k):
        if self.after_end == "cycle":
            return k % self._n
        return min(k, self._n - 1) if self.after_end == "hold" else min(k, self._n)

    def output(self, k):
        if self.m.name == "single":
            i = self._index(k)
            return self._rows[i] if self._rows is not None else self._table[i, 0]
        # every instance plays the same sample index
        return self._table[self._index(int(k[0]))]

    def update(self, k):
        return k + 1
