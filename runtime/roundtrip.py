"""Saving a loaded graph file with its comments, key order and layout (ruamel.yaml).

A graph loaded from a file keeps the text it was read from (:class:`Origin`). Saving it
(:func:`edited_text`) applies the edits made since, the difference between the graph's
``to_dict()`` as loaded and as it is now, to ruamel.yaml's round-trip document of that text:
changed values are replaced in place, new keys and blocks are appended at the end of their
mapping (in the flow or block style of their neighbours), removed ones are deleted.

ruamel.yaml does not reproduce every file as written: a flow mapping wrapped over several lines
comes out on one line and loses the comments inside it, the spaces before an end-of-line comment
of a changed line may change. So the text written is a three-way merge of lines: the loaded
text, with only the lines that ruamel's output changed between before and after the edits
replaced. A line no edit touches is kept byte for byte. A removed entry takes its own lines with
it, and the comments on and inside them; full-line comments above and below it stay (they often
describe a group of entries, or the next one).

A variant (``extends: base.yaml``) is written as a variant: an edit of a block of the base copies
the block into the variant's ``blocks:`` (a variant's block replaces the base's whole), a removed
base block goes into ``remove:``. Edits a variant cannot say (removing a probe, input or output of
its base) raise :class:`CannotKeepComments`, as does any edit whose result would not load back as
the edited graph; ``Graph.save`` then writes the plain dump and warns.
"""

from __future__ import annotations

import difflib
import hashlib
import io
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import yaml
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import YAMLError
from ruamel.yaml.util import load_yaml_guess_indent

#: ruamel's line width: no limit, so that an edited flow collection comes out on one line, to be
#: wrapped as the file wrapped it (:func:`_rewrapped`)
WIDTH = 1 << 16

_PYYAML = yaml.resolver.Resolver()
_STR = "tag:yaml.org,2002:str"


class CannotKeepComments(Exception):
    """The edits cannot be written into the loaded text; the message says why."""


class CommentsLostWarning(UserWarning):
    """``Graph.save`` wrote a loaded graph without its comments (the message says why)."""


@dataclass(frozen=True, eq=False)
class Origin:
    """What a graph was loaded from: the text, its digest, and the graph's ``to_dict()`` right
    after loading. A variant also keeps its ``extends:`` and what its base gave it. Never
    changed once made (a save makes a new one), so copies of a graph share it."""

    text: str
    data: dict[str, Any]
    extends: str | None = None
    base_blocks: frozenset[str] = frozenset()
    base_probes: tuple[str, ...] = ()
    digest: str = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "digest", digest(self.text))

    def __deepcopy__(self, memo: dict) -> Origin:
        return self


def digest(text: str) -> str:
    """The SHA-256 of ``text`` (as UTF-8): how a save tells that its file changed on disk."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def edited_text(origin: Origin, new: dict[str, Any], extends: str | None = None) -> str:
    """``origin.text`` with the edits from ``origin.data`` to ``new`` applied; ``extends`` is the
    variant's base as the saved file must name it (it moves with the file)."""
    bom = "\ufeff" if origin.text.startswith("\ufeff") else ""
    text = origin.text.removeprefix("\ufeff")
    newline = "\r\n" if "\r\n" in text else "\n"
    rt = _yaml(text)
    try:
        before = _dump(rt, rt.load(text))
        doc = rt.load(text)
    except YAMLError as exc:  # pragma: no cover - the text loaded once already
        raise CannotKeepComments(f"ruamel.yaml cannot read the file: {exc}") from None
    if not isinstance(doc, CommentedMap):
        raise CannotKeepComments("the file is not a mapping")
    if origin.extends is None:
        _patch_map(doc, origin.data, new)
    else:
        _patch_variant(doc, origin, new, extends)
    # ruamel keeps the '\r' of a CRLF file in its comments ('# x\r' + '\n'); a raw CR is a line
    # break in YAML, so none belongs in ruamel's text: its lines end in '\n', made ``newline`` here
    before, after = before.replace("\r", ""), _dump(rt, doc).replace("\r", "")
    if newline != "\n":
        before, after = before.replace("\n", newline), after.replace("\n", newline)
    return bom + merge(text, before, after)


# ----- ruamel.yaml ---------------------------------------------------------------------------------
def _yaml(text: str) -> YAML:
    rt = YAML(typ="rt")
    rt.preserve_quotes = True
    rt.width = WIDTH
    try:
        _, indent, offset = load_yaml_guess_indent(text)
    except YAMLError:  # pragma: no cover - the text loaded once already
        indent, offset = None, None
    # ruamel guesses the column of a block sequence's items: its ``sequence`` indent, dash included
    indent = indent or 2
    rt.indent(mapping=indent, sequence=indent, offset=offset or 0)
    rt.representer.add_representer(float, _float)
    rt.representer.add_representer(str, _str)
    return rt


def _dump(rt: YAML, doc: Any) -> str:
    buf = io.StringIO()
    rt.dump(doc, buf)
    return buf.getvalue()


def _float(rep: Any, value: float) -> Any:
    """A float as PyYAML writes it (and so reads it back): ``repr``, to the last bit, with a
    ``.0`` that YAML 1.1 needs to read ``1e-300`` as a number."""
    if math.isnan(value):
        text = ".nan"
    elif math.isinf(value):
        text = ".inf" if value > 0 else "-.inf"
    else:
        text = repr(value)
        if "." not in text and "e" in text:
            text = text.replace("e", ".0e", 1)
    return rep.represent_scalar("tag:yaml.org,2002:float", text)


def _str(rep: Any, value: str) -> Any:
    """A string that cpgflow's loader (PyYAML, YAML 1.1) reads back as the same string: quoted
    where YAML 1.1 would read it as something else (``on``, ``1_000``, ``12:30``)."""
    if "\n" in value:
        return rep.represent_scalar(_STR, value, style="|")
    plain = _PYYAML.resolve(yaml.ScalarNode, value, (True, False))
    return rep.represent_scalar(_STR, value, style=None if plain == _STR else '"')


# ----- applying the edits --------------------------------------------------------------------------
def _same(a: Any, b: Any) -> bool:
    """Equal, and of the same types all the way down (1 is not 1.0 here, nor True 1)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return list(a) == list(b) and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(map(_same, a, b))
    if isinstance(a, float) and math.isnan(a):
        return math.isnan(b)
    return bool(a == b)


def _patch_map(node: CommentedMap, old: Mapping[str, Any], new: Mapping[str, Any]) -> None:
    """Make ``node`` (the file's mapping whose value was ``old``) say ``new``."""
    for key in old:
        if key not in new and key in node:
            del node[key]
    for key, value in new.items():
        if key not in old or key not in node:
            _add(node, key, _styled(value, _sibling(node)), list(new))
        elif not _same(old[key], value):
            _patch_value(node, key, old[key], value)


def _add(node: CommentedMap, key: str, value: Any, order: list[str]) -> None:
    """Add ``key`` to ``node`` after the keys that come before it in ``order`` (``params`` of a
    block after its ``type``, ``dt`` after ``name``), else first; a new block, last."""
    before = set(order[: order.index(key)])
    at = max((n + 1 for n, k in enumerate(node) if k in before), default=0)
    if at >= len(node):
        node[key] = value
    else:
        node.insert(at, key, value)


def _patch_value(node: Any, key: Any, old: Any, new: Any) -> None:
    here = node[key]
    if isinstance(new, dict) and isinstance(old, dict) and isinstance(here, CommentedMap):
        _patch_map(here, old, new)
    elif isinstance(new, list) and isinstance(old, list) and isinstance(here, CommentedSeq):
        _patch_seq(here, old, new)
    else:
        node[key] = _styled(new, here)


def _patch_seq(node: CommentedSeq, old: list[Any], new: list[Any]) -> None:
    if len(old) == len(new) == len(node):
        for i, (was, now) in enumerate(zip(old, new)):
            if not _same(was, now):
                _patch_value(node, i, was, now)
    elif len(new) > len(old) == len(node) and _same(new[: len(old)], old):
        for value in new[len(old) :]:
            node.append(_styled(value, node[-1] if len(node) else None))
    else:
        del node[:]
        node.extend(_styled(v, None) for v in new)


def _patch_variant(doc: CommentedMap, origin: Origin, new: dict[str, Any], extends: str | None) -> None:
    """Write the edits of a variant as a variant: what its base gives stays in the base."""
    old = origin.data
    if extends is not None and doc.get("extends") != extends:
        doc["extends"] = extends
    for key in ("name", "doc", "dt"):
        if not _same(old.get(key), new.get(key)):
            if key not in new:
                raise CannotKeepComments(f"a variant cannot remove the '{key}' of its base")
            _put(doc, key, _styled(new[key], doc.get(key)))
    for section in ("inputs", "outputs", "blocks"):
        was, now = old.get(section) or {}, new.get(section) or {}
        if _same(was, now):
            continue
        if section not in doc or not isinstance(doc[section], CommentedMap):
            _put(doc, section, _styled({}, None))
            doc[section].fa.set_block_style()
        mine: CommentedMap = doc[section]
        for name in was:
            if name in now:
                continue
            if section != "blocks":
                raise CannotKeepComments(f"a variant cannot remove {section[:-1]} '{name}' of its base")
            if name in mine:
                del mine[name]
            if name in origin.base_blocks:
                _remove_base_block(doc, name)
        for name, value in now.items():
            if name in mine and name in was:
                if not _same(was[name], value):
                    _patch_value(mine, name, was[name], value)
            elif name not in was or not _same(was[name], value):
                _add(mine, name, _styled(value, _sibling(mine)), list(now))
    _patch_variant_probes(doc, origin, new.get("probes") or [])


#: the order of a graph file's top-level keys, where a variant gains one
_TOP = ["extends", "name", "doc", "dt", "remove", "inputs", "outputs", "blocks", "probes"]


def _put(doc: CommentedMap, key: str, value: Any) -> None:
    if key in doc:
        doc[key] = value
    else:
        _add(doc, key, value, _TOP)


def _remove_base_block(doc: CommentedMap, name: str) -> None:
    if "remove" not in doc:
        _put(doc, "remove", _styled([], None))
    if name not in doc["remove"]:
        doc["remove"].append(name)


def _patch_variant_probes(doc: CommentedMap, origin: Origin, now: list[str]) -> None:
    base = list(origin.base_probes)
    if now[: len(base)] != base:
        raise CannotKeepComments("a variant cannot remove or reorder the probes of its base")
    own, mine = now[len(base) :], doc.get("probes")
    if isinstance(mine, CommentedSeq):
        if list(mine) != own:
            _patch_seq(mine, list(mine), own) if own else doc.pop("probes")
    elif own:
        _put(doc, "probes", _styled(own, None))


def _sibling(node: CommentedMap) -> Any:
    """A model for the style of a value added to ``node``: its last value where all its values are
    alike (blocks, inputs), else none (a block's fields: ``params`` is not styled as ``inputs``)."""
    kinds = {type(v) for v in node.values()}
    return node[next(reversed(node))] if len(kinds) == 1 else None


def _leafy(value: Any) -> bool:
    """Small enough for one line: only scalars, or lists of scalars."""
    items = value.values() if isinstance(value, dict) else value
    return all(not isinstance(v, (dict, list)) or (isinstance(v, list) and _leafy(v)) for v in items)


def _styled(value: Any, like: Any) -> Any:
    """``value`` as ruamel nodes, in the style of ``like`` (the value it replaces, or a
    neighbour's): flow where ``like`` is flow, or, with nothing to go by, where it fits a line."""
    out: CommentedMap | CommentedSeq
    if isinstance(value, dict):
        out = CommentedMap()
        for k, v in value.items():
            out[k] = _styled(v, like.get(k) if isinstance(like, CommentedMap) else None)
    elif isinstance(value, list):
        out = CommentedSeq(_styled(v, None) for v in value)
    else:
        return value
    flow = like.fa.flow_style() if isinstance(like, (CommentedMap, CommentedSeq)) else None
    if flow is None:
        flow = _leafy(value)
    if flow:
        out.fa.set_flow_style()
    else:
        out.fa.set_block_style()
    return out


# ----- merging the lines ---------------------------------------------------------------------------
def merge(original: str, before: str, after: str) -> str:
    """``original`` with the changes from ``before`` to ``after`` (ruamel's writing of the document
    before and after the edits), line by line: where ``before`` differs from ``original`` only
    (ruamel's layout), the original lines stay; where it differs from ``after`` only (an edit), the
    edited lines come in; where both (an edit of a line ruamel lays out differently), the edited
    ones. A three-way merge, as diff3 does it."""
    o, b, a = (s.splitlines(keepends=True) for s in (original, before, after))
    if o and not o[-1].endswith(("\n", "\r")):
        o[-1] += "\n"  # the last line's missing newline is not a difference
    to_o, to_a = _matches(b, o), _matches(b, a)
    out: list[str] = []
    last = (-1, -1, -1)  # (b, o, a) of the previous line all three share
    for i in sorted(set(to_o) & set(to_a)) + [len(b)]:
        j, k = (to_o[i], to_a[i]) if i < len(b) else (len(o), len(a))
        base, ours, theirs = b[last[0] + 1 : i], o[last[1] + 1 : j], a[last[2] + 1 : k]
        if theirs == base:
            out += ours
        elif ours == base:
            out += _edited(base, theirs)
        else:
            out += _both(base, ours, theirs)
        if i < len(b):
            out.append(o[j])
        last = (i, j, k)
    return "".join(out)


def _both(base: list[str], ours: list[str], theirs: list[str]) -> list[str]:
    """Lines that ruamel lays out differently (``ours`` in the file, ``base`` from ruamel) and that an
    edit changed (``theirs``): the file's lines if the edit only adds lines before or after them or
    only changes lines before or after them (those lines edited), else the edited ones."""
    for start in range(len(theirs) - len(base) + 1):
        if theirs[start : start + len(base)] == base:
            return theirs[:start] + ours + theirs[start + len(base) :]
    # an edit of the lines just before (or after) the ones ruamel lays out differently: the edited
    # lines from the edit, the others from the file
    for n in range(1, len(base)):
        head, tail = base[:n], base[n:]
        if ours[:n] == head and theirs[len(theirs) - len(tail) :] == tail:
            return _edited(head, theirs[: len(theirs) - len(tail)]) + ours[n:]
        if theirs[:n] == head and ours[len(ours) - len(tail) :] == tail:
            return ours[: len(ours) - len(tail)] + _edited(tail, theirs[n:])
    if len(theirs) == 1 and len(ours) > 1:
        return _rewrapped(theirs[0], ours)
    return theirs


def _rewrapped(line: str, like: list[str]) -> list[str]:
    """An edited flow collection (one ``line``) wrapped as the file wrapped it (``like``): breaks
    after a comma, as long as the file's longest line, continued at its indentation; the
    comments at the ends of the file's lines stay at the ends of the same lines."""
    newline = line[len(line.rstrip("\r\n")) :]
    code, comment = _split_comment(line.rstrip("\r\n"))
    parts = [_split_comment(x.rstrip("\r\n")) for x in like]
    width = max(len(c.rstrip()) for c, _ in parts)
    indent = " " * (len(parts[1][0]) - len(parts[1][0].lstrip()))
    out: list[str] = []
    rest = code.rstrip()
    while rest:
        cut = _last_comma(rest, width) if len(rest) > width else -1
        head, rest = (rest, "") if cut < 0 else (rest[: cut + 1], indent + rest[cut + 1 :].lstrip())
        out.append(head)
    notes = [c for _, c in parts]
    if comment and comment not in notes:
        notes[-1] = comment
    lines = []
    for n, head in enumerate(out):
        note = notes[n] if n < len(notes) else ""
        if note:
            column = len(parts[n][0]) if n < len(parts) else len(head) + 1
            head = head.ljust(column - 1) + " " + note if len(head) < column else head + " " + note
        lines.append(head + newline)
    extra = [c for c in notes[len(out) :] if c]
    if extra:
        lines[-1] = lines[-1].rstrip("\r\n") + " " + " ".join(extra) + newline
    return lines


def _unquoted(text: str) -> Iterator[tuple[int, str]]:
    """The column and character of every character of ``text`` outside quotes (the quote
    characters themselves excluded)."""
    quote = ""
    for n, ch in enumerate(text):
        if quote:
            if ch == quote:
                quote = ""
        elif ch in "'\"":
            quote = ch
        else:
            yield n, ch


def _split_comment(line: str) -> tuple[str, str]:
    """A line as its code and its comment (``# ...``, outside quotes; empty if none)."""
    for n, ch in _unquoted(line):
        if ch == "#" and (n == 0 or line[n - 1] in " \t"):
            return line[:n], line[n:]
    return line, ""


def _last_comma(code: str, limit: int) -> int:
    """The last comma (outside quotes) at or before column ``limit``, else the first one."""
    commas = [n for n, ch in _unquoted(code) if ch == ","]
    fit = [n for n in commas if n < limit]
    return fit[-1] if fit else (commas[0] if commas else -1)


def _matches(x: list[str], y: list[str]) -> dict[int, int]:
    """The lines of ``x`` that ``y`` keeps, and where they are in ``y``."""
    found: dict[int, int] = {}
    for tag, i1, i2, j1, _ in difflib.SequenceMatcher(None, x, y, autojunk=False).get_opcodes():
        if tag == "equal":
            found.update({i1 + n: j1 + n for n in range(i2 - i1)})
    return found


def _edited(base: list[str], theirs: list[str]) -> list[str]:
    """An edit of ``base`` into ``theirs``, except that lines it only deletes keep the full-line
    comments (and blank lines) above and below the deleted entry's own lines."""
    out: list[str] = []
    for tag, i1, i2, j1, j2 in difflib.SequenceMatcher(None, base, theirs, autojunk=False).get_opcodes():
        if tag != "delete":
            out += theirs[j1:j2]
            continue
        gone = base[i1:i2]
        code = [n for n, line in enumerate(gone) if not _comment_or_blank(line)]
        out += gone[: code[0]] + gone[code[-1] + 1 :] if code else gone
    return out


def _comment_or_blank(line: str) -> bool:
    stripped = line.strip()
    return not stripped or stripped.startswith("#")
