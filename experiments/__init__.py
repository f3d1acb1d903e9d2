"""Experiments reproducing the paper's results, run as ``cpgflow experiment NAME --out DIR``.

Each experiment module registers itself in :data:`REGISTRY` with :func:`experiment`: a function
that adds its command-line options to an argparse parser, and a function ``run(args) -> int``.
"""
from __future__ import annotations

import argparse
import importlib
from dataclasses import dataclass
from typing import Callable

MODULES = ("fig2", "closed_loop")


@dataclass(frozen=True)
class Experiment:
    name: str
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


REGISTRY: dict[str, Experiment] = {}


def experiment(name: str, help: str, add_arguments: Callable[[argparse.ArgumentParser], None]):
    """Decorator registering ``run(args) -> int`` as experiment ``name``."""
    def deco(run: Callable[[argparse.Namespace], int]):
        REGISTRY[name] = Experiment(name, help, add_arguments, run)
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
