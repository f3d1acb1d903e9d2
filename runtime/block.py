"""The block model: typed ports, validated parameters, state kept outside the block.

A block *declares* everything before the first tick (after Drake's LeafSystem):

- ``inputs`` / ``outputs``: :class:`Port` tuples (name, dtype, shape, unit, range, doc);
- ``Params``: a pydantic model, validated on construction and on every change;
- ``states``: :class:`State` tuples; the values live in the simulator's context, never on the
  block, so reset, checkpoint, cloning and batched runs cost nothing on the block side;
- ``output(...)``: computes the outputs that are not plain state. Its *signature* declares the
  direct feedthrough: an output computed from an input argument depends on that input in the same
  tick. An output declared with ``state="..."`` shows that state variable and never feeds through.
- ``update(...)``: the next state from this tick's inputs and state (the two-phase update: a
  neuron's output at tick t is its state, computed from the inputs of tick t-1).

``output`` and ``update`` name their arguments after ports and states (and ``resource``, for a
block that owns one: :class:`Resource`); the compiler binds them once at build time and calls
them positionally. They must not mutate their inputs (a block may update its own array states in
place). An input value may be a view of the caller's buffer (a graph input row, another block's
state): a block that keeps an input as state keeps a copy. They are written once for both
execution modes: with the batch axis (numpy arrays of shape ``(B, *shape)``) and without it
(batch 1, plain scalars), so index trailing axes with ``...`` and use ``self.m`` for maths
(``self.m.tanh``, ``self.m.where``): both modes then compute bit-identical values.
"""

from __future__ import annotations

import inspect
import math
import types
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Literal, Protocol, Union, get_args, get_origin

import numpy as np
from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, ValidationError

from . import mathns
from .errors import ParameterError, did_you_mean

DTYPES = ("float64", "int64", "bool")

#: at most this many input plus output ports per block (a ``Sum`` of ``n`` inputs, ``sensors``)
MAX_PORTS = 1024
#: at most this many elements per instance in one port, state or constant (2**24: 128 MiB of float64)
MAX_ELEMENTS = 2**24
#: at most this many axes per shape
MAX_DIMS = 16
_INT64 = 2**63 - 1


@dataclass(frozen=True)
class Port:
    """A typed input or output. ``default`` (inputs only) makes the input optional."""

    name: str
    dtype: str = "float64"
    shape: tuple[int, ...] = ()
    unit: str | None = None
    range: tuple[float, float] | None = None
    doc: str = ""
    default: Any = None
    state: str | None = None  # outputs only: the state variable this output shows

    def __post_init__(self):
        if self.dtype not in DTYPES:
            raise ValueError(f"port {self.name!r}: dtype must be one of {DTYPES}, got {self.dtype!r}")
        object.__setattr__(self, "shape", tuple(int(n) for n in self.shape))

    @property
    def required(self) -> bool:
        return self.default is None

    @property
    def type_str(self) -> str:
        return type_str(self.dtype, self.shape)


def type_str(dtype: str, shape: tuple[int, ...]) -> str:
    """``float64``, ``float64[18]``, ``int64[126,2]``: how ports and states show their type."""
    return dtype + (f"[{','.join(map(str, shape))}]" if shape else "")


def In(
    name: str,
    dtype: str = "float64",
    shape: tuple[int, ...] = (),
    *,
    default: Any = None,
    unit: str | None = None,
    range: tuple[float, float] | None = None,
    doc: str = "",
) -> Port:
    """Declare an input port."""
    return Port(name, dtype, shape, unit, range, doc, default)


def Out(
    name: str,
    dtype: str = "float64",
    shape: tuple[int, ...] = (),
    *,
    state: str | None = None,
    unit: str | None = None,
    range: tuple[float, float] | None = None,
    doc: str = "",
) -> Port:
    """Declare an output port; ``state=`` makes it show a state variable (no feedthrough)."""
    return Port(name, dtype, shape, unit, range, doc, None, state)


@dataclass(frozen=True)
class State:
    """A state variable: per-instance shape, dtype and initial value.

    ``init`` is a constant, the name of a parameter, or a callable ``f(block) -> value``.
    """

    name: str
    init: Any = 0.0
    dtype: str = "float64"
    shape: tuple[int, ...] = ()
    doc: str = ""


class Resource(Protocol):
    """What a block keeps outside the simulator's arrays (a robot's physics worlds), opened by
    :meth:`Block.open_resource` once per simulator.

    The simulator owns it: ``checkpoint()`` stores its ``snapshot()``, ``restore()`` and
    ``reset()`` give it back to ``restore``, ``clone()`` opens a second one and restores the
    first one's snapshot into it (so a snapshot must restore into any resource opened by a block
    of the same type and parameters), and closing the simulator closes it.
    """

    def snapshot(self) -> Any: ...

    def restore(self, snapshot: Any) -> None: ...

    def close(self) -> None: ...


#: the argument name by which ``initial_state``, ``output`` and ``update`` receive the block's resource
RESOURCE_ARG = "resource"


class NoParams(BaseModel):
    model_config = ConfigDict(extra="forbid")


def _as_list(value: Any) -> Any:
    return value.tolist() if isinstance(value, np.ndarray) else value


PER_INSTANCE = "per_instance"
#: A float parameter that may also be given one value per batch instance (a list of length B).
PerInstanceFloat = Annotated[float | list[float], BeforeValidator(_as_list), PER_INSTANCE]

#: Field metadata of a parameter that may be nan or ±inf (every other float must be finite):
#: ``x: Annotated[float, NONFINITE] = ...``
NONFINITE = "nonfinite"


def size_text(shape: tuple[int, ...] | list[int], itemsize: int = 8) -> str:
    """'10,000,000,000 elements (74.5 GiB as float64)'."""
    n = math.prod(shape)
    size = float(n * itemsize)
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"):
        if size < 1024 or unit == "EiB":
            break
        size /= 1024
    return f"{n:,} elements ({size:.1f} {unit} as float64)"


def check_size(shape: tuple[int, ...] | list[int], what: str) -> str | None:
    """Why ``shape`` is too large to allocate per instance, or None."""
    if len(shape) > MAX_DIMS:
        return f"{what} has {len(shape)} axes; the limit is {MAX_DIMS} (MAX_DIMS in cpgflow.runtime.block)"
    if math.prod(shape) > MAX_ELEMENTS:
        return (
            f"{what} {list(shape)} has {size_text(shape)} per instance; the limit is "
            f"{MAX_ELEMENTS:,} elements (MAX_ELEMENTS in cpgflow.runtime.block)"
        )
    return None


def _bounded_shape(shape: list[int]) -> list[int]:
    why = check_size(shape, "shape")
    if why:
        raise ValueError(why)
    return shape


#: A per-instance shape parameter: non-negative axes, at most MAX_ELEMENTS elements (checked before
#: anything is allocated).
Shape = Annotated[list[Annotated[int, Field(ge=0)]], AfterValidator(_bounded_shape)]

#: A parameter that sets a number of ports (``Sum``'s ``n``): 1 .. MAX_PORTS.
PortCount = Annotated[int, Field(ge=1, le=MAX_PORTS)]


class Block:
    """Base class of every block. Subclasses declare ports, ``Params``, ``states``, and define
    ``output`` and/or ``update``; see the module docstring for the contract."""

    Params: ClassVar[type[BaseModel]] = NoParams
    inputs: ClassVar[tuple[Port, ...]] = ()
    outputs: ClassVar[tuple[Port, ...]] = ()
    states: ClassVar[tuple[State, ...]] = ()
    #: how the block is drawn in wiring diagrams: "neuron", "delay", "source", "robot" or "".
    kind: ClassVar[str] = ""
    #: update every ``rate`` ticks of the base clock (a graph file's ``rate:`` overrides it)
    rate: ClassVar[int] = 1

    m = mathns.single  # rebound per build: mathns.single or mathns.batched
    batch: int = 1
    rng: np.random.Generator | None = None

    _reserved: ClassVar[frozenset[str]] = frozenset()

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        clash = set(cls.Params.model_fields) & set(dir(Block))
        if clash:
            raise TypeError(f"{cls.__name__}: parameter names {sorted(clash)} shadow Block attributes")
        if cls.Params is not NoParams and cls.Params.model_config.get("extra") != "forbid":
            # unknown parameter names must be errors, not silently ignored
            cls.Params.model_config["extra"] = "forbid"
            cls.Params.model_rebuild(force=True)

    def __init__(self, **params: Any):
        self.params = self.validate_params(params)
        self._bind_params()

    if TYPE_CHECKING:
        # every parameter of ``Params`` is bound as an attribute of the same name (``self.k``)
        def __getattr__(self, name: str) -> Any: ...

    # ----- parameters -------------------------------------------------------------------------
    @classmethod
    def validate_params(cls, params: dict[str, Any]) -> BaseModel:
        """``Params`` from ``params``, strictly: a bool is not a number, a string is not a number
        or a bool, every float is finite (unless its field is marked ``NONFINITE``), every int
        fits in int64. A :class:`ParameterError` names the type, parameter and value; its
        ``param`` attribute is the parameter's name (None when it is not one parameter's)."""
        fields = cls.Params.model_fields
        for name, value in params.items():
            if name not in fields:
                continue  # pydantic reports it, with a "did you mean"
            why = strictly(fields[name].annotation, value, NONFINITE in fields[name].metadata)
            if why:
                raise param_error(f"{cls.__name__} parameter '{name}': {why}", name)
        try:
            return cls.Params(**params)
        except ValidationError as exc:
            errs = exc.errors()
            first = str(errs[0]["loc"][0]) if errs and errs[0]["loc"] else None
            raise param_error(format_validation(cls.__name__, exc, params, list(fields)), first) from None

    def _bind_params(self) -> None:
        for name in type(self.params).model_fields:
            setattr(self, name, getattr(self.params, name))
        self.configure()

    def configure(self) -> None:
        """Derive helper attributes from parameters (called after every parameter change)."""

    def with_params(self, **changes: Any) -> Block:
        """A new block of the same type with some parameters changed (validated)."""
        merged = {**self.params.model_dump(exclude_unset=True), **changes}
        return type(self)(**merged)

    def explicit_params(self) -> dict[str, Any]:
        """The parameters that were set explicitly (what a graph file should write back)."""
        return self.params.model_dump(exclude_unset=True, mode="json")

    @classmethod
    def per_instance_params(cls) -> set[str]:
        return {n for n, f in cls.Params.model_fields.items() if PER_INSTANCE in f.metadata}

    # ----- declarations ------------------------------------------------------------------------
    def input_ports(self) -> tuple[Port, ...]:
        """Input ports; override when they depend on parameters (e.g. a sum of n inputs)."""
        return type(self).inputs

    def output_ports(self) -> tuple[Port, ...]:
        return type(self).outputs

    def state_vars(self) -> tuple[State, ...]:
        return type(self).states

    def feedthrough(self) -> set[str]:
        """Inputs that some output depends on within the same tick (read off ``output``)."""
        if type(self).output is Block.output:
            return set()
        names = {p.name for p in self.input_ports()}
        sig = inspect.signature(self.output)
        if any(p.kind is p.VAR_POSITIONAL for p in sig.parameters.values()):
            bound = {n for n in sig.parameters if n in names}
            return bound | {
                p.name for p in self.input_ports() if p.name not in {s.name for s in self.state_vars()}
            }
        return {n for n in sig.parameters if n in names}

    def computed_outputs(self) -> tuple[Port, ...]:
        return tuple(p for p in self.output_ports() if p.state is None)

    def tick_seconds(self) -> float | None:
        """The seconds per tick this block demands of its graph's base clock (a robot's control
        step), or None (the default) for a block that runs at any tick length. A graph's ``dt``
        is derived from it, and a graph file that gives another ``dt`` is an error."""
        return None

    def open_resource(self) -> Resource | None:
        """Open what this block keeps outside the simulator's arrays, for one simulator (see
        :class:`Resource`); the default: nothing. A block with a resource receives it as the
        argument named ``resource`` of ``initial_state``, ``output`` and ``update``."""
        return None

    # ----- behaviour ---------------------------------------------------------------------------
    def output(self, *args):  # pragma: no cover - overridden
        raise NotImplementedError

    def update(self, *args):  # pragma: no cover - overridden
        raise NotImplementedError

    def initial_state(self) -> dict[str, np.ndarray]:
        """Initial state with the batch axis, shape ``(self.batch, *shape)``."""
        out = {}
        for s in self.state_vars():
            value = s.init
            if callable(value):
                value = value(self)
            elif isinstance(value, str):
                value = getattr(self, value)
            arr = np.asarray(value, dtype=s.dtype)
            if arr.shape == (self.batch, *s.shape):
                out[s.name] = arr.copy()
            else:
                out[s.name] = np.broadcast_to(arr, (self.batch, *s.shape)).copy()
        return out

    @property
    def type_name(self) -> str:
        return type(self).__name__

    def describe(self) -> dict[str, Any]:
        """Ports, parameters and states, as `cpgflow blocks` prints them."""
        # a block with a resource (a robot) starts from what the resource reads: not known here
        init = self.initial_state() if type(self).open_resource is Block.open_resource else {}
        return {
            "type": self.type_name,
            "doc": (type(self).__doc__ or "").strip().splitlines()[0] if type(self).__doc__ else "",
            "inputs": [port_dict(p) for p in self.input_ports()],
            "outputs": [port_dict(p) for p in self.output_ports()],
            "states": [self._state_dict(s, init.get(s.name)) for s in self.state_vars()],
            "feedthrough": sorted(self.feedthrough()),
        }

    @staticmethod
    def _state_dict(s: State, init: np.ndarray | None) -> dict[str, Any]:
        """A state as `cpgflow blocks` shows it: name, type, initial value of the first instance
        (one number when every element starts equal, the values when there are at most 8, else
        ``"varies"``; none for a block whose resource gives it), doc."""
        d: dict[str, Any] = {"name": s.name, "type": type_str(s.dtype, s.shape)}
        if init is not None:
            values = init[0].ravel()
            if values.size and (values == values[0]).all():
                d["initial"] = values[0].item()
            else:
                d["initial"] = init[0].tolist() if values.size <= 8 else "varies"
        if s.doc:
            d["doc"] = s.doc
        return d

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.explicit_params().items())
        return f"{self.type_name}({args})"


def port_dict(p: Port) -> dict[str, Any]:
    d: dict[str, Any] = {"name": p.name, "type": p.type_str}
    if p.unit:
        d["unit"] = p.unit
    if p.range:
        d["range"] = list(p.range)
    if p.default is not None:
        d["default"] = p.default
    if p.doc:
        d["doc"] = p.doc
    return d


def param_error(message: str, param: str | None) -> ParameterError:
    """A :class:`ParameterError` that says which parameter is at fault (``exc.param``), so that a
    graph file's loader can point at its line."""
    exc = ParameterError(message)
    exc.param = param  # type: ignore[attr-defined]  # which parameter, for the caller's location
    return exc


def format_validation(
    type_name: str, exc: ValidationError, given: dict[str, Any], fields: list[str] | None = None
) -> str:
    """One line per pydantic error: parameter, what was expected, what was given; an unknown
    parameter with the closest known name."""
    lines = []
    for err in exc.errors():
        loc = ".".join(str(x) for x in err["loc"]) or "?"
        if err["type"] == "extra_forbidden":
            known = list(fields or ())
            hint = did_you_mean(str(err["loc"][0]), known, f" (parameters: {', '.join(known) or 'none'})")
            lines.append(f"{type_name} has no parameter '{loc}'{hint}")
            continue
        got = given.get(str(err["loc"][0]), None) if err["loc"] else None
        msg = err["msg"].removeprefix("Value error, ")
        given_text = f" (got {shown(got)})" if got is not None and shown(got) not in msg else ""
        what = f"parameter '{loc}'" if err["loc"] else "parameters"  # a check of several at once
        lines.append(f"{type_name} {what}: {msg}{given_text}")
    return "; ".join(lines)


def shown(value: Any, limit: int = 60) -> str:
    """A parameter value as a graph file spells it: true, .nan, -.inf, 'text', [1, 2]."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (float, np.floating)) and not math.isfinite(value):
        return ".nan" if math.isnan(value) else (".inf" if value > 0 else "-.inf")
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


# ----- strict numbers ----------------------------------------------------------------------------
_NUMBER = (int, float)
_NONE = type(None)


def strictly(annotation: Any, value: Any, nonfinite: bool = False) -> str | None:
    """Why ``value`` must not be accepted for ``annotation`` although pydantic's lax mode would
    (a bool as a number, a string as a number or bool, 1 as true, nan, an int beyond int64), or
    None. Anything else is left to pydantic."""
    why = _strict(annotation, value, nonfinite)
    return None if why is _OK else why


_OK = ""  # accepted; any other str: the reason


def _strict(ann: Any, value: Any, nonfinite: bool) -> str:
    origin, args = get_origin(ann), get_args(ann)
    if origin is Annotated:
        return _strict(args[0], value, nonfinite or NONFINITE in args[1:])
    if origin is Union or origin is types.UnionType:
        reasons = [_strict(a, value, nonfinite) for a in args]
        if _OK in reasons:
            return _OK
        return next((r for r in reasons if r != _MISMATCH), _MISMATCH)
    if origin is Literal:
        return _OK  # pydantic compares values; 1 is not accepted for a str literal
    if ann is Any or ann is object or isinstance(ann, type) and issubclass(ann, BaseModel):
        return _OK
    if origin in (list, tuple, set, frozenset) or ann in (list, tuple, set, frozenset):
        if not isinstance(value, (list, tuple)):
            return _MISMATCH if not isinstance(value, np.ndarray) else _OK
        if not args:
            return _OK
        if origin is tuple and not (len(args) == 2 and args[1] is Ellipsis):
            items = list(zip(args, value))
        else:
            items = [(args[0], v) for v in value]
        for i, (a, v) in enumerate(items):
            why = _strict(a, v, nonfinite)
            if why and why is not _MISMATCH:
                return f"item {i}: {why}"
            if why:
                return _MISMATCH
        return _OK
    if origin is dict or ann is dict:
        if not isinstance(value, dict):
            return _MISMATCH
        if len(args) == 2:
            for k, v in value.items():
                why = _strict(args[1], v, nonfinite)
                if why:
                    return f"'{k}': {why}" if why is not _MISMATCH else _MISMATCH
        return _OK
    return _leaf(ann, value, nonfinite)


_MISMATCH = "has the wrong type"


def _leaf(ann: Any, value: Any, nonfinite: bool) -> str:
    if ann is _NONE:
        return _OK if value is None else _MISMATCH
    if ann is bool:
        if isinstance(value, (bool, np.bool_)):
            return _OK
        return f"expects true or false, got {shown(value)}"
    if ann in _NUMBER:
        kind = "an int" if ann is int else "a number"
        if isinstance(value, (bool, np.bool_)):
            return f"expects {kind}, got the bool {shown(value)} (a bool is not a number)"
        if isinstance(value, str):
            return f"expects {kind}, got the string {shown(value)}"
        if isinstance(value, (int, np.integer)):
            if ann is int and abs(int(value)) > _INT64:
                return f"{value} does not fit in a 64-bit int"
            if ann is float and abs(int(value)) > 2**1023:
                return f"{shown(value)} is too large for a float"
        if isinstance(value, (float, np.floating)) and not math.isfinite(value) and not nonfinite:
            return f"must be finite, got {shown(value)}"
        return _OK
    return _OK


def call_plan(fn: Callable, ports: list[str], states: list[str], what: str) -> list[tuple[str, str]]:
    """Bind a block method's arguments to ('in', port) / ('state', name), positional order."""
    sig = inspect.signature(fn)
    plan: list[tuple[str, str]] = []
    for name, prm in sig.parameters.items():
        if prm.kind is prm.VAR_POSITIONAL:
            taken = {n for _, n in plan}
            plan.extend(("in", p) for p in ports if p not in taken)
        elif name in states:
            plan.append(("state", name))
        elif name == RESOURCE_ARG:
            plan.append(("resource", name))
        elif name in ports:
            plan.append(("in", name))
        elif prm.default is not prm.empty:
            continue
        else:
            raise TypeError(
                f"{what}: argument '{name}' is neither an input port ({ports}), "
                f"a state ({states}) nor '{RESOURCE_ARG}'"
            )
    return plan
