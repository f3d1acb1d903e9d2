"""Block type registry: type names to classes, plus ``module:Class`` import paths."""
from __future__ import annotations

import difflib
import importlib

from .block import Block
from .errors import GraphError

_REGISTRY: dict[str, type[Block]] = {}
#: the packages whose blocks graph files may name without an import path; the robot's package
#: (which imports pybullet) is loaded only when a name is not found in the others
LIBRARIES = ("cpgflow.blocks", "cpgflow.robots.block")
_LOADED: set[str] = set()


def register(cls: type[Block]) -> type[Block]:
    """Class decorator: make a block type available to graph files by its class name."""
    name = cls.__name__
    if name in _REGISTRY and _REGISTRY[name] is not cls:
        raise TypeError(f"block type {name!r} is registered twice "
                        f"({_REGISTRY[name].__module__} and {cls.__module__})")
    _REGISTRY[name] = cls
    return cls


def _load_library(everything: bool = False) -> None:
    for name in LIBRARIES if everything else LIBRARIES[:1]:
        if name not in _LOADED:
            _LOADED.add(name)
            importlib.import_module(name)


def registered() -> dict[str, type[Block]]:
    _load_library(everything=True)
    return dict(sorted(_REGISTRY.items()))


def resolve(type_name: str) -> type[Block]:
    """The class for ``type_name``: a registered name or ``package.module:ClassName``."""
    _load_library()
    if ":" in type_name:
        module_name, _, attr = type_name.partition(":")
        try:
            module = importlib.import_module(module_name)
        except ImportError as exc:
            raise GraphError(f"cannot import module '{module_name}' for block type "
                             f"'{type_name}': {exc}") from None
        cls = getattr(module, attr, None)
        if cls is None:
            raise GraphError(f"module '{module_name}' has no class '{attr}'")
        if not (isinstance(cls, type) and issubclass(cls, Block)):
            raise GraphError(f"'{type_name}' is not a Block subclass")
        return cls
    if type_name not in _REGISTRY:
        _load_library(everything=True)
    try:
        return _REGISTRY[type_name]
    except KeyError:
        close = difflib.get_close_matches(type_name, list(_REGISTRY), n=1, cutoff=0.6)
        hint = f" — did you mean '{close[0]}'?" if close else " (see `cpgflow blocks`)"
        raise GraphError(f"unknown block type '{type_name}'{hint}") from None


def type_path(cls: type[Block]) -> str:
    """How a graph file names ``cls``: its registered name, else ``module:Class``."""
    _load_library()
    if _REGISTRY.get(cls.__name__) is cls:
        return cls.__name__
    return f"{cls.__module__}:{cls.__qualname__}"
