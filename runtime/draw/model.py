"""What is drawn: the diagram read off the flat graph, so it shows what runs.

Every leaf block is a box with its named input ports (left) and output ports (right), subgraphs
are nested clusters named by their dotted prefix, the graph's own inputs and outputs are
terminals. A wire whose source output shows a state (a neuron's, a delay's) carries the value of
the previous tick.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .style import MEANING

if TYPE_CHECKING:
    from ..flatten import FlatGraph, Source
    from ..graph import Graph


@dataclass
class Port:
    name: str
    label: str
    const: bool = False  # driven by a constant: no wire, its value is written instead


@dataclass
class Box:
    """A block, or a terminal (kind "input"/"output") for one of the graph's own ports."""

    id: str  # the block's full dotted name, or 'input:NAME' / 'output:NAME'
    title: str
    subtitle: str
    kind: str
    cluster: str
    ins: list[Port]
    outs: list[Port]

    @property
    def terminal(self) -> bool:
        return self.kind in ("input", "output")

    @property
    def closed(self) -> bool:
        """A subgraph drawn as one box (``depth``): its inputs and outputs are its ports."""
        return self.kind == "subgraph"

    def ref(self, side: str, index: int) -> str:
        """How a graph file names this port ('post.hyst.a', 'inputs.x', 'outputs.y')."""
        if self.terminal:
            return f"{self.kind}s.{self.id.partition(':')[2]}"
        return f"{self.id}.{(self.ins if side == 'in' else self.outs)[index].name}"


@dataclass(frozen=True)
class Wire:
    src: str
    src_port: int
    dst: str
    dst_port: int
    delay: bool  # the source output shows a state: the value of the previous tick


@dataclass
class Closed:
    """How a subgraph is drawn as one box: the box, what drives each of its input ports (the
    box and output port, with its delay; None for a constant or an undriven input), and which of
    its output ports shows each output port of a block inside it."""

    box: Box
    feeds: list[tuple[str, int, bool] | None]
    exits: dict[tuple[str, int], int]


@dataclass
class Diagram:
    title: str
    boxes: dict[str, Box]
    wires: list[Wire]
    clusters: dict[str, str]  # dotted prefix -> label, for the subgraphs that hold blocks
    closed: dict[str, Closed] = field(default_factory=dict)  # every cluster, drawn as one box

    def tip(self, w: Wire) -> str:
        src, dst = self.boxes[w.src].ref("out", w.src_port), self.boxes[w.dst].ref("in", w.dst_port)
        return f"{src} → {dst}" + (" (value of the previous tick)" if w.delay else "")

    def tree(self) -> dict[str, list[str]]:
        """Cluster prefix -> its direct subclusters, in the order the graph declares them."""
        kids: dict[str, list[str]] = {"": [], **{c: [] for c in self.clusters}}
        for c in self.clusters:
            kids[parent(c)].append(c)
        return kids

    def members(self) -> dict[str, list[Box]]:
        """Cluster prefix -> the boxes directly in it."""
        members: dict[str, list[Box]] = {"": [], **{c: [] for c in self.clusters}}
        for box in self.boxes.values():
            members[box.cluster].append(box)
        return members


def diagram(graph: Graph, levels: int | None = None) -> Diagram:
    """The diagram of ``graph``, which is validated (and flattened) first. ``levels`` draws that
    many levels of nesting: the graph's own blocks are level 1, and a subgraph at level
    ``levels`` is one box with its inputs and outputs as ports (None: every subgraph open)."""
    flat = graph.validate()
    boxes: dict[str, Box] = {}
    for name in flat.inputs:
        boxes[f"input:{name}"] = Box(f"input:{name}", name, "", "input", "", [], [Port(name, "")])
    for name, fb in flat.blocks.items():
        ins = []
        for port in fb.in_ports:
            src = fb.inputs.get(port)
            if src is not None and src.kind == "const":
                ins.append(Port(port, f"{port}={short(src.value)}", const=True))
            else:
                ins.append(Port(port, port))
        rate = f" · every {fb.rate} ticks" if fb.rate > 1 else ""
        boxes[name] = Box(
            name,
            name.rpartition(".")[2],
            fb.block.type_name + rate,
            fb.block.kind or "",
            fb.cluster,
            ins,
            [Port(p, p) for p in fb.out_ports],
        )
    for name, src in flat.outputs.items():
        title = f"{name}={short(src.value)}" if src.kind == "const" else name
        boxes[f"output:{name}"] = Box(f"output:{name}", title, "", "output", "", [Port(name, "")], [])

    wires = []
    for name, fb in flat.blocks.items():
        for i, port in enumerate(fb.in_ports):
            found = _source(flat, fb.inputs[port]) if port in fb.inputs else None
            if found:
                wires.append(Wire(found[0], found[1], name, i, found[2]))
    for name, src in flat.outputs.items():
        found = _source(flat, src)
        if found:
            wires.append(Wire(found[0], found[1], f"output:{name}", 0, found[2]))
    clusters = {
        p: label
        for p, label in flat.clusters.items()
        if p and any(inside(b.cluster, p) for b in boxes.values())
    }
    d = Diagram(graph.label, boxes, wires, clusters)
    d.closed = {c: _closed(flat, d, c) for c in clusters}
    return d if levels is None else collapse(d, {c for c in clusters if depth(c) == levels})


def _source(flat: FlatGraph, src: Source | None) -> tuple[str, int, bool] | None:
    """The box and output port a value comes from, and whether it shows a state; None for a
    constant."""
    if src is not None and src.kind == "block":
        fb = flat.blocks[src.name]
        return src.name, list(fb.out_ports).index(src.port), fb.out_ports[src.port].state is not None
    if src is not None and src.kind == "input":
        return f"input:{src.name}", 0, False
    return None


def _closed(flat: FlatGraph, d: Diagram, prefix: str) -> Closed:
    """Subgraph ``prefix`` as one box: its file's inputs and outputs as ports, and a port named
    by its dotted path for a wire that reaches inside without one (``u: sub.block.y``)."""
    scope = flat.top
    for part in prefix.split("."):
        scope = scope.subscopes[part]
    ins: list[Port] = []
    feeds: list[tuple[str, int, bool] | None] = []
    for name in scope.graph.inputs:
        src = scope.bindings.get(name)
        const = src is not None and src.kind == "const"
        ins.append(Port(name, f"{name}={short(src.value)}" if const else name, const))
        feeds.append(_source(flat, src))
    outs: list[Port] = []
    exits: dict[tuple[str, int], int] = {}
    for name, ref in scope.graph.outputs.items():
        found = _source(flat, scope.resolve(ref, None))
        outs.append(Port(name, name))
        if found and inside(d.boxes[found[0]].cluster, prefix):
            exits.setdefault(found[:2], len(outs) - 1)
    # a wire into a subgraph always comes through one of its inputs (a file names only its own
    # blocks and inputs); one out of it may reach inside by a dotted path ('sub.block.port')
    for w in d.wires:
        if inside(d.boxes[w.src].cluster, prefix) and not inside(d.boxes[w.dst].cluster, prefix):
            if (w.src, w.src_port) not in exits:
                exits[(w.src, w.src_port)] = len(outs)
                name = d.boxes[w.src].ref("out", w.src_port)[len(prefix) + 1 :]
                outs.append(Port(name, name))
    # the subtitle is its file's graph name only: a box's width is what a wide diagram can spare least
    box = Box(prefix, prefix.rpartition(".")[2], scope.graph.label, "subgraph", parent(prefix), ins, outs)
    return Closed(box, feeds, exits)


def collapse(d: Diagram, shut: set[str]) -> Diagram:
    """``d`` with the subgraphs ``shut`` drawn as one box each (what is inside them hidden)."""
    owner: dict[str, str] = {}
    for box in d.boxes.values():
        outer = [c for c in shut if inside(box.cluster, c)]
        if outer:
            owner[box.id] = min(outer, key=depth)
    boxes: dict[str, Box] = {}
    for box in d.boxes.values():  # a closed subgraph stands where its first block stood
        c = owner.get(box.id)
        if c is None:
            boxes[box.id] = box
        elif c not in boxes:
            boxes[c] = d.closed[c].box

    def end(box: str, port: int) -> tuple[str, int] | None:
        c = owner.get(box)
        if c is None:
            return box, port
        exit = d.closed[c].exits.get((box, port))
        return None if exit is None else (c, exit)

    wires = [(end(w.src, w.src_port), w.dst, w.dst_port, w.delay) for w in d.wires if w.dst not in owner]
    for c in boxes:
        if c in shut:
            wires += [(end(f[0], f[1]), c, i, f[2]) for i, f in enumerate(d.closed[c].feeds) if f]
    drawn = [Wire(*src, dst, port, delay) for src, dst, port, delay in wires if src is not None]
    clusters = {c: label for c, label in d.clusters.items() if not any(inside(c, s) for s in shut)}
    return Diagram(d.title, boxes, list(dict.fromkeys(drawn)), clusters, d.closed)


def short(value: Any) -> str:
    """A constant as a port label shows it: numbers compactly, at most 12 characters."""
    arr = np.asarray(value)
    if arr.dtype.kind in "biuf":
        text = ",".join(f"{v:g}" if arr.dtype.kind == "f" else str(v) for v in arr.ravel().tolist())
        text = f"[{text}]" if arr.ndim else text
    else:
        text = str(value)
    return text if len(text) <= 12 else text[:11] + "…"


def legend(d: Diagram) -> list[str]:
    """The marks ``d`` uses, as keys of :data:`style.MEANING`, in its order."""
    used = {b.kind for b in d.boxes.values() if not b.terminal}
    used |= {"cluster"} if d.clusters else set()
    used |= {"terminal"} if any(b.terminal for b in d.boxes.values()) else set()
    used |= {"const"} if any(p.const for b in d.boxes.values() for p in b.ins) else set()
    used |= {"delay wire" if w.delay else "wire" for w in d.wires}
    return [key for key in MEANING if key in used]


# ----- clusters, by their dotted prefix ('' is the top level) ----------------------------------
def inside(cluster: str, prefix: str) -> bool:
    return cluster == prefix or cluster.startswith(prefix + ".")


def parent(prefix: str) -> str:
    return prefix.rpartition(".")[0]


def depth(prefix: str) -> int:
    return prefix.count(".") + 1 if prefix else 0


def common(a: str, b: str) -> str:
    """The innermost cluster holding both."""
    shared = []
    for x, y in zip(a.split(".") if a else [], b.split(".") if b else []):
        if x != y:
            break
        shared.append(x)
    return ".".join(shared)
