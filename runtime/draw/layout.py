"""The built-in layered layout: where every box, cluster and wire of a diagram goes, without Graphviz.

A box's layer is its longest path from the sources, so the diagram reads left to right; the
wires that close a loop are drawn backwards.
"""

from __future__ import annotations

import networkx as nx

from .model import Box, Diagram, Wire, common, depth, inside, parent

MARGIN, TITLE_HEAD = 16.0, 34.0
EDGE = 28.0  # left and right of the outer layers, for wires that turn back there
HEAD, ROW = 32.0, 14.0  # a block's title band, one port row
PAD, CLUSTER_HEAD = 12.0, 22.0
GAP_X, GAP_Y, LANE_GAP = 36.0, 14.0, 8.0
MIN_COL = 24.0
ARROW = 7.0
ROUNDS = 12  # barycentre passes; the layout settles well before this on the graphs we draw

Point = tuple[float, float]
Segment = tuple[Point, ...]  # (point,) a line to it, (c1, c2, point) a cubic curve to it
Key = tuple[str, str]  # what is stacked in a layer: ("n", box or lane) or ("c", cluster prefix)


def text_width(text: str, size: float, bold: bool = False) -> float:
    # an estimate good enough for sans-serif: the layout must not depend on installed fonts
    return len(text) * size * (0.66 if bold else 0.6)


def _box_size(box: Box) -> tuple[float, float]:
    if box.terminal:
        return max(40.0, text_width(box.title, 10) + 22), 22.0
    ports = (
        max((text_width(p.label, 9) for p in box.ins), default=0)
        + max((text_width(p.label, 9) for p in box.outs), default=0)
        + 24
    )
    w = max(text_width(box.title, 11, True), text_width(box.subtitle, 9), ports, 48) + 16
    return w, HEAD + max(len(box.ins), len(box.outs)) * ROW + 6


def _layers(d: Diagram) -> tuple[dict[str, int], set[Wire]]:
    """Layer of every box (longest path from the sources) and the wires that run backwards."""
    rank = {b: i for i, b in enumerate(d.boxes)}
    dag: nx.DiGraph[str] = nx.DiGraph()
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


class Layout:
    """Layered (Sugiyama-style) placement: wires longer than one layer run through lanes in the
    layers between, and every block, lane and cluster settles at the height its neighbours pull
    it to, stacked without overlap in each layer."""

    def __init__(self, d: Diagram):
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
        if box.terminal:
            return 0.0
        return HEAD + index * ROW + ROW / 2 - self.h[node] / 2

    def _lanes(self) -> None:
        self.chain: dict[Wire, list[str]] = {}
        self.links: dict[str, list[tuple[str, float, float]]] = {n: [] for n in self.layer}
        for w in self.d.wires:
            a, b = self.layer[w.src], self.layer[w.dst]
            # a backward wire also takes a lane in its end layers, to pass above or below its ends
            steps = range(a, b - 1, -1) if w in self.back else range(a + 1, b)
            home = common(self.cluster[w.src], self.cluster[w.dst])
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
            dys = [
                self.port_dy(w.src, "out", w.src_port),
                *[0.0] * len(lanes),
                self.port_dy(w.dst, "in", w.dst_port),
            ]
            for i in range(len(chain) - 1):
                p, q, dp, dq = chain[i], chain[i + 1], dys[i], dys[i + 1]
                self.links[p].append((q, dp, dq))
                self.links[q].append((p, dq, dp))

    def _columns(self) -> None:
        n = max(self.layer.values(), default=0) + 1
        width = [MIN_COL] * n
        self.span: dict[Key, tuple[int, int]] = {("c", ""): (0, n - 1)}
        for node, L in self.layer.items():
            width[L] = max(width[L], self.w[node] + 2 * PAD * depth(self.cluster[node]))
            self.span[("n", node)] = (L, L)
            c = self.cluster[node]
            while c:
                lo, hi = self.span.get(("c", c), (L, L))
                self.span[("c", c)] = (min(lo, L), max(hi, L))
                c = parent(c)
        for c, label in self.d.clusters.items():  # a cluster's label must fit inside it
            lo, hi = self.span[("c", c)]
            need = text_width(label, 10, True) + 2 * PAD * depth(c)
            have = sum(width[lo : hi + 1]) + GAP_X * (hi - lo)
            width[hi] += max(0.0, need - have)
        self.col_w = width
        self.col_x = [EDGE + sum(width[:L]) + GAP_X * L for L in range(n)]
        self.width = self.col_x[-1] + width[-1] + EDGE

    def _place(self) -> None:
        self.children: dict[str, list[Key]] = {"": [], **{c: [] for c in self.d.clusters}}
        for c in self.d.clusters:
            self.children[parent(c)].append(("c", c))
        for node in self.layer:
            self.children[self.cluster[node]].append(("n", node))
        self.members = {c: [n for n in self.layer if inside(self.cluster[n], c)] for c in self.d.clusters}
        first = {("n", n): r for n, r in self.rank.items()}
        first.update({("c", c): min(self.rank[n] for n in ms) for c, ms in self.members.items()})
        for kids in self.children.values():
            kids.sort(key=first.__getitem__)
        self.height: dict[Key, float] = {("n", n): self.h[n] for n in self.layer}
        self.rel: dict[Key, float] = {}
        self.top: dict[Key, float] = {}
        # deepest clusters first: a cluster's height is known before its parent stacks it
        inner_first = sorted(self.d.clusters, key=depth, reverse=True) + [""]
        for _ in range(ROUNDS):
            pull = self._pulls() if self.top else {}
            for c in inner_first:
                self._stack(c, pull)
            top: dict[Key, float] = {}
            self._absolute("", 0.0, top)
            if top == self.top:
                break
            self.top = top
        self.total_height = self.height[("c", "")]

    def _pulls(self) -> dict[Key, float]:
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

    def _stack(self, c: str, pull: dict[Key, float]) -> None:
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

    def _absolute(self, c: str, y0: float, top: dict[Key, float]) -> None:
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
        inset = PAD * (depth(c) - 1)
        x0, x1 = self.col_x[lo] + inset, self.col_x[hi] + self.col_w[hi] - inset
        return x0, self.top[("c", c)], x1 - x0, self.height[("c", c)]

    def port(self, node: str, side: str, index: int) -> Point:
        x, y, w, h = self.box(node)
        return (x + w if side == "out" else x), y + h / 2 + self.port_dy(node, side, index)

    def path(self, w: Wire) -> tuple[Point, list[Segment]]:
        """The wire as a start point and segments: (point,) a line, (c1, c2, point) a curve."""
        start = self.port(w.src, "out", w.src_port)
        tip = self.port(w.dst, "in", w.dst_port)
        end = (tip[0] - ARROW + 1, tip[1])
        lanes = self.chain[w][1:-1]
        turn = GAP_X * 0.45
        segs: list[Segment] = []
        here = start

        def curve(to: Point, out_dx: float | None = None, in_dx: float | None = None) -> None:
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
