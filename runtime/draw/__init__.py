"""Wiring diagrams of a graph: Graphviz source, Mermaid, and SVG/PNG with or without Graphviz.

The picture is read off the flat graph, so it shows what runs: every leaf block with its named
input ports (left) and output ports (right), subgraphs as nested clusters, the graph's own inputs
and outputs as terminals. A wire whose source output shows a state (a neuron's, a delay's)
carries the value of the previous tick: it is dashed, red, and marked z⁻¹ at its source port.

``.svg``/``.png`` go through Graphviz ``dot`` when it is on PATH; otherwise a built-in layered
layout draws them (written as SVG text, or painted by matplotlib), so a plain pip install can draw.

One idea per module, each importing only those before it: ``style`` (the look), ``model`` (the
diagram read off the graph), ``dot`` and ``mermaid`` (source for other programs), ``layout``
(the built-in placement), ``scene`` (the placed diagram as shapes), ``paint`` (shapes to SVG, PNG),
``comments`` (a graph file's comments on a key) and ``viewer`` (the interactive HTML page; its
script ``viewer.js`` lays the diagram out again in the browser whenever a subgraph opens or closes).

Every format can draw a subgraph closed, as one box with its inputs and outputs as ports
(``depth``), and carries a legend of the marks it uses.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import GraphError
from ..files import write_atomic
from . import dot, mermaid, paint, viewer
from .layout import Layout
from .model import diagram
from .scene import Scene, compose
from .style import DELAY_MARK, STYLE

if TYPE_CHECKING:
    from ..graph import Graph

__all__ = [
    "draw",
    "to_svg",
    "to_png",
    "to_dot",
    "to_mermaid",
    "to_html",
    "DELAY_MARK",
    "STYLE",
    "SUFFIXES",
    "ENGINES",
    "ENGINE_ENV",
]

SUFFIXES = (".svg", ".png", ".dot", ".mmd", ".html")
ENGINES = ("auto", "graphviz", "builtin")
#: picks the engine when ``draw(..., engine=None)``, e.g. to force the built-in layout
ENGINE_ENV = "CPGFLOW_DRAW_ENGINE"


def draw(
    graph: Graph, path: str | os.PathLike[str], engine: str | None = None, depth: int | None = None
) -> Path:
    """Write the wiring diagram of ``graph``; the suffix picks the format (.svg .png .dot .mmd
    .html, the interactive viewer).

    ``engine`` lays out .svg and .png: "graphviz" (the ``dot`` program), "builtin" (pure Python),
    or "auto" (dot when installed); None reads $CPGFLOW_DRAW_ENGINE, else "auto". ``depth``
    draws that many levels: the graph's own blocks are level 1, a subgraph at level ``depth`` is
    one box (None: every subgraph open; the viewer opens and closes them on a click).
    """
    path = Path(path)
    writers: dict[str, Callable[[], str | bytes]] = {
        ".svg": lambda: to_svg(graph, engine, depth),
        ".png": lambda: to_png(graph, engine, depth),
        ".dot": lambda: to_dot(graph, depth),
        ".mmd": lambda: to_mermaid(graph, depth),
        ".html": lambda: to_html(graph, depth),
    }
    writer = writers.get(path.suffix.lower())
    if writer is None:
        raise GraphError(
            f"cannot draw to '{path.name}': the suffix picks the format, one of {', '.join(SUFFIXES)}"
        )
    write_atomic(path, writer())
    return path


def to_svg(graph: Graph, engine: str | None = None, depth: int | None = None) -> str:
    """The diagram as SVG text (what Jupyter shows for a Graph)."""
    if _use_graphviz(engine):
        return dot.run(to_dot(graph, depth), "svg").decode("utf-8")
    return paint.svg(_builtin(graph, depth))


def to_png(graph: Graph, engine: str | None = None, depth: int | None = None) -> bytes:
    if _use_graphviz(engine):
        return dot.run(to_dot(graph, depth), "png")
    return paint.png(_builtin(graph, depth))


def to_dot(graph: Graph, depth: int | None = None) -> str:
    """Graphviz source: HTML-like record nodes with one port per block port."""
    return dot.source(diagram(graph, depth))


def to_mermaid(graph: Graph, depth: int | None = None) -> str:
    """A Mermaid flowchart; Mermaid has no ports, so each wire is labelled 'out→in'."""
    return mermaid.source(diagram(graph, depth))


def to_html(graph: Graph, depth: int | None = None) -> str:
    """The interactive viewer: one HTML file with its script and style inline, no network."""
    return viewer.page(graph, depth)


def _builtin(graph: Graph, depth: int | None) -> Scene:
    return compose(Layout(diagram(graph, depth)))


def _use_graphviz(engine: str | None) -> bool:
    engine = engine or os.environ.get(ENGINE_ENV) or "auto"
    if engine not in ENGINES:
        raise GraphError(f"unknown drawing engine '{engine}': use one of {', '.join(ENGINES)}")
    found = engine != "builtin" and shutil.which("dot") is not None
    if engine == "graphviz" and not found:
        raise GraphError(
            "drawing engine 'graphviz' needs the Graphviz 'dot' program on PATH; "
            "install Graphviz, or use engine='builtin'"
        )
    return found
