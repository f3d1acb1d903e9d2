"""The look every format shares: colours by block kind, the wire colours, the delay mark."""

from __future__ import annotations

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
    "subgraph": ("#f5f6f8", "#8c929c"),  # a subgraph drawn as one box: a cluster, closed
}
STATEFUL = ("neuron", "delay")
CLUSTER_FILLS = ("#f5f6f8", "#e9ecf1")  # alternate with depth so nested clusters read apart
INK, GREY, WIRE, DELAY_WIRE = "#222222", "#888888", "#555555", "#b03a2e"


def colours(kind: str) -> tuple[str, str]:
    """(fill, stroke) of a box of this kind."""
    return STYLE.get(kind, STYLE[""])


#: what each mark means, in the order every legend lists them: a box kind ("" a plain block),
#: "cluster", "terminal", "const" (a constant input), "wire", "delay wire"
MEANING = {
    "neuron": "neuron (holds state)",
    "delay": "delay (holds state)",
    "source": "source",
    "robot": "robot",
    "": "block",
    "subgraph": "subgraph, closed (--depth)",
    "cluster": "subgraph",
    "terminal": "graph input, output",
    "const": "constant input, no wire",
    "wire": "value of this tick",
    "delay wire": f"{DELAY_MARK} value of the previous tick (a state)",
}
