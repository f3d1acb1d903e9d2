"""Writing files so that nothing is lost: every file cpgflow writes goes through here.

A crash, a full disk or Ctrl-C in the middle of a write leaves either the old file or the new
one, never half of each.
"""

from __future__ import annotations

import csv
import io
import os
import tempfile
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from .errors import RunError


class OutputError(RunError, OSError):
    """A file cannot be written (an unwritable folder, a full disk): names the file and what was
    kept. Also an ``OSError``, with the ``errno`` of the failure."""

    def __init__(self, message: str, path: str | os.PathLike | None = None, errno: int | None = None):
        super().__init__(message)
        self.errno, self.filename = errno, None if path is None else str(path)


def output_error(path: str | os.PathLike, exc: OSError, kept: str = "") -> OutputError:
    """The OutputError of a failed write of ``path``; ``kept`` says what is left."""
    reason = exc.strerror or str(exc)
    return OutputError(f"cannot write '{path}': {reason}" + (f"; {kept}" if kept else ""), path, exc.errno)


def write_atomic(path: str | os.PathLike, data: bytes | str) -> None:
    """Write ``data`` to ``path`` so that a crash leaves either the old file or the new one.
    A failure (an unwritable folder, a full disk) is an :class:`OutputError` naming ``path``;
    the old file, if any, is left as it was."""
    path = Path(path)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    try:
        _write_atomic(path, raw)
    except OutputError:
        raise
    except OSError as exc:
        raise output_error(path, exc) from None


def _write_atomic(path: Path, raw: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
            fh.flush()
            os.fsync(fh.fileno())
        # mkstemp creates 0600; give the file the mode a plain open() would have
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def write_csv(path: str | os.PathLike, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> None:
    """A CSV table with a header row, written atomically."""
    buf = io.StringIO(newline="")
    w = csv.writer(buf)
    w.writerow(header)
    w.writerows(rows)
    write_atomic(path, buf.getvalue())
