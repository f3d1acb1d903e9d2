"""Sources that replay recorded or synthetic signals into a graph."""

from __future__ import annotations

import zipfile
from pathlib import Path
from typing import Any, cast

import numpy as np
from pydantic import BaseModel, Field, model_validator

from cpgflow.runtime import Block, Out, State, register
from cpgflow.runtime.block import check_size, param_error, shown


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
            arr = _recorded(Path(self.file), cast(str, self.key))
            per_instance = True
        else:
            arr = _samples(self.data)
            per_instance = False
        if arr.ndim == 0 or len(arr) == 0:
            raise param_error(
                "Replay: data needs at least one sample along its first axis",
                "file" if per_instance else "data",
            )
        if per_instance:
            if arr.ndim < 2:
                raise param_error(
                    f"Replay: array '{self.key}' of '{self.file}' has shape {list(arr.shape)}; "
                    "a recording array needs shape (T, batch, ...)",
                    "key",
                )
            self._shape = arr.shape[2:]
            cols = arr.shape[1]
            # the batch is known once a simulator binds it (an instance attribute); a block made
            # for validation only has the class default and takes a recording of any width
            bound = "batch" in vars(self)
            if cols not in (1, self.batch) and bound:
                raise param_error(
                    f"Replay: recording has {cols} instances for a batch of {self.batch}", "file"
                )
            width = self.batch if bound else cols
            arr = np.broadcast_to(arr, (arr.shape[0], width, *self._shape))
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


def _samples(data: Any) -> np.ndarray:
    """``data`` as a float array of shape (T, *shape): numbers only (a bool or a string is not a
    sample), every sample of one shape, finite."""
    try:
        arr = np.asarray(data)
    except ValueError:
        arr = None
    if arr is None or arr.dtype == object:
        odd = next((i for i, x in enumerate(data) if isinstance(x, (str, dict))), None)
        if odd is not None:
            raise param_error(
                f"Replay parameter 'data': sample {odd} is {shown(data[odd])}, not a number or a "
                "list of numbers",
                "data",
            )
        shapes = [np.shape(x) for x in data]
        bad = next((i for i, sh in enumerate(shapes) if sh != shapes[0]), 0)
        raise param_error(
            f"Replay parameter 'data': ragged: sample {bad} has shape {shapes[bad]}, sample 0 has "
            f"{shapes[0]} (every sample needs the same shape)",
            "data",
        )
    if arr.dtype.kind not in "iuf":
        what = {"b": "bools", "U": "strings", "S": "strings"}.get(arr.dtype.kind, arr.dtype.name)
        first = next(iter(arr.flat), None)
        first = first.item() if isinstance(first, np.generic) else first
        raise param_error(
            f"Replay parameter 'data': samples must be numbers, got {what} (first: {shown(first)})", "data"
        )
    arr = arr.astype(float)
    _finite(arr, "parameter 'data'", "data")
    return arr


def _recorded(path: Path, key: str) -> np.ndarray:
    """Array ``key`` of the .npz recording at ``path``, checked before use."""
    try:
        z = np.load(path, allow_pickle=False)
    except OSError as exc:
        raise param_error(f"Replay: cannot read '{path}': {exc.strerror or exc}", "file") from None
    except (ValueError, EOFError, zipfile.BadZipFile):
        # numpy's own words would suggest unpickling the file: not for a file one was sent
        raise param_error(
            f"Replay: '{path}' is not a .npz recording (a zip archive of .npy arrays)", "file"
        ) from None
    if not isinstance(z, np.lib.npyio.NpzFile):
        raise param_error(
            f"Replay: '{path}' is a single .npy array, not a .npz recording of named arrays", "file"
        )
    with z:
        if key not in z.files:
            raise param_error(
                f"Replay: '{path}' has no array '{key}' (it has {', '.join(z.files) or 'none'})", "key"
            )
        try:
            arr = z[key]
        except (ValueError, OSError, EOFError, zipfile.BadZipFile) as exc:
            raise param_error(f"Replay: array '{key}' of '{path}' cannot be read ({exc})", "file") from None
    if arr.dtype.kind not in "iuf":
        raise param_error(f"Replay: array '{key}' of '{path}' holds {arr.dtype} values, not numbers", "key")
    why = check_size(arr.shape[2:], f"array '{key}' of '{path}': a sample of shape")  # () below 2 axes
    if why:
        raise param_error(f"Replay: {why}", "key")
    arr = arr.astype(float)
    _finite(arr, f"array '{key}' of '{path}'", "key")
    return arr


def _finite(arr: np.ndarray, what: str, param: str) -> None:
    if not arr.size:
        return
    bad = np.flatnonzero(~np.isfinite(arr.reshape(len(arr), -1)).all(axis=1))
    if len(bad):
        i = int(bad[0])
        value = arr[i] if arr.ndim == 1 else arr[i].flat[np.flatnonzero(~np.isfinite(arr[i]))[0]]
        raise param_error(
            f"Replay {what}: sample {i} is {shown(float(value))} (samples must be finite)", param
        )
