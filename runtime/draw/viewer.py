"""The interactive wiring viewer: one HTML page with its data, script and style inline.

The page needs no network: the diagram read off the graph (every block, wire and subgraph, and
how each subgraph is drawn as one box) is embedded as JSON, and ``viewer.js`` lays it out and
draws it in the browser, so a subgraph opens and closes on a click. A click on a block shows its
type, ports, parameters (with where each is set and the graph file's comment on it) and docs.
The same graph gives the same bytes.
"""

from __future__ import annotations

import html
import inspect
import json
from importlib import resources
from typing import TYPE_CHECKING, Any

from ..block import Port, shown
from .comments import Comments
from .model import Diagram, diagram, inside, legend
from .paint import svg
from .scene import Scene, legend_group
from .style import CLUSTER_FILLS, DELAY_MARK, DELAY_WIRE, GREY, INK, MEANING, STATEFUL, STYLE, WIRE

if TYPE_CHECKING:
    from ..flatten import FlatBlock, FlatGraph
    from ..graph import Graph


def page(graph: Graph, levels: int | None = None) -> str:
    """The viewer of ``graph``, its subgraphs below level ``levels`` closed at first."""
    flat = graph.validate()
    d = diagram(graph)
    data = {
        "title": d.title,
        "depth": levels,
        "style": {k: list(v) for k, v in STYLE.items()},
        "look": {
            "ink": INK,
            "grey": GREY,
            "wire": WIRE,
            "delay": DELAY_WIRE,
            "mark": DELAY_MARK,
            "clusters": list(CLUSTER_FILLS),
            "stateful": list(STATEFUL),
        },
        **_contents(flat, d),
    }
    # a viewer can close any subgraph: its legend says how a closed one looks
    keys = [k for k in MEANING if k in legend(d) or (k == "subgraph" and d.clusters)]
    key, width, height = legend_group(keys, 480.0, 0.0)
    key_svg = svg(Scene("legend", width, height, [key]))
    # "</" would end the script element early: JSON allows "<\/" for it
    text = json.dumps(data, ensure_ascii=True, separators=(",", ":")).replace("</", "<\\/")
    folder = resources.files(__package__)
    return _PAGE.format(
        title=html.escape(d.title),
        css=(folder / "viewer.css").read_text(encoding="utf-8"),
        js=(folder / "viewer.js").read_text(encoding="utf-8"),
        data=text,
        legend=key_svg,
    )


def _contents(flat: FlatGraph, d: Diagram) -> dict[str, Any]:
    notes = Comments()
    for scope in _scopes(flat.top):
        g = scope.graph
        if g.origin is not None and g.pos is not None:
            notes.add(g.pos.file, g.origin.text)
    boxes = []
    for box in d.boxes.values():
        entry: dict[str, Any] = {
            "id": box.id,
            "title": box.title,
            "subtitle": box.subtitle,
            "kind": box.kind,
            "cluster": box.cluster,
            "ins": [[p.name, p.label, p.const] for p in box.ins],
            "outs": [[p.name, p.label] for p in box.outs],
        }
        if box.id in flat.blocks:
            entry["info"] = _block_info(flat, flat.blocks[box.id], notes)
        elif box.kind == "input":
            entry["info"] = {"ports": {"in": [], "out": [_port(flat.inputs[box.title])]}}
        else:
            src = flat.outputs[box.id.partition(":")[2]]
            entry["info"] = {"ports": {"in": [_port(flat.port_of(src), str(src))], "out": []}}
        boxes.append(entry)
    clusters = []
    for c, closed in d.closed.items():
        scope = _scope(flat, c)
        node = scope.node
        where = node.where(key=True) if node is not None else None
        blocks = sum(1 for fb in flat.blocks.values() if inside(fb.cluster, c))
        shown_by = {i: box_port for box_port, i in closed.exits.items()}  # out port -> (box, port)
        info = {
            "type": f"subgraph {scope.graph.label}, {blocks} block{'s' if blocks != 1 else ''}",
            "file": str(scope.graph.source) if scope.graph.source else "",
            "where": str(where or ""),
            "doc": scope.graph.doc or "",
            "comment": notes.of_key(where, entry=True),
            "ports": {
                "in": [
                    _port(
                        _bound_port(flat, scope, p.name), str(scope.bindings.get(p.name) or "not connected")
                    )
                    for p in closed.box.ins
                ],
                "out": [
                    _port(_renamed(flat, shown_by[i], p.name)) if i in shown_by else {"name": p.name}
                    for i, p in enumerate(closed.box.outs)
                ],
            },
        }
        clusters.append(
            {
                "id": c,
                "label": d.clusters[c],
                "box": {
                    "title": closed.box.title,
                    "subtitle": closed.box.subtitle,
                    "ins": [[p.name, p.label, p.const] for p in closed.box.ins],
                    "outs": [[p.name, p.label] for p in closed.box.outs],
                },
                "feeds": [list(f) if f else None for f in closed.feeds],
                "exits": {f"{b}#{k}": i for (b, k), i in closed.exits.items()},
                "info": info,
            }
        )
    wires = [[w.src, w.src_port, w.dst, w.dst_port, w.delay] for w in d.wires]
    return {"boxes": boxes, "wires": wires, "clusters": clusters}


def _block_info(flat: FlatGraph, fb: FlatBlock, notes: Comments) -> dict[str, Any]:
    block, node = fb.block, fb.node
    cls = type(block)
    params = []
    lines = set()
    fields = cls.Params.model_fields
    for name, field in fields.items():
        where = _param_origin(flat, fb, name)
        if where is not None and where.file == (node.pos.file if node.pos else None):
            lines.add(where.line)
        params.append(
            {
                "name": name,
                "value": shown(getattr(block.params, name), 200),
                "where": str(where) if where else "default",
                "comment": notes.of_key(where),
                "doc": field.description or "",
            }
        )
    key = node.where(key=True)
    return {
        "type": f"{cls.__name__} ({cls.__module__})",
        "where": str(key or ""),
        "rate": fb.rate,
        "doc": "\n\n".join(t for t in (node.doc, inspect.cleandoc(cls.__doc__ or "")) if t),
        "comment": notes.of_key(key, entry=True, skip=frozenset(lines)),
        "params": params,
        "ports": {
            "in": [
                _port(p, str(fb.inputs[n]) if n in fb.inputs else "not connected")
                for n, p in fb.in_ports.items()
            ],
            "out": [_port(p) for p in fb.out_ports.values()],
        },
    }


def _param_origin(flat: FlatGraph, fb: FlatBlock, name: str) -> Any:
    """Where the value of parameter ``name`` of ``fb`` is written: the outermost subgraph entry
    that overrides it (``params: {member.name: ...}``), else the block's own entry; None if it
    is the block type's default (or was set in code, where no file says it)."""
    parts = fb.name.split(".")
    scope = flat.top
    for i, part in enumerate(parts[:-1]):
        found = _written(scope.graph.nodes[part], ".".join([*parts[i + 1 :], name]))
        if found:
            return found
        scope = scope.subscopes[part]
    return _written(fb.node, name)


def _written(node: Any, key: str) -> Any:
    if key not in node.params or node.pos is None:
        return None
    path = (*node.path, "params", key)
    return node.where("params", key, key=True) if path in node.pos.keys else None


def _port(p: Port, source: str | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {"name": p.name, "dtype": p.dtype, "shape": list(p.shape)}
    out.update({k: v for k, v in (("unit", p.unit), ("doc", p.doc), ("from", source)) if v})
    if p.range:
        out["range"] = list(p.range)
    if p.state:
        out["state"] = p.state
    return out


def _bound_port(flat: FlatGraph, scope: Any, name: str) -> Port:
    """A subgraph's input as a port: typed as what drives it, else as its file declares it."""
    spec, src = scope.graph.inputs[name], scope.bindings.get(name)
    have = flat.port_of(src) if src is not None else Port(name, spec.dtype or "float64", spec.shape or ())
    return Port(name, have.dtype, have.shape, spec.unit, doc=spec.doc or "")


def _renamed(flat: FlatGraph, box_port: tuple[str, int], name: str) -> Port:
    """The output port of a block inside a subgraph, as the subgraph's output ``name``."""
    port = list(flat.blocks[box_port[0]].out_ports.values())[box_port[1]]
    return Port(name, port.dtype, port.shape, port.unit, port.range, port.doc, state=port.state)


def _scope(flat: FlatGraph, prefix: str) -> Any:
    scope = flat.top
    for part in prefix.split("."):
        scope = scope.subscopes[part]
    return scope


def _scopes(scope: Any) -> list[Any]:
    return [scope, *(s for sub in scope.subscopes.values() for s in _scopes(sub))]


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<link rel="icon" href="data:,">
<title>{title} — cpgflow wiring</title>
<style>
{css}</style>
</head>
<body>
<header>
  <strong>{title}</strong>
  <input id="search" type="search" placeholder="find a block…" autocomplete="off" spellcheck="false">
  <ul id="matches"></ul>
  <button id="open-all" type="button">open all</button>
  <button id="close-all" type="button">close all</button>
  <button id="fit" type="button">fit</button>
</header>
<main>
  <svg id="canvas" xmlns="http://www.w3.org/2000/svg"><g id="view"></g></svg>
  <aside>
    <div id="details"><p class="hint">Click a block for its type, ports, parameters and docs.
    Click + or − on a subgraph to open or close it; drag to pan, wheel to zoom.</p></div>
    <details id="legend" open><summary>Legend</summary>{legend}</details>
  </aside>
  <div id="tip" hidden></div>
</main>
<script type="application/json" id="cpgflow-data">{data}</script>
<script>
{js}</script>
</body>
</html>
"""
