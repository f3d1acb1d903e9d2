"""The cpgflow command line. Its sub-commands are declared under the entry-point group
``cpgflow.commands`` (:mod:`cpgflow.runtime.commands` has the framework's own; a package adds
its own the same way), and only the one being run is imported.

Bad input (a graph file, a parameter, an input file) prints ``file:line:col: message`` and
exits with 2, without a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .errors import CpgflowError
from .plugins import COMMANDS, declared

EXIT_BAD_INPUT = 2


def _wanted(argv: Sequence[str]) -> str | None:
    """The sub-command named on the command line (the first word that is not an option)."""
    for word in argv:
        if not word.startswith("-"):
            return word
    return None


def build_parser(argv: Sequence[str] = ()) -> argparse.ArgumentParser:
    """The parser; of the declared sub-commands, only the one named in ``argv`` is imported (all
    of them when none is named, for ``--help``)."""
    p = argparse.ArgumentParser(
        prog="cpgflow", description="Block-diagram dataflow framework for neural robot control."
    )
    from importlib.metadata import PackageNotFoundError, version

    try:
        p.add_argument("--version", action="version", version=f"cpgflow {version('cpgflow')}")
    except PackageNotFoundError:  # running from a source tree that is not installed
        pass
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    commands = declared(COMMANDS)
    wanted = _wanted(argv)
    for name, ep in commands.items():
        if wanted in commands and name != wanted:
            sub.add_parser(name)  # listed, not imported
            continue
        cmd = ep.load()
        sp = sub.add_parser(name, help=cmd.help, description=cmd.help)
        cmd.add_arguments(sp)
        sp.set_defaults(func=cmd.run)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser(argv).parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except CpgflowError as exc:
        text = str(exc)
        print(text if exc.where or ":" in text.split(" ", 1)[0] else f"error: {text}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except OSError as exc:  # an output folder that cannot be made or written, ...
        where = f" '{exc.filename}'" if exc.filename else ""
        print(f"error: cannot write{where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
