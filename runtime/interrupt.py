"""Stopping a run cleanly on Ctrl-C or SIGTERM.

:class:`StopOnSignal` installs handlers for SIGINT and SIGTERM that only set a flag; a run passes
it as ``sim.run(..., stop=flag)``, finishes the chunk it is in, and the command writes what ran
(its summary says ``interrupted``) and exits with 128 + the signal (130 for Ctrl-C, 143 for
SIGTERM). A second signal while it finishes raises :class:`KeyboardInterrupt` at once: the user
who presses Ctrl-C twice wants out now.
"""

from __future__ import annotations

import signal
import threading
from types import FrameType
from typing import Any

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopOnSignal:
    """A context manager; ``flag()`` is True once SIGINT or SIGTERM arrived, ``signum`` says which."""

    def __init__(self) -> None:
        self.signum: int | None = None
        self._old: dict[int, Any] = {}

    def __call__(self) -> bool:
        return self.signum is not None

    @property
    def exit_code(self) -> int:
        """128 + the signal, as a shell reports a process a signal ended."""
        return 128 + (self.signum or 0)

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name if self.signum else ""

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.signum is not None:
            raise KeyboardInterrupt  # the second one: stop now, mid-chunk
        self.signum = signum

    def __enter__(self) -> StopOnSignal:
        if threading.current_thread() is threading.main_thread():  # handlers live in the main thread
            for s in SIGNALS:
                if signal.getsignal(s) is signal.SIG_IGN:
                    continue  # a shell started us in the background, ignoring it: keep it so
                self._old[s] = signal.signal(s, self._handle)
        return self

    def __exit__(self, *exc: Any) -> None:
        for s, old in self._old.items():
            signal.signal(s, old)
        self._old.clear()
