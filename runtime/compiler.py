"""The compiler: a flat graph -> a :class:`Plan`, one generated Python function per tick loop.

Build time does all the work (after Nengo's builder): every block is copied for this plan and
bound to its maths namespace, batch size and random generator; its ``output``/``update`` are
bound to local variables of one generated function. A tick is then a straight run of calls on
locals: no dict lookup, no validation, no pydantic in the loop. Probes add a line to the loop
only when there are any.

Tick semantics (the published two-phase update, spec §0):

1. outputs computed from state only (neurons, delays) -- available before any input;
2. feedthrough outputs, in topological order;
3. probes record the values of tick t;
4. every state advances from the inputs of tick t (all reads see the old states).

A block with ``rate: k`` computes and updates on ticks ``t % k == 0`` and holds its outputs in
between.

Besides the two loops a run calls (with and without probes), a plan generates on demand a
*checking* variant of each: the same tick, followed by a finiteness test of every float output
and state, stopping after the first tick that produced a non-finite value (the simulator replays
a chunk with it to name that value; see :mod:`cpgflow.runtime.nonfinite`).

The generated code is meant to be read (``Simulator.source()``, ``cpgflow validate --plan``):
each variable is named after its block path and port (``pre_fc1_y``), each line carries a
comment naming the block and its type, and the lines follow the data flow.
"""

from __future__ import annotations

import copy
import keyword
import math
import re
import warnings
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import networkx as nx
import numpy as np

from . import mathns
from .block import Block, Port, call_plan
from .errors import GraphError, ParameterError
from .flatten import FlatBlock, FlatGraph, Source
from .order import block_order

#: names the generated function uses itself
_RESERVED = {"t", "t0", "k", "k0", "n", "S", "H", "U", "R", "W", "np", "_plan"}


def seed_for(seed: int, name: str) -> np.random.Generator:
    """The random generator of block ``name`` in a simulator seeded with ``seed``."""
    return np.random.default_rng([int(seed), zlib.crc32(name.encode())])


@dataclass
class Plan:
    """A compiled graph: the blocks (this plan's own copies), the layout of the context and the
    generated tick loops (with and without probes)."""

    flat: FlatGraph
    mode: str
    batch: int
    blocks: dict[str, Block]
    state_keys: list[tuple[str, str]]  # (block, state) per slot of S
    held_keys: list[tuple[str, str]]  # (block, output) per slot of H (rate > 1)
    inputs_used: list[str]  # graph inputs per slot of U
    probe_sources: dict[str, Source]  # recorded port -> its source, per slot of R
    resource_keys: list[str]  # blocks with a resource, per slot of W
    functions: dict[bool, Callable] = field(default_factory=dict)  # record? -> loop
    source: str = ""  # the generated code of the recording loop
    float_states: list[int] = field(default_factory=list)  # slots of S that hold floats
    float_held: list[int] = field(default_factory=list)  # slots of H that hold floats
    constants: list[tuple[str, str, Any]] = field(default_factory=list)  # folded (block, port, value)
    checked_outputs: list[tuple[str, str]] = field(default_factory=list)  # per output test of a check loop
    _generate: Callable[[bool, bool], Callable] | None = None
    _checking: dict[bool, Callable] = field(default_factory=dict)

    @property
    def probe_keys(self) -> list[str]:
        return list(self.probe_sources)

    def checking(self, record: bool) -> Callable:
        """The checking variant of the loop (compiled on first use): returns ``None``, or
        ``(k, kind, slot, value)`` for the first tick ``k`` that produced a non-finite float
        output (``kind`` "output", ``slot`` indexing ``checked_outputs``) or state ("state", a
        slot of ``state_keys``), after finishing that tick."""
        if record not in self._checking:
            assert self._generate is not None
            self._checking[record] = self._generate(record, True)
        return self._checking[record]


class _Names:
    """Unique Python identifiers made from block paths and ports."""

    def __init__(self) -> None:
        self.taken = set(_RESERVED)

    def __call__(self, *parts: str) -> str:
        base = re.sub(r"\W", "_", "_".join(p for p in parts if p)).strip("_") or "v"
        if base[0].isdigit() or keyword.iskeyword(base):
            base = "_" + base
        name, k = base, 2
        while name in self.taken:
            name, k = f"{base}_{k}", k + 1
        self.taken.add(name)
        return name


def compile_plan(
    flat: FlatGraph, mode: str = "single", batch: int = 1, seed: int = 0, probes: list[str] | None = None
) -> Plan:
    """Compile ``flat`` for ``batch`` instances in ``mode`` ("single" or "batched"); ``probes``
    are recorded besides the graph's own."""
    order = block_order(flat)
    m = mathns.single if mode == "single" else mathns.batched
    blocks: dict[str, Block] = {}
    for name, fb in flat.blocks.items():
        b = copy.copy(fb.block)
        b.m, b.batch, b.rng = m, batch, seed_for(seed, name)
        try:
            _bind_per_instance(name, b, mode, batch)
        except ParameterError as exc:  # a parameter that does not fit this batch (a recording's width)
            param = getattr(exc, "param", None)
            where = exc.where or fb.node.where(*(("params", param) if param in fb.node.params else ()))
            raise ParameterError(f"block '{name}': {exc.message}", where) from None
        blocks[name] = b
    probe_sources: dict[str, Source] = dict(flat.probes)
    for ref in probes or ():
        try:
            probe_sources[ref] = flat.resolve(ref)
        except GraphError as exc:
            raise GraphError(f"probe '{ref}': {exc.message}") from None
    plan = Plan(
        flat,
        mode,
        batch,
        blocks,
        [],
        [],
        [],
        probe_sources,
        [n for n, b in blocks.items() if _has_resource(b)],
    )
    _check_returns(plan)
    _codegen(plan, order)
    return plan


def _has_resource(b: Block) -> bool:
    return type(b).open_resource is not Block.open_resource


def _bind_per_instance(name: str, b: Block, mode: str, batch: int) -> None:
    from .errors import RunError

    for pname in b.per_instance_params():
        value = getattr(b, pname)
        if isinstance(value, list):
            if len(value) != batch:
                raise RunError(
                    f"block '{name}': parameter '{pname}' has {len(value)} values for a batch of {batch}"
                )
            setattr(b, pname, value[0] if mode == "single" else np.asarray(value))
    b.configure()


# ----- build-time check of the block code -------------------------------------------------------
def _check_returns(plan: Plan) -> None:
    """Call every block's ``output`` and ``update`` once on its initial state and zero inputs
    (on a throw-away copy) and check that it returns one value per computed output and per
    state: a wrong count is a build error naming the block, not a crash in the middle of a run.
    Blocks with a resource (a physics world) are checked on their first tick instead."""
    for name, b in plan.blocks.items():
        if name in plan.resource_keys:
            continue
        fb = plan.flat.blocks[name]
        try:
            # a throw-away copy (its update must not touch the real block), without the generator:
            # rebuilding a numpy Generator through pickle is most of the copy's cost
            trial = copy.deepcopy(b, {id(b.rng): None})
            trial.rng = np.random.default_rng(0)
            init = trial.initial_state()
        except Exception:
            continue
        states = {s.name: _internal(init[s.name], plan.mode) for s in trial.state_vars()}
        zeros = {
            p: _internal(np.zeros((plan.batch, *port.shape), port.dtype), plan.mode)
            for p, port in fb.in_ports.items()
        }
        checks = [("update", trial.update, len(trial.state_vars()), "state")]
        if trial.computed_outputs():
            checks.insert(0, ("output", trial.output, len(trial.computed_outputs()), "computed output"))
        for what, fn, want, noun in checks:
            if want == 0:
                continue
            args = []
            for kind, n in call_plan(fn, list(fb.in_ports), list(states), f"{b.type_name}.{what}"):
                args.append(copy.deepcopy(states[n]) if kind == "state" else zeros[n])
            try:
                with np.errstate(all="ignore"), warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    got = fn(*args)
            except Exception:
                continue  # zero inputs are not every block's domain; the run will tell
            n_got = len(got) if isinstance(got, tuple) else 1
            if n_got != want:
                names = (
                    ", ".join(p.name for p in trial.computed_outputs())
                    if what == "output"
                    else ", ".join(s.name for s in trial.state_vars())
                )
                raise GraphError(
                    f"block '{name}' ({b.type_name}): {what}() returns {n_got} "
                    f"value{'s' if n_got != 1 else ''}, but the block declares {want} "
                    f"{noun}{'s' if want != 1 else ''} ({names})",
                    fb.node.where(),
                )


def _internal(arr: np.ndarray, mode: str) -> Any:
    """Public (batch-axis) value -> what the generated loop holds in this mode."""
    if mode == "batched":
        return np.array(arr, copy=True)
    v = np.asarray(arr)[0]
    return v.item() if v.ndim == 0 else v.copy()


# ----- code generation --------------------------------------------------------------------------
@dataclass
class _Var:
    expr: str  # Python expression in the generated code
    port: Port


def _codegen(plan: Plan, order: list[str]) -> None:
    flat = plan.flat
    names = list(flat.blocks)
    ident = _Names()
    env: dict[str, Any] = {"np": np}
    var: dict[tuple[str, str], _Var] = {}
    svar: dict[tuple[str, str], str] = {}
    what = {n: f"{n} ({fb.block.type_name})" for n, fb in flat.blocks.items()}

    for name in names:
        for st in plan.blocks[name].state_vars():
            svar[(name, st.name)] = ident(name, st.name)
            plan.state_keys.append((name, st.name))
    for name in names:
        fb = flat.blocks[name]
        for p in fb.out_ports.values():
            if p.state is not None:
                var[(name, p.name)] = _Var(svar[(name, p.state)], p)
            else:
                var[(name, p.name)] = _Var(ident(name, p.name), p)
                if fb.rate > 1:
                    plan.held_keys.append((name, p.name))
    rvar = {name: ident(name, "resource") for name in plan.resource_keys}
    in_var: dict[str, tuple[str, str]] = {}  # graph input -> (row variable, column variable)

    def source_expr(src: Source, want: Port, consumer: str, port: str) -> str:
        if src.kind == "block":
            return var[(src.name, src.port)].expr
        if src.kind == "input":
            if src.name not in in_var:
                plan.inputs_used.append(src.name)
                in_var[src.name] = (ident("in", src.name), ident("in", src.name, "series"))
            return in_var[src.name][0]
        const = ident("const", consumer, port)
        env[const] = _const_value(src.value, want, plan.mode, plan.batch)
        return const

    def args(fb: FlatBlock, fn: Callable, kind: str) -> str:
        states = [s.name for s in plan.blocks[fb.name].state_vars()]
        parts = []
        for k, n in call_plan(fn, list(fb.in_ports), states, f"{fb.block.type_name}.{kind}"):
            if k == "state":
                parts.append(svar[(fb.name, n)])
            elif k == "resource":
                parts.append(rvar[fb.name])
            else:
                parts.append(source_expr(fb.inputs[n], fb.in_ports[n], fb.name, n))
        return ", ".join(parts)

    def guarded(fb: FlatBlock, line: str, comment: str) -> list[str]:
        if fb.rate == 1:
            return [f"{line}  # {comment}"]
        return [f"if t % {fb.rate} == 0:  # {comment}, every {fb.rate} ticks", "    " + line]

    # phases 1 and 2: computed outputs in dependency order
    outputs: list[str] = []
    constants: list[str] = []
    out_checks: list[tuple[str, bool]] = []  # (variable, a plain float?) per checked float output
    for name in order:
        fb, b = flat.blocks[name], plan.blocks[name]
        targets = [var[(name, p.name)].expr for p in b.computed_outputs()]
        if not fb.in_ports and not b.state_vars() and fb.rate == 1 and name not in rvar:
            # a pure source (a constant): evaluated once, here
            values = b.output()
            values = (values,) if len(targets) == 1 else tuple(values)
            for tgt, val, port in zip(targets, values, b.computed_outputs()):
                env[tgt] = val
                if port.dtype == "float64":
                    plan.constants.append((name, port.name, val))
                shown = repr(val) if np.ndim(val) == 0 else f"array of shape {np.shape(val)}"
                constants.append(f"    # {tgt} = {shown}: {what[name]}, a constant, evaluated once")
            continue
        for p in b.computed_outputs():
            if p.dtype == "float64":
                out_checks.append((var[(name, p.name)].expr, p.shape == () and plan.mode == "single"))
                plan.checked_outputs.append((name, p.name))
        fn_name = ident(name, "output")
        env[fn_name] = b.output
        outputs += guarded(
            fb, f"{', '.join(targets)} = {fn_name}({args(fb, b.output, 'output')})", f"{what[name]}: output"
        )

    # phase 3: probes
    rec_lines: list[str] = []
    rec_setup: list[tuple[str, str]] = []
    for key, src in plan.probe_sources.items():
        port = flat.port_of(src)
        expr = source_expr(src, port, "probe", key)
        rv = ident("rec", key)
        if plan.mode == "single" and port.shape == ():
            rec_setup.append((rv, f"{rv} = R[{len(rec_setup)}].append"))
            rec_lines.append(f"{rv}({expr})  # probe {key}")
        else:
            rec_setup.append((rv, f"{rv} = R[{len(rec_setup)}]"))
            rec_lines.append(f"{rv}[k] = {expr}  # probe {key}")

    # phase 4: state updates; a block whose states are read by a later update goes first
    stateful = [n for n in names if plan.blocks[n].state_vars()]
    reads: dict[str, set[str]] = {}
    for name in stateful:
        fb = flat.blocks[name]
        srcs = {
            fb.inputs[p].name
            for p in fb.inputs
            if fb.inputs[p].kind == "block"
            and flat.blocks[fb.inputs[p].name].out_ports[fb.inputs[p].port].state is not None
        }
        reads[name] = srcs - {name}
    dep: nx.DiGraph = nx.DiGraph()
    dep.add_nodes_from(stateful)
    for reader, srcs in reads.items():
        for s in srcs:
            if s in dep:
                dep.add_edge(reader, s)  # the reader must update before s overwrites its state
    try:
        rank = {name: i for i, name in enumerate(stateful)}  # not stateful.index: quadratic
        upd_order = list(nx.lexicographical_topological_sort(dep, key=rank.__getitem__))
        direct = True
    except nx.NetworkXUnfeasible:
        upd_order, direct = stateful, False
    updates, assigns = [], []
    for name in upd_order:
        fb, b = flat.blocks[name], plan.blocks[name]
        fn_name = ident(name, "update")
        env[fn_name] = b.update
        a = args(fb, b.update, "update")
        targets = [svar[(name, s.name)] for s in b.state_vars()]
        if direct:
            updates += guarded(fb, f"{', '.join(targets)} = {fn_name}({a})", f"{what[name]}: update")
        else:
            tmps = [f"new_{t}" for t in targets]
            updates += guarded(fb, f"{', '.join(tmps)} = {fn_name}({a})", f"{what[name]}: update")
            assigns += guarded(
                fb, "; ".join(f"{t} = {n}" for t, n in zip(targets, tmps)), f"{what[name]}: new state"
            )
    updates += assigns

    states = [svar[k] for k in plan.state_keys]
    # the finiteness tests: a plain float by math.isfinite, anything else by numpy
    env["_isfinite"], env["_allfinite"] = math.isfinite, _all_finite
    state_vars = {(b, st.name): st for b in names for st in plan.blocks[b].state_vars()}
    plan.float_states = [i for i, k in enumerate(plan.state_keys) if state_vars[k].dtype == "float64"]
    plan.float_held = [
        i for i, (b, p) in enumerate(plan.held_keys) if flat.blocks[b].out_ports[p].dtype == "float64"
    ]

    def test(expr: str, plain: bool) -> str:
        return f"_isfinite({expr})" if plain else f"_allfinite({expr})"

    def state_test(i: int) -> str:
        st = state_vars[plan.state_keys[i]]
        return test(states[i], plan.mode == "single" and st.shape == ())

    # the states of a block with a resource (a robot's sensor channels) are tested every tick
    watched = [i for i in plan.float_states if plan.state_keys[i][0] in rvar]
    watch = (
        [
            "# the states of the blocks with a resource, tested every tick (the sensor channels)",
            f"if not ({' and '.join(state_test(i) for i in watched)}):",
            "    _nonfinite = True",
        ]
        if watched
        else []
    )
    # the state slots of each block, in order: (block, first, end)
    state_runs: list[tuple[str, int, int]] = []
    for i, (block, _) in enumerate(plan.state_keys):
        if state_runs and state_runs[-1][0] == block:
            state_runs[-1] = (block, state_runs[-1][1], i + 1)
        else:
            state_runs.append((block, i, i + 1))
    held = [var[k].expr for k in plan.held_keys]
    needs_t = any(fb.rate > 1 for fb in flat.blocks.values())

    def loop_source(record: bool, check: bool = False) -> str:
        src = [
            "def _plan(t0, k0, n, S, H, U, R, W):",
            f"    # {flat.graph.label}: {len(flat.blocks)} blocks, {plan.batch} instance(s), "
            f"{plan.mode} mode" + (", checking every float output and state" if check else ""),
            *constants,
        ]
        for block, i, j in state_runs:
            src.append(f"    {', '.join(states[i:j])}, = S[{i}:{j}]  # state of {what[block]}")
        if held:
            src.append(f"    {', '.join(held)}, = H")
        for i, name in enumerate(plan.inputs_used):
            src.append(f"    {in_var[name][1]} = U[{i}]  # graph input {name}")
        for i, name in enumerate(plan.resource_keys):
            src.append(f"    {rvar[name]} = W[{i}]  # resource of {what[name]}")
        if record:
            src += [f"    {line}" for _, line in rec_setup]
        if check:
            src.append("    _hit = None")
        elif watch:
            src.append("    _nonfinite = False")
        src.append("    for k in range(k0, k0 + n):")
        if needs_t:
            src.append("        t = t0 + k")
        for name in plan.inputs_used:
            src.append(f"        {in_var[name][0]} = {in_var[name][1]}[k]")
        body = (
            (["# outputs, in data-flow order"] + outputs if outputs else [])
            + (["# probes: the values of tick t"] + rec_lines if record and rec_lines else [])
            + (["# state updates from the inputs of tick t"] + updates if updates else [])
        )
        if check:
            tests = [
                f"if _hit is None and not {test(e, plain)}:  # {plan.checked_outputs[j][0]}."
                f"{plan.checked_outputs[j][1]}\n    _hit = (k, 'output', {j}, {e})"
                for j, (e, plain) in enumerate(out_checks)
            ]
            tests = [ln for t in tests for ln in t.split("\n")]
            state_tests = [
                ln
                for i in plan.float_states
                for ln in (
                    f"if _hit is None and not {state_test(i)}:  # state {'.'.join(plan.state_keys[i])}",
                    f"    _hit = (k, 'state', {i}, {states[i]})",
                )
            ]
            n_out = len(outputs) + 1 if outputs else 0
            body = body[:n_out] + tests + body[n_out:] + state_tests + ["if _hit is not None:", "    break"]
        elif watch:
            body += watch
        src += ["        " + ln for ln in body] or ["        pass"]
        for _, i, j in state_runs:
            src.append(f"    S[{i}:{j}] = [{', '.join(states[i:j])}]")
        if held:
            src.append(f"    H[:] = [{', '.join(held)}]")
        if check:
            src.append("    return _hit")
        elif watch:
            src.append("    return _nonfinite")
        return "\n".join(src) + "\n"

    def generate(record: bool, check: bool = False) -> Callable:
        source = loop_source(record, check)
        scope = dict(env)
        exec(compile(source, f"<cpgflow plan: {flat.graph.label}>", "exec"), scope)
        if record and not check:
            plan.source = source
        return scope["_plan"]

    for record in (True, False):
        plan.functions[record] = generate(record)
    plan._generate = generate


def _all_finite(v: Any) -> bool:
    return bool(np.isfinite(v).all())


def _const_value(value: Any, port: Port, mode: str, batch: int) -> Any:
    arr = np.asarray(value, dtype=port.dtype)
    if mode == "single":
        return arr.item() if arr.ndim == 0 and port.shape == () else np.broadcast_to(arr, port.shape).copy()
    return np.broadcast_to(arr, (batch, *port.shape)).copy()
