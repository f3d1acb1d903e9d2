"""The simulator: a compiled plan plus its context, the whole state of a run.

The context is everything a run changes: the tick counter, every block's state, the held outputs
of slow blocks, every block's random generator, and the resources blocks keep outside the arrays
(a robot's physics worlds). Because the simulator owns all of it, ``checkpoint()`` /
``restore()`` return to a tick exactly, ``clone()`` is an independent twin, and ``reset()`` is
cheap. A simulator never changes the :class:`~cpgflow.runtime.graph.Graph` it was built from: it
compiles its own copy (``sim.graph``), and ``set_param`` / ``replace`` edit that copy.
"""

from __future__ import annotations

import copy
import math
import os
import time
import warnings
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from .block import Block
from .compiler import Plan, _internal, compile_plan, seed_for
from .errors import Location, RunError
from .files import OutputError
from .flatten import FlatGraph, flatten
from .nonfinite import POLICIES, Hit, NonFiniteError, NonFiniteWarning, first_bad, first_bad_tick, is_finite
from .progress import Progress
from .recording import Recording, RecordingWriter

if TYPE_CHECKING:
    from .graph import Graph


#: the first chunk of a run, in ticks; later ones are sized to take CHUNK_SECONDS of wall time
FIRST_CHUNK = 16
CHUNK_SECONDS = 0.5


def _physical_memory() -> int:
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return 8 << 30


#: bytes a simulator may allocate for its states (batch) or a run for its recording (ticks);
#: more is refused at once with the estimate. Half the machine's memory; set it to change that.
MEMORY_LIMIT = _physical_memory() // 2


class MemoryLimitError(RunError):
    """A batch or a recording that would take more memory than ``MEMORY_LIMIT``; ``what`` is
    "batch" or "ticks", ``estimate`` and ``limit`` are bytes."""

    def __init__(self, message: str, what: str, estimate: int, limit: int):
        super().__init__(message)
        self.what, self.estimate, self.limit = what, estimate, limit


def _size(n: float) -> str:
    for unit in ("bytes", "KB", "MB", "GB", "TB", "PB"):
        if n < 1000 or unit == "PB":
            return f"{n:,.0f} {unit}" if unit == "bytes" else f"{n:.1f} {unit}"
        n /= 1000
    raise AssertionError


def _tick_count(value: Any, what: str = "ticks") -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise RunError(f"{what} must be an int, got {value!r} ({type(value).__name__})")
    if value < 0:
        raise RunError(f"{what} must be >= 0, got {value}")
    return int(value)


def _check_batch_memory(flat: FlatGraph, batch: int) -> None:
    """Refuse a batch whose states and outputs would not fit: each state is held by the loop,
    by the initial context and by a chunk's checkpoint; each output by the loop and a temporary."""
    per = 0
    for fb in flat.blocks.values():
        for st in fb.block.state_vars():
            per += 3 * math.prod(st.shape) * np.dtype(st.dtype).itemsize
        for port in fb.out_ports.values():
            per += 2 * math.prod(port.shape) * np.dtype(port.dtype).itemsize
    need, limit = per * batch, MEMORY_LIMIT
    if need > limit:
        raise MemoryLimitError(
            f"batch {batch:,}: the states and outputs of {len(flat.blocks)} blocks would take about "
            f"{_size(need)} ({_size(per)} per instance), more than the memory limit of "
            f"{_size(limit)} (cpgflow.runtime.simulator.MEMORY_LIMIT)",
            what="batch",
            estimate=need,
            limit=limit,
        )


def _copied(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return v.copy()
    if isinstance(v, (float, int, bool, np.generic)):
        return v
    return copy.deepcopy(v)


def _chunk_records(R: list[Any], a: int, n: int) -> list[Any]:
    """What the loop writes the ticks [a, a + n) into: a list (appended to) or an array's rows."""
    return [r if isinstance(r, list) else r[a : a + n] for r in R]


def _truncate(R: list[Any], n: int) -> None:
    """Forget what a list-probe recorded after the first ``n`` ticks (arrays are overwritten)."""
    for r in R:
        if isinstance(r, list):
            del r[n:]


def _generator(b: Block) -> np.random.Generator:
    assert b.rng is not None, "every block of a simulator has its generator"
    return b.rng


class Simulator:
    """A compiled graph plus its context (states, held outputs, generators, resources, tick).

    ``batch`` independent instances run at once. ``mode`` is ``"single"`` (batch 1, scalar
    arithmetic, the fastest for one instance) or ``"batched"`` (numpy arrays with a leading batch
    axis); both give bit-identical values. Close it (or use it as a context manager) to release
    its resources at once rather than when it is garbage-collected.
    """

    def __init__(
        self,
        graph: Graph,
        batch: int = 1,
        seed: int = 0,
        mode: str | None = None,
        probes: list[str] | None = None,
    ):
        if isinstance(batch, bool) or not isinstance(batch, (int, np.integer)) or batch < 1:
            raise RunError(f"batch must be an int >= 1, got {batch!r}")
        batch = int(batch)
        mode = mode or ("single" if batch == 1 else "batched")
        if mode not in ("single", "batched"):
            raise RunError(f"mode must be 'single' or 'batched', got {mode!r}")
        if mode == "single" and batch != 1:
            raise RunError("mode 'single' runs one instance; use mode='batched' for batch > 1")
        self.batch, self.seed, self.mode = batch, int(seed), mode
        self.extra_probes = list(probes or [])
        self.t = 0
        self.partial: Recording | None = None
        self.stopped = False  # the last run ended early because its stop() said so
        self._resources: dict[str, Any] = {}
        self._initial_resource: dict[str, tuple[Any, dict[str, np.ndarray]]] = {}
        self._graph = graph.copy()
        self._install(self._compile(self._graph))
        self._open(self._plan.resource_keys)
        self.reset()

    # ----- building ---------------------------------------------------------------------------
    def _compile(self, graph: Graph) -> Plan:
        flat = flatten(graph)
        _check_batch_memory(flat, self.batch)
        return compile_plan(flat, self.mode, self.batch, self.seed, self.extra_probes)

    def _install(self, plan: Plan) -> None:
        self._plan = plan
        self.flat = plan.flat
        self.blocks: dict[str, Block] = plan.blocks
        self.probe_sources = plan.probe_sources
        self._float_probes = [
            i
            for i, key in enumerate(plan.probe_keys)
            if self.flat.port_of(self.probe_sources[key]).dtype == "float64"
        ]

    def _open(self, names: list[str]) -> None:
        """Open the resources of these blocks and remember their tick-0 state (for ``reset``)."""
        for name in names:
            b = self.blocks[name]
            res = b.open_resource()
            assert res is not None, f"block '{name}' declares a resource and opened none"
            self._resources[name] = res
            # a block with a resource reads its initial state off it
            self._initial_resource[name] = (res.snapshot(), b.initial_state(resource=res))  # type: ignore[call-arg]

    @property
    def graph(self) -> Graph:
        """The simulator's own copy of the graph it runs (edit it through ``set_param`` and
        ``replace``; ``sim.graph.save(path)`` keeps an edit)."""
        return self._graph

    @property
    def dt(self) -> float | None:
        """Seconds per tick: the graph's ``dt``, or the one its blocks demand (a robot's control step)."""
        return self.flat.dt

    def source(self) -> str:
        """The generated code of one recorded run: named after block paths and ports, one
        commented line per block call, in data-flow order."""
        return self._plan.source

    def resource(self, name: str) -> Any:
        """The resource block ``name`` keeps outside the arrays (e.g. the robot's physics worlds)."""
        if name not in self._resources:
            have = ", ".join(self._resources) or "none"
            raise RunError(f"block '{name}' has no resource (blocks with one: {have})")
        return self._resources[name]

    # ----- context ----------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to tick 0: every block's initial state, generator and resource (a robot back at
        its start pose)."""
        self._reset()

    def _reset(self, keep: set[str] | frozenset[str] = frozenset()) -> None:
        """``reset()``, leaving the resources of the blocks in ``keep`` as they are."""
        self.t = 0
        init: dict[str, dict[str, np.ndarray]] = {}
        for name, b in self.blocks.items():
            if name in self._resources:
                snap, state = self._initial_resource[name]
                if name not in keep:
                    self._resources[name].restore(snap)
                init[name] = state
            else:
                init[name] = b.initial_state()
            b.rng = seed_for(self.seed, name)
        self._S = [_internal(init[b][s], self.mode) for b, s in self._plan.state_keys]
        self._H = [
            _internal(
                np.zeros(
                    (self.batch, *self.flat.blocks[b].out_ports[p].shape),
                    self.flat.blocks[b].out_ports[p].dtype,
                ),
                self.mode,
            )
            for b, p in self._plan.held_keys
        ]

    def _public(self, v: Any, dtype: str, shape: tuple) -> np.ndarray:
        return np.array(v, dtype=dtype, copy=True).reshape(
            self.batch if self.mode == "batched" else 1, *shape
        )

    @property
    def state(self) -> dict[str, dict[str, np.ndarray]]:
        """Every block's state, as arrays with the batch axis (a copy)."""
        out: dict[str, dict[str, np.ndarray]] = {}
        for (b, s), v in zip(self._plan.state_keys, self._S):
            st = next(x for x in self.blocks[b].state_vars() if x.name == s)
            out.setdefault(b, {})[s] = self._public(v, st.dtype, st.shape)
        return out

    def checkpoint(self) -> dict[str, Any]:
        """The whole context (tick, states, held outputs, generators, resources); ``restore``
        returns to it exactly: the same ticks run again give bit-identical recordings."""
        return {
            "t": self.t,
            "S": copy.deepcopy(self._S),
            "H": copy.deepcopy(self._H),
            "rng": {n: _generator(b).bit_generator.state for n, b in self.blocks.items()},
            "resources": {n: r.snapshot() for n, r in self._resources.items()},
            "keys": list(self._plan.state_keys),
            "held": list(self._plan.held_keys),
            "mode": self.mode,
            "batch": self.batch,
        }

    def restore(self, ckpt: dict[str, Any]) -> None:
        """Return to a checkpoint of this simulator (or of a twin of the same graph and mode)."""
        if (ckpt["mode"], ckpt["batch"], ckpt["keys"], ckpt["held"]) != (
            self.mode,
            self.batch,
            self._plan.state_keys,
            self._plan.held_keys,
        ) or set(ckpt["resources"]) != set(self._resources):
            raise RunError("checkpoint belongs to a different graph, batch or mode; use set_state()")
        for name, snap in ckpt["resources"].items():
            self._resources[name].restore(snap)
        for name, state in ckpt["rng"].items():
            _generator(self.blocks[name]).bit_generator.state = state
        self.t = ckpt["t"]
        self._S = copy.deepcopy(ckpt["S"])
        self._H = copy.deepcopy(ckpt["H"])

    def clone(self) -> Simulator:
        """An independent simulator in the same context: its own graph copy, its own block
        objects and generators, its own resources (a second physics world) restored to this
        one's state."""
        twin = Simulator(self._graph, self.batch, self.seed, self.mode, self.extra_probes)
        twin.restore(self.checkpoint())
        return twin

    def set_state(self, state: dict[str, dict[str, Any]]) -> None:
        """Overwrite states given as {block: {state: array with batch axis}}; others are kept."""
        for i, (b, s) in enumerate(self._plan.state_keys):
            if b in state and s in state[b]:
                st = next(x for x in self.blocks[b].state_vars() if x.name == s)
                arr = np.asarray(state[b][s], dtype=st.dtype)
                if arr.shape != (self.batch, *st.shape):
                    raise RunError(
                        f"state {b}.{s}: expected shape {(self.batch, *st.shape)}, got {arr.shape}"
                    )
                self._S[i] = _internal(arr, self.mode)

    # ----- editing between runs -----------------------------------------------------------------
    def replace(self, name: str, block: Any, params: dict[str, Any] | None = None) -> None:
        """Swap a block (see :meth:`Graph.replace`) in the simulator's graph; every other block
        keeps its state, and a resource (a robot's world) stays as it is."""
        graph = self._graph.copy()
        graph.replace(name, block, params)
        self._rebuild(graph, fresh={n for n in self.flat.blocks if n == name or n.startswith(name + ".")})

    def set_param(self, target: str, value: Any) -> None:
        """Change a parameter of the simulator's graph between runs; the states are kept. A block
        that owns a resource (a robot's world) can change only before the first tick."""
        graph = self._graph.copy()
        graph.set_param(target, value)
        self._rebuild(graph)

    def _rebuild(self, graph: Graph, fresh: frozenset[str] | set[str] = frozenset()) -> None:
        plan = self._compile(graph)  # any error leaves the simulator as it was
        keep, reopen = {}, []
        for name in plan.resource_keys:
            old, new = self.blocks.get(name), plan.blocks[name]
            if (
                name in self._resources
                and name not in fresh
                and type(old) is type(new)
                and old.params == new.params
            ):
                keep[name] = self._resources[name]
            elif self.t > 0:
                raise RunError(
                    f"cannot change block '{name}' ({new.type_name}) at tick {self.t}: it "
                    f"owns a resource outside the simulator's arrays (its physics world), "
                    f"built from its parameters, and rebuilding it would put it back at "
                    f"its start. Change it before the first tick (or after reset()), or "
                    f"build a new simulator from an edited graph (sim.graph.copy())"
                )
            else:
                reopen.append(name)
        for name in set(self._resources) - set(keep):
            self._resources.pop(name).close()
            self._initial_resource.pop(name, None)
        old_state, t = self.state, self.t
        old_held = dict(zip(self._plan.held_keys, self._H))
        old_rng = {n: _generator(b).bit_generator.state for n, b in self.blocks.items()}
        self._graph = graph
        self._install(plan)
        self._open(reopen)
        self._reset(keep=set(keep))  # a kept resource stays where it is (the robot does not jump back)
        self.t = t
        unchanged = {b for b in self.blocks if b in old_state and b not in fresh}
        self.set_state(
            {
                b: s
                for b, s in old_state.items()
                if b in unchanged
                and set(s) == {x.name for x in self.blocks[b].state_vars()}
                and all(s[x.name].shape == (self.batch, *x.shape) for x in self.blocks[b].state_vars())
            }
        )
        for name, st in old_rng.items():
            if name in self.blocks and name not in fresh:
                _generator(self.blocks[name]).bit_generator.state = st
        self._H = [old_held.get(k, h) for k, h in zip(self._plan.held_keys, self._H)]

    # ----- running ----------------------------------------------------------------------------
    def run(
        self,
        ticks: int,
        inputs: dict[str, Any] | None = None,
        progress: bool | str = False,
        chunk: int | None = None,
        record: bool = True,
        sink: RecordingWriter | None = None,
        stop: Callable[[], Any] | None = None,
        nonfinite: str = "raise",
    ) -> Recording:
        """Advance ``ticks`` ticks; return the recording of the probed ports.

        ``inputs`` maps each graph input to an array of shape ``(ticks, batch, *shape)`` or
        ``(ticks, *shape)`` (the same for every instance), or to a constant.
        ``record=False`` runs without the probes (a transient nobody looks at), keeps nothing
        per tick and returns an empty recording (no keys, no ticks).

        The run goes in chunks of about half a second of wall time (``chunk`` fixes their
        length in ticks). Between chunks: ``sink`` (a :class:`RecordingWriter`) receives the
        chunk's recording and keeps a readable prefix on disk; ``stop()`` is polled, and when it
        returns true the run ends there and returns what it ran, with ``self.stopped`` set.

        ``nonfinite``: a NaN or ±inf in a float state or output of any block, or in a graph
        input, is a :class:`NonFiniteError` naming the block, port (or state), instance and tick
        of its first occurrence (``"raise"``); ``"warn"`` issues a :class:`NonFiniteWarning`
        for the first one and runs on; ``"ignore"`` does not check (see
        :mod:`cpgflow.runtime.nonfinite` for what is checked and how cheaply).

        If the run stops with an exception (KeyboardInterrupt included), the simulator is left
        at the end of the last whole chunk (or, for a NonFiniteError, after the tick that made
        the value), ``self.partial`` holds what was recorded up to there, and ``sink`` has
        written it to disk.
        """
        ticks = _tick_count(ticks)
        if nonfinite not in POLICIES:
            raise RunError(f"nonfinite must be one of {', '.join(POLICIES)}, got {nonfinite!r}")
        if chunk is not None:
            chunk = _tick_count(chunk, "chunk")
            if chunk < 1:
                raise RunError(f"chunk must be >= 1 tick, got {chunk}")
        self.partial, self.stopped = None, False
        if record:
            self._check_record_memory(ticks)
        guard = nonfinite != "ignore"
        t0 = self.t
        series, input_hit = self._prepare_inputs(inputs or {}, ticks, check=guard)
        if guard:
            hit = self._context_hit()
            if hit is not None:
                self._report(hit, nonfinite)  # raises, or warns once
                guard = False
        R = self._alloc_records(ticks) if record else []
        W = [self._resources[n] for n in self._plan.resource_keys]
        loop = self._plan.functions[bool(record)]
        bar = Progress(
            ticks,
            label=progress if isinstance(progress, str) else self._graph.label,
            enabled=bool(progress),
            seconds_per_step=self.dt,
        )
        done = 0
        self._sent = 0  # ticks of this run given to the sink
        n = chunk or FIRST_CHUNK
        ck: Any = None
        try:
            self._send(sink, R, t0, 0)  # the keys, even for a run of 0 ticks
            while done < ticks:
                if guard and input_hit is not None and done == input_hit.tick - t0:
                    self._report(input_hit, nonfinite)
                    guard = False
                end = ticks
                if guard and input_hit is not None:
                    end = min(end, input_hit.tick - t0)
                m = min(n, end - done)
                ck = self._snapshot()
                started = time.perf_counter()
                U = self._chunk_inputs(series, done, m)
                flagged = loop(self.t, 0, m, self._S, self._H, U, _chunk_records(R, done, m), W)
                if guard and (flagged or not self._context_finite() or not self._probes_finite(R, done, m)):
                    hit, ran = self._pinpoint(ck, record, series, R, done, m)
                    done += ran
                    self.t = t0 + done
                    ck = None
                    self._send(sink, R, t0, done)
                    self._report(hit, nonfinite)
                    guard = False
                    continue
                ck = None
                done += m
                self.t = t0 + done
                self._send(sink, R, t0, done)
                bar.update(done)
                if stop is not None and done < ticks and stop():
                    self.stopped = True
                    break
                if chunk is None:
                    rate = m / max(time.perf_counter() - started, 1e-9)
                    n = max(1, min(int(rate * CHUNK_SECONDS), 64 * m))
        except BaseException:
            if ck is not None:  # stopped inside a chunk: back to its start, a consistent context
                try:
                    self._restore_snapshot(ck)
                except Exception:  # a resource that failed cannot be restored either
                    pass
                _truncate(R, done)
            self.t = t0 + done
            self.partial = self._recording(R, t0, 0, done)
            bar.close()
            if sink is not None:
                try:
                    self._send(sink, R, t0, done)
                    sink.flush()
                except OutputError:
                    pass  # the error being raised says more; the writer's prefix is kept
            raise
        bar.close()
        if not record:  # nothing per tick, not even the tick numbers
            return Recording(np.zeros(0, np.int64), {}, self.dt)
        return self._recording(R, t0, 0, done)

    # ----- the non-finite guard -------------------------------------------------------------------
    def _context_finite(self) -> bool:
        S, H = self._S, self._H
        return all(is_finite(S[i]) for i in self._plan.float_states) and all(
            is_finite(H[i]) for i in self._plan.float_held
        )

    def _context_hit(self) -> Hit | None:
        batched = self.mode == "batched"
        for i in self._plan.float_states:
            if not is_finite(self._S[i]):
                return self._state_hit(i, self.t, *first_bad(self._S[i], batched, self.batch))
        for i in self._plan.float_held:
            if not is_finite(self._H[i]):
                b, p = self._plan.held_keys[i]
                return Hit("output", b, p, None, self.t, *first_bad(self._H[i], batched, self.batch))
        for b, p, v in self._plan.constants:
            if not is_finite(v):
                return Hit("output", b, p, None, self.t, *first_bad(v, batched, self.batch))
        return None

    def _state_hit(self, slot: int, tick: int, inst: int, value: float, idx: tuple) -> Hit:
        b, st = self._plan.state_keys[slot]
        port = next((p.name for p in self.flat.blocks[b].out_ports.values() if p.state == st), None)
        return Hit("state", b, port, st, tick, inst, value, idx)

    def _probes_finite(self, R: list[Any], a: int, n: int) -> bool:
        for i in self._float_probes if R else ():
            r = R[i]
            if isinstance(r, list):
                try:
                    if math.isfinite(sum(r[a : a + n], 0.0)):
                        continue
                except OverflowError:
                    pass
                if first_bad_tick(np.asarray(r[a : a + n], dtype=float)) is not None:
                    return False
            elif not np.isfinite(r[a : a + n]).all():
                return False
        return True

    def _pinpoint(self, ck: Any, record: bool, series: list, R: list[Any], a: int, n: int) -> tuple[Hit, int]:
        """Replay the chunk [a, a + n) from its checkpoint with the checking loop: the first
        non-finite value, and the ticks run (up to and including the one that made it)."""
        self._restore_snapshot(ck)
        _truncate(R, a)
        W = [self._resources[name] for name in self._plan.resource_keys]
        check = self._plan.checking(bool(record))
        found = check(
            self.t, 0, n, self._S, self._H, self._chunk_inputs(series, a, n), _chunk_records(R, a, n), W
        )
        batched = self.mode == "batched"
        if found is None:
            # only a probe of a graph input can see it: the checking loop tests every block's
            # output and state, which a probe records unchanged, and the inputs were tested
            # before the run, so the caller's array changed during it (from stop())
            for i in self._float_probes if R else ():
                rows = np.asarray(R[i][a : a + n], dtype=float)
                k = first_bad_tick(rows)
                if k is not None:
                    name = self.probe_sources[self._plan.probe_keys[i]].name
                    where = first_bad(rows[k], batched, self.batch)
                    return Hit("input", None, name, None, self.t + k, *where), n
            raise RunError(
                f"a non-finite value appeared in ticks {self.t}..{self.t + n - 1}, "
                f"and the replay did not find it"
            )
        k, kind, slot, value = found
        where = first_bad(value, batched, self.batch)
        if kind == "output":
            b, p = self._plan.checked_outputs[slot]
            return Hit("output", b, p, None, self.t + k, *where), k + 1
        return self._state_hit(slot, self.t + k + 1, *where), k + 1  # the state of the next tick

    def _report(self, hit: Hit, policy: str) -> None:
        err = NonFiniteError(self._describe(hit), self._where(hit), hit)
        if policy == "raise":
            raise err
        warnings.warn(NonFiniteWarning(str(err)), stacklevel=3)

    def _describe(self, hit: Hit) -> str:
        if hit.kind == "input":
            readers = [
                f"{fb.name}.{p}"
                for fb in self.flat.blocks.values()
                for p, src in fb.inputs.items()
                if src.kind == "input" and src.name == hit.port
            ]
            what = f"graph input '{hit.port}'" + (f" (read by {', '.join(readers)})" if readers else "")
        else:
            assert hit.block is not None
            typ = self.flat.blocks[hit.block].block.type_name
            if hit.kind == "output":
                what = f"block '{hit.block}' ({typ}) output '{hit.port}'"
            elif hit.port is not None:
                what = f"block '{hit.block}' ({typ}) output '{hit.port}' (its state '{hit.state}')"
            else:
                what = f"block '{hit.block}' ({typ}) state '{hit.state}'"
        if hit.index:
            what += f"[{', '.join(map(str, hit.index))}]"
        when = f"tick {hit.tick}" + (f" ({hit.tick * self.dt:.3f} s)" if self.dt else "")
        return (
            f"non-finite value: {what} is {hit.value} at {when}, instance {hit.instance}: the first "
            f"in this run (nonfinite='warn' reports it and runs on, 'ignore' does not check)"
        )

    def _where(self, hit: Hit) -> Location | None:
        fb = self.flat.blocks.get(hit.block or "")
        if fb is None or fb.node is None:
            return None
        return fb.node.where()

    # ----- chunks -------------------------------------------------------------------------------
    def _snapshot(self) -> tuple:
        """The context at a chunk's start (like ``checkpoint()``, lighter: a Python number is
        kept as it is, an array copied)."""
        return (
            self.t,
            [_copied(v) for v in self._S],
            [_copied(v) for v in self._H],
            [_generator(b).bit_generator.state for b in self.blocks.values()],
            {n: r.snapshot() for n, r in self._resources.items()},
        )

    def _restore_snapshot(self, snap: tuple) -> None:
        t, S, H, rng, res = snap
        for name, r in res.items():
            self._resources[name].restore(r)
        for b, st in zip(self.blocks.values(), rng):
            _generator(b).bit_generator.state = st
        self.t, self._S, self._H = t, [_copied(v) for v in S], [_copied(v) for v in H]

    def _send(self, sink: RecordingWriter | None, R: list[Any], t0: int, done: int) -> None:
        """Give the sink the ticks of this run up to ``done`` it has not had yet (once: a
        writer that failed to flush keeps them for its next flush)."""
        if sink is None or (done == self._sent and done > 0):
            return
        rec = self._recording(R, t0, self._sent, done)  # 0 ticks: the keys, for a run of 0 ticks
        self._sent = done
        sink.write(rec)

    def _chunk_inputs(self, series: list[np.ndarray], a: int, n: int) -> list[Any]:
        """The rows [a, a + n) of each graph input, as the loop reads them."""
        if self.mode == "batched":
            return [arr[a : a + n] for arr in series]
        return [
            arr[a : a + n, 0].tolist() if arr.ndim == 2 else np.ascontiguousarray(arr[a : a + n, 0])
            for arr in series
        ]

    def _prepare_inputs(
        self, inputs: dict[str, Any], ticks: int, check: bool = False
    ) -> tuple[list[np.ndarray], Hit | None]:
        """Each graph input as a (ticks, batch, *shape) array (a view where it can be), and
        the first non-finite value among them (when ``check``)."""
        flat = self.flat
        unknown = set(inputs) - set(flat.inputs)
        if unknown:
            raise RunError(
                f"unknown graph inputs {sorted(unknown)}; the graph has {sorted(flat.inputs) or 'no inputs'}"
            )
        series: list[np.ndarray] = []
        first: Hit | None = None
        for name in self._plan.inputs_used:
            port = flat.inputs[name]
            if name not in inputs:
                if port.default is None:
                    raise RunError(
                        f"graph input '{name}' ({port.type_str}) is not driven: pass it in "
                        f"inputs= (or --input) or give it a default"
                    )
                value = port.default
            else:
                value = inputs[name]
            arr = np.asarray(value, dtype=port.dtype)
            full = (ticks, self.batch, *port.shape)
            if arr.ndim >= 1 and arr.shape[0] > ticks and arr.shape[1:] in (full[1:], full[2:]):
                arr = arr[:ticks]  # a longer recording: its first `ticks` samples
            per_tick = arr.shape in (full, (ticks, *port.shape))
            if arr.shape == full:
                wide = arr
            elif arr.shape == (ticks, *port.shape):
                wide = np.broadcast_to(arr[:, None], full)
            elif arr.shape == port.shape or arr.ndim == 0:
                wide = np.broadcast_to(arr, full)
            else:
                raise RunError(
                    f"graph input '{name}': expected shape {full} or {(ticks, *port.shape)}, got {arr.shape}"
                )
            if check and port.dtype == "float64" and ticks:
                # the array as given, before broadcasting: a constant is checked once
                k = first_bad_tick(arr) if per_tick else (None if is_finite(arr) else 0)
                if k is not None and (first is None or self.t + k < first.tick):
                    first = Hit("input", None, name, None, self.t + k, *first_bad(wide[k], True, self.batch))
            series.append(wide)  # broadcast views stay views: a per-instance constant costs no memory
        return series, first

    def _alloc_records(self, ticks: int) -> list[Any]:
        R: list[Any] = []
        for key in self._plan.probe_keys:
            port = self.flat.port_of(self.probe_sources[key])
            if self.mode == "single" and port.shape == ():
                R.append([])
            elif self.mode == "single":
                R.append(np.empty((ticks, *port.shape), port.dtype))
            else:
                R.append(np.empty((ticks, self.batch, *port.shape), port.dtype))
        return R

    def _record_bytes(self, ticks: int) -> int:
        """What recording ``ticks`` ticks of every probe takes (a list of Python floats for a
        scalar probe of the single mode, then its array)."""
        total = 0
        for key in self._plan.probe_keys:
            port = self.flat.port_of(self.probe_sources[key])
            size = math.prod(port.shape) * np.dtype(port.dtype).itemsize
            if self.mode == "single" and port.shape == ():
                total += 40
            else:
                total += size * (self.batch if self.mode == "batched" else 1)
        return total * ticks

    def _check_record_memory(self, ticks: int) -> None:
        need, limit = self._record_bytes(ticks), MEMORY_LIMIT
        if need > limit:
            n = len(self._plan.probe_keys)
            raise MemoryLimitError(
                f"ticks {ticks:,}: recording {n} probe{'s' if n != 1 else ''} of {self.batch:,} "
                f"instance{'s' if self.batch != 1 else ''} would take about {_size(need)}, more "
                f"than the memory limit of {_size(limit)} (cpgflow.runtime.simulator.MEMORY_LIMIT); "
                f"run fewer ticks, record fewer ports, or run without recording",
                what="ticks",
                estimate=need,
                limit=limit,
            )

    def _recording(self, R: list[Any], t0: int, a: int, b: int) -> Recording:
        """The recording of the ticks [a, b) of a run that started at tick ``t0``."""
        keys = self._plan.probe_keys
        t = np.arange(t0 + a, t0 + b)
        if not R and keys:
            return Recording(t, {}, self.dt)
        data = {}
        for key, r in zip(keys, R):
            port = self.flat.port_of(self.probe_sources[key])
            arr = np.asarray(r[a:b], dtype=port.dtype)
            data[key] = arr.reshape(b - a, 1, *port.shape) if self.mode == "single" else arr
        return Recording(t, data, self.dt)

    # ----- lifetime ---------------------------------------------------------------------------
    def close(self) -> None:
        """Release the resources (a robot's physics clients) now. Idempotent."""
        for res in self.__dict__.get("_resources", {}).values():
            res.close()
        self.__dict__.get("_resources", {}).clear()

    def __enter__(self) -> Simulator:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown: a resource's library may be gone already
            pass

    def __repr__(self) -> str:
        return (
            f"Simulator({self._graph.label!r}, {len(self.blocks)} blocks, batch={self.batch}, "
            f"mode={self.mode}, t={self.t})"
        )
