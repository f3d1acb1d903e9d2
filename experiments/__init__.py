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
from dataclasses import dataclass
from typing import Callable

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
