"""Independent closed-loop runs in parallel processes, one pybullet world each."""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Sequence
from typing import Any

from cpgflow.runtime.progress import Progress


def _indexed(job: tuple[int, Callable[[Any], Any], Any]) -> tuple[int, Any]:
    k, fn, arg = job
    return k, fn(arg)


def run_parallel(
    fn: Callable[[Any], Any], jobs: Sequence[Any], workers: int = 2, label: str = "", progress: bool = False
) -> list[Any]:
    """``fn(job)`` for every job, in ``workers`` spawned processes (each opens its own pybullet
    world) or in this one (``workers`` <= 1); the results in job order, a progress bar over the
    finished jobs. ``fn`` must be a module-level function (it is pickled)."""
    jobs = list(jobs)
    out: list[Any] = [None] * len(jobs)
    bar = Progress(len(jobs), label, enabled=progress)
    try:
        if workers <= 1:
            for k, job in enumerate(jobs):
                out[k] = fn(job)
                bar.update(k + 1)
        else:
            with multiprocessing.get_context("spawn").Pool(workers) as pool:
                tasks = [(k, fn, job) for k, job in enumerate(jobs)]
                for n, (k, result) in enumerate(pool.imap_unordered(_indexed, tasks), 1):
                    out[k] = result
                    bar.update(n)
    finally:
        bar.close()
    return out
