"""Experiments reproducing the paper's results, run as ``cpgflow experiment NAME --out DIR``.

Each experiment module registers itself in :data:`REGISTRY` with :func:`experiment`: a function
that adds its command-line options to an argparse parser, and a function ``run(args) -> int``.

An experiment registered with ``results=True`` belongs on the results page: ``cpgflow experiment
results --out docs`` (``experiments/results.py``) runs it with its default options into
``docs/results/NAME/`` and includes the ``summary.md`` it writes there (a table and its figures,
image paths relative to that folder).
"""
from __future__ import annotations

import argparse
import importlib
import multiprocessing
from dataclasses import dataclass
from typing import Any, Callable, Sequence

MODULES = ("fig2", "closed_loop", "untrapping", "learning", "scenarios", "parcours", "results")


@dataclass(frozen=True)
class Experiment:
    name: str
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]
    results: bool = False


REGISTRY: dict[str, Experiment] = {}


def experiment(name: str, help: str, add_arguments: Callable[[argparse.ArgumentParser], None],
               results: bool = False):
    """Decorator registering ``run(args) -> int`` as experiment ``name``; ``results=True`` puts its
    ``summary.md`` on the results page."""
    def deco(run: Callable[[argparse.Namespace], int]):
        REGISTRY[name] = Experiment(name, help, add_arguments, run, results)
        return run
    return deco


def load_all() -> dict[str, Experiment]:
    for mod in MODULES:
        try:
            importlib.import_module(f"{__name__}.{mod}")
        except ModuleNotFoundError as exc:
            if exc.name != f"{__name__}.{mod}":
                raise
    return REGISTRY


def _indexed(job: tuple[int, Callable[[Any], Any], Any]) -> tuple[int, Any]:
    k, fn, arg = job
    return k, fn(arg)


def run_parallel(fn: Callable[[Any], Any], jobs: Sequence[Any], workers: int = 2, label: str = "",
                 progress: bool = False) -> list[Any]:
    """``fn(job)`` for every job, in ``workers`` spawned processes (each opens its own pybullet
    world) or in this one (``workers`` <= 1); the results in job order, a progress bar over the
    finished jobs. ``fn`` must be a module-level function (it is pickled)."""
    from cpgflow.runtime.progress import Progress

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
