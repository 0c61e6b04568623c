"""Issue 17, finding 8: scenario and campaign names are portable file names, checked when the
file is read, before any set-up work (no model, no JSBSim, no bank, no folder).

A name became the results folder: NUL or a name over 255 bytes gave a traceback after the
set-up work, and newlines, backslashes and U+2215 (a slash look-alike) were accepted as
folder names.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from testbed.cli import main

HOSTILE = {
    "nul": "a\0b",
    "over_255_bytes": "x" * 300,
    "256_bytes_of_e_acute": "é" * 128,
    "newline": "a\nb",
    "carriage_return": "a\rb",
    "backslash": "a\\b",
    "division_slash": "a\u2215b",
    "slash": "a/b",
    "dot_dot": "..",
    "leading_dot": ".hidden",
    "leading_dash": "-rf",
    "space": "a b",
    "empty": "",
    "kelvin_sign": "\u212a",
    "right_to_left": "\u202eevil",
    "101_chars": "n" * 101,
}

SCENARIO = """name: {name}
seed: 3
flight: {{duration: 12.0, warmup: 2.0}}
fdi:
  thresholds: {{calibration_flights: 2, settling: 2.0, baseline: 2.0}}
"""

CAMPAIGN = """name: {name}
base: base.yaml
root_seed: 1
runs: {{faulty: 0, fault_free: 1}}
calibration: {{flights: 2}}
"""


def _one_line_error(err: str, command: str) -> None:
    assert err.startswith(f"testbed {command}: error: "), err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert "portable name" in err or "characters" in err, err


@pytest.mark.parametrize("name", list(HOSTILE.values()), ids=list(HOSTILE))
def test_run_refuses_a_hostile_scenario_name_before_any_setup(
    name: str, tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.format(name=json.dumps(name)), encoding="utf-8")
    out = tmp_path / "results"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 2
    _one_line_error(capsys.readouterr().err, "run")
    assert not out.exists()  # nothing written, not even the results root


@pytest.mark.parametrize("stem", ["a\u2215b", "a\\b", "a b", "x" * 120, "-x"])
def test_a_file_name_that_is_no_portable_name_is_refused(
    stem: str, tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    """Without ``name:``, the scenario is named after its file: the same rule applies."""
    path = tmp_path / f"{stem}.yaml"
    path.write_text(SCENARIO.format(name="x").replace("name: x\n", ""), encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    err = capsys.readouterr().err
    _one_line_error(err, "run")
    assert "(the file name)" in err
    assert not (tmp_path / "r").exists()


def test_fly_refuses_it_too(tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.format(name=json.dumps("a\nb")), encoding="utf-8")
    assert main(["fly", str(path), "--out", str(tmp_path / "f")]) == 2
    _one_line_error(capsys.readouterr().err, "fly")
    assert not (tmp_path / "f").exists()


@pytest.mark.parametrize("name", list(HOSTILE.values()), ids=list(HOSTILE))
def test_campaign_refuses_a_hostile_name_before_any_setup(
    name: str, tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "base.yaml").write_text(SCENARIO.format(name="base"), encoding="utf-8")
    path = tmp_path / "c.yaml"
    path.write_text(CAMPAIGN.format(name=json.dumps(name)), encoding="utf-8")
    out = tmp_path / "folder"
    assert main(["campaign", str(path), "--out", str(out), "--quiet", "--workers", "1"]) == 2
    _one_line_error(capsys.readouterr().err, "campaign")
    assert not out.exists()


def test_a_campaign_name_leaves_room_for_its_run_names(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    """Each run is the base scenario named ``<campaign>-<run id>`` (up to 18 more characters):
    a campaign name of 83 characters used to load, then fail every run after calibration."""
    from testbed.config import load_campaign

    (tmp_path / "base.yaml").write_text(SCENARIO.format(name="base"), encoding="utf-8")
    path = tmp_path / "c.yaml"
    path.write_text(CAMPAIGN.format(name="c" * 82), encoding="utf-8")
    c = load_campaign(path)
    for g, i in c.run_keys():  # every run's scenario is valid
        assert c.scenario(c.draw(g, i)).name == f"{'c' * 82}-{g}-{i:05d}"
    assert c.scenario(c.calibration_draw(0, 1)).name.endswith("-calibration-00001")
    path.write_text(CAMPAIGN.format(name="c" * 83), encoding="utf-8")
    out = tmp_path / "folder"
    assert main(["campaign", str(path), "--out", str(out), "--quiet", "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert "at most 82 characters" in err and err.count("\n") == 1
    assert not out.exists()


def test_portable_names_are_accepted(tmp_path: Path) -> None:
    from testbed.config import load_scenario

    for name in ["prop_blade", "A.b-c_9", "_x", "9" * 100]:
        path = tmp_path / "s.yaml"
        path.write_text(SCENARIO.format(name=json.dumps(name)), encoding="utf-8")
        assert load_scenario(path).name == name
