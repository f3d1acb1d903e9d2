"""Validate a graph and flatten its subgraphs into one list of blocks and port-to-port edges.

Everything that can be wrong with a graph is found here, before the first tick: unknown block
types and ports, bad parameter values, unconnected required inputs, dtype and shape mismatches.
Subgraph members get dotted names ('post.hyst'); their ports are probed as 'post.hyst.a'.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .block import Block, Port
from .errors import CpgflowError, ErrorList, GraphError, Location, ParameterError
from .nodes import ALL, Node, parse_ref

if TYPE_CHECKING:
    from .graph import Graph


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

    def full(self, name: str) -> str:
        return self.prefix + name

    def resolve(self, ref: str, where: Location | None) -> Source:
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
            return bound
        if head not in self.graph.nodes:
            import difflib

            close = difflib.get_close_matches(head, list(self.graph.nodes), n=1)
            hint = f" — did you mean '{close[0]}'?" if close else ""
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
        head, _, rest = ref.partition(".")
        if head in self.subscopes and "." in rest:
            return self.subscopes[head].resolve_dotted(rest, where)
        if head in self.graph.nodes and not self.graph.nodes[head].is_subgraph and "." in rest:
            raise GraphError(f"'{ref}': '{head}' is a block, not a subgraph", where)
        return self.resolve(ref, where)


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
    _infer_top_inputs(top, flat)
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
        if node.is_subgraph:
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
            bad = _bad_param(exc, params)
            where = ov[bad][1] if bad in ov else node.where("params", bad) if bad else node.where()
            errors.append(ParameterError(f"block '{scope.full(name)}': {exc.message}", where))
            continue
        fb = FlatBlock(scope.full(name), block, node.rate or block.rate, node, scope.prefix[:-1])
        fb.in_ports = {p.name: p for p in block.input_ports()}
        fb.out_ports = {p.name: p for p in block.output_ports()}
        scope.flat.blocks[fb.name] = fb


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


def _infer_top_inputs(top: _Scope, flat: FlatGraph) -> None:
    """Dtype/shape of the graph's own inputs: declared, else taken from the first consumer."""
    for name, spec in top.graph.inputs.items():
        like = _first_consumer(top, name, flat)
        dtype = spec.dtype or (like.dtype if like else "float64")
        shape = tuple(spec.shape) if spec.shape is not None else (like.shape if like else ())
        flat.inputs[name] = Port(name, dtype, shape, spec.unit, None, spec.doc or "", spec.default)


def _first_consumer(scope: _Scope, input_name: str, flat: FlatGraph) -> Port | None:
    for name, node in scope.graph.nodes.items():
        if node.is_subgraph:
            ports = list(node.subgraph.inputs)
        else:
            fb = flat.blocks.get(scope.full(name))
            ports = list(fb.in_ports) if fb is not None else []
        for port, ref in _connections(scope, name, node, ports, None).items():
            if ref == f"inputs.{input_name}":
                if node.is_subgraph:
                    found = _first_consumer(scope.subscopes[name], port, flat)
                    if found is not None:
                        return found
                else:
                    fb = flat.blocks.get(scope.full(name))
                    if fb is not None and port in fb.in_ports:
                        return fb.in_ports[port]
    return None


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
            import difflib

            close = difflib.get_close_matches(src, [*scope.graph.nodes, "inputs"], n=1)
            hint = f" — did you mean '{close[0]}'?" if close else ""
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
                    bindings[iname] = Source("const", value=spec.default)
            _wire(sub, errors)
            continue
        fb = flat.blocks.get(scope.full(name))
        if fb is None:
            continue
        connections = _connections(scope, name, node, list(fb.in_ports), errors)
        for port, ref in connections.items():
            if port not in fb.in_ports:
                import difflib

                close = difflib.get_close_matches(port, list(fb.in_ports), n=1)
                hint = (
                    f" — did you mean '{close[0]}'?"
                    if close
                    else f" (inputs: {', '.join(fb.in_ports) or 'none'})"
                )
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
                errors.append(GraphError(err, where))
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
    have = flat.port_of(src)
    if src.kind == "const":
        return None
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
