"""The cpgflow command line. Its sub-commands are declared under the entry-point group
``cpgflow.commands`` (:mod:`cpgflow.runtime.commands` has the framework's own; a package adds
its own the same way), and only the one being run is imported.

One error path for every command: bad input (a graph file, a parameter, an option, an input
file) prints ``file:line:col: message`` or ``command line: --option VALUE: message`` and exits
with 2, without a traceback; any other exception is a bug of cpgflow, printed in one line (exit
1) with a pointer to ``--debug``, which prints the traceback. The current directory is taken off
the import path first: validating a graph never imports a module that lies next to it.
"""

from __future__ import annotations

import os
import sys
import traceback
from collections.abc import Sequence

from .cliargs import CommandLineError, Parser
from .errors import CpgflowError
from .plugins import COMMANDS, declared

EXIT_BAD_INPUT, EXIT_BUG = 2, 1
DEBUG = "--debug"


def _wanted(argv: Sequence[str]) -> str | None:
    """The sub-command named on the command line (the first word that is not an option)."""
    for word in argv:
        if not word.startswith("-"):
            return word
    return None


def build_parser(argv: Sequence[str] = ()) -> Parser:
    """The parser; of the declared sub-commands, only the one named in ``argv`` is imported (all
    of them when none is named, for ``--help``)."""
    p = Parser(prog="cpgflow", description="Block-diagram dataflow framework for neural robot control.")
    from importlib.metadata import PackageNotFoundError, version

    try:
        p.add_argument("--version", action="version", version=f"cpgflow {version('cpgflow')}")
    except PackageNotFoundError:  # running from a source tree that is not installed
        pass
    p.add_argument(
        DEBUG, action="store_true", help="print the traceback of an error (before or after the command)"
    )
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


def _no_cwd_on_path() -> None:
    """Take the current directory off ``sys.path`` (``python -m`` puts it first, an interactive
    interpreter as ''), so no module next to a graph file is ever imported; directories the
    user put on PYTHONPATH stay."""
    cwd = os.path.realpath(os.getcwd())
    kept = {os.path.realpath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p}
    sys.path[:] = [
        p for p in sys.path if p != "" and (os.path.realpath(p) != cwd or os.path.realpath(p) in kept)
    ]


def _print_error(exc: CpgflowError) -> None:
    """The error, then its notes (what a stopped run kept, ...)."""
    text = str(exc)
    print(text if exc.where or ":" in text.split(" ", 1)[0] else f"error: {text}", file=sys.stderr)
    for note in getattr(exc, "__notes__", ()):
        print(note, file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``cpgflow ARGV``; returns the exit code (0 done, 1 a bug of cpgflow or a failed
    verdict, 2 bad input, 130 Ctrl-C, 143 SIGTERM)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    end = argv.index("--") if "--" in argv else len(argv)
    debug = DEBUG in argv[:end]
    argv = [a for i, a in enumerate(argv) if not (i < end and a == DEBUG)]
    _no_cwd_on_path()
    try:
        args = build_parser(argv).parse_args(argv)
        args.argv = ["cpgflow", *argv]  # a run folder keeps the command line it was made by
        return int(args.func(args) or 0)
    except SystemExit as exc:  # --help, --version
        return exc.code if isinstance(exc.code, int) else 0
    except CpgflowError as exc:
        if debug and not (isinstance(exc, CommandLineError) and exc.prog):  # not argparse's own
            traceback.print_exc()
        _print_error(exc)
        if isinstance(exc, CommandLineError) and exc.prog:
            print(f"(`{exc.prog} --help` lists the options)", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt as exc:
        print("interrupted", *getattr(exc, "__notes__", ()), sep="\n", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except OSError as exc:  # an output folder that cannot be made or written, a file gone, ...
        if debug:
            traceback.print_exc()
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"{where}{exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:
        if debug:
            traceback.print_exc()
        text = str(exc).strip().splitlines()
        print(
            f"internal error: {type(exc).__name__}: {text[0] if text else ''} "
            f"(this is a bug in cpgflow; run again with {DEBUG} for the traceback)",
            file=sys.stderr,
        )
        return EXIT_BUG


if __name__ == "__main__":
    sys.exit(main())
