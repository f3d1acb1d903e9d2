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
from typing import TYPE_CHECKING, Any

import numpy as np

from .block import Block
from .compiler import Plan, _internal, compile_plan, seed_for
from .errors import RunError
from .flatten import flatten
from .progress import Progress
from .recording import Recording

if TYPE_CHECKING:
    from .graph import Graph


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
        if batch < 1:
            raise RunError(f"batch must be >= 1, got {batch}")
        mode = mode or ("single" if batch == 1 else "batched")
        if mode not in ("single", "batched"):
            raise RunError(f"mode must be 'single' or 'batched', got {mode!r}")
        if mode == "single" and batch != 1:
            raise RunError("mode 'single' runs one instance; use mode='batched' for batch > 1")
        self.batch, self.seed, self.mode = batch, int(seed), mode
        self.extra_probes = list(probes or [])
        self.t = 0
        self.partial: Recording | None = None
        self._resources: dict[str, Any] = {}
        self._initial_resource: dict[str, tuple[Any, dict[str, np.ndarray]]] = {}
        self._graph = graph.copy()
        self._install(self._compile(self._graph))
        self._open(self._plan.resource_keys)
        self.reset()

    # ----- building ---------------------------------------------------------------------------
    def _compile(self, graph: Graph) -> Plan:
        return compile_plan(flatten(graph), self.mode, self.batch, self.seed, self.extra_probes)

    def _install(self, plan: Plan) -> None:
        self._plan = plan
        self.flat = plan.flat
        self.blocks: dict[str, Block] = plan.blocks
        self.probe_sources = plan.probe_sources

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
    ) -> Recording:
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
        W = [self._resources[n] for n in self._plan.resource_keys]
        loop = self._plan.functions[bool(record)]
        t0 = self.t
        step = chunk or (max(1, ticks // 200) if progress else ticks)
        bar = Progress(
            ticks,
            label=progress if isinstance(progress, str) else self._graph.label,
            enabled=bool(progress),
            seconds_per_step=self.dt,
        )
        done = 0
        self.partial = None
        try:
            while done < ticks:
                n = min(step, ticks - done)
                loop(t0, done, n, self._S, self._H, U, R, W)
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
            raise RunError(
                f"unknown graph inputs {sorted(unknown)}; the graph has {sorted(flat.inputs) or 'no inputs'}"
            )
        U = []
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
            if arr.shape == full:
                pass
            elif arr.shape == (ticks, *port.shape):
                arr = np.broadcast_to(arr[:, None], full)
            elif arr.shape == port.shape or arr.ndim == 0:
                arr = np.broadcast_to(arr, full)
            else:
                raise RunError(
                    f"graph input '{name}': expected shape {full} or {(ticks, *port.shape)}, got {arr.shape}"
                )
            if self.mode == "single":
                arr = arr[:, 0]
                U.append(arr.tolist() if port.shape == () else np.ascontiguousarray(arr))
            else:
                U.append(arr)  # broadcast views stay views: a per-instance constant costs no memory
        return U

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

    def _recording(self, R: list[Any], t0: int, n: int) -> Recording:
        keys = self._plan.probe_keys
        if not R and keys:
            return Recording(np.arange(t0, t0 + n), {}, self.dt)
        data = {}
        for key, r in zip(keys, R):
            port = self.flat.port_of(self.probe_sources[key])
            arr = np.asarray(r[:n], dtype=port.dtype)
            data[key] = arr.reshape(n, 1, *port.shape) if self.mode == "single" else arr
        return Recording(np.arange(t0, t0 + n), data, self.dt)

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
