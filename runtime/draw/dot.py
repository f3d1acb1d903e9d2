"""Graphviz: the diagram as dot source, and the ``dot`` program that lays it out.

Every block is an HTML-like record node with one port per block port, so a wire leaves and
enters at its port; subgraphs are nested clusters, the graph's inputs and outputs rank first and
last.
"""

from __future__ import annotations

import subprocess

from ..errors import GraphError
from .model import Box, Diagram, depth, legend
from .style import CLUSTER_FILLS, DELAY_MARK, DELAY_WIRE, GREY, MEANING, STATEFUL, WIRE, colours

LEGEND_COLUMNS = 4  # legend entries per row
LEGEND_HEAD = '<font point-size="9">Legend</font>'


def source(d: Diagram) -> str:
    """Graphviz source: HTML-like record nodes with one port per block port."""
    kids, members = d.tree(), d.members()
    number = {c: i for i, c in enumerate(d.clusters)}
    out = [
        f"digraph {_q(d.title)} {{",
        f'  graph [rankdir=LR, newrank=true, nodesep=0.25, ranksep=0.6, fontname="Helvetica", '
        f"fontsize=13, labelloc=t, labeljust=l, label=<{_title(d)}>];",
        '  node [shape=plain, fontname="Helvetica", fontsize=10];',
        f'  edge [fontname="Helvetica", fontsize=9, color="{WIRE}", arrowsize=0.6];',
    ]

    def emit(prefix: str, indent: str) -> None:
        for box in members[prefix]:
            out.append(f"{indent}{_q(box.id)} [label=<{_label(box)}>];")
        for sub in kids[prefix]:
            fill = CLUSTER_FILLS[(depth(sub) - 1) % 2]
            out.append(f"{indent}subgraph cluster_{number[sub]} {{")
            out.append(
                f'{indent}  graph [label={_q(d.clusters[sub])}, style="rounded,filled", '
                f'fillcolor="{fill}", color="#aaaaaa", fontsize=10];'
            )
            emit(sub, indent + "  ")
            out.append(f"{indent}}}")

    emit("", "  ")
    for kind, rank in (("input", "min"), ("output", "max")):
        ends = [_q(b.id) for b in d.boxes.values() if b.kind == kind]
        if ends:
            out.append(f"  {{rank={rank}; {'; '.join(ends)};}}")
    for w in d.wires:
        style = (
            (f' [style=dashed, color="{DELAY_WIRE}", fontcolor="{DELAY_WIRE}", label="{DELAY_MARK}"]')
            if w.delay
            else ""
        )
        out.append(f"  {_q(w.src)}:o{w.src_port}:e -> {_q(w.dst)}:i{w.dst_port}:w{style};")
    out.append("}")
    return "\n".join(out) + "\n"


def run(text: str, fmt: str) -> bytes:
    """Lay out and render the dot source ``text`` with the Graphviz ``dot`` program (``fmt``: svg, png)."""
    proc = subprocess.run(["dot", f"-T{fmt}"], input=text.encode("utf-8"), capture_output=True)
    if proc.returncode != 0:
        raise GraphError(f"Graphviz dot failed: {proc.stderr.decode('utf-8', 'replace').strip()}")
    return proc.stdout


def _title(d: Diagram) -> str:
    """The graph's label: its title over the legend, as an HTML-like table."""
    cells = [
        f'<td>{_sample(k)}</td><td align="left"><font point-size="10">{_h(MEANING[k])}</font></td>'
        for k in legend(d)
    ]
    rows = ["".join(cells[i : i + LEGEND_COLUMNS]) for i in range(0, len(cells), LEGEND_COLUMNS)]
    return (
        f'<table border="0" cellspacing="2" cellpadding="1"><tr><td colspan="{2 * LEGEND_COLUMNS}" '
        f'align="left"><b>{_h(d.title)}</b></td></tr>'
        + "".join(f"<tr><td>{LEGEND_HEAD if i == 0 else ''}</td>{r}</tr>" for i, r in enumerate(rows))
        + "</table>"
    )


def _sample(key: str) -> str:
    """The mark of a legend entry, as an HTML-like label cell's content."""
    if key in ("wire", "delay wire"):
        color = DELAY_WIRE if key == "delay wire" else WIRE
        return f'<font color="{color}">{"- - -" if key == "delay wire" else "———"}&gt;</font>'
    if key == "const":
        return f'<font color="{GREY}">x=1</font>'
    fill, stroke = colours("input" if key == "terminal" else key)
    if key == "cluster":
        fill, stroke = CLUSTER_FILLS[0], "#aaaaaa"
    look = ' style="rounded"' if key in (*STATEFUL, "terminal", "cluster", "subgraph") else ""
    border = 2 if key in STATEFUL else 1
    size = ("18", "4") if key == "subgraph" else ("22", "8")
    table = (
        f'<table border="{border}" cellborder="0" cellspacing="0" bgcolor="{fill}" color="{stroke}"{look}>'
        f'<tr><td width="{size[0]}" height="{size[1]}"></td></tr></table>'
    )
    return _double(table, fill, stroke) if key == "subgraph" else table


def _label(box: Box) -> str:
    fill, stroke = colours(box.kind)
    look = ' style="rounded"' if box.kind in STATEFUL or box.terminal or box.closed else ""
    border = 2 if box.kind in STATEFUL else 1
    head = (
        f'<table border="{border}" cellborder="0" cellspacing="0" cellpadding="2" '
        f'bgcolor="{fill}" color="{stroke}"{look}>'
    )
    if box.terminal:
        port = "o0" if box.kind == "input" else "i0"
        return f'{head}<tr><td port="{port}" cellpadding="3">{_h(box.title)}</td></tr></table>'
    rows = [
        f'<tr><td colspan="2" cellpadding="4"><b>{_h(box.title)}</b><br/>'
        f'<font point-size="8" color="#555555">{_h(box.subtitle)}</font></td></tr>'
    ]
    for i in range(max(len(box.ins), len(box.outs))):
        left = right = "<td></td>"
        if i < len(box.ins):
            p = box.ins[i]
            text = f'<font color="{GREY}">{_h(p.label)}</font>' if p.const else _h(p.label)
            left = f'<td port="i{i}" align="left">{text}</td>'
        if i < len(box.outs):
            right = f'<td port="o{i}" align="right">{_h(box.outs[i].label)}</td>'
        rows.append(f"<tr>{left}{right}</tr>")
    table = head + "".join(rows) + "</table>"
    return _double(table, fill, stroke) if box.closed else table


def _double(table: str, fill: str, stroke: str) -> str:
    """A closed subgraph's double outline: its table inside a second one."""
    return (
        f'<table border="1" cellborder="0" cellspacing="0" cellpadding="1" bgcolor="{fill}" '
        f'color="{stroke}" style="rounded"><tr><td>{table}</td></tr></table>'
    )


def _q(text: str) -> str:
    """A Graphviz quoted string."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _h(text: str) -> str:
    """Text inside a Graphviz HTML-like label (it knows only the XML entities)."""
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")
