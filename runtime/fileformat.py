"""The graph file format, as pydantic models (``cpgflow schema`` prints their JSON Schema).

A graph file reads top to bottom like its wiring diagram; a block names its inputs where they are
consumed, as ``block.port`` (``sub.port`` for a subgraph's exposed output, ``inputs.NAME`` for an
input of the graph itself)::

    name: loop
    blocks:
      drive: {type: Constant, params: {value: 0.5}}
      sum:   {type: Sum, params: {n: 2}, inputs: {in0: drive.y, in1: gain.y}}
      neuron: {type: TanhNeuron, inputs: {x: sum.y}}
      gain:  {type: Gain, params: {k: 1.5}, inputs: {u: neuron.y}}
    probes: [neuron.y]
"""

from __future__ import annotations

import json
import math
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    StrictInt,
    field_validator,
    model_validator,
)

NAME_PATTERN = r"^[A-Za-z_][A-Za-z0-9_]*$"
REF_PATTERN = r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)+$"
RESERVED = {"inputs"}
#: the ``inputs:`` key that connects every remaining input by name: ``{"*": robot}``
ALL_INPUTS = "*"


def _number(value: Any) -> Any:
    """A number as the file wrote it: a bool (``true``) or a string (``"2"``) is not one, nor is
    NaN or infinity."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"must be a number, got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"must be a finite number, got {value!r}")
    return value


#: a finite float written as a number (an int is one, a bool is not)
Number = Annotated[float, BeforeValidator(_number)]


class InputSpec(BaseModel):
    """An input of the graph itself: fed by the including graph, or by ``run(inputs=...)``."""

    model_config = ConfigDict(extra="forbid")
    dtype: Literal["float64", "int64", "bool"] | None = Field(
        None, description="float64, int64 or bool; inferred from consumers if omitted"
    )
    shape: list[Annotated[StrictInt, Field(ge=0)]] | None = Field(
        None, description="per-instance shape; inferred if omitted"
    )
    default: Any = Field(None, description="value used when nothing drives this input")
    unit: str | None = None
    doc: str | None = None


class BlockSpec(BaseModel):
    """One block, or one subgraph used as a block (``graph:`` instead of ``type:``)."""

    model_config = ConfigDict(extra="forbid")
    type: str | None = Field(None, description="registered block type, or 'package.module:Class'")
    graph: str | None = Field(
        None, description="subgraph file, relative to this file or shipped with cpgflow"
    )
    params: dict[str, Any] = Field(
        default_factory=dict, description="parameters; for a subgraph, 'member.param' overrides"
    )
    inputs: dict[str, str] = Field(
        default_factory=dict,
        description="input port -> source 'block.port' or 'inputs.NAME'; "
        "'*' -> a block name (or 'inputs'): every other input from the "
        "same-named output of that block",
    )
    rate: StrictInt | None = Field(
        None,
        ge=1,
        description="update every `rate` ticks of the base clock and hold "
        "the outputs between; default: the block type's rate (1)",
    )
    doc: str | None = None

    @model_validator(mode="after")
    def _type_or_graph(self):
        if (self.type is None) == (self.graph is None):
            raise ValueError("a block needs exactly one of 'type' (a block) or 'graph' (a subgraph file)")
        return self

    @field_validator("inputs")
    @classmethod
    def _refs(cls, v: dict[str, str]) -> dict[str, str]:
        import re

        for port, ref in v.items():
            if port == ALL_INPUTS:
                if not isinstance(ref, str) or not re.match(NAME_PATTERN, ref):
                    raise ValueError(
                        f"input '*': connects every other input to the same-named output "
                        f"of one block: name the block (or 'inputs'), got {ref!r}"
                    )
                continue
            if not isinstance(ref, str) or not re.match(REF_PATTERN, ref):
                raise ValueError(f"input '{port}': source must be 'block.port' or 'inputs.NAME', got {ref!r}")
        return v


class GraphSpec(BaseModel):
    """A cpgflow graph file."""

    model_config = ConfigDict(extra="forbid", title="cpgflow graph")
    extends: str | None = Field(
        None,
        description="start from this graph file: a block of the same "
        "name replaces the base's, inputs/outputs are merged, probes added",
    )
    remove: list[str] = Field(default_factory=list, description="with extends: base blocks to drop")
    name: str | None = None
    doc: str | None = None
    dt: Number | None = Field(None, gt=0, description="seconds per tick of the base clock")
    inputs: dict[str, InputSpec | None] = Field(default_factory=dict)
    outputs: dict[str, str] = Field(default_factory=dict, description="exposed output -> 'block.port'")
    blocks: dict[str, BlockSpec] = Field(default_factory=dict)
    probes: list[str] = Field(
        default_factory=list, description="ports to record, 'block.port'; 'block.*' records every output"
    )


def json_schema() -> str:
    schema = GraphSpec.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["$id"] = "https://cpgflow.dev/schema/graph.json"
    return json.dumps(schema, indent=2)
