"""CLI subcommands. Each module exposes ``register(subparsers)``."""

from __future__ import annotations

import importlib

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
