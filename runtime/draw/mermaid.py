"""Mermaid: the diagram as a flowchart for Markdown pages. Mermaid has no ports, so each wire is
labelled 'out→in'."""

from __future__ import annotations

from .model import Diagram, legend
from .style import DELAY_MARK, MEANING, STATEFUL, colours


def source(d: Diagram) -> str:
    """A Mermaid flowchart, left to right, subgraphs as nested subgraphs."""
    kids, members = d.tree(), d.members()
    ids = {b: f"n{i}" for i, b in enumerate(d.boxes)}
    sub_ids = {c: f"c{i}" for i, c in enumerate(d.clusters)}
    out = ["flowchart LR", f"  %% {_m(d.title)}"]

    def emit(prefix: str, indent: str) -> None:
        for box in members[prefix]:
            text = _m(box.title) if box.terminal else f"<b>{_m(box.title)}</b><br/>{_m(box.subtitle)}"
            out.append(f"{indent}{ids[box.id]}{_shape(box.kind).format(text)}:::{box.kind or 'block'}")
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
    out += _legend(d)
    for kind in dict.fromkeys(b.kind for b in d.boxes.values()):
        fill, stroke = colours(kind)
        out.append(f"  classDef {kind or 'block'} fill:{fill},stroke:{stroke}")
    return "\n".join(out) + "\n"


def _shape(kind: str) -> str:
    """A box's node shape: a state's rounded, a terminal's a stadium, a closed subgraph's a
    subroutine (double sides)."""
    if kind in STATEFUL:
        return '("{}")'
    return {"input": '(["{}"])', "output": '(["{}"])', "subgraph": '[["{}"]]'}.get(kind, '["{}"]')


def _m(text: str) -> str:
    """Text in a quoted Mermaid label: its quote, entity and markup characters as entity codes."""
    return "".join(f"#{ord(c)};" if c in '"#&<>' else c for c in " ".join(text.splitlines()))


def _legend(d: Diagram) -> list[str]:
    """The legend as a subgraph: a sample node of each kind of box, a sample link of each wire."""
    out = ['  subgraph legend["Legend"]', "    direction LR"]
    links = []
    for i, key in enumerate(legend(d)):
        text = _m(MEANING[key])
        if key in ("wire", "delay wire"):
            arrow = "-.->" if key == "delay wire" else "-->"
            out.append(f'    k{i}a[" "]:::legend')
            out.append(f'    k{i}b[" "]:::legend')
            links.append(f'  k{i}a {arrow}|"{text}"| k{i}b')
        elif key in ("const", "cluster"):
            out.append(f'    k{i}["{text}"]:::legend')
        else:
            kind = next(b.kind for b in d.boxes.values() if b.terminal) if key == "terminal" else key
            out.append(f"    k{i}{_shape(kind).format(text)}:::{kind or 'block'}")
    out.append("  end")
    return [*out, *links, "  classDef legend fill:#ffffff,stroke:#cccccc"]
