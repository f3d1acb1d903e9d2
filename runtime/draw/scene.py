"""The scene: a laid-out diagram as shapes to paint (rectangles, texts, paths, in groups that carry
each block's, wire's and cluster's name and tooltip), so SVG and PNG paint the same picture."""

from __future__ import annotations

from dataclasses import dataclass, field

from .layout import ARROW, HEAD, MARGIN, Layout, Point, Segment, text_width
from .model import Box, depth, legend
from .style import CLUSTER_FILLS, DELAY_MARK, DELAY_WIRE, GREY, INK, MEANING, STATEFUL, WIRE, colours

LEGEND_ROW, SAMPLE = 20.0, 26.0  # a legend's row height, the width of a mark's sample


@dataclass
class Rect:
    x: float
    y: float
    w: float
    h: float
    fill: str
    stroke: str
    width: float = 1.0
    radius: float = 0.0


@dataclass
class Text:
    x: float
    y: float  # baseline
    text: str
    size: float
    color: str = INK
    anchor: str = "start"  # start | middle | end
    bold: bool = False
    halo: bool = False  # a white outline keeps it readable over wires


@dataclass
class Path:
    start: Point
    segments: list[Segment]
    stroke: str
    width: float = 1.0
    dashed: bool = False
    fill: str | None = None  # closed and filled when set


@dataclass
class Group:
    kind: str  # the SVG class
    tip: str  # tooltip
    attrs: dict[str, str] = field(default_factory=dict)
    items: list[Item] = field(default_factory=list)


@dataclass
class Scene:
    title: str
    width: float
    height: float
    items: list[Item]


Item = Rect | Text | Path | Group


def compose(lay: Layout) -> Scene:
    """The shapes of a laid-out diagram, in painting order: clusters, wires, then boxes."""
    d = lay.d
    items: list[Item] = [Text(MARGIN, MARGIN + 8, d.title, 13, bold=True)]
    for c in sorted(d.clusters, key=depth):  # outer first, so inner ones paint over them
        x, y, w, h = lay.cluster_box(c)
        items.append(
            Group(
                "cluster",
                d.clusters[c],
                {"data-cluster": c},
                [
                    Rect(x, y, w, h, CLUSTER_FILLS[(depth(c) - 1) % 2], "#aaaaaa", 1.0, 10.0),
                    Text(x + 9, y + 15, d.clusters[c], 10, "#555555", bold=True),
                ],
            )
        )
    marked = set()
    for wire in d.wires:
        color = DELAY_WIRE if wire.delay else WIRE
        start, segs = lay.path(wire)
        tip = lay.port(wire.dst, "in", wire.dst_port)
        arrow = Path(
            (tip[0] - ARROW, tip[1] - 3.5),
            [(tip,), ((tip[0] - ARROW, tip[1] + 3.5),)],
            color,
            1.0,
            fill=color,
        )
        group = Group(
            "wire delay" if wire.delay else "wire",
            d.tip(wire),
            {
                "data-from": d.boxes[wire.src].ref("out", wire.src_port),
                "data-to": d.boxes[wire.dst].ref("in", wire.dst_port),
            },
            [Path(start, segs, color, 1.2, wire.delay), arrow],
        )
        if wire.delay and (wire.src, wire.src_port) not in marked:  # one mark per source port
            marked.add((wire.src, wire.src_port))
            group.items.append(Text(start[0] + 4, start[1] - 4, DELAY_MARK, 9, DELAY_WIRE, halo=True))
        items.append(group)
    for box in d.boxes.values():
        items.append(_box_group(lay, box))
    key, width, height = legend_group(legend(d), lay.width, lay.total_height)
    items.append(key)
    return Scene(d.title, width, height, items)


def legend_group(keys: list[str], width: float, top: float) -> tuple[Group, float, float]:
    """The legend below the diagram, its entries in rows as wide as the diagram (at least 480):
    the group, and the scene's width and height with it."""
    width = max(width, 480.0)
    group = Group("legend", "legend", {"data-legend": ""}, [Text(MARGIN, top + 12, "Legend", 10, bold=True)])
    x, y = MARGIN + 52, top
    for k in keys:
        w = SAMPLE + 8 + text_width(MEANING[k], 10) + 18
        if x + w > width - MARGIN and x > MARGIN + 52:
            x, y = MARGIN + 52, y + LEGEND_ROW
        group.items += [*_sample(k, x, y + 4), Text(x + SAMPLE + 8, y + 12, MEANING[k], 10)]
        x += w
    return group, width, y + LEGEND_ROW + MARGIN


def _sample(key: str, x: float, y: float) -> list[Item]:
    """The mark of legend entry ``key``, SAMPLE wide and 11 high, at (x, y)."""
    mid = y + 5.5
    if key in ("wire", "delay wire"):
        color = DELAY_WIRE if key == "delay wire" else WIRE
        return [
            Path((x, mid), [((x + SAMPLE - ARROW, mid),)], color, 1.2, key == "delay wire"),
            Path(
                (x + SAMPLE - ARROW, mid - 3.5),
                [((x + SAMPLE, mid),), ((x + SAMPLE - ARROW, mid + 3.5),)],
                color,
                1.0,
                fill=color,
            ),
        ]
    if key == "const":
        return [Rect(x, mid - 2.5, 5, 5, GREY, GREY, 0.5, 2.5), Text(x + 8, y + 9, "x=1", 9, GREY)]
    if key == "cluster":
        return [Rect(x, y, SAMPLE, 11, CLUSTER_FILLS[0], "#aaaaaa", 1.0, 4.0)]
    if key == "terminal":
        return [Rect(x, y, SAMPLE, 11, *colours("input"), 1.0, 5.5)]
    return _outline(key, x, y, SAMPLE, 11, 4.0 if key in (*STATEFUL, "subgraph") else 1.0)


def _outline(kind: str, x: float, y: float, w: float, h: float, radius: float) -> list[Item]:
    """A box's outline in the look of its kind: a state's bold, a closed subgraph's double."""
    fill, stroke = colours(kind)
    rect = Rect(x, y, w, h, fill, stroke, 1.8 if kind in STATEFUL else 1.0, radius)
    if kind != "subgraph":
        return [rect]
    return [rect, Rect(x + 2.5, y + 2.5, w - 5, h - 5, "none", stroke, 0.7, max(radius - 2.5, 1.0))]


def _box_group(lay: Layout, box: Box) -> Group:
    x, y, w, h = lay.box(box.id)
    fill, stroke = colours(box.kind)
    if box.terminal:
        px = x + w if box.kind == "input" else x
        ref = box.ref("out" if box.kind == "input" else "in", 0)
        return Group(
            f"terminal {box.kind}",
            ref,
            {"data-terminal": ref},
            [
                Rect(x, y, w, h, fill, stroke, 1.0, h / 2),
                Text(x + w / 2, y + h / 2 + 3.5, box.title, 10, anchor="middle"),
                Rect(px - 2.5, y + h / 2 - 2.5, 5, 5, stroke, stroke, 0.5, 2.5),
            ],
        )
    items: list[Item] = [
        *_outline(box.kind, x, y, w, h, 8.0 if box.kind in STATEFUL or box.closed else 3.0),
        Text(x + w / 2, y + 15, box.title, 11, anchor="middle", bold=True),
        Text(x + w / 2, y + 27, box.subtitle, 9, "#666666", anchor="middle"),
        Path((x, y + HEAD), [((x + w, y + HEAD),)], stroke, 0.5),
    ]
    for side, ports in (("in", box.ins), ("out", box.outs)):
        for i, p in enumerate(ports):
            px, py = lay.port(box.id, side, i)
            color = GREY if p.const else INK
            items.append(Rect(px - 2.5, py - 2.5, 5, 5, GREY if p.const else stroke, stroke, 0.5, 2.5))
            dx, anchor = (6, "start") if side == "in" else (-6, "end")
            items.append(Text(px + dx, py + 3.5, p.label, 9, color, anchor))
    tip = f"{box.id}: {box.subtitle}"
    if box.closed:
        return Group("subgraph", tip, {"data-subgraph": box.id}, items)
    return Group(f"block {box.kind}".strip(), tip, {"data-block": box.id}, items)
