"""Parameter overrides written as ``block.param=value`` (the command line's ``--set``).

``value`` is read as YAML, so ``k=0.8`` is a float, ``force=4`` an int, ``windows=[0, 20]`` a
list and ``world=flat`` a string::

    from cpgflow.runtime import Graph, apply_sets, parse_set
    g = apply_sets(Graph.load("amos_wd06.yaml"), parse_set(["gait.selector.force=4"]))
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

import yaml

from .errors import CpgflowError

if TYPE_CHECKING:
    from .graph import Graph

#: one override: the dotted parameter path and its value
Override = tuple[str, Any]


def parse_set(items: Iterable[str]) -> list[Override]:
    """``["a.b.k=0.8", ...]`` -> ``[("a.b.k", 0.8), ...]``; a malformed item is a CpgflowError."""
    out = []
    for item in items:
        target, eq, raw = item.partition("=")
        target = target.strip()
        if not eq or "." not in target:
            raise CpgflowError(f"--set {item!r}: expected block.param=value")
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError:
            value = raw
        out.append((target, value))
    return out


def apply_sets(graph: Graph, sets: Sequence[Override]) -> Graph:
    """Set every override on ``graph`` (in place, checked as ``Graph.set_param`` checks); returns it."""
    for target, value in sets:
        graph.set_param(target, value)
    return graph
