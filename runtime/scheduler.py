"""The scheduler: orders the blocks once, compiles one flat Python loop, runs it.

Build time does all the work (after Nengo's builder): the flat graph is checked, the blocks are
ordered with networkx from their direct-feedthrough edges, and every block's ``output``/``update``
is bound to local variables of one generated function. A tick is then a straight run of calls
on locals: no dict lookup, no validation, no pydantic in the loop. Probes add a line to the loop
only when there are any.

Tick semantics (the published two-phase update, spec §0):

1. outputs computed from state only (neurons, delays) -- available before any input;
2. feedthrough outputs, in topological order;
3. probes record the values of tick t;
4. every state advances from the inputs of tick t (all reads see the old states).

A block with ``rate: k`` computes and updates on ticks ``t % k == 0`` and holds its outputs in
between.
"""
from __future__ import annotations

import copy
import zlib
from dataclasses import dataclass
from typing import Any, Callable

import networkx as nx
import numpy as np

from . import mathns
from .block import Block, Port, call_plan
from .errors import GraphError, RunError
from .flatten import FlatBlock, FlatGraph, Source
from .graph import Graph
from .progress import Progress
from .recording import Recording


def block_order(flat: FlatGraph) -> list[str]:
    """Blocks with computed outputs in dependency order; an algebraic loop is an error."""
    g = nx.DiGraph()
    for name, fb in flat.blocks.items():
        if fb.block.computed_outputs():
            g.add_node(name)
    for name, fb in flat.blocks.items():
        if name not in g:
            continue
        for port in sorted(fb.block.feedthrough()):
            src = fb.inputs.get(port)
            if src is None or src.kind != "block":
                continue
            sp = flat.blocks[src.name].out_ports[src.port]
            if sp.state is None:
                g.add_edge(src.name, name, ports=(src.port, port))
    try:
        # lexicographic tie-break keeps the order (and thus the generated code) deterministic
        return list(nx.lexicographical_topological_sort(g, key=list(flat.blocks).index))
    except nx.NetworkXUnfeasible:
        cycle = nx.find_cycle(g)
        message, (dst, port) = _loop_message(flat, cycle)
        raise GraphError(message, flat.blocks[dst].node.where("inputs", port)) from None


def _loop_message(flat: FlatGraph, cycle: list[tuple[str, str]]) -> tuple[str, tuple[str, str]]:
    lines = ["algebraic loop: every block on this cycle computes its output from its input "
             "in the same tick, so no order can evaluate it:"]
    g_edges = []
    for a, b in cycle:
        fb = flat.blocks[b]
        for port in sorted(fb.block.feedthrough()):
            src = fb.inputs.get(port)
            if src is not None and src.kind == "block" and src.name == a:
                g_edges.append((a, src.port, b, port))
                break
    for a, out, b, inp in g_edges:
        outs = ", ".join(p.name for p in flat.blocks[b].block.computed_outputs())
        lines.append(f"  {a}.{out} -> {b}.{inp}   ({flat.blocks[b].block.type_name} '{b}' feeds "
                     f"{inp} through to {outs})")
    a, out, b, inp = g_edges[0]
    lines.append(f"break it by inserting a UnitDelay (or a neuron block, which has no direct "
                 f"feedthrough) on one of these connections, e.g. between {a}.{out} and {b}.{inp}")
    return "\n".join(lines), (b, inp)


def _seed_for(seed: int, name: str) -> np.random.Generator:
    return np.random.default_rng([int(seed), zlib.crc32(name.encode())])


@dataclass
class _Var:
    expr: str          # Python expression in the generated code
    port: Port


class Simulator:
    """A compiled graph plus its context (states, held outputs, tick counter).

    ``batch`` independent instances run at once. ``mode`` is ``"single"`` (batch 1, scalar
    arithmetic, the fastest for one instance) or ``"batched"`` (numpy arrays with a leading batch
    axis); both give bit-identical values.
    """

    def __init__(self, graph: Graph, batch: int = 1, seed: int = 0, mode: str | None = None,
                 probes: list[str] | None = None):
        if batch < 1:
            raise RunError(f"batch must be >= 1, got {batch}")
        mode = mode or ("single" if batch == 1 else "batched")
        if mode not in ("single", "batched"):
            raise RunError(f"mode must be 'single' or 'batched', got {mode!r}")
        if mode == "single" and batch != 1:
            raise RunError("mode 'single' runs one instance; use mode='batched' for batch > 1")
        self.graph, self.batch, self.seed, self.mode = graph, batch, int(seed), mode
        self.extra_probes = list(probes or [])
        self.t = 0
        self._compile()
        self.reset()

    # ----- building ---------------------------------------------------------------------------
    def _compile(self) -> None:
        flat = self.graph.validate()
        self.flat = flat
        order = block_order(flat)
        m = mathns.single if self.mode == "single" else mathns.batched
        self.blocks: dict[str, Block] = {}
        for name, fb in flat.blocks.items():
            b = copy.copy(fb.block)
            b.m, b.batch, b.rng = m, self.batch, _seed_for(self.seed, name)
            self._bind_per_instance(name, b)
            self.blocks[name] = b
        self.probe_sources: dict[str, Source] = dict(flat.probes)
        for ref in self.extra_probes:
            try:
                self.probe_sources[ref] = flat.resolve(ref)
            except GraphError as exc:
                raise GraphError(f"probe '{ref}': {exc.message}") from None
        self._codegen(order)

    def _bind_per_instance(self, name: str, b: Block) -> None:
        for pname in b.per_instance_params():
            value = getattr(b, pname)
            if isinstance(value, list):
                if len(value) != self.batch:
                    raise RunError(f"block '{name}': parameter '{pname}' has {len(value)} values "
                                   f"for a batch of {self.batch}")
                setattr(b, pname, value[0] if self.mode == "single" else np.asarray(value))
        b.configure()

    def _codegen(self, order: list[str]) -> None:
        flat = self.flat
        names = list(flat.blocks)
        env: dict[str, Any] = {"np": np}
        self._state_keys: list[tuple[str, str]] = []   # (block, state) per S slot
        self._held_keys: list[tuple[str, str]] = []    # (block, output) per H slot
        var: dict[tuple[str, str], _Var] = {}
        svar: dict[tuple[str, str], str] = {}

        for name in names:
            fb = flat.blocks[name]
            for st in self.blocks[name].state_vars():
                svar[(name, st.name)] = f"s{len(self._state_keys)}"
                self._state_keys.append((name, st.name))
        for name in names:
            fb = flat.blocks[name]
            for p in fb.out_ports.values():
                if p.state is not None:
                    var[(name, p.name)] = _Var(svar[(name, p.state)], p)
                else:
                    var[(name, p.name)] = _Var(f"v{len(var)}", p)
                    if fb.rate > 1:
                        self._held_keys.append((name, p.name))

        self._inputs_used: list[str] = []
        consts: list[Any] = []

        def source_expr(src: Source, want: Port) -> str:
            if src.kind == "block":
                return var[(src.name, src.port)].expr
            if src.kind == "input":
                if src.name not in self._inputs_used:
                    self._inputs_used.append(src.name)
                return f"x{self._inputs_used.index(src.name)}"
            consts.append(self._const_value(src.value, want))
            env[f"c{len(consts) - 1}"] = consts[-1]
            return f"c{len(consts) - 1}"

        def args(fb: FlatBlock, fn: Callable, what: str) -> str:
            states = [s.name for s in self.blocks[fb.name].state_vars()]
            plan = call_plan(fn, list(fb.in_ports), states, f"{fb.block.type_name}.{what}")
            parts = []
            for kind, n in plan:
                if kind == "state":
                    parts.append(svar[(fb.name, n)])
                else:
                    parts.append(source_expr(fb.inputs[n], fb.in_ports[n]))
            return ", ".join(parts)

        body: list[str] = []
        needs_t = any(fb.rate > 1 for fb in flat.blocks.values())

        def guarded(fb: FlatBlock, lines: list[str]) -> list[str]:
            if fb.rate == 1:
                return lines
            return [f"if t % {fb.rate} == 0:"] + ["    " + ln for ln in lines]

        # phases 1 and 2: computed outputs in dependency order
        for name in order:
            fb = flat.blocks[name]
            b = self.blocks[name]
            targets = [var[(name, p.name)].expr for p in b.computed_outputs()]
            if not fb.in_ports and not b.state_vars() and fb.rate == 1:
                # a pure source (a constant): evaluate once, here
                values = b.output()
                values = (values,) if len(targets) == 1 else tuple(values)
                for tgt, val in zip(targets, values):
                    env[tgt] = val
                continue
            fn_name = f"out_{names.index(name)}"
            env[fn_name] = b.output
            lhs = targets[0] if len(targets) == 1 else ", ".join(targets)
            body += guarded(fb, [f"{lhs} = {fn_name}({args(fb, b.output, 'output')})"])

        # phase 3: probes
        self._probe_keys = list(self.probe_sources)
        rec_lines = []
        for i, key in enumerate(self._probe_keys):
            src = self.probe_sources[key]
            port = flat.port_of(src)
            expr = source_expr(src, port)
            if self.mode == "single" and port.shape == ():
                rec_lines.append(f"ra{i}({expr})")
            else:
                rec_lines.append(f"r{i}[k] = {expr}")
        n_pre = len(body)

        # phase 4: state updates; a block whose states are read by a later update goes first
        stateful = [n for n in names if self.blocks[n].state_vars()]
        reads: dict[str, set[str]] = {}
        upd_lines: dict[str, tuple[str, list[str], list[str]]] = {}
        for name in stateful:
            fb, b = flat.blocks[name], self.blocks[name]
            fn_name = f"upd_{names.index(name)}"
            env[fn_name] = b.update
            a = args(fb, b.update, "update")
            srcs = {fb.inputs[p].name for p in fb.inputs if fb.inputs[p].kind == "block"
                    and flat.blocks[fb.inputs[p].name].out_ports[fb.inputs[p].port].state is not None}
            reads[name] = srcs - {name}
            targets = [svar[(name, s.name)] for s in b.state_vars()]
            upd_lines[name] = (fn_name, targets, [a])
        dep = nx.DiGraph()
        dep.add_nodes_from(stateful)
        for reader, srcs in reads.items():
            for s in srcs:
                if s in dep:
                    dep.add_edge(reader, s)  # the reader must update before s overwrites its state
        try:
            upd_order = list(nx.lexicographical_topological_sort(dep, key=stateful.index))
            direct = True
        except nx.NetworkXUnfeasible:
            upd_order, direct = stateful, False
        assigns = []
        for name in upd_order:
            fn_name, targets, (a,) = upd_lines[name]
            fb = flat.blocks[name]
            if direct:
                lhs = targets[0] if len(targets) == 1 else ", ".join(targets)
                body += guarded(fb, [f"{lhs} = {fn_name}({a})"])
            else:
                tmps = ["n" + t[1:] for t in targets]
                lhs = tmps[0] if len(tmps) == 1 else ", ".join(tmps)
                body += guarded(fb, [f"{lhs} = {fn_name}({a})"])
                assigns += guarded(fb, [f"{t} = {n}" for t, n in zip(targets, tmps)])
        body += assigns

        # the generated functions: with the probes, and without them for unrecorded runs
        n_s, n_h, n_u = len(self._state_keys), len(self._held_keys), len(self._inputs_used)
        held_vars = [var[k].expr for k in self._held_keys]

        def plan_source(record: bool) -> str:
            src = ["def _plan(t0, k0, n, S, H, U, R):"]
            if n_s:
                src.append(f"    {', '.join(f's{i}' for i in range(n_s))}, = S")
            if n_h:
                src.append(f"    {', '.join(held_vars)}, = H")
            for i in range(n_u):
                src.append(f"    u{i} = U[{i}]")
            for i in range(len(self._probe_keys) if record else 0):
                if rec_lines[i].startswith("ra"):
                    src.append(f"    ra{i} = R[{i}].append")
                else:
                    src.append(f"    r{i} = R[{i}]")
            src.append("    for k in range(k0, k0 + n):")
            if needs_t:
                src.append("        t = t0 + k")
            for i in range(n_u):
                src.append(f"        x{i} = u{i}[k]")
            lines = body[:n_pre] + (rec_lines if record else []) + body[n_pre:]
            src += ["        " + ln for ln in lines] or ["        pass"]
            if n_s:
                src.append(f"    S[:] = [{', '.join(f's{i}' for i in range(n_s))}]")
            if n_h:
                src.append(f"    H[:] = [{', '.join(held_vars)}]")
            return "\n".join(src) + "\n"

        self._plans = {}
        for record in (True, False):
            source = plan_source(record)
            scope = dict(env)
            exec(compile(source, f"<cpgflow plan: {self.graph.label}>", "exec"), scope)
            self._plans[record] = scope["_plan"]
            if record:
                self.source = source

    def _const_value(self, value: Any, port: Port) -> Any:
        arr = np.asarray(value, dtype=port.dtype)
        if self.mode == "single":
            return arr.item() if arr.ndim == 0 and port.shape == () else np.broadcast_to(arr, port.shape).copy()
        return np.broadcast_to(arr, (self.batch, *port.shape)).copy()

    # ----- context ----------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to tick 0 with every block's initial state."""
        self.t = 0
        init = {name: b.initial_state() for name, b in self.blocks.items()}
        self._S = [self._internal(init[b][s]) for b, s in self._state_keys]
        self._H = [self._internal(np.zeros((self.batch, *self.flat.blocks[b].out_ports[p].shape),
                                           self.flat.blocks[b].out_ports[p].dtype))
                   for b, p in self._held_keys]

    def _internal(self, arr: np.ndarray) -> Any:
        """Public (batch-axis) value -> what the generated loop holds in this mode."""
        if self.mode == "batched":
            return np.array(arr, copy=True)
        v = np.asarray(arr)[0]
        return v.item() if v.ndim == 0 else v.copy()

    def _public(self, v: Any, dtype: str, shape: tuple) -> np.ndarray:
        if self.mode == "batched":
            return np.array(v, dtype=dtype, copy=True).reshape(self.batch, *shape)
        return np.array(v, dtype=dtype, copy=True).reshape(1, *shape)

    @property
    def state(self) -> dict[str, dict[str, np.ndarray]]:
        """Every block's state, as arrays with the batch axis (a copy)."""
        out: dict[str, dict[str, np.ndarray]] = {}
        for (b, s), v in zip(self._state_keys, self._S):
            st = next(x for x in self.blocks[b].state_vars() if x.name == s)
            out.setdefault(b, {})[s] = self._public(v, st.dtype, st.shape)
        return out

    def clone(self) -> "Simulator":
        """An independent simulator of the same graph in the same context (a cheap fork)."""
        twin = copy.copy(self)
        twin.restore(self.checkpoint())
        return twin

    def checkpoint(self) -> dict[str, Any]:
        """A deep copy of the whole context; ``restore`` returns to it exactly."""
        return {"t": self.t, "S": copy.deepcopy(self._S), "H": copy.deepcopy(self._H),
                "keys": list(self._state_keys), "held": list(self._held_keys), "mode": self.mode}

    def restore(self, ckpt: dict[str, Any]) -> None:
        if ckpt["mode"] != self.mode or ckpt["keys"] != self._state_keys:
            raise RunError("checkpoint belongs to a different graph or mode; use set_state()")
        self.t = ckpt["t"]
        self._S = copy.deepcopy(ckpt["S"])
        self._H = copy.deepcopy(ckpt["H"])

    def set_state(self, state: dict[str, dict[str, Any]]) -> None:
        """Overwrite states given as {block: {state: array with batch axis}}; others are kept."""
        for i, (b, s) in enumerate(self._state_keys):
            if b in state and s in state[b]:
                st = next(x for x in self.blocks[b].state_vars() if x.name == s)
                arr = np.asarray(state[b][s], dtype=st.dtype)
                if arr.shape != (self.batch, *st.shape):
                    raise RunError(f"state {b}.{s}: expected shape {(self.batch, *st.shape)}, got {arr.shape}")
                self._S[i] = self._internal(arr)

    # ----- editing between runs -----------------------------------------------------------------
    def replace(self, name: str, block: Any, params: dict[str, Any] | None = None) -> None:
        """Swap a block (see :meth:`Graph.replace`); every other block keeps its state."""
        self.graph.replace(name, block, params)
        self._rebuild(fresh={name})

    def set_param(self, target: str, value: Any) -> None:
        """Change a parameter between runs; the states are kept."""
        self.graph.set_param(target, value)
        self._rebuild()

    def _rebuild(self, fresh: set[str] = frozenset()) -> None:
        old_state, t = self.state, self.t
        old_held = dict(zip(self._held_keys, self._H))
        self._compile()
        self.reset()
        self.t = t
        keep = {b: s for b, s in old_state.items()
                if b in self.blocks and b not in fresh and set(s) == {x.name for x in self.blocks[b].state_vars()}
                and all(s[x.name].shape == (self.batch, *x.shape) for x in self.blocks[b].state_vars())}
        self.set_state(keep)
        self._H = [old_held.get(k, h) for k, h in zip(self._held_keys, self._H)]

    # ----- running ----------------------------------------------------------------------------
    def run(self, ticks: int, inputs: dict[str, Any] | None = None, progress: bool | str = False,
            chunk: int | None = None, record: bool = True) -> Recording:
        """Advance ``ticks`` ticks; return the recording of the probed ports.

        ``inputs`` maps each graph input to an array of shape ``(ticks, batch, *shape)`` or
        ``(ticks, *shape)`` (the same for every instance), or to a constant.
        ``record=False`` runs without the probes (a transient nobody looks at) and returns an
        empty recording. If the run stops with an exception, the part recorded so far is kept in
        ``self.partial``.
        """
        ticks = int(ticks)
        if ticks < 0:
            raise RunError(f"ticks must be >= 0, got {ticks}")
        U = self._prepare_inputs(inputs or {}, ticks)
        R = self._alloc_records(ticks) if record else []
        plan = self._plans[bool(record)]
        t0 = self.t
        step = chunk or (max(1, ticks // 200) if progress else ticks)
        bar = Progress(ticks, label=progress if isinstance(progress, str) else self.graph.label,
                       enabled=bool(progress), seconds_per_step=self.graph.dt)
        done = 0
        self.partial = None
        try:
            while done < ticks:
                n = min(step, ticks - done)
                plan(t0, done, n, self._S, self._H, U, R)
                done += n
                self.t = t0 + done
                bar.update(done)
        except BaseException:
            self.t = t0 + done
            self.partial = self._recording(R, t0, done)
            bar.close()
            raise
        bar.close()
        return self._recording(R, t0, ticks)

    def _prepare_inputs(self, inputs: dict[str, Any], ticks: int) -> list[Any]:
        flat = self.flat
        unknown = set(inputs) - set(flat.inputs)
        if unknown:
            raise RunError(f"unknown graph inputs {sorted(unknown)}; the graph has "
                           f"{sorted(flat.inputs) or 'no inputs'}")
        U = []
        for name in self._inputs_used:
            port = flat.inputs[name]
            if name not in inputs:
                if port.default is None:
                    raise RunError(f"graph input '{name}' ({port.type_str}) is not driven: pass it in "
                                   f"inputs= (or --input) or give it a default")
                value = port.default
            else:
                value = inputs[name]
            arr = np.asarray(value, dtype=port.dtype)
            full = (ticks, self.batch, *port.shape)
            if arr.ndim >= 1 and arr.shape[0] > ticks and arr.shape[1:] in (full[1:], full[2:]):
                arr = arr[:ticks]  # a longer recording: its first `ticks` samples
            if arr.shape == full:
                pass
            elif arr.shape == (ticks, *port.shape):
                arr = np.broadcast_to(arr[:, None], full)
            elif arr.shape == port.shape or arr.ndim == 0:
                arr = np.broadcast_to(arr, full)
            else:
                raise RunError(f"graph input '{name}': expected shape {full} or {(ticks, *port.shape)}, "
                               f"got {arr.shape}")
            if self.mode == "single":
                arr = arr[:, 0]
                U.append(arr.tolist() if port.shape == () else np.ascontiguousarray(arr))
            else:
                U.append(arr)  # broadcast views stay views: a per-instance constant costs no memory
        return U

    def _alloc_records(self, ticks: int) -> list[Any]:
        R = []
        for key in self._probe_keys:
            port = self.flat.port_of(self.probe_sources[key])
            if self.mode == "single" and port.shape == ():
                R.append([])
            elif self.mode == "single":
                R.append(np.empty((ticks, *port.shape), port.dtype))
            else:
                R.append(np.empty((ticks, self.batch, *port.shape), port.dtype))
        return R

    def _recording(self, R: list[Any], t0: int, n: int) -> Recording:
        if not R and self._probe_keys:
            return Recording(np.arange(t0, t0 + n), {}, self.graph.dt)
        data = {}
        for key, r in zip(self._probe_keys, R):
            port = self.flat.port_of(self.probe_sources[key])
            arr = np.asarray(r[:n], dtype=port.dtype)
            data[key] = arr.reshape(n, 1, *port.shape) if self.mode == "single" else arr
        return Recording(np.arange(t0, t0 + n), data, self.graph.dt)

    def __repr__(self) -> str:
        return (f"Simulator({self.graph.label!r}, {len(self.blocks)} blocks, batch={self.batch}, "
                f"mode={self.mode}, t={self.t})")
