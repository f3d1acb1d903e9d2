"""Recordings: probed port values over time, saved as ``.npz`` with keys ``block.port``.

Every array has shape ``(ticks, batch, *port_shape)``; ``t`` holds the tick indices and, when the
graph declares its tick length ``dt``, ``time`` the seconds.
"""

from __future__ import annotations

import io
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .errors import RunError
from .files import write_atomic

_META = ("t", "time", "dt")


class Recording(Mapping[str, np.ndarray]):
    def __init__(self, t: np.ndarray, data: dict[str, np.ndarray], dt: float | None = None):
        self.t = np.asarray(t, dtype=np.int64)
        self.data = data
        self.dt = dt

    def __getitem__(self, key: str) -> np.ndarray:
        try:
            return self.data[key]
        except KeyError:
            raise KeyError(
                f"'{key}' was not recorded; recorded: {', '.join(self.data) or 'nothing'}"
            ) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self.data)

    def __len__(self) -> int:
        return len(self.data)

    @property
    def time(self) -> np.ndarray:
        return self.t * (self.dt if self.dt is not None else 1.0)

    @property
    def ticks(self) -> int:
        return len(self.t)

    def instance(self, i: int) -> dict[str, np.ndarray]:
        """The arrays of batch instance ``i`` (shape ``(ticks, *port_shape)``)."""
        return {k: v[:, i] for k, v in self.data.items()}

    @classmethod
    def concat(cls, parts: list[Recording]) -> Recording:
        parts = [p for p in parts if p.ticks]
        if not parts:
            return cls(np.zeros(0, np.int64), {})
        keys = parts[0].data.keys()
        return cls(
            np.concatenate([p.t for p in parts]),
            {k: np.concatenate([p.data[k] for p in parts]) for k in keys},
            parts[0].dt,
        )

    def save(self, path: str | Path) -> Path:
        """Write an ``.npz`` atomically (a crash never leaves a half-written file)."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(path.suffix + ".npz") if path.suffix else path.with_suffix(".npz")
        buf = io.BytesIO()
        extra: dict[str, Any] = {"t": self.t}
        if self.dt is not None:
            extra["time"] = self.time
            extra["dt"] = np.float64(self.dt)
        clash = set(self.data) & set(extra)
        if clash:
            raise RunError(f"recording keys {sorted(clash)} clash with the time vector names")
        arrays: dict[str, Any] = {**extra, **self.data}
        np.savez_compressed(buf, **arrays)
        write_atomic(path, buf.getvalue())
        return path

    @classmethod
    def load(cls, path: str | Path) -> Recording:
        try:
            with np.load(path) as z:
                data = {k: z[k] for k in z.files if k not in _META}
                t = z["t"] if "t" in z.files else np.arange(len(next(iter(data.values()), [])))
                dt = float(z["dt"]) if "dt" in z.files else None
        except (OSError, ValueError) as exc:
            raise RunError(f"{path}: cannot read recording: {exc}") from None
        return cls(t, data, dt)

    def __repr__(self) -> str:
        return f"Recording({self.ticks} ticks, {', '.join(self.data)})"
