"""Validate a graph and flatten its subgraphs into one list of blocks and port-to-port edges.

Everything that can be wrong with a graph is found here, before the first tick: unknown block
types and ports, bad parameter values, unconnected required inputs, dtype and shape mismatches.
Subgraph members get dotted names ('post.hyst'); their ports are probed as 'post.hyst.a'.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .block import MAX_PORTS, Block, Port, check_size, shown
from .errors import CpgflowError, ErrorList, GraphError, Location, ParameterError, did_you_mean
from .fileformat import REF_PATTERN
from .nodes import ALL, Node, parse_ref

if TYPE_CHECKING:
    from .graph import Graph

#: at most this many blocks in a flattened graph (subgraphs included, each instance counted)
MAX_BLOCKS = 1_000_000


@dataclass(frozen=True)
class Source:
    """Where an input's value comes from: a block output, a graph input, or a constant."""

    kind: str  # "block" | "input" | "const"
    name: str = ""
    port: str = ""
    value: Any = None

    def __str__(self) -> str:
        if self.kind == "block":
            return f"{self.name}.{self.port}"
        if self.kind == "input":
            return f"inputs.{self.name}"
        return f"constant {self.value!r}"


@dataclass
class FlatBlock:
    name: str
    block: Block
    rate: int
    node: Node
    cluster: str  # dotted subgraph prefix ('' at top level)
    inputs: dict[str, Source] = field(default_factory=dict)
    in_ports: dict[str, Port] = field(default_factory=dict)
    out_ports: dict[str, Port] = field(default_factory=dict)


@dataclass
class FlatGraph:
    graph: Graph
    blocks: dict[str, FlatBlock]
    inputs: dict[str, Port]
    outputs: dict[str, Source]
    probes: dict[str, Source]
    clusters: dict[str, str]  # prefix -> label
    top: Any = None  # the top-level scope, for resolving dotted references later
    dt: float | None = None  # seconds per tick: the graph's, or the one its blocks demand

    def port_of(self, src: Source) -> Port:
        if src.kind == "block":
            return self.blocks[src.name].out_ports[src.port]
        if src.kind == "input":
            return self.inputs[src.name]
        return _const_port(src.value)

    def resolve(self, ref: str) -> Source:
        """A dotted port reference from the top of the graph ('post.hyst.a')."""
        return self.top.resolve_dotted(ref, None)


def _const_port(value: Any) -> Port:
    arr = np.asarray(value)
    dtype = "bool" if arr.dtype == bool else ("int64" if arr.dtype.kind in "iu" else "float64")
    return Port("const", dtype, arr.shape)


class _Scope:
    """One graph (top level or a subgraph instance) while flattening."""

    def __init__(
        self,
        graph: Graph,
        prefix: str,
        bindings: dict[str, Source | None] | None,
        node: Node | None,
        flat: FlatGraph,
        errors: list,
    ):
        self.graph, self.prefix, self.bindings, self.node = graph, prefix, bindings, node
        self.flat, self.errors = flat, errors
        self.subscopes: dict[str, _Scope] = {}
        # where the parent wires each bound input: a wrong wire is reported there, in the
        # including file, not at the member that reads the input inside the subgraph's file
        self.bound_at: dict[str, Location | None] = {}
        self._consumers: dict[str, Port] | None = None

    def wire_of(self, ref: str, where: Location | None) -> Location | None:
        """Where the wire that brings ``ref`` into this scope is written: ``where`` itself unless
        ``ref`` reads an input bound by the parent (then the parent's wire, recursively)."""
        head, _, port = ref.partition(".")
        if head == "inputs" and self.bindings is not None and self.bound_at.get(port) is not None:
            return self.bound_at[port]
        return where

    def full(self, name: str) -> str:
        return self.prefix + name

    def resolve(self, ref: str, where: Location | None) -> Source:
        _check_ref(ref, where)
        head, port = parse_ref(ref)
        if "." in head:
            return self.resolve_dotted(ref, where)
        if head == "inputs":
            if self.bindings is None:  # top level: fed by run(inputs=...)
                if port not in self.graph.inputs:
                    raise GraphError(
                        f"'{ref}': graph has no input '{port}' (declare it under 'inputs:')", where
                    )
                return Source("input", port)
            if port not in self.graph.inputs:
                raise GraphError(f"'{ref}': subgraph '{self.graph.label}' declares no input '{port}'", where)
            bound = self.bindings.get(port)
            if bound is None:
                raise _Unbound(port)
            if bound is _REPORTED:
                raise _Skip()
            return bound
        if head not in self.graph.nodes:
            hint = did_you_mean(head, list(self.graph.nodes))
            raise GraphError(f"'{ref}': no block named '{head}'{hint}", where)
        node = self.graph.nodes[head]
        if node.is_subgraph:
            sub = self.subscopes[head]
            if port not in sub.graph.outputs:
                raise GraphError(
                    f"'{ref}': subgraph '{head}' exposes no output '{port}' "
                    f"(it has {sorted(sub.graph.outputs)})",
                    where,
                )
            return sub.resolve(
                sub.graph.outputs[port], sub.graph.pos.at(("outputs", port)) if sub.graph.pos else None
            )
        fb = self.flat.blocks.get(self.full(head))
        if fb is None:  # the block itself failed to build; its error is already reported
            raise _Skip()
        if port not in fb.out_ports:
            raise GraphError(
                f"'{ref}': {fb.block.type_name} block '{fb.name}' has no output '{port}' "
                f"(outputs: {', '.join(fb.out_ports) or 'none'})",
                where,
            )
        return Source("block", fb.name, port)

    def resolve_dotted(self, ref: str, where: Location | None) -> Source:
        _check_ref(ref, where)
        head, _, rest = ref.partition(".")
        if head in self.subscopes and "." in rest:
            return self.subscopes[head].resolve_dotted(rest, where)
        if head in self.graph.nodes and not self.graph.nodes[head].is_subgraph and "." in rest:
            raise GraphError(f"'{ref}': '{head}' is a block, not a subgraph", where)
        if "." in rest:
            hint = did_you_mean(head, list(self.subscopes))
            raise GraphError(f"'{ref}': no subgraph named '{head}'{hint}", where)
        return self.resolve(ref, where)


def _check_ref(ref: Any, where: Location | None) -> None:
    if not isinstance(ref, str) or not re.match(REF_PATTERN, ref):
        raise GraphError(
            f"{shown(ref)} is not a 'block.port' reference (or 'inputs.NAME', 'sub.port')", where
        )


#: the binding of a subgraph input whose problem (a bad default) is already reported
_REPORTED = Source("const", value="already reported")


class _Unbound(Exception):
    def __init__(self, name: str):
        self.name = name


class _Skip(Exception):
    pass


def flatten(graph: Graph) -> FlatGraph:
    """Check ``graph`` completely and return its flat form; raise every problem found at once."""
    errors: list[CpgflowError] = []
    flat = FlatGraph(graph, {}, {}, {}, {}, {"": graph.label})
    top = _Scope(graph, "", None, None, flat, errors)
    flat.top = top
    _instantiate(top, {}, errors)
    flat.dt = _tick_seconds(graph, flat, errors)
    _infer_top_inputs(top, flat, errors)
    _wire(top, errors)
    if not errors:
        _exposed(top, flat, errors)
    if errors:
        raise errors[0] if len(errors) == 1 else ErrorList(errors)
    return flat


def _instantiate(scope: _Scope, overrides: dict[str, tuple[Any, Location | None]], errors: list) -> None:
    g = scope.graph
    mine: dict[str, dict[str, tuple[Any, Location | None]]] = {}
    for key, val in overrides.items():
        member, _, rest = key.partition(".")
        if member not in g.nodes or not rest:
            errors.append(
                GraphError(
                    f"parameter override '{scope.prefix}{key}': subgraph '{g.label}' has no block '{member}'",
                    val[1],
                )
            )
            continue
        mine.setdefault(member, {})[rest] = val
    for name, node in g.nodes.items():
        ov = mine.get(name, {})
        if len(scope.flat.blocks) >= MAX_BLOCKS:
            raise GraphError(
                f"graph '{scope.flat.graph.label}' has more than {MAX_BLOCKS:,} blocks with its subgraphs "
                f"flattened (MAX_BLOCKS in cpgflow.runtime.flatten); stopped at '{scope.full(name)}'",
                node.where(),
            )
        if node.is_subgraph:
            if node.rate is not None:
                # a rate multiplied into every member would silently retime the subgraph's own
                # delays and windows (counted in ticks); its blocks say their rates themselves
                errors.append(
                    GraphError(
                        f"'{scope.full(name)}' is a subgraph ({node.subgraph.label}): 'rate' applies to "
                        f"blocks only; give 'rate' to the blocks of its file",
                        node.where("rate"),
                    )
                )
            sub_ov = {k: (v, node.where("params", k)) for k, v in node.params.items()}
            sub_ov.update(ov)
            sub = _Scope(node.subgraph, scope.full(name) + ".", {}, node, scope.flat, errors)
            assert sub.bindings is not None
            scope.subscopes[name] = sub
            scope.flat.clusters[sub.prefix[:-1]] = f"{name} ({node.subgraph.label})"
            _instantiate(sub, sub_ov, errors)
            continue
        try:
            cls = node.block_class()
        except GraphError as exc:
            errors.append(exc)
            continue
        params = dict(node.params)
        params.update({k: v for k, (v, _) in ov.items()})
        try:
            block = cls(**params)
        except ParameterError as exc:
            bad = getattr(exc, "param", None) or _bad_param(exc, params)
            bad = bad if bad in params else None
            where = ov[bad][1] if bad in ov else node.where("params", bad) if bad else node.where()
            # an error inside a file the parameter names (a weight file) is located there
            errors.append(ParameterError(f"block '{scope.full(name)}': {exc.message}", exc.where or where))
            continue
        fb = FlatBlock(scope.full(name), block, node.rate or block.rate, node, scope.prefix[:-1])
        too_large = _too_large(fb.name, block)
        if too_large:
            errors.append(GraphError(too_large, node.where()))
            continue
        fb.in_ports = {p.name: p for p in block.input_ports()}
        fb.out_ports = {p.name: p for p in block.output_ports()}
        scope.flat.blocks[fb.name] = fb


def _too_large(name: str, block: Block) -> str | None:
    """Why ``block`` cannot be built (too many ports, a port or state too large to allocate)."""
    ins, outs = block.input_ports(), block.output_ports()
    if len(ins) + len(outs) > MAX_PORTS:
        return (
            f"{block.type_name} block '{name}' has {len(ins) + len(outs):,} ports; the limit is "
            f"{MAX_PORTS:,} per block (MAX_PORTS in cpgflow.runtime.block)"
        )
    for kind, shapes in (
        ("input", ((p.name, p.shape) for p in ins)),
        ("output", ((p.name, p.shape) for p in outs)),
        ("state", ((v.name, v.shape) for v in block.state_vars())),
    ):
        for pname, shape in shapes:
            why = check_size(tuple(shape), f"{kind} '{pname}' of shape")
            if why:
                return f"{block.type_name} block '{name}': {why}"
    return None


def _tick_seconds(graph: Graph, flat: FlatGraph, errors: list) -> float | None:
    """The graph's seconds per tick: derived from the blocks that demand one (a robot's control
    step), checked against the graph's own ``dt`` if it gives one."""
    dt, by = graph.dt, None
    where = graph.pos.at(("dt",)) if graph.pos and graph.dt is not None else None
    for name, fb in flat.blocks.items():
        want = fb.block.tick_seconds()
        if want is None:
            continue
        if dt is None:
            dt, by = want, name
        elif not math.isclose(want, dt, rel_tol=1e-9, abs_tol=0.0):
            given = f"block '{by}' demands {dt!r} s" if by else f"dt is {dt!r} s"
            errors.append(
                GraphError(
                    f"{given} per tick, but {fb.block.type_name} block '{name}' runs at {want!r} s per "
                    f"tick; {'drop dt: it is derived from the block' if by is None else 'make them agree'}",
                    where or fb.node.where(),
                )
            )
    return dt


def _bad_param(exc: ParameterError, params: dict[str, Any]) -> str | None:
    for name in params:
        if f"'{name}'" in exc.message:
            return name
    return None


def _infer_top_inputs(top: _Scope, flat: FlatGraph, errors: list) -> None:
    """Dtype/shape of the graph's own inputs: declared, else taken from the first consumer; a
    default must be a value of that dtype and shape."""
    for name, spec in top.graph.inputs.items():
        like = _first_consumer(top, name) if spec.dtype is None or spec.shape is None else None
        dtype = spec.dtype or (like.dtype if like else "float64")
        shape = tuple(spec.shape) if spec.shape is not None else (like.shape if like else ())
        port = Port(name, dtype, shape, spec.unit, None, spec.doc or "", spec.default)
        why = _bad_default(port)
        if why:
            errors.append(GraphError(f"input '{name}': {why}", _default_at(top, name)))
        flat.inputs[name] = port


def _default_at(scope: _Scope, name: str) -> Location | None:
    g = scope.graph
    return g.pos.at(("inputs", name, "default")) if g.pos else None


def _bad_default(port: Port) -> str | None:
    """Why ``port.default`` is no value of the port's dtype and shape (a bool is not a number,
    a string is none; a float is finite), or None."""
    value = port.default
    if value is None:
        return None
    items = _leaves(value)
    if items is None:
        return f"default {shown(value)} is not a {port.type_str} value (a number or a list of numbers)"
    for x in items:
        if port.dtype == "bool" and not isinstance(x, bool):
            return f"default {shown(value)} is not a bool value (true or false)"
        if port.dtype != "bool" and (isinstance(x, bool) or not isinstance(x, (int, float))):
            kind = "an int" if port.dtype == "int64" else "a number"
            return f"default {shown(value)} of a {port.type_str} input: {shown(x)} is not {kind}"
        if port.dtype == "int64" and isinstance(x, float):
            return f"default {shown(value)} of an int64 input: {shown(x)} is not an int"
        if port.dtype == "int64" and abs(x) > 2**63 - 1:
            return f"default {shown(value)} does not fit in int64"
        if isinstance(x, float) and not math.isfinite(x):
            return f"default {shown(value)} must be finite"
    try:
        arr = np.asarray(value, dtype=port.dtype)
        np.broadcast_to(arr, port.shape)
    except (ValueError, OverflowError):
        return f"default {shown(value)} does not fit the input's shape {list(port.shape)}"
    return None


def _leaves(value: Any) -> list[Any] | None:
    """The scalars of a nested list (None if it holds anything else: a string, a mapping)."""
    if isinstance(value, (list, tuple)):
        out: list[Any] = []
        for v in value:
            sub = _leaves(v)
            if sub is None:
                return None
            out += sub
        return out
    return [value] if isinstance(value, (bool, int, float)) else None


def _first_consumer(scope: _Scope, input_name: str) -> Port | None:
    """The port of the first block (in file order, through subgraphs) that reads ``inputs.NAME``
    of ``scope``; one pass over the scope for all its inputs."""
    if scope._consumers is None:
        found: dict[str, Port] = {}
        for name, node in scope.graph.nodes.items():
            if node.is_subgraph:
                ports = list(node.subgraph.inputs)
            else:
                fb = scope.flat.blocks.get(scope.full(name))
                ports = list(fb.in_ports) if fb is not None else []
            for port, ref in _connections(scope, name, node, ports, None).items():
                head, _, iname = ref.partition(".")
                if head != "inputs" or iname in found:
                    continue
                if node.is_subgraph:
                    like = _first_consumer(scope.subscopes[name], port)
                else:
                    fb = scope.flat.blocks.get(scope.full(name))
                    like = fb.in_ports.get(port) if fb is not None else None
                if like is not None:
                    found[iname] = like
        scope._consumers = found
    return scope._consumers.get(input_name)


def _outputs_of(scope: _Scope, name: str) -> list[str] | None:
    """The output names of block ``name`` of this scope ('inputs': the graph's own inputs);
    None if there is no such block."""
    if name == "inputs":
        return list(scope.graph.inputs)
    node = scope.graph.nodes.get(name)
    if node is None:
        return None
    if node.is_subgraph:
        return list(node.subgraph.outputs)
    fb = scope.flat.blocks.get(scope.full(name))
    return list(fb.out_ports) if fb is not None else []


def _connections(
    scope: _Scope, name: str, node: Node, ports: list[str], errors: list | None
) -> dict[str, str]:
    """``node.inputs`` with a ``"*": src`` entry expanded: every port in ``ports`` not connected
    explicitly reads the same-named output of ``src``."""
    explicit = {p: r for p, r in node.inputs.items() if p != ALL}
    src = node.inputs.get(ALL)
    if src is None:
        return explicit
    outs = _outputs_of(scope, src)
    where = node.where("inputs", ALL)
    if outs is None:
        if errors is not None:
            hint = did_you_mean(src, [*scope.graph.nodes, "inputs"])
            errors.append(GraphError(f"{scope.full(name)}: inputs '*': no block named '{src}'{hint}", where))
        return explicit
    remaining = [p for p in ports if p not in explicit]
    matched = {p: f"{src}.{p}" for p in remaining if p in outs}
    if not matched and errors is not None:
        why = (
            f"every input of '{name}' is connected explicitly"
            if not remaining
            else f"no remaining input of '{name}' ({', '.join(remaining)}) is named like an output of "
            f"'{src}' ({', '.join(outs) or 'none'})"
        )
        errors.append(GraphError(f"{scope.full(name)}: inputs '*' connects nothing: {why}", where))
    return {**explicit, **matched}


def _wire(scope: _Scope, errors: list) -> None:
    g, flat = scope.graph, scope.flat
    for name, node in g.nodes.items():
        if node.is_subgraph:
            sub = scope.subscopes[name]
            bindings = sub.bindings
            assert bindings is not None  # a subgraph's inputs are bound by its parent
            for port, ref in _connections(scope, name, node, list(sub.graph.inputs), errors).items():
                where = node.where("inputs", port)
                if port not in sub.graph.inputs:
                    errors.append(
                        GraphError(
                            f"{scope.full(name)}.{port}: subgraph '{sub.graph.label}' "
                            f"has no input '{port}' (inputs: {', '.join(sub.graph.inputs) or 'none'})",
                            node.where("inputs", port, key=True),
                        )
                    )
                    continue
                try:
                    bindings[port] = scope.resolve(ref, where)
                    sub.bound_at[port] = scope.wire_of(ref, where)
                except GraphError as exc:
                    errors.append(exc)
                except _Unbound as ub:
                    errors.append(
                        GraphError(
                            f"{scope.full(name)}.{port} is driven by inputs.{ub.name}, which nothing drives",
                            where,
                        )
                    )
                except _Skip:
                    pass
            for iname, spec in sub.graph.inputs.items():
                if iname not in bindings and spec.default is not None:
                    like = _first_consumer(sub, iname) if spec.dtype is None or spec.shape is None else None
                    dtype = spec.dtype or (like.dtype if like else "float64")
                    shape = tuple(spec.shape) if spec.shape is not None else (like.shape if like else ())
                    why = _bad_default(Port(iname, dtype, shape, default=spec.default))
                    if why:
                        errors.append(GraphError(f"input '{iname}': {why}", _default_at(sub, iname)))
                        bindings[iname] = _REPORTED  # its readers are not "undriven" as well
                        continue
                    bindings[iname] = Source("const", value=spec.default)
                    sub.bound_at[iname] = _default_at(sub, iname)
            _wire(sub, errors)
            continue
        fb = flat.blocks.get(scope.full(name))
        if fb is None:
            continue
        connections = _connections(scope, name, node, list(fb.in_ports), errors)
        for port, ref in connections.items():
            if port not in fb.in_ports:
                hint = did_you_mean(port, list(fb.in_ports), f" (inputs: {', '.join(fb.in_ports) or 'none'})")
                errors.append(
                    GraphError(
                        f"{fb.block.type_name} block '{fb.name}' has no input '{port}'{hint}",
                        node.where("inputs", port, key=True),
                    )
                )
                continue
            where = node.where("inputs", port)
            try:
                src = scope.resolve(ref, where)
            except GraphError as exc:
                errors.append(exc)
                continue
            except _Unbound as ub:
                if fb.in_ports[port].required:
                    owner = scope.node
                    errors.append(
                        GraphError(
                            f"required input {fb.name}.{port} is not connected: it reads "
                            f"inputs.{ub.name} of subgraph '{scope.prefix[:-1]}', which nothing drives",
                            owner.where() if owner else where,
                        )
                    )
                continue
            except _Skip:
                continue
            err = _type_mismatch(fb, port, src, flat)
            if err:
                wire = scope.wire_of(ref, where)
                via = f" (through subgraph input {scope.prefix}{parse_ref(ref)[1]})" if wire != where else ""
                errors.append(GraphError(err + via, wire))
                continue
            fb.inputs[port] = src
        for port, p in fb.in_ports.items():
            if port in fb.inputs:
                continue
            if p.required and port not in connections:
                errors.append(
                    GraphError(
                        f"required input {fb.name}.{port} ({p.type_str}"
                        f"{', ' + p.doc if p.doc else ''}) is not connected",
                        node.where(),
                    )
                )
            elif not p.required:
                fb.inputs[port] = Source("const", value=p.default)


def _type_mismatch(fb: FlatBlock, port: str, src: Source, flat: FlatGraph) -> str | None:
    want = fb.in_ports[port]
    if src.kind == "const":
        why = _bad_default(Port(port, want.dtype, want.shape, default=src.value))
        return f"{fb.name}.{port} ({want.type_str}): {why}" if why else None
    have = flat.port_of(src)
    if have.dtype != want.dtype:
        return f"{fb.name}.{port} expects {want.dtype}, got {have.dtype} from {src}"
    if have.shape != want.shape:
        return f"{fb.name}.{port} expects shape {list(want.shape)}, got {list(have.shape)} from {src}"
    return None


def _exposed(top: _Scope, flat: FlatGraph, errors: list) -> None:
    g = top.graph
    for name, ref in g.outputs.items():
        where = g.pos.at(("outputs", name)) if g.pos else None
        try:
            flat.outputs[name] = top.resolve(ref, where)
        except GraphError as exc:
            errors.append(exc)
    _collect_probes(top, flat, errors)


def _every_output(scope: _Scope, path: str, where: Location | None) -> list[str]:
    """'robot' -> ['robot.FC1', ...]: every output of the block (or subgraph) at ``path``."""
    head, _, rest = path.partition(".")
    if rest:
        if head not in scope.subscopes:
            raise GraphError(f"'{path}.*': '{head}' is not a subgraph of '{scope.graph.label}'", where)
        return [f"{head}.{r}" for r in _every_output(scope.subscopes[head], rest, where)]
    outs = _outputs_of(scope, head) if head != "inputs" else None
    if outs is None:
        raise GraphError(f"'{path}.*': no block named '{head}'", where)
    return [f"{head}.{p}" for p in outs]


def _collect_probes(scope: _Scope, flat: FlatGraph, errors: list) -> None:
    g = scope.graph
    for i, ref in enumerate(g.probes):
        where = g.pos.at(("probes", i)) if g.pos else None
        try:
            if ref.endswith(".*"):
                for each in _every_output(scope, ref[:-2], where):
                    flat.probes[scope.prefix + each] = scope.resolve_dotted(each, where)
                continue
            flat.probes[scope.prefix + ref] = scope.resolve_dotted(ref, where)
        except GraphError as exc:
            errors.append(exc)
        except _Unbound:
            pass
    for sub in scope.subscopes.values():
        _collect_probes(sub, flat, errors)
