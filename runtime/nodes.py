"""One entry of a graph: a block (a type with parameters) or a subgraph, with its input wiring.

A :class:`Node` is what a graph file's ``blocks:`` entry says, before anything is built. Its
``inputs`` map each input port to a source: ``block.port``, ``sub.port`` (a subgraph's exposed
output) or ``inputs.NAME`` (the enclosing graph's own input); the key ``"*"`` with a bare block
name (``{"*": robot}``) connects every remaining input to the same-named output of that block.
"""

from __future__ import annotations

import builtins
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from .block import Block
from .errors import GraphError, Location
from .fileformat import ALL_INPUTS as ALL
from .registry import resolve
from .yamlio import Positions

if TYPE_CHECKING:
    from .graph import Graph


@dataclass
class Node:
    """A block of a graph: a leaf block type with params, or a subgraph with overrides."""

    name: str
    type: str | None = None
    params: dict[str, Any] = field(default_factory=dict)
    inputs: dict[str, str] = field(default_factory=dict)
    rate: int | None = None  # None: the block type's own rate
    doc: str | None = None
    graph: Graph | None = None
    graph_file: str | None = None
    pos: Positions | None = None
    path: tuple = ()
    cls: builtins.type[Block] | None = None  # set when added in code (the class may not be importable)

    @property
    def is_subgraph(self) -> bool:
        return self.graph is not None

    @property
    def subgraph(self) -> Graph:
        """The graph of a subgraph entry."""
        if self.graph is None:
            raise GraphError(f"'{self.name}' is a block, not a subgraph", self.where())
        return self.graph

    def where(self, *sub: Any, key: bool = False) -> Location | None:
        """Location of this node's entry (or a field of it) in its graph file."""
        if self.pos is None:
            return None
        return self.pos.at(self.path + sub, key=key)

    def block_class(self) -> builtins.type[Block]:
        if self.cls is not None:
            return self.cls
        if self.type is None:
            raise GraphError(f"'{self.name}' is a subgraph, not a block", self.where())
        try:
            return resolve(self.type)
        except GraphError as exc:
            raise GraphError(exc.message, self.where("type")) from None


def parse_ref(ref: str) -> tuple[str, str]:
    """'a.b.port' -> ('a.b', 'port')."""
    head, _, port = ref.rpartition(".")
    if not head:
        raise GraphError(f"'{ref}' is not a 'block.port' reference")
    return head, port


def source_block(port: str, ref: str) -> str:
    """The block (or 'inputs') an entry of ``inputs:`` reads from: 'robot' for both
    ``FC1: robot.FC1`` and ``"*": robot``."""
    return ref if port == ALL else parse_ref(ref)[0]
