"""The order of a tick: blocks with computed outputs sorted by their direct-feedthrough edges.

An output computed from an input in the same tick (declared by the signature of the block's
``output``) makes an edge; an output that shows a state does not (it is the previous tick's
value, a unit delay). A cycle of feedthrough edges is an algebraic loop: an error that lists
every port on the cycle and says how to break it (after Drake's DiagramBuilder).
"""

from __future__ import annotations

import networkx as nx

from .errors import GraphError
from .flatten import FlatGraph


def block_order(flat: FlatGraph) -> list[str]:
    """Blocks with computed outputs in dependency order; an algebraic loop is an error."""
    g: nx.DiGraph = nx.DiGraph()
    for name, fb in flat.blocks.items():
        if fb.block.computed_outputs():
            g.add_node(name)
    for name, fb in flat.blocks.items():
        if name not in g:
            continue
        for port in sorted(fb.block.feedthrough()):
            src = fb.inputs.get(port)
            if src is None or src.kind != "block":
                continue
            sp = flat.blocks[src.name].out_ports[src.port]
            if sp.state is None:
                g.add_edge(src.name, name, ports=(src.port, port))
    try:
        # lexicographic tie-break keeps the order (and thus the generated code) deterministic;
        # the key is a dict lookup: list.index here made validation quadratic in the block count
        rank = {name: i for i, name in enumerate(flat.blocks)}
        return list(nx.lexicographical_topological_sort(g, key=rank.__getitem__))
    except nx.NetworkXUnfeasible:
        cycle = nx.find_cycle(g)
        message, (dst, port) = _loop_message(flat, cycle)
        raise GraphError(message, flat.blocks[dst].node.where("inputs", port)) from None


def _loop_message(flat: FlatGraph, cycle: list[tuple[str, str]]) -> tuple[str, tuple[str, str]]:
    lines = [
        "algebraic loop: every block on this cycle computes its output from its input "
        "in the same tick, so no order can evaluate it:"
    ]
    g_edges = []
    for a, b in cycle:
        fb = flat.blocks[b]
        for port in sorted(fb.block.feedthrough()):
            src = fb.inputs.get(port)
            if src is not None and src.kind == "block" and src.name == a:
                g_edges.append((a, src.port, b, port))
                break
    for a, out, b, inp in g_edges:
        outs = ", ".join(p.name for p in flat.blocks[b].block.computed_outputs())
        lines.append(
            f"  {a}.{out} -> {b}.{inp}   ({flat.blocks[b].block.type_name} '{b}' feeds "
            f"{inp} through to {outs})"
        )
    a, out, b, inp = g_edges[0]
    lines.append(
        f"break it by inserting a UnitDelay (or a neuron block, which has no direct "
        f"feedthrough) on one of these connections, e.g. between {a}.{out} and {b}.{inp}"
    )
    return "\n".join(lines), (b, inp)
