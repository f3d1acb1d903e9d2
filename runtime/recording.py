"""Recordings: probed port values over time, saved as ``.npz`` with keys ``block.port``.

Every array has shape ``(ticks, batch, *port_shape)``; ``t`` holds the tick indices and, when the
graph declares its tick length ``dt``, ``time`` the seconds.

A :class:`RecordingWriter` writes a recording while the run goes: every few seconds it adds the
ticks recorded since its last flush as a chunk file ``PATH.partial/chunk-NNNNNN.npz`` (written
atomically: a chunk file is whole or absent), and ``close()`` joins the chunks into ``PATH``
atomically and removes the folder. So a run killed at any moment (SIGKILL, a power cut) leaves a
prefix of its recording on disk, at most one flush interval plus one chunk behind; each chunk file
is an ordinary ``.npz`` numpy loads, and ``Recording.load(PATH)`` loads the prefix they hold.
"""

from __future__ import annotations

import io
import shutil
import time
import zipfile
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .errors import RunError
from .files import OutputError, output_error, write_atomic

_META = ("t", "time", "dt")
#: the folder next to PATH that holds the chunks of a recording being written
PARTIAL = ".partial"
_CHUNK = "chunk-{:06d}.npz"


def npz_path(path: str | Path) -> Path:
    """``path`` with the ``.npz`` suffix a recording file gets."""
    path = Path(path)
    if path.suffix == ".npz":
        return path
    return path.with_suffix(path.suffix + ".npz") if path.suffix else path.with_suffix(".npz")


def partial_folder(path: str | Path) -> Path:
    """Where a :class:`RecordingWriter` keeps the chunks of ``path`` until it is closed."""
    p = npz_path(path)
    return p.with_name(p.name + PARTIAL)


class Recording(Mapping[str, np.ndarray]):
    """Probed port values over time. ``complete`` is False for a recording loaded from the
    chunks of a run that never closed its writer (killed): the prefix it got to write."""

    def __init__(
        self, t: np.ndarray, data: dict[str, np.ndarray], dt: float | None = None, complete: bool = True
    ):
        self.t = np.asarray(t, dtype=np.int64)
        self.data = data
        self.dt = dt
        self.complete = complete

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
        """Write an ``.npz`` atomically (a crash never leaves a half-written file); a failure
        is an :class:`OutputError` naming the file."""
        path = npz_path(path)
        write_atomic(path, self.to_bytes())
        return path

    def to_bytes(self) -> bytes:
        """The ``.npz`` file's bytes."""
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
        return buf.getvalue()

    @classmethod
    def load(cls, path: str | Path) -> Recording:
        """Load a recording: the file ``path`` or, when there is none but a
        :class:`RecordingWriter` left its chunk folder ``PATH.partial/`` (the run was killed
        before it closed the writer), the prefix those chunks hold, with ``complete`` False.
        Each chunk is itself an ``.npz`` file of the same format (keys ``block.port``, ``t``,
        ``time``, ``dt``)."""
        p = Path(path)
        if not p.exists():
            folder = partial_folder(p)
            if folder.is_dir():
                return cls._load_partial(folder)
        return cls._load_file(p)

    @classmethod
    def _load_file(cls, path: Path) -> Recording:
        try:
            loaded = np.load(path, allow_pickle=False)
            if not hasattr(loaded, "files"):  # np.load gives a bare array for a .npy file
                raise ValueError("a single array (.npy), not an .npz archive of named arrays")
            with loaded as z:
                data = {k: z[k] for k in z.files if k not in _META}
                t = z["t"] if "t" in z.files else np.arange(len(next(iter(data.values()), [])))
                dt = float(z["dt"]) if "dt" in z.files else None
        except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile) as exc:
            reason = getattr(exc, "strerror", None) or str(exc) or type(exc).__name__
            raise RunError(f"{path}: cannot read recording: {reason}") from None
        return cls(t, data, dt)

    @classmethod
    def _load_partial(cls, folder: Path) -> Recording:
        chunks = sorted(folder.glob("chunk-*.npz"))
        parts: list[Recording] = []
        for c in chunks:
            part = cls._load_file(c)
            if parts and (not part.ticks or part.t[0] != parts[-1].t[-1] + 1):
                break  # not contiguous: the prefix ends here
            parts.append(part)
        if not parts:
            raise RunError(f"{folder}: the run was stopped before it wrote any ticks")
        rec = cls.concat(parts) if any(p.ticks for p in parts) else parts[0]
        rec.complete = False
        return rec

    def __repr__(self) -> str:
        return f"Recording({self.ticks} ticks, {', '.join(self.data)})"


class RecordingWriter:
    """Writes a recording to ``path`` while a run goes (``Simulator.run(..., sink=writer)``).

    ``write()`` takes each chunk's recording; every ``flush_seconds`` of wall time (and at the
    first chunk) the ticks received since the last flush go to disk as one chunk file in
    ``PATH.partial/``, so the prefix on disk is at most one flush interval and one chunk behind.
    ``close()`` joins the chunks into ``path`` (the ``.npz`` format of :meth:`Recording.save`)
    atomically and removes the folder. Opening the writer removes what a previous run left at
    ``path`` (its file, its chunk folder), so a stale recording never passes for this one's.
    A failure to write (an unwritable folder, a full disk) is an :class:`OutputError` at once,
    naming the file; the chunks written before it are kept.
    """

    def __init__(self, path: str | Path, flush_seconds: float = 5.0):
        self.path = npz_path(path)
        self.folder = partial_folder(self.path)
        self.flush_seconds = float(flush_seconds)
        self._buffer: list[Recording] = []
        self._template: Recording | None = None
        self._chunks = 0
        self._ticks_on_disk = 0
        self._last_flush = time.monotonic()
        self.closed = False
        try:
            if self.folder.exists():
                shutil.rmtree(self.folder)
            self.path.unlink(missing_ok=True)
            self.folder.mkdir(parents=True)
        except OSError as exc:
            raise output_error(exc.filename or self.folder, exc) from None

    def write(self, rec: Recording) -> None:
        """Take the next ticks of the recording; flush when the interval has passed."""
        if self.closed:
            raise RunError(f"recording writer of '{self.path}' is closed")
        if self._template is None:
            self._template = rec
        if rec.ticks:
            self._buffer.append(rec)
        if self._buffer and (self._chunks == 0 or time.monotonic() - self._last_flush >= self.flush_seconds):
            self.flush()

    def flush(self) -> None:
        """Write the ticks received since the last flush as one chunk file."""
        self._last_flush = time.monotonic()
        if not self._buffer:
            return
        rec = Recording.concat(self._buffer)
        target = self.folder / _CHUNK.format(self._chunks)
        try:
            write_atomic(target, rec.to_bytes())
        except OutputError as exc:
            raise OutputError(f"{exc.message}; {self._kept()}", target, exc.errno) from None
        self._buffer.clear()
        self._chunks += 1
        self._ticks_on_disk += rec.ticks

    def _kept(self) -> str:
        if not self._ticks_on_disk:
            return "no ticks were written before"
        return (
            f"the {self._ticks_on_disk} ticks written before are kept in '{self.folder}' "
            f"(Recording.load('{self.path}') reads them)"
        )

    def close(self) -> Path:
        """Join the chunks into ``path`` atomically and remove the chunk folder; the path."""
        if self.closed:
            return self.path
        self.flush()
        parts = [Recording._load_file(c) for c in sorted(self.folder.glob("chunk-*.npz"))]
        if parts:  # each holds ticks: a flush writes none of a buffer of no ticks
            rec = Recording.concat(parts)
        else:
            rec = self._template if self._template is not None else Recording(np.zeros(0, np.int64), {})
        try:
            write_atomic(self.path, rec.to_bytes())
        except OutputError as exc:
            raise OutputError(f"{exc.message}; {self._kept()}", self.path, exc.errno) from None
        shutil.rmtree(self.folder, ignore_errors=True)
        self.closed = True
        return self.path

    def __enter__(self) -> RecordingWriter:
        return self

    def __exit__(self, kind: Any, exc: Any, tb: Any) -> None:
        if kind is None:
            self.close()
            return
        try:  # after an error: keep what was recorded, in one file if the disk allows
            self.close()
        except (OutputError, RunError):
            pass

    def __repr__(self) -> str:
        return f"RecordingWriter({str(self.path)!r}, {self._ticks_on_disk} ticks on disk)"
