"""The closed-loop graph: the simulated AMOS-WD06 driven by its neural controller (paper Fig. 1).

:func:`closed_loop_graph` loads ``graphs/amos_wd06_closed_loop.yaml`` (or a variant), resolves
every path the experiments read and set in it (:mod:`.paths`) and sets its world, forced period,
noise seed and ``--set`` overrides; :func:`simulate` runs it for a number of simulated seconds
and releases the robot. The graph's ``dt`` is derived from the robot block's control step
(``graph.validate().dt``, after a build ``sim.dt``), whatever ``--set`` does to its rates.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cpgflow.runtime import Graph, Recording

from . import paths as P

GRAPH = "amos_wd06_closed_loop.yaml"


def closed_loop_graph(
    world: str | None = None,
    period: int | None = None,
    seed: int | None = None,
    sets: Sequence[tuple[str, Any]] = (),
    gui: bool = False,
    path: str | Path = GRAPH,
    paths: Sequence[P.Paths] = P.CLOSED_LOOP,
) -> Graph:
    """The closed-loop graph ``path`` with its world, a forced period (None: the sensors decide),
    the robot's noise seed and parameter overrides. Every path of ``paths`` is resolved first: a
    graph without one is a GraphError naming it with the file and line."""
    g = Graph.load(path)
    P.check(g, paths)
    if world is not None:
        g.set_param(P.WORLD, world)
    if period is not None:
        g.set_param(P.FORCE, int(period))
    if seed is not None:
        g.set_param(P.SEED, int(seed))
    if gui:
        g.set_param(P.GUI, True)
    g.set_params(sets)  # together: parameters that constrain each other may change as one
    return g


def param_value(graph: Graph, path: str) -> Any:
    """The value of parameter ``path`` ('block.param') as ``graph`` runs it: its default if
    unset, a subgraph override of an including graph applied."""
    head, _, name = path.rpartition(".")
    return getattr(graph.validate().blocks[head].block, name)


def robot_block(graph: Graph):
    """The graph's robot block as configured (no physics client is opened until a build)."""
    node = graph.find_block(P.ROBOT_BLOCK)
    return node.block_class()(**node.params)


def world_of(graph: Graph):
    """The graph's robot's world, loaded from its file."""
    from cpgflow.robots.worlds import resolve

    return resolve(param_value(graph, P.WORLD))


def ticks_for(dt: float, seconds: float) -> int:
    """Ticks of ``dt`` seconds in ``seconds`` (at least one)."""
    return max(1, int(round(seconds / dt)))


def simulate(
    graph: Graph, seconds: float, seed: int = 0, probes: Sequence[str] = (), progress: bool | str = False
) -> Recording:
    """Build ``graph`` (simulator seed ``seed``, ``probes`` recorded besides the graph's own), run
    it for ``seconds`` simulated seconds and release its robot."""
    with graph.build(seed=seed, probes=list(probes) or None) as sim:
        return sim.run(ticks_for(sim.dt, seconds), progress=progress)
