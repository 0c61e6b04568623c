"""The console script exists, lists every command, and rejects bad usage with exit code 2."""

import subprocess
import sys

from testbed.commands import load_commands


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "testbed.cli", *args], capture_output=True, text=True, timeout=120
    )


def test_help_runs() -> None:
    out = _cli("--help")
    assert out.returncode == 0 and out.stdout.startswith("usage: testbed")
    for module in load_commands():  # every registered command is listed
        assert module.__name__.rsplit(".", 1)[1] in out.stdout


def test_bad_usage_exits_2_with_the_help_on_stderr() -> None:
    for args in ((), ("no-such-command",), ("run",), ("analyze", "--no-such-option", "x.yaml")):
        out = _cli(*args)
        assert out.returncode == 2, args
        assert out.stdout == "" and "usage: testbed" in out.stderr and "Traceback" not in out.stderr, args
