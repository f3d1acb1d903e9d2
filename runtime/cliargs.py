"""Command-line option types, and the error of a command line at fault.

argparse calls a ``type=`` function with the option's text; these raise
:class:`argparse.ArgumentTypeError` with a message that names the value, which the CLI prints as
``command line: --seed -1: a seed is an integer from 0 to 4294967295``. Every number is read
strictly: an int option takes no ``1.5`` and no ``True``, a float option takes no ``nan`` or
``inf``.
"""

from __future__ import annotations

import argparse
import math
import re
from typing import Any

from .errors import CpgflowError, Location

COMMAND_LINE = Location("command line")

#: the seeds every generator cpgflow seeds accepts (numpy's legacy range, an unsigned 32-bit int)
SEED_MAX = 2**32 - 1

_INT = re.compile(r"[+-]?\d+")


class CommandLineError(CpgflowError):
    """The command line is at fault; printed as ``command line: --option VALUE: message``."""

    def __init__(self, message: str, prog: str | None = None):
        super().__init__(message, COMMAND_LINE)
        self.prog = prog  # the (sub-)command whose --help lists the options, printed after the message


def option_error(option: str, value: object, message: str) -> CommandLineError:
    """``command line: OPTION VALUE: message``."""
    return CommandLineError(f"{option} {value}: {message}")


def _integer(text: str) -> int:
    if not _INT.fullmatch(text.strip()):
        raise argparse.ArgumentTypeError("expected an integer")
    return int(text)


def integer(text: str) -> int:
    """Any integer, written as one (no ``1.5``, ``1e3`` or ``True``)."""
    return _integer(text)


def non_negative_int(text: str) -> int:
    n = _integer(text)
    if n < 0:
        raise argparse.ArgumentTypeError("expected an integer >= 0")
    return n


def positive_int(text: str) -> int:
    n = _integer(text)
    if n < 1:
        raise argparse.ArgumentTypeError("expected an integer >= 1")
    return n


def seed(text: str) -> int:
    """A random seed: an integer from 0 to :data:`SEED_MAX`."""
    if not _INT.fullmatch(text.strip()) or not 0 <= int(text) <= SEED_MAX:
        raise argparse.ArgumentTypeError(f"a seed is an integer from 0 to {SEED_MAX}")
    return int(text)


def finite_float(text: str) -> float:
    """A finite number (no ``nan``, ``inf``)."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError("expected a number") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError("expected a finite number")
    return x


def non_negative_float(text: str) -> float:
    """A finite number >= 0 (simulated seconds: 0 means none)."""
    x = finite_float(text)
    if x < 0:
        raise argparse.ArgumentTypeError("expected a number >= 0")
    return x


def positive_float(text: str) -> float:
    x = finite_float(text)
    if x <= 0:
        raise argparse.ArgumentTypeError("expected a number > 0")
    return x


class Parser(argparse.ArgumentParser):
    """An argparse parser whose errors are :class:`CommandLineError` (the CLI prints them, then
    a pointer to --help, and exits with 2) instead of a usage message and ``SystemExit``; an option's bad
    value reads ``--seed -1: a seed is ...``. Sub-parsers are of this class too. An option is
    never abbreviated (``--tick`` is no ``--ticks``)."""

    def __init__(self, *args: Any, **kwargs: Any):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def _get_value(self, action: argparse.Action, arg_string: str):
        try:
            return super()._get_value(action, arg_string)
        except argparse.ArgumentError as exc:
            name = max(action.option_strings, key=len) if action.option_strings else action.dest
            raise CommandLineError(f"{name} {arg_string}: {exc.message}", self.prog) from None

    def error(self, message: str):  # NoReturn: it raises
        raise CommandLineError(re.sub(r"^argument (\S+?)(/\S+)?: ", r"\1: ", message), self.prog)
