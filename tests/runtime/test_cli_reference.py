"""The command-line reference page of the docs site (``docs/site/cli.md``) is what ``cpgflow
COMMAND --help`` prints, for every declared command: an option, its metavar, default or help
text that changes fails here until the page is written again, on purpose, with
``python tests/runtime/test_cli_reference.py`` (so the change shows in review, and the site's
reference never goes stale)."""

from __future__ import annotations

import contextlib
import io
import os
import sys
from pathlib import Path

from cpgflow.runtime.cli import main
from cpgflow.runtime.plugins import COMMANDS, declared

PAGE = Path(__file__).parents[2] / "docs" / "site" / "cli.md"
WIDTH = "100"  # argparse wraps to the terminal: the page is written at one width

HEAD = """# Command-line reference

What `cpgflow --help` and `cpgflow COMMAND --help` print, for every command (written by
`python tests/runtime/test_cli_reference.py`; the suite fails when it is out of date). Exit
codes: 0 done, 1 a bug of cpgflow or a failed verdict, 2 bad input (a located one-line error,
no traceback), 130 Ctrl-C, 143 SIGTERM.
"""


def _help(argv: list[str]) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main([*argv, "--help"])
    assert code == 0, argv
    return out.getvalue()


def page() -> str:
    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = WIDTH
    try:
        parts = [HEAD, "## cpgflow\n", "```text\n" + _help([]) + "```\n"]
        for name in sorted(declared(COMMANDS)):
            parts += [f"## cpgflow {name}\n", "```text\n" + _help([name]) + "```\n"]
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    return "\n".join(parts)


def test_the_reference_page_is_what_the_commands_print():
    assert PAGE.read_text(encoding="utf-8") == page(), (
        "docs/site/cli.md is out of date: write it again with python tests/runtime/test_cli_reference.py"
    )


def test_the_page_has_every_command_and_its_options():
    text = PAGE.read_text(encoding="utf-8")
    for name in declared(COMMANDS):
        assert f"## cpgflow {name}\n" in text
    for option in ("--set", "--probe BLOCK.PORT", "--seed", "--record", "--depth", "--allow-import"):
        assert option in text, option


if __name__ == "__main__":
    PAGE.write_text(page(), encoding="utf-8")
    print(f"wrote {PAGE}", file=sys.stderr)
