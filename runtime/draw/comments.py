"""The YAML comments of graph files, read back for the viewer: the notes a key carries.

A key's comment is what a person writing the file puts next to it: the full-line comments right
above it at its own indentation, and the end-of-line comment on its line. An entry (a block of
``blocks:``) also owns the comments inside it, the lines indented under its key; the
[P]/[G]/[D] provenance notes of the shipped graphs sit there.
"""

from __future__ import annotations

from ..errors import CpgflowError, Location
from ..roundtrip import _split_comment
from ..yamlio import read_text


class Comments:
    """Graph files by name, read once, and the comments at a key's location in them."""

    def __init__(self) -> None:
        self._files: dict[str, list[str] | None] = {}

    def add(self, file: str, text: str) -> None:
        """The text ``file`` was loaded from (a graph made from a string has no file to read)."""
        self._files.setdefault(file, text.splitlines())

    def _lines(self, file: str) -> list[str] | None:
        if file not in self._files:
            try:
                self._files[file] = read_text(file).splitlines()
            except (CpgflowError, OSError):
                self._files[file] = None
        return self._files[file]

    def of_key(self, where: Location | None, entry: bool = False, skip: frozenset[int] = frozenset()) -> str:
        """The comment of the key at ``where`` (a key's location); with ``entry``, also the comments
        of the lines under it, except the end-of-line comments of the lines ``skip`` (1-based)."""
        lines = self._lines(where.file) if where and where.file and where.line else None
        if lines is None or where is None or where.line is None or where.line > len(lines):
            return ""
        row, col = where.line - 1, (where.column or 1) - 1
        key_starts_line = not lines[row][:col].strip() or lines[row][:col].strip() == "-"
        notes: list[str] = []
        if key_starts_line:
            above = row - 1
            while above >= 0 and _full_line(lines[above]) and _indent(lines[above]) == _indent(lines[row]):
                above -= 1
            notes += [_text(line) for line in lines[above + 1 : row]]
        code, eol = _split_comment(lines[row])
        if eol:
            notes.append(_text(eol))
        if entry and key_starts_line:
            for n in range(row + 1, len(lines)):
                line = lines[n]
                if line.strip() and _indent(line) <= _indent(lines[row]):
                    break
                code, eol = _split_comment(line)
                if eol and (not code.strip() or n + 1 not in skip):
                    notes.append(_text(eol))
        return "\n".join(notes).strip()


def _full_line(line: str) -> bool:
    return line.lstrip().startswith("#")


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip())


def _text(comment: str) -> str:
    return comment.strip()[1:].removeprefix(" ").rstrip()
