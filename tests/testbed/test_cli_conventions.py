"""CLI conventions: help on stderr for usage errors, defaults in --help, a closed pipe ends
quietly, JSON where a script needs it."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from testbed.cli import main


def test_no_command_prints_help_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "usage: testbed" in err and "COMMAND" in err


def test_a_usage_error_prints_the_commands_help_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["run", "prop_blade", "--seed", "many"])
    assert exc.value.code == 2
    out, err = capsys.readouterr()
    assert out == "" and "usage: testbed run" in err and "options:" in err
    assert err.rstrip().endswith("invalid int value: 'many'")


def test_help_shows_defaults(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["bank", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "(default: 120.0)" in text and "(default: 11)" in text and "(default: cruise_turns)" in text
    assert "(default: None)" not in text and "(default: False)" not in text
    with pytest.raises(SystemExit):
        main(["analyze", "--help"])
    assert "(default: 0)" in capsys.readouterr().out  # --seed


def test_a_closed_pipe_ends_quietly() -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "testbed.cli", "scenarios"], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    assert proc.stdout is not None and proc.stderr is not None
    first = proc.stdout.readline()
    proc.stdout.close()  # `| head -1`
    err = proc.stderr.read().decode()
    proc.stderr.close()
    assert proc.wait(timeout=120) == 0, err
    assert first.strip() and "Traceback" not in err and "BrokenPipe" not in err, err


def test_scenarios_json_lists_scenarios_and_campaigns(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenarios", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    names = {s["name"] for s in data["scenarios"]}
    assert {"prop_blade", "cruise_nominal"} <= names
    prop = next(s for s in data["scenarios"] if s["name"] == "prop_blade")
    assert prop["faults"][0]["onset_s"] == 31.5 and prop["model"] == "fixed_wing_uav"
    camp = {c["name"]: c for c in data["campaigns"]}
    assert camp["prop_blade_mc"]["runs"] == 200 and camp["prop_blade_mc"]["flight_s"] == 40.0


def test_an_unknown_shipped_name_is_a_clear_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "prop_blad"]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'prop_blade'" in err and "Traceback" not in err
