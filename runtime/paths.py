"""Checked paths: the dotted names by which code outside a graph reaches into it.

An experiment that records ``controller.gait.p`` or sets ``controller.gait.selector.force``
depends on the graph's inner structure. :func:`check_paths` resolves every such path when the
graph is loaded, so a renamed block fails at once, with the file and line where the path breaks,
instead of as a ``KeyError`` minutes into a run::

    check_paths(graph, ports=["controller.gait.p"], params=["controller.gait.selector.force"],
                purpose="the scenarios")
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

from .errors import CpgflowError, ErrorList, GraphError, Location, did_you_mean
from .nodes import Node, parse_ref

if TYPE_CHECKING:
    from .graph import Graph


def check_paths(
    graph: Graph, ports: Iterable[str] = (), params: Iterable[str] = (), purpose: str = ""
) -> None:
    """Raise a located GraphError (all problems at once) unless every ``ports`` path names an
    output ('block.port', 'sub.block.port', 'sub.port') and every ``params`` path a parameter
    ('sub.block.param') of ``graph``."""
    errors: list[CpgflowError] = []
    for ref in ports:
        try:
            port_path(graph, ref)
        except GraphError as exc:
            errors.append(_for(exc, purpose))
    for ref in params:
        try:
            param_path(graph, ref)
        except GraphError as exc:
            errors.append(_for(exc, purpose))
    if errors:
        raise errors[0] if len(errors) == 1 else ErrorList(errors)


def _for(exc: GraphError, purpose: str) -> GraphError:
    return GraphError(f"{purpose} reads {exc.message}" if purpose else exc.message, exc.where)


def _walk(graph: Graph, names: list[str], ref: str) -> tuple[Graph, Node, Location | None]:
    """The node at ``names`` through subgraphs, with the graph holding it."""
    g, where = graph, graph.pos.at(("blocks",), key=True) if graph.pos else None
    node = None
    for i, name in enumerate(names):
        if node is not None:
            if not node.is_subgraph:
                raise GraphError(
                    f"'{ref}': '{'.'.join(names[:i])}' is a {node.type} block, not a subgraph",
                    node.where("type"),
                )
            where = node.where("graph")
            g = node.subgraph
        if name not in g.nodes:
            hint = did_you_mean(name, list(g.nodes), f" (blocks: {', '.join(g.nodes)})")
            raise GraphError(
                f"'{ref}': graph '{g.label}' has no block '{name}'{hint}",
                where if where is not None else _file_of(g),
            )
        node = g.nodes[name]
    assert node is not None
    return g, node, where


def _file_of(g: Graph) -> Location | None:
    return Location(str(g.source)) if g.source else None


def port_path(graph: Graph, ref: str) -> Node:
    """The node whose output ``ref`` names; a located GraphError if there is none."""
    head, port = parse_ref(ref)
    _, node, _ = _walk(graph, head.split("."), ref)
    if node.is_subgraph:
        outs = list(node.subgraph.outputs)
    else:
        cls = node.block_class()
        try:
            outs = [p.name for p in cls(**node.params).output_ports()]
        except CpgflowError:
            outs = [p.name for p in cls.outputs]
    if port not in outs:
        hint = did_you_mean(port, outs, f" (outputs: {', '.join(outs) or 'none'})")
        raise GraphError(f"'{ref}': block '{head}' has no output '{port}'{hint}", node.where())
    return node


def param_path(graph: Graph, ref: str) -> Node:
    """The block node whose parameter ``ref`` names; a located GraphError if there is none."""
    head, param = parse_ref(ref)
    _, node, _ = _walk(graph, head.split("."), ref)
    if node.is_subgraph:
        raise GraphError(
            f"'{ref}': '{head}' is a subgraph; name a parameter of one of its blocks "
            f"({', '.join(node.subgraph.nodes)})",
            node.where(),
        )
    fields = list(node.block_class().Params.model_fields)
    if param not in fields:
        hint = did_you_mean(param, fields, f" (parameters: {', '.join(fields) or 'none'})")
        raise GraphError(
            f"'{ref}': {node.type} block '{head}' has no parameter '{param}'{hint}", node.where()
        )
    return node
