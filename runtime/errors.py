"""Errors a user can act on: each names where (file:line:col, block, port) and what was expected."""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Location:
    """A place in a graph file (1-based line and column), or in code when ``file`` is None."""

    file: str | None = None
    line: int | None = None
    column: int | None = None

    def __str__(self) -> str:
        if self.file is None:
            return ""
        if self.line is None:
            return self.file
        return f"{self.file}:{self.line}:{self.column}"


class CpgflowError(Exception):
    """Base of every error cpgflow reports to a user (the CLI prints it and exits with 2)."""

    def __init__(self, message: str, where: Location | None = None):
        self.message = message
        self.where = where
        super().__init__(self.__str__())

    def __str__(self) -> str:
        prefix = str(self.where) if self.where else ""
        return f"{prefix}: {self.message}" if prefix else self.message


class GraphError(CpgflowError):
    """A graph is malformed: bad YAML, unknown block type or port, type mismatch, algebraic loop."""


class ParameterError(GraphError):
    """A block parameter failed validation."""


class RunError(CpgflowError):
    """A simulation was asked for something it cannot do (missing input, wrong input shape)."""


class ErrorList(GraphError):
    """Several independent problems found in one pass; printed one per line."""

    def __init__(self, errors: Sequence[CpgflowError]):
        self.errors = list(errors)
        super().__init__("\n".join(str(e) for e in errors))

    def __str__(self) -> str:
        return "\n".join(str(e) for e in self.errors)


def did_you_mean(word: str, choices: Iterable[str], otherwise: str = "") -> str:
    """`` — did you mean 'X'?`` for the choice closest to a mistyped ``word`` (difflib's
    ratio ≥ 0.6), else ``otherwise`` (e.g. a list of what there is)."""
    close = difflib.get_close_matches(word, list(choices))
    return f" — did you mean '{close[0]}'?" if close else otherwise
