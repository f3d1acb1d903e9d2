"""What is drawn: the diagram read off the flat graph, so it shows what runs.

Every leaf block is a box with its named input ports (left) and output ports (right), subgraphs
are nested clusters named by their dotted prefix, the graph's own inputs and outputs are
terminals. A wire whose source output shows a state (a neuron's, a delay's) carries the value of
the previous tick.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ..flatten import Source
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
class Diagram:
    title: str
    boxes: dict[str, Box]
    wires: list[Wire]
    clusters: dict[str, str]  # dotted prefix -> label, for the subgraphs that hold blocks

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


def diagram(graph: Graph) -> Diagram:
    """The diagram of ``graph``, which is validated (and flattened) first."""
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

    def source(src: Source) -> tuple[str, int, bool] | None:
        if src.kind == "block":
            fb = flat.blocks[src.name]
            return src.name, list(fb.out_ports).index(src.port), fb.out_ports[src.port].state is not None
        if src.kind == "input":
            return f"input:{src.name}", 0, False
        return None

    wires = []
    for name, fb in flat.blocks.items():
        for i, port in enumerate(fb.in_ports):
            found = source(fb.inputs[port]) if port in fb.inputs else None
            if found:
                wires.append(Wire(found[0], found[1], name, i, found[2]))
    for name, src in flat.outputs.items():
        found = source(src)
        if found:
            wires.append(Wire(found[0], found[1], f"output:{name}", 0, found[2]))
    clusters = {
        p: label
        for p, label in flat.clusters.items()
        if p and any(inside(b.cluster, p) for b in boxes.values())
    }
    return Diagram(graph.label, boxes, wires, clusters)


def short(value: Any) -> str:
    """A constant as a port label shows it: numbers compactly, at most 12 characters."""
    arr = np.asarray(value)
    if arr.dtype.kind in "biuf":
        text = ",".join(f"{v:g}" if arr.dtype.kind == "f" else str(v) for v in arr.ravel().tolist())
        text = f"[{text}]" if arr.ndim else text
    else:
        text = str(value)
    return text if len(text) <= 12 else text[:11] + "…"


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
