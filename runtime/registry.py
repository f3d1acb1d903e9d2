"""Block type registry: type names to classes, plus ``module:Class`` import paths.

Short type names come from the block libraries declared under the entry-point group
``cpgflow.blocks`` (:mod:`cpgflow.runtime.plugins`): cpgflow's own, and any plug-in package's. A
library is imported only when a name is not found among the libraries already imported, so a
graph of core blocks never imports the robot library.
"""

from __future__ import annotations

import difflib
import importlib

from .block import Block
from .errors import GraphError
from .plugins import BLOCKS, declared

_REGISTRY: dict[str, type[Block]] = {}
_LOADED: set[str] = set()


def register(cls: type[Block]) -> type[Block]:
    """Class decorator: make a block type available to graph files by its class name."""
    name = cls.__name__
    if name in _REGISTRY and _REGISTRY[name] is not cls:
        raise TypeError(
            f"block type {name!r} is registered twice ({_REGISTRY[name].__module__} and {cls.__module__})"
        )
    _REGISTRY[name] = cls
    return cls


def libraries() -> dict[str, str]:
    """The declared block libraries: entry-point name -> module."""
    return {name: ep.value for name, ep in declared(BLOCKS).items()}


def _load_next() -> bool:
    """Import the next declared library not imported yet; False when all are."""
    for name, module in libraries().items():
        if module not in _LOADED:
            _LOADED.add(module)
            try:
                importlib.import_module(module)
            except ImportError as exc:
                raise GraphError(f"block library '{name}' ({module}) cannot be imported: {exc}") from None
            return True
    return False


def registered() -> dict[str, type[Block]]:
    """Every block type of every declared library, by name."""
    while _load_next():
        pass
    return dict(sorted(_REGISTRY.items()))


def resolve(type_name: str) -> type[Block]:
    """The class for ``type_name``: a registered name or ``package.module:ClassName``."""
    if ":" in type_name:
        module_name, _, attr = type_name.partition(":")
        try:
            module = importlib.import_module(module_name)
        except ImportError as exc:
            raise GraphError(
                f"cannot import module '{module_name}' for block type '{type_name}': {exc}"
            ) from None
        cls = getattr(module, attr, None)
        if cls is None:
            raise GraphError(f"module '{module_name}' has no class '{attr}'")
        if not (isinstance(cls, type) and issubclass(cls, Block)):
            raise GraphError(f"'{type_name}' is not a Block subclass")
        return cls
    while type_name not in _REGISTRY and _load_next():
        pass
    try:
        return _REGISTRY[type_name]
    except KeyError:
        close = difflib.get_close_matches(type_name, list(_REGISTRY), n=1, cutoff=0.6)
        hint = f" — did you mean '{close[0]}'?" if close else " (see `cpgflow blocks`)"
        raise GraphError(f"unknown block type '{type_name}'{hint}") from None


def type_path(cls: type[Block]) -> str:
    """How a graph file names ``cls``: its registered name, else ``module:Class``."""
    if _REGISTRY.get(cls.__name__) is cls:
        return cls.__name__
    return f"{cls.__module__}:{cls.__qualname__}"
