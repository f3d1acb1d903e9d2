"""A dependency-free progress bar on stderr; ``enabled=False`` (the CLI's ``--quiet``) silences it."""

from __future__ import annotations

import sys
import time


class Progress:
    def __init__(
        self,
        total: int,
        label: str = "",
        enabled: bool = True,
        stream=None,
        seconds_per_step: float | None = None,
    ):
        """``seconds_per_step`` (a graph's ``dt``) shows simulated seconds instead of steps."""
        self.total, self.label = max(int(total), 1), label
        self.dt = seconds_per_step
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.start = time.perf_counter()
        self._last = -1.0

    def update(self, done: int) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if done < self.total and now - self._last < 0.1:
            return
        self._last = now
        frac = min(done / self.total, 1.0)
        elapsed = now - self.start
        eta = elapsed / frac - elapsed if frac > 0 else 0.0
        bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
        count = (
            f"{done * self.dt:.1f}/{self.total * self.dt:.1f} s simulated"
            if self.dt
            else f"{done}/{self.total}"
        )
        self.stream.write(
            f"\r{self.label} [{bar}] {100 * frac:5.1f}%  {count}  {elapsed:6.1f}s elapsed, {eta:6.1f}s left "
        )
        self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()
            self.enabled = False

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.start
