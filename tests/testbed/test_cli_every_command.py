"""Every command alike: each takes ``--json``, and a bad input to each gives exit code 2, one
``testbed <command>: error:`` line on stderr, no traceback, and nothing written."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from testbed.cli import main
from testbed.commands import load_commands

#: A bad input to each command (a file or folder that does not exist), run in an empty folder.
BAD = {
    "analyze": ["nope.yaml"],
    "lint": ["nope.yaml"],
    "bank": ["nope.yaml", "--out", "o/b.json"],
    "codegen": ["nope.yaml", "--out", "o"],
    "mso": ["nope.yaml", "--out", "o/m.jsonl"],
    "fly": ["nope.yaml", "--out", "o"],
    "run": ["nope.yaml", "--out", "o"],
    "identify": ["nope.yaml", "x.csv", "--out", "o/i.json"],
    "replay": ["x.csv", "--model", "carbonz_t28", "--calibrate", "y.csv", "--out", "o"],
    "plot": ["nope", "--out", "o/p.png"],
    "scenarios": ["--dir", "nope"],
    "campaign": ["nope.yaml", "--out", "o"],
    "report": ["nope"],
    "compare": ["nope1", "nope2"],
}


def _names() -> list[str]:
    return [m.__name__.rsplit(".", 1)[1] for m in load_commands()]


def test_every_command_is_covered() -> None:
    assert sorted(BAD) == sorted(_names())


@pytest.mark.parametrize("command", sorted(BAD))
def test_every_command_takes_json(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as done:
        main([command, "--help"])
    assert done.value.code == 0
    assert "--json" in capsys.readouterr().out


@pytest.mark.parametrize("command", sorted(BAD))
def test_bad_input_is_one_line_exit_2_and_writes_nothing(command: str, tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "testbed.cli", command, *BAD[command]],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2, (done.stdout, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"testbed {command}: error: "), done.stderr
    assert "Traceback" not in done.stderr
    assert list(tmp_path.iterdir()) == [], "nothing may be written on bad input"
