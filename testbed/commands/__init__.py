"""CLI subcommands. Each module exposes ``register(subparsers)``; every command takes ``--json``."""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from typing import Any

# Order is the order shown in ``testbed --help``.
COMMAND_MODULES: tuple[str, ...] = (
    "testbed.commands.analyze",
    "testbed.commands.lint",
    "testbed.commands.bank",
    "testbed.commands.codegen",
    "testbed.commands.mso",
    "testbed.commands.fly",
    "testbed.commands.run",
    "testbed.commands.identify",
    "testbed.commands.replay",
    "testbed.commands.plot",
    "testbed.commands.scenarios",
    "testbed.commands.campaign",
    "testbed.commands.report",
    "testbed.commands.compare",
)


def load_commands() -> list:
    """Import every subcommand module."""
    return [importlib.import_module(name) for name in COMMAND_MODULES]


class Output:
    """A command's output: its lines on stdout, or with ``--json`` one JSON document on stdout
    and the lines on stderr (so a script reads the document and a person still sees progress)."""

    def __init__(self, args: argparse.Namespace) -> None:
        self.json = bool(getattr(args, "json", False))

    def say(self, line: str = "") -> None:
        """A line for the reader: stdout, or stderr under ``--json``."""
        print(line, file=sys.stderr if self.json else sys.stdout)

    def result(self, data: Any) -> None:
        """The command's result: printed as JSON under ``--json`` (nothing otherwise)."""
        if self.json:
            print(json.dumps(data, indent=1, default=str))


def add_json(parser: argparse.ArgumentParser, what: str = "the result") -> None:
    """The ``--json`` option of a command."""
    parser.add_argument("--json", action="store_true", help=f"print {what} as JSON (the lines go to stderr)")
