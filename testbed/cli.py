"""The ``testbed`` command line.

Exit codes: 0 success, 1 a finding (lint violation, undetected fault, diverged run),
2 bad input (printed as one clear message, never a traceback; a usage error prints the
command's help on stderr), 130 interrupted. A closed pipe (``testbed scenarios | head -1``)
ends the command quietly. ``--help`` shows every option's default.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Sequence
from typing import NoReturn

from fdi.errors import TestbedError

from . import __version__
from .commands import load_commands


class HelpFormatter(argparse.HelpFormatter):
    """Shows ``(default: ...)`` after an option's help, unless the help already says it or the
    default is empty (None, False, a suppressed value)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if (
            "default" in text
            or default is None
            or default is False  # a flag (0 is a default worth showing: `is`, not `==`)
            or default == argparse.SUPPRESS
            or not action.option_strings
            or isinstance(action, (argparse._HelpAction, argparse._VersionAction))
        ):
            return text
        return f"{text} (default: %(default)s)"


class Parser(argparse.ArgumentParser):
    """An argument parser that prints its help on stderr on a usage error (exit code 2)."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]

    def error(self, message: str) -> NoReturn:
        self.print_help(sys.stderr)
        self.exit(2, f"\n{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser with every registered subcommand."""
    parser = Parser(
        prog="testbed", description="Structural fault diagnosis testbed for a fixed-wing electric UAV."
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in load_commands():
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``testbed`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    with warnings.catch_warnings(record=True) as caught:
        # numpy's RuntimeWarnings (an empty slice, an invalid division: samples the results
        # treat as missing) are collected and summed up in one note, never printed line by
        # line; after bad input only its one error line is printed
        warnings.simplefilter("always", RuntimeWarning)
        try:
            code = int(args.func(args) or 0)
        except TestbedError as exc:
            print(f"testbed {args.command}: error: {exc}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print(f"testbed {args.command}: interrupted", file=sys.stderr)
            return 130
        except BrokenPipeError:  # the reader went away (`| head`): stop quietly
            _silence_stdout()
            return 0
    _report(args.command, caught)
    return code


def _report(command: str, caught: Sequence[warnings.WarningMessage]) -> None:
    """Other warnings as Python shows them; the numerical ones in one note on stderr."""
    numeric = [w for w in caught if issubclass(w.category, RuntimeWarning)]
    for w in caught:
        if w not in numeric:
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    if numeric:
        kinds = sorted({str(w.message).split(":")[0].strip() for w in numeric})
        shown = "; ".join(kinds[:3]) + ("; ..." if len(kinds) > 3 else "")
        print(
            f"testbed {command}: note: {len(numeric)} numerical warning(s) on missing or degenerate "
            f"samples ({shown}); those samples count as missing",
            file=sys.stderr,
        )


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # no real file descriptor (a captured stream)
        pass


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
