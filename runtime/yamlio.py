"""YAML in and out, keeping the line and column of every key and value for error messages."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from .errors import GraphError, Location

Path_ = tuple  # a path of keys/indices into the loaded document


class Positions:
    """Where each key and value of a loaded document stands in its file."""

    def __init__(self, file: str):
        self.file = file
        self.values: dict[tuple, tuple[int, int]] = {}
        self.keys: dict[tuple, tuple[int, int]] = {}

    def at(self, path: tuple, key: bool = False) -> Location:
        """The location of ``path`` (its key with ``key=True``), or of its nearest ancestor."""
        table = self.keys if key else self.values
        p = tuple(path)
        while p:
            if p in table:
                return Location(self.file, *table[p])
            if not key and p in self.keys:
                return Location(self.file, *self.keys[p])
            p = p[:-1]
        return Location(self.file, 1, 1)


def _mark(node: yaml.Node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


class _Loader(yaml.SafeLoader):
    pass


def _construct(node: yaml.Node, path: tuple, pos: Positions, loader: _Loader) -> Any:
    pos.values[path] = _mark(node)
    if isinstance(node, yaml.MappingNode):
        out: dict[Any, Any] = {}
        loader.flatten_mapping(node)
        for knode, vnode in node.value:
            key = loader.construct_object(knode, deep=True)
            if isinstance(key, bool) and knode.value.lower() not in ("true", "false"):
                raise GraphError(
                    f"key '{knode.value}' reads as the boolean {key} in YAML; quote it ('{knode.value}')",
                    Location(pos.file, *_mark(knode)),
                )
            if not isinstance(key, (str, int, float, bool)):
                raise GraphError("mapping keys must be plain scalars", Location(pos.file, *_mark(knode)))
            if key in out:
                first = pos.keys[path + (key,)]
                raise GraphError(
                    f"duplicate key '{key}' (first defined at line {first[0]})",
                    Location(pos.file, *_mark(knode)),
                )
            pos.keys[path + (key,)] = _mark(knode)
            out[key] = _construct(vnode, path + (key,), pos, loader)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_construct(v, path + (i,), pos, loader) for i, v in enumerate(node.value)]
    return loader.construct_object(node, deep=True)


def load_yaml(text: str, file: str) -> tuple[Any, Positions]:
    """Parse ``text``; return the data and the positions of all its keys and values."""
    pos = Positions(file)
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return {}, pos
        return _construct(node, (), pos, loader), pos
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = Location(file, mark.line + 1, mark.column + 1) if mark else Location(file)
        raise GraphError(f"invalid YAML: {exc.problem or exc.context}", where) from None
    finally:
        loader.dispose()


def load_yaml_file(path: str | os.PathLike, what: str = "graph file") -> tuple[Any, Positions]:
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise GraphError(f"cannot read {what}: {exc.strerror}", Location(str(path))) from None
    return load_yaml(text, str(path))


class _Dumper(yaml.SafeDumper):
    pass


def _str_presenter(dumper, data):
    return dumper.represent_scalar("tag:yaml.org,2002:str", data, style="|" if "\n" in data else None)


_Dumper.add_representer(str, _str_presenter)


def dump_yaml(data: Any) -> str:
    return yaml.dump(
        data, Dumper=_Dumper, sort_keys=False, default_flow_style=None, width=100, allow_unicode=True
    )
