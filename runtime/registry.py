"""Block type registry: type names to classes, plus ``module:Class`` import paths.

Short type names come from the block libraries declared under the entry-point group
``cpgflow.blocks`` (:mod:`cpgflow.runtime.plugins`): cpgflow's own, and any plug-in package's. A
library is imported only when a name is not found among the libraries already imported, so a
graph of core blocks never imports the robot library.

A graph file may also name a class by its import path, ``type: "package.module:Class"``. Safe by
default: such a module is imported only if it is a declared block library or one of its
submodules, or if the user trusts it — :func:`allow_import` (the CLI's ``--allow-import MOD``)
or the environment variable :data:`ALLOW_IMPORT_ENV` (``CPGFLOW_ALLOW_IMPORT=mylab,other.mod``).
A module the process has already imported is looked up without a check: no code runs (a class
defined by the script or test that built the graph is found again when its saved file is loaded).
Validating a graph someone sent you therefore never runs code you have not chosen to trust.
"""

from __future__ import annotations

import importlib
import os
import re
import sys
from typing import Any

from .block import Block
from .errors import GraphError, did_you_mean
from .plugins import BLOCKS, declared

_REGISTRY: dict[str, type[Block]] = {}
_LOADED: set[str] = set()
_ALLOWED: set[str] = set()

#: the environment variable of trusted module prefixes, comma-separated
ALLOW_IMPORT_ENV = "CPGFLOW_ALLOW_IMPORT"
_MODULE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*")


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


def allow_import(*prefixes: str) -> None:
    """Trust the modules ``prefixes`` (and their submodules) as block libraries: a graph file's
    ``type: "prefix.module:Class"`` may then import them. ``allow_import("mylab")`` trusts
    ``mylab`` and ``mylab.blocks``, not ``mylab2``. A prefix must be an absolute dotted module
    name; anything else is a :class:`GraphError`. Trust lasts for the process."""
    for prefix in prefixes:
        if not isinstance(prefix, str) or not _MODULE.fullmatch(prefix):
            raise GraphError(
                f"cannot allow imports of {prefix!r}: expected a module name such as 'mylab.blocks'"
            )
    _ALLOWED.update(prefixes)


def allowed_imports() -> set[str]:
    """The trusted module prefixes: the declared block libraries, those given to
    :func:`allow_import`, and those of the environment variable :data:`ALLOW_IMPORT_ENV`."""
    env = {p.strip() for p in os.environ.get(ALLOW_IMPORT_ENV, "").split(",") if p.strip()}
    return set(libraries().values()) | _ALLOWED | {p for p in env if _MODULE.fullmatch(p)}


def _trusted(module_name: str) -> bool:
    return any(module_name == p or module_name.startswith(p + ".") for p in allowed_imports())


def _import_path(type_name: str) -> tuple[str, str]:
    """'package.module:Class' -> ('package.module', 'Class'), checked for form."""
    module_name, _, attr = type_name.partition(":")
    if not _MODULE.fullmatch(module_name) or not _MODULE.fullmatch(attr):
        raise GraphError(
            f"block type '{type_name}' is neither a registered name nor an import path "
            f"'package.module:Class' (absolute module, one ':', a class name)"
        )
    return module_name, attr


def resolve(type_name: str) -> type[Block]:
    """The class for ``type_name``: a registered name or ``package.module:ClassName``."""
    if not isinstance(type_name, str) or not type_name:
        raise GraphError(f"block type must be a name, got {type_name!r}")
    if ":" in type_name:
        module_name, attr = _import_path(type_name)
        if module_name not in sys.modules and not _trusted(module_name):
            raise GraphError(
                f"block type '{type_name}': module '{module_name}' is not a registered block library; "
                f"pass --allow-import {module_name} to trust it (or set {ALLOW_IMPORT_ENV})"
            )
        try:
            module = importlib.import_module(module_name)
        except Exception as exc:  # an ImportError, or whatever the module raises as it runs
            raise GraphError(
                f"cannot import module '{module_name}' for block type '{type_name}': "
                f"{type(exc).__name__}: {exc}"
            ) from None
        cls: Any = module
        for part in attr.split("."):
            cls = getattr(cls, part, None)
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
        hint = did_you_mean(type_name, list(_REGISTRY), " (see `cpgflow blocks`)")
        raise GraphError(f"unknown block type '{type_name}'{hint}") from None


def type_path(cls: type[Block]) -> str:
    """How a graph file names ``cls``: its registered name, else ``module:Class``."""
    if _REGISTRY.get(cls.__name__) is cls:
        return cls.__name__
    return f"{cls.__module__}:{cls.__qualname__}"
