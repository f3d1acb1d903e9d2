"""Wiring diagrams of a graph: Graphviz source, Mermaid, and SVG/PNG with or without Graphviz.

The picture is read off the flat graph, so it shows what runs: every leaf block with its named
input ports (left) and output ports (right), subgraphs as nested clusters, the graph's own inputs
and outputs as terminals. A wire whose source output shows a state (a neuron's, a delay's)
carries the value of the previous tick: it is dashed, red, and marked z⁻¹ at its source port.

``.svg``/``.png`` go through Graphviz ``dot`` when it is on PATH; otherwise a built-in layered
layout draws them (written as SVG text, or painted by matplotlib), so a plain pip install can draw.
"""
from __future__ import annotations

import html
import io
import os
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np

from .errors import GraphError
from .files import write_atomic

SUFFIXES = (".svg", ".png", ".dot", ".mmd")
ENGINES = ("auto", "graphviz", "builtin")
#: picks the engine when ``draw(..., engine=None)``, e.g. to force the built-in layout
ENGINE_ENV = "CPGFLOW_DRAW_ENGINE"
DELAY_MARK = "z⁻¹"

# (fill, stroke) by block kind; the blocks that hold state (neurons, delays) stand out
STYLE = {
    "": ("#ffffff", "#555555"),
    "neuron": ("#e4edfb", "#2f5fa8"),
    "delay": ("#fdf1d6", "#b7791f"),
    "source": ("#e7f5e8", "#3c8d40"),
    "robot": ("#f0e7f8", "#7448a0"),
    "input": ("#f1f1f1", "#777777"),
    "output": ("#f1f1f1", "#777777"),
}
STATEFUL = ("neuron", "delay")
CLUSTER_FILLS = ("#f5f6f8", "#e9ecf1")  # alternate with depth so nested clusters read apart
INK, GREY, WIRE, DELAY_WIRE = "#222222", "#888888", "#555555", "#b03a2e"


def draw(graph, path: str | os.PathLike, engine: str | None = None) -> Path:
    """Write the wiring diagram of ``graph``; the suffix picks the format (.svg .png .dot .mmd).

    ``engine`` lays out .svg and .png: "graphviz" (the ``dot`` program), "builtin" (pure Python),
    or "auto" (dot when installed); None reads $CPGFLOW_DRAW_ENGINE, else "auto".
    """
    path = Path(path)
    writers = {".svg": lambda: to_svg(graph, engine), ".png": lambda: to_png(graph, engine),
               ".dot": lambda: to_dot(graph), ".mmd": lambda: to_mermaid(graph)}
    writer = writers.get(path.suffix.lower())
    if writer is None:
        raise GraphError(f"cannot draw to '{path.name}': the suffix picks the format, one of "
                         f"{', '.join(SUFFIXES)}")
    write_atomic(path, writer())
    return path


def to_svg(graph, engine: str | None = None) -> str:
    """The diagram as SVG text (what Jupyter shows for a Graph)."""
    if _use_graphviz(engine):
        return _run_dot(to_dot(graph), "svg").decode("utf-8")
    return _svg(_scene(_Layout(_diagram(graph))))


def to_png(graph, engine: str | None = None) -> bytes:
    if _use_graphviz(engine):
        return _run_dot(to_dot(graph), "png")
    return _png(_scene(_Layout(_diagram(graph))))


def _use_graphviz(engine: str | None) -> bool:
    engine = engine or os.environ.get(ENGINE_ENV) or "auto"
    if engine not in ENGINES:
        raise GraphError(f"unknown drawing engine '{engine}': use one of {', '.join(ENGINES)}")
    found = engine != "builtin" and shutil.which("dot") is not None
    if engine == "graphviz" and not found:
        raise GraphError("drawing engine 'graphviz' needs the Graphviz 'dot' program on PATH; "
                         "install Graphviz, or use engine='builtin'")
    return found


def _run_dot(source: str, fmt: str) -> bytes:
    proc = subprocess.run(["dot", f"-T{fmt}"], input=source.encode("utf-8"), capture_output=True)
    if proc.returncode != 0:
        raise GraphError(f"Graphviz dot failed: {proc.stderr.decode('utf-8', 'replace').strip()}")
    return proc.stdout


# ----- what is drawn ----------------------------------------------------------------------------
@dataclass
class _Port:
    name: str
    label: str
    const: bool = False  # driven by a constant: no wire, its value is written instead


@dataclass
class _Box:
    """A block, or a terminal (kind "input"/"output") for one of the graph's own ports."""

    id: str  # the block's full dotted name, or 'input:NAME' / 'output:NAME'
    title: str
    subtitle: str
    kind: str
    cluster: str
    ins: list[_Port]
    outs: list[_Port]

    def ref(self, side: str, index: int) -> str:
        """How a graph file names this port ('post.hyst.a', 'inputs.x', 'outputs.y')."""
        if self.kind in ("input", "output"):
            return f"{self.kind}s.{self.id.partition(':')[2]}"
        return f"{self.id}.{(self.ins if side == 'in' else self.outs)[index].name}"


@dataclass(frozen=True)
class _Wire:
    src: str
    src_port: int
    dst: str
    dst_port: int
    delay: bool  # the source output shows a state: the value of the previous tick


@dataclass
class _Diagram:
    title: str
    boxes: dict[str, _Box]
    wires: list[_Wire]
    clusters: dict[str, str]  # dotted prefix -> label, for the subgraphs that hold blocks

    def tip(self, w: _Wire) -> str:
        src, dst = self.boxes[w.src].ref("out", w.src_port), self.boxes[w.dst].ref("in", w.dst_port)
        return f"{src} → {dst}" + (" (value of the previous tick)" if w.delay else "")


def _diagram(graph) -> _Diagram:
    flat = graph.validate()
    boxes: dict[str, _Box] = {}
    for name in flat.inputs:
        boxes[f"input:{name}"] = _Box(f"input:{name}", name, "", "input", "", [], [_Port(name, "")])
    for name, fb in flat.blocks.items():
        ins = []
        for port in fb.in_ports:
            src = fb.inputs.get(port)
            const = src is not None and src.kind == "const"
            ins.append(_Port(port, f"{port}={_short(src.value)}" if const else port, const))
        rate = f" · every {fb.rate} ticks" if fb.rate > 1 else ""
        boxes[name] = _Box(name, name.rpartition(".")[2], fb.block.type_name + rate,
                           fb.block.kind or "", fb.cluster, ins, [_Port(p, p) for p in fb.out_ports])
    for name, src in flat.outputs.items():
        title = f"{name}={_short(src.value)}" if src.kind == "const" else name
        boxes[f"output:{name}"] = _Box(f"output:{name}", title, "", "output", "", [_Port(name, "")], [])

    def source(src) -> tuple[str, int, bool] | None:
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
                wires.append(_Wire(found[0], found[1], name, i, found[2]))
    for name, src in flat.outputs.items():
        found = source(src)
        if found:
            wires.append(_Wire(found[0], found[1], f"output:{name}", 0, found[2]))
    clusters = {p: label for p, label in flat.clusters.items()
                if p and any(_inside(b.cluster, p) for b in boxes.values())}
    return _Diagram(graph.label, boxes, wires, clusters)


def _short(value: Any) -> str:
    arr = np.asarray(value)
    if arr.dtype.kind in "biuf":
        text = ",".join(f"{v:g}" if arr.dtype.kind == "f" else str(v) for v in arr.ravel().tolist())
        text = f"[{text}]" if arr.ndim else text
    else:
        text = str(value)
    return text if len(text) <= 12 else text[:11] + "…"


def _inside(cluster: str, prefix: str) -> bool:
    return cluster == prefix or cluster.startswith(prefix + ".")


def _parent(prefix: str) -> str:
    return prefix.rpartition(".")[0]


def _depth(prefix: str) -> int:
    return prefix.count(".") + 1 if prefix else 0


def _common(a: str, b: str) -> str:
    """The innermost cluster holding both."""
    shared = []
    for x, y in zip(a.split(".") if a else [], b.split(".") if b else []):
        if x != y:
            break
        shared.append(x)
    return ".".join(shared)


def _tree(d: _Diagram) -> dict[str, list[str]]:
    """Cluster prefix -> its direct subclusters, in the order the graph declares them."""
    kids: dict[str, list[str]] = {"": [], **{c: [] for c in d.clusters}}
    for c in d.clusters:
        kids[_parent(c)].append(c)
    return kids


# ----- Graphviz and Mermaid source --------------------------------------------------------------
def to_dot(graph) -> str:
    """Graphviz source: HTML-like record nodes with one port per block port."""
    d = _diagram(graph)
    kids, members = _tree(d), _members(d)
    number = {c: i for i, c in enumerate(d.clusters)}
    out = [f"digraph {_q(d.title)} {{",
           f'  graph [rankdir=LR, newrank=true, nodesep=0.25, ranksep=0.6, fontname="Helvetica", '
           f'fontsize=13, labelloc=t, labeljust=l, label={_q(d.title)}];',
           '  node [shape=plain, fontname="Helvetica", fontsize=10];',
           f'  edge [fontname="Helvetica", fontsize=9, color="{WIRE}", arrowsize=0.6];']

    def emit(prefix: str, indent: str) -> None:
        for box in members[prefix]:
            out.append(f"{indent}{_q(box.id)} [label=<{_dot_label(box)}>];")
        for sub in kids[prefix]:
            fill = CLUSTER_FILLS[(_depth(sub) - 1) % 2]
            out.append(f"{indent}subgraph cluster_{number[sub]} {{")
            out.append(f'{indent}  graph [label={_q(d.clusters[sub])}, style="rounded,filled", '
                       f'fillcolor="{fill}", color="#aaaaaa", fontsize=10];')
            emit(sub, indent + "  ")
            out.append(f"{indent}}}")

    emit("", "  ")
    for kind, rank in (("input", "min"), ("output", "max")):
        ends = [_q(b.id) for b in d.boxes.values() if b.kind == kind]
        if ends:
            out.append(f"  {{rank={rank}; {'; '.join(ends)};}}")
    for w in d.wires:
        style = (f' [style=dashed, color="{DELAY_WIRE}", fontcolor="{DELAY_WIRE}", '
                 f'label="{DELAY_MARK}"]') if w.delay else ""
        out.append(f"  {_q(w.src)}:o{w.src_port}:e -> {_q(w.dst)}:i{w.dst_port}:w{style};")
    out.append("}")
    return "\n".join(out) + "\n"


def _members(d: _Diagram) -> dict[str, list[_Box]]:
    members: dict[str, list[_Box]] = {"": [], **{c: [] for c in d.clusters}}
    for box in d.boxes.values():
        members[box.cluster].append(box)
    return members


def _dot_label(box: _Box) -> str:
    fill, stroke = STYLE.get(box.kind, STYLE[""])
    look = ' style="rounded"' if box.kind in STATEFUL + ("input", "output") else ""
    border = 2 if box.kind in STATEFUL else 1
    head = f'<table border="{border}" cellborder="0" cellspacing="0" cellpadding="2" ' \
           f'bgcolor="{fill}" color="{stroke}"{look}>'
    if box.kind in ("input", "output"):
        port = "o0" if box.kind == "input" else "i0"
        return f'{head}<tr><td port="{port}" cellpadding="3">{_h(box.title)}</td></tr></table>'
    rows = [f'<tr><td colspan="2" cellpadding="4"><b>{_h(box.title)}</b><br/>'
            f'<font point-size="8" color="#555555">{_h(box.subtitle)}</font></td></tr>']
    for i in range(max(len(box.ins), len(box.outs))):
        left = right = "<td></td>"
        if i < len(box.ins):
            p = box.ins[i]
            text = f'<font color="{GREY}">{_h(p.label)}</font>' if p.const else _h(p.label)
            left = f'<td port="i{i}" align="left">{text}</td>'
        if i < len(box.outs):
            right = f'<td port="o{i}" align="right">{_h(box.outs[i].label)}</td>'
        rows.append(f"<tr>{left}{right}</tr>")
    return head + "".join(rows) + "</table>"


def _q(text: str) -> str:
    """A Graphviz quoted string."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _h(text: str) -> str:
    """Text inside a Graphviz HTML-like label (it knows only the XML entities)."""
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def to_mermaid(graph) -> str:
    """A Mermaid flowchart; Mermaid has no ports, so each wire is labelled 'out→in'."""
    d = _diagram(graph)
    kids, members = _tree(d), _members(d)
    ids = {b: f"n{i}" for i, b in enumerate(d.boxes)}
    sub_ids = {c: f"c{i}" for i, c in enumerate(d.clusters)}
    out = ["flowchart LR", f"  %% {_m(d.title)}"]

    def emit(prefix: str, indent: str) -> None:
        for box in members[prefix]:
            cls = box.kind or "block"
            if box.kind in ("input", "output"):
                out.append(f'{indent}{ids[box.id]}(["{_m(box.title)}"]):::{cls}')
                continue
            text = f"<b>{_m(box.title)}</b><br/>{_m(box.subtitle)}"
            shape = '("{}")' if box.kind in STATEFUL else '["{}"]'
            out.append(f"{indent}{ids[box.id]}{shape.format(text)}:::{cls}")
        for sub in kids[prefix]:
            out.append(f'{indent}subgraph {sub_ids[sub]}["{_m(d.clusters[sub])}"]')
            out.append(f"{indent}  direction LR")
            emit(sub, indent + "  ")
            out.append(f"{indent}end")

    emit("", "  ")
    for w in d.wires:
        a, b = d.boxes[w.src], d.boxes[w.dst]
        ports = "→".join(p for p in (a.outs[w.src_port].label, b.ins[w.dst_port].label) if p)
        if w.delay:
            ports = f"{DELAY_MARK} {ports}".strip()
        arrow = "-.->" if w.delay else "-->"
        label = f'|"{_m(ports)}"|' if ports else ""
        out.append(f"  {ids[w.src]} {arrow}{label} {ids[w.dst]}")
    for kind in dict.fromkeys(b.kind for b in d.boxes.values()):
        fill, stroke = STYLE.get(kind, STYLE[""])
        out.append(f"  classDef {kind or 'block'} fill:{fill},stroke:{stroke}")
    return "\n".join(out) + "\n"


def _m(text: str) -> str:
    """Text in a quoted Mermaid label: its quote, entity and markup characters as entity codes."""
    return "".join(f"#{ord(c)};" if c in '"#&<>' else c for c in " ".join(text.splitlines()))


# ----- the built-in layout ----------------------------------------------------------------------
MARGIN, TITLE_HEAD = 16.0, 34.0
EDGE = 36.0  # left and right of the outer layers, for wires that turn back there
HEAD, ROW = 32.0, 14.0      # a block's title band, one port row
PAD, CLUSTER_HEAD = 12.0, 22.0
GAP_X, GAP_Y, LANE_GAP = 64.0, 14.0, 8.0
MIN_COL = 24.0
ARROW = 7.0
ROUNDS = 12  # barycentre passes; the layout settles well before this on the graphs we draw


def _text_width(text: str, size: float, bold: bool = False) -> float:
    # an estimate good enough for sans-serif: the layout must not depend on installed fonts
    return len(text) * size * (0.66 if bold else 0.6)


def _box_size(box: _Box) -> tuple[float, float]:
    if box.kind in ("input", "output"):
        return max(40.0, _text_width(box.title, 10) + 22), 22.0
    ports = (max((_text_width(p.label, 9) for p in box.ins), default=0)
             + max((_text_width(p.label, 9) for p in box.outs), default=0) + 24)
    w = max(_text_width(box.title, 11, True), _text_width(box.subtitle, 9), ports, 48) + 16
    return w, HEAD + max(len(box.ins), len(box.outs)) * ROW + 6


def _layers(d: _Diagram) -> tuple[dict[str, int], set[_Wire]]:
    """Layer of every box (longest path from the sources) and the wires that run backwards."""
    rank = {b: i for i, b in enumerate(d.boxes)}
    dag = nx.DiGraph()
    dag.add_nodes_from(d.boxes)
    dag.add_edges_from((w.src, w.dst) for w in d.wires)
    # depth first in the order the graph file declares things: a wire into a box still being
    # walked closes a cycle and is drawn backwards, so the rest reads left to right like the file
    walking, closing = set(), set()
    for u, v, step in nx.dfs_labeled_edges(dag):
        if step == "forward":
            walking.add(v)
        elif step == "reverse":
            walking.discard(v)
        elif v in walking:
            closing.add((u, v))
    dag.remove_edges_from(closing)
    back = {w for w in d.wires if (w.src, w.dst) in closing}
    layer: dict[str, int] = {}
    for v in nx.lexicographical_topological_sort(dag, key=rank.get):
        layer[v] = max((layer[u] + 1 for u in dag.predecessors(v)), default=0)
    last = max((layer[b] for b, box in d.boxes.items() if box.kind != "output"), default=-1)
    for b, box in d.boxes.items():
        if box.kind == "output":
            layer[b] = last + 1
    # a source (a constant, a free-running oscillator) stands just before its first consumer
    for v in d.boxes:
        if d.boxes[v].kind != "input" and dag.in_degree(v) == 0 and dag.out_degree(v):
            layer[v] = min(layer[s] for s in dag.successors(v)) - 1
    return layer, back


class _Layout:
    """Layered (Sugiyama-style) placement: wires longer than one layer run through lanes in the
    layers between, and every block, lane and cluster settles at the height its neighbours pull
    it to, stacked without overlap in each layer."""

    def __init__(self, d: _Diagram):
        self.d = d
        self.w: dict[str, float] = {}
        self.h: dict[str, float] = {}
        for box in d.boxes.values():
            self.w[box.id], self.h[box.id] = _box_size(box)
        self.layer, self.back = _layers(d)
        self.cluster = {b.id: b.cluster for b in d.boxes.values()}
        self.rank: dict[str, float] = {b: float(i) for i, b in enumerate(d.boxes)}
        self._lanes()
        self._columns()
        self._place()

    def port_dy(self, node: str, side: str, index: int) -> float:
        """Height of a port relative to its box's centre."""
        box = self.d.boxes[node]
        if box.kind in ("input", "output"):
            return 0.0
        return HEAD + index * ROW + ROW / 2 - self.h[node] / 2

    def _lanes(self) -> None:
        self.chain: dict[_Wire, list[str]] = {}
        self.links: dict[str, list[tuple[str, float, float]]] = {n: [] for n in self.layer}
        for w in self.d.wires:
            a, b = self.layer[w.src], self.layer[w.dst]
            # a backward wire also takes a lane in its end layers, to pass above or below its ends
            steps = range(a, b - 1, -1) if w in self.back else range(a + 1, b)
            home = _common(self.cluster[w.src], self.cluster[w.dst])
            lanes = []
            for L in steps:
                lane = f"~{len(self.layer)}"  # no block name starts with '~'
                self.layer[lane], self.cluster[lane] = L, home
                self.w[lane] = self.h[lane] = 0.0
                self.rank[lane] = self.rank[w.src] + 0.5
                self.links[lane] = []
                lanes.append(lane)
            chain = [w.src, *lanes, w.dst]
            self.chain[w] = chain
            dys = [self.port_dy(w.src, "out", w.src_port), *[0.0] * len(lanes),
                   self.port_dy(w.dst, "in", w.dst_port)]
            for i in range(len(chain) - 1):
                p, q, dp, dq = chain[i], chain[i + 1], dys[i], dys[i + 1]
                self.links[p].append((q, dp, dq))
                self.links[q].append((p, dq, dp))

    def _columns(self) -> None:
        n = max(self.layer.values(), default=0) + 1
        width = [MIN_COL] * n
        self.span: dict[tuple, tuple[int, int]] = {("c", ""): (0, n - 1)}
        for node, L in self.layer.items():
            width[L] = max(width[L], self.w[node] + 2 * PAD * _depth(self.cluster[node]))
            self.span[("n", node)] = (L, L)
            c = self.cluster[node]
            while c:
                lo, hi = self.span.get(("c", c), (L, L))
                self.span[("c", c)] = (min(lo, L), max(hi, L))
                c = _parent(c)
        for c, label in self.d.clusters.items():  # a cluster's label must fit inside it
            lo, hi = self.span[("c", c)]
            need = _text_width(label, 10, True) + 2 * PAD * _depth(c)
            have = sum(width[lo:hi + 1]) + GAP_X * (hi - lo)
            width[hi] += max(0.0, need - have)
        self.col_w = width
        self.col_x = [EDGE + sum(width[:L]) + GAP_X * L for L in range(n)]
        self.width = self.col_x[-1] + width[-1] + EDGE

    def _place(self) -> None:
        self.children: dict[str, list[tuple]] = {"": [], **{c: [] for c in self.d.clusters}}
        for c in self.d.clusters:
            self.children[_parent(c)].append(("c", c))
        for node in self.layer:
            self.children[self.cluster[node]].append(("n", node))
        self.members = {c: [n for n in self.layer if _inside(self.cluster[n], c)] for c in self.d.clusters}
        first = {("n", n): r for n, r in self.rank.items()}
        first.update({("c", c): min(self.rank[n] for n in ms) for c, ms in self.members.items()})
        for kids in self.children.values():
            kids.sort(key=first.__getitem__)
        self.height: dict[tuple, float] = {("n", n): self.h[n] for n in self.layer}
        self.rel: dict[tuple, float] = {}
        self.top: dict[tuple, float] = {}
        # deepest clusters first: a cluster's height is known before its parent stacks it
        inner_first = sorted(self.d.clusters, key=_depth, reverse=True) + [""]
        for _ in range(ROUNDS):
            pull = self._pulls() if self.top else {}
            for c in inner_first:
                self._stack(c, pull)
            top: dict[tuple, float] = {}
            self._absolute("", 0.0, top)
            if top == self.top:
                break
            self.top = top
        self.total_height = self.height[("c", "")]

    def _pulls(self) -> dict[tuple, float]:
        """Where its neighbours pull the centre of each item (its ports level with theirs)."""
        centre = {("n", n): self.top[("n", n)] + self.h[n] / 2 for n in self.layer}
        centre.update({("c", c): self.top[("c", c)] + self.height[("c", c)] / 2 for c in self.d.clusters})
        pull = dict(centre)
        for n, links in self.links.items():
            if links:
                mid = sum(centre[("n", m)] + dm - dn for m, dn, dm in links) / len(links)
                # half way only: two neighbours that each jumped to the other would swap forever
                pull[("n", n)] = (centre[("n", n)] + mid) / 2
        for c, ms in self.members.items():
            pull[("c", c)] += sum(pull[("n", n)] - centre[("n", n)] for n in ms) / len(ms)
        return pull

    def _stack(self, c: str, pull: dict[tuple, float]) -> None:
        """Stack the children of cluster ``c`` in each layer, relative to its top."""
        lo, hi = self.span[("c", c)]
        head = CLUSTER_HEAD if c else TITLE_HEAD
        fill = {L: head for L in range(lo, hi + 1)}
        kids = self.children[c]
        if pull:
            kids.sort(key=pull.__getitem__)
        bottom = head
        for it in kids:
            a, b = self.span[it]
            y = max(fill[L] for L in range(a, b + 1))
            self.rel[it] = y
            gap = LANE_GAP if it[1].startswith("~") else GAP_Y
            for L in range(a, b + 1):
                fill[L] = y + self.height[it] + gap
            bottom = max(bottom, y + self.height[it])
        self.height[("c", c)] = bottom + (PAD if c else MARGIN)

    def _absolute(self, c: str, y0: float, top: dict[tuple, float]) -> None:
        top[("c", c)] = y0
        for it in self.children[c]:
            if it[0] == "c":
                self._absolute(it[1], y0 + self.rel[it], top)
            else:
                top[it] = y0 + self.rel[it]

    # geometry, once placed
    def box(self, node: str) -> tuple[float, float, float, float]:
        L = self.layer[node]
        x = self.col_x[L] + (self.col_w[L] - self.w[node]) / 2
        return x, self.top[("n", node)], self.w[node], self.h[node]

    def cluster_box(self, c: str) -> tuple[float, float, float, float]:
        lo, hi = self.span[("c", c)]
        inset = PAD * (_depth(c) - 1)
        x0, x1 = self.col_x[lo] + inset, self.col_x[hi] + self.col_w[hi] - inset
        return x0, self.top[("c", c)], x1 - x0, self.height[("c", c)]

    def port(self, node: str, side: str, index: int) -> tuple[float, float]:
        x, y, w, h = self.box(node)
        return (x + w if side == "out" else x), y + h / 2 + self.port_dy(node, side, index)

    def path(self, w: _Wire) -> tuple[tuple[float, float], list[tuple]]:
        """The wire as a start point and segments: (point,) a line, (c1, c2, point) a curve."""
        start = self.port(w.src, "out", w.src_port)
        tip = self.port(w.dst, "in", w.dst_port)
        end = (tip[0] - ARROW + 1, tip[1])
        lanes = self.chain[w][1:-1]
        turn = GAP_X * 0.45
        segs: list[tuple] = []
        here = start

        def curve(to, out_dx=None, in_dx=None):
            nonlocal here
            half = (to[0] - here[0]) / 2
            c1 = (here[0] + (half if out_dx is None else out_dx), here[1])
            c2 = (to[0] - (half if in_dx is None else in_dx), to[1])
            segs.append((c1, c2, to))
            here = to

        backwards = w in self.back
        for i, lane in enumerate(lanes):
            L = self.layer[lane]
            left, right, y = self.col_x[L], self.col_x[L] + self.col_w[L], self.top[("n", lane)]
            if backwards:
                # the first lane is beside the source: leave rightwards, turn back into the lane
                curve((right, y), turn, -turn) if i == 0 else curve((right, y))
                segs.append(((left, y),))
                here = (left, y)
            else:
                curve((left, y))
                segs.append(((right, y),))
                here = (right, y)
        if backwards:
            curve(end, -turn, turn)
        else:
            curve(end)
        return start, segs


# ----- painting ---------------------------------------------------------------------------------
@dataclass
class _Rect:
    x: float
    y: float
    w: float
    h: float
    fill: str
    stroke: str
    width: float = 1.0
    radius: float = 0.0


@dataclass
class _Text:
    x: float
    y: float  # baseline
    text: str
    size: float
    color: str = INK
    anchor: str = "start"  # start | middle | end
    bold: bool = False
    halo: bool = False  # a white outline keeps it readable over wires


@dataclass
class _Path:
    start: tuple[float, float]
    segments: list[tuple]
    stroke: str
    width: float = 1.0
    dashed: bool = False
    fill: str | None = None  # closed and filled when set


@dataclass
class _Group:
    kind: str  # the SVG class
    tip: str   # tooltip
    attrs: dict[str, str] = field(default_factory=dict)
    items: list = field(default_factory=list)


@dataclass
class _Scene:
    title: str
    width: float
    height: float
    items: list


def _scene(lay: _Layout) -> _Scene:
    d = lay.d
    items: list = [_Text(MARGIN, MARGIN + 8, d.title, 13, bold=True)]
    for c in sorted(d.clusters, key=_depth):  # outer first, so inner ones paint over them
        x, y, w, h = lay.cluster_box(c)
        items.append(_Group("cluster", d.clusters[c], {"data-cluster": c}, [
            _Rect(x, y, w, h, CLUSTER_FILLS[(_depth(c) - 1) % 2], "#aaaaaa", 1.0, 10.0),
            _Text(x + 9, y + 15, d.clusters[c], 10, "#555555", bold=True)]))
    marked = set()
    for wire in d.wires:
        color = DELAY_WIRE if wire.delay else WIRE
        start, segs = lay.path(wire)
        tip = lay.port(wire.dst, "in", wire.dst_port)
        arrow = _Path((tip[0] - ARROW, tip[1] - 3.5), [(tip,), ((tip[0] - ARROW, tip[1] + 3.5),)],
                      color, 1.0, fill=color)
        group = _Group("wire delay" if wire.delay else "wire", d.tip(wire),
                       {"data-from": d.boxes[wire.src].ref("out", wire.src_port),
                        "data-to": d.boxes[wire.dst].ref("in", wire.dst_port)},
                       [_Path(start, segs, color, 1.2, wire.delay), arrow])
        if wire.delay and (wire.src, wire.src_port) not in marked:  # one mark per source port
            marked.add((wire.src, wire.src_port))
            group.items.append(_Text(start[0] + 4, start[1] - 4, DELAY_MARK, 9, DELAY_WIRE, halo=True))
        items.append(group)
    for box in d.boxes.values():
        items.append(_box_group(lay, box))
    return _Scene(d.title, lay.width, lay.total_height, items)


def _box_group(lay: _Layout, box: _Box) -> _Group:
    x, y, w, h = lay.box(box.id)
    fill, stroke = STYLE.get(box.kind, STYLE[""])
    if box.kind in ("input", "output"):
        px = x + w if box.kind == "input" else x
        ref = box.ref("out" if box.kind == "input" else "in", 0)
        return _Group(f"terminal {box.kind}", ref, {"data-terminal": ref}, [
            _Rect(x, y, w, h, fill, stroke, 1.0, h / 2),
            _Text(x + w / 2, y + h / 2 + 3.5, box.title, 10, anchor="middle"),
            _Rect(px - 2.5, y + h / 2 - 2.5, 5, 5, stroke, stroke, 0.5, 2.5)])
    stateful = box.kind in STATEFUL
    items: list = [
        _Rect(x, y, w, h, fill, stroke, 1.8 if stateful else 1.0, 8.0 if stateful else 3.0),
        _Text(x + w / 2, y + 15, box.title, 11, anchor="middle", bold=True),
        _Text(x + w / 2, y + 27, box.subtitle, 9, "#666666", anchor="middle"),
        _Path((x, y + HEAD), [((x + w, y + HEAD),)], stroke, 0.5)]
    for side, ports in (("in", box.ins), ("out", box.outs)):
        for i, p in enumerate(ports):
            px, py = lay.port(box.id, side, i)
            color = GREY if p.const else INK
            items.append(_Rect(px - 2.5, py - 2.5, 5, 5, GREY if p.const else stroke, stroke, 0.5, 2.5))
            dx, anchor = (6, "start") if side == "in" else (-6, "end")
            items.append(_Text(px + dx, py + 3.5, p.label, 9, color, anchor))
    tip = f"{box.id}: {box.subtitle}"
    return _Group(f"block {box.kind}".strip(), tip, {"data-block": box.id}, items)


def _n(v: float) -> str:
    return f"{v:.1f}"


def _svg(scene: _Scene) -> str:
    w, h = _n(scene.width), _n(scene.height)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" '
           f'font-family="Helvetica, Arial, sans-serif">',
           f"<title>{_x(scene.title)}</title>",
           f'<rect width="{w}" height="{h}" fill="#ffffff"/>']

    def emit(item) -> None:
        if isinstance(item, _Group):
            attrs = "".join(f' {k}="{_x(v)}"' for k, v in item.attrs.items())
            out.append(f'<g class="{item.kind}"{attrs}><title>{_x(item.tip)}</title>')
            for sub in item.items:
                emit(sub)
            out.append("</g>")
        elif isinstance(item, _Rect):
            out.append(f'<rect x="{_n(item.x)}" y="{_n(item.y)}" width="{_n(item.w)}" height="{_n(item.h)}" '
                       f'rx="{_n(item.radius)}" fill="{item.fill}" stroke="{item.stroke}" '
                       f'stroke-width="{item.width}"/>')
        elif isinstance(item, _Text):
            style = (' font-weight="bold"' if item.bold else "") + \
                    (' stroke="#ffffff" stroke-width="3" paint-order="stroke"' if item.halo else "")
            out.append(f'<text x="{_n(item.x)}" y="{_n(item.y)}" font-size="{item.size}" fill="{item.color}" '
                       f'text-anchor="{item.anchor}"{style}>{_x(item.text)}</text>')
        else:
            d = f"M{_n(item.start[0])},{_n(item.start[1])}"
            for seg in item.segments:
                d += (" L" if len(seg) == 1 else " C") + " ".join(f"{_n(px)},{_n(py)}" for px, py in seg)
            paint = f'fill="{item.fill}"' if item.fill else 'fill="none"'
            dash = ' stroke-dasharray="5,3"' if item.dashed else ""
            out.append(f'<path d="{d}{" Z" if item.fill else ""}" {paint} stroke="{item.stroke}" '
                       f'stroke-width="{item.width}"{dash}/>')

    for item in scene.items:
        emit(item)
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _x(text: str) -> str:
    return html.escape(text, quote=True)


def _png(scene: _Scene) -> bytes:
    """Paint the scene with matplotlib's Agg canvas (no pyplot, no global backend switch)."""
    from matplotlib import patheffects
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import FancyBboxPatch, PathPatch
    from matplotlib.path import Path as MPath

    px = 0.75  # points per pixel at 96 dpi
    fig = Figure(figsize=(scene.width / 96, scene.height / 96), dpi=96)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, scene.width)
    ax.set_ylim(scene.height, 0)
    ax.axis("off")
    order = iter(range(1, 1_000_000))  # paint in scene order, as the SVG does

    def paint(item) -> None:
        if isinstance(item, _Group):
            for sub in item.items:
                paint(sub)
        elif isinstance(item, _Rect):
            style = f"round,pad=0,rounding_size={item.radius}" if item.radius else "square,pad=0"
            ax.add_patch(FancyBboxPatch((item.x, item.y), item.w, item.h, boxstyle=style,
                                        facecolor=item.fill, edgecolor=item.stroke,
                                        linewidth=item.width * px, zorder=next(order)))
        elif isinstance(item, _Text):
            effects = [patheffects.withStroke(linewidth=3 * px, foreground="#ffffff")] if item.halo else None
            ax.text(item.x, item.y, item.text, fontsize=item.size * px, color=item.color,
                    ha={"start": "left", "middle": "center", "end": "right"}[item.anchor],
                    va="baseline", fontweight="bold" if item.bold else "normal",
                    path_effects=effects, zorder=next(order))
        else:
            verts, codes = [item.start], [MPath.MOVETO]
            for seg in item.segments:
                verts.extend(seg)
                codes.extend([MPath.LINETO] if len(seg) == 1 else [MPath.CURVE4] * 3)
            if item.fill:
                verts.append(item.start)
                codes.append(MPath.CLOSEPOLY)
            ax.add_patch(PathPatch(MPath(verts, codes), facecolor=item.fill or "none",
                                   edgecolor=item.stroke, linewidth=item.width * px,
                                   linestyle=(0, (5, 3)) if item.dashed else "solid",
                                   zorder=next(order)))

    for item in scene.items:
        paint(item)
    # big diagrams at 1x, small ones sharper: keeps the file of a 60-block graph moderate
    dpi = 96 * min(2.0, max(1.0, 3000 / max(scene.width, scene.height)))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, facecolor="#ffffff", metadata={"Software": None})
    return buf.getvalue()
