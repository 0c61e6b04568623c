"""Issue 17, finding 6: a damaged run file no longer blocks a campaign resume.

A truncated ``runs/*.json``, or ``{}``, gave a traceback on resume, and the files had to be
deleted by hand, one crash at a time. Now each unreadable or invalid run file is set aside
(``<run-id>.json.corrupt``, with a note on stderr) and its run is done again: the resumed
campaign has exactly the rows of an undisturbed one.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from testbed.cli import main

pytestmark = pytest.mark.slow

BASE = """name: base
seed: 5
flight: {duration: 25.0}
fdi:
  thresholds: {calibration_flights: 2}
"""

CAMPAIGN = """name: corrupt
base: base.yaml
root_seed: 17
runs: {faulty: 4, fault_free: 3}
calibration: {flights: 2}
faults:
  - {kind: propeller_damage, target: propeller, magnitude: [0.3, 0.5], onset: {uniform: [20.0, 22.0]}}
dispersions:
  wind: {speed: {uniform: [0.0, 2.0]}, direction: {uniform: [0.0, 6.283185]}}
"""


def _campaign(folder: Path, out: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(
        ["campaign", str(folder / "c.yaml"), "--out", str(out), "--workers", "1", "--quiet", "--no-report"]
    )
    return code, capsys.readouterr().err


def _rows(out: Path) -> dict[str, dict]:
    return {p.stem: json.loads(p.read_text())["row"] for p in sorted((out / "runs").glob("*.json"))}


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("campaign")
    (folder / "base.yaml").write_text(BASE, encoding="utf-8")
    (folder / "c.yaml").write_text(CAMPAIGN, encoding="utf-8")
    code = main(
        [
            "campaign",
            str(folder / "c.yaml"),
            "--out",
            str(folder / "ref"),
            "--workers",
            "1",
            "--quiet",
            "--no-report",
        ]
    )
    assert code == 0
    return folder


def _other_run(p: Path) -> None:
    """The file of another run, under this run's name (a copy gone wrong)."""
    others = sorted(q for q in p.parent.glob("*.json") if q != p)
    p.write_bytes(others[0].read_bytes())


def _wrong_type(p: Path) -> None:
    d = json.loads(p.read_text())
    d["row"]["flight_seed"] = str(d["row"]["flight_seed"])
    d.pop("sha256", None)  # as an earlier version (no checksum) would have left it
    p.write_text(json.dumps(d))


def _altered(p: Path) -> None:
    d = json.loads(p.read_text())
    d["row"]["wind_north"] += 1.0
    p.write_text(json.dumps(d))


DAMAGE = {
    "faulty-00000": lambda p: p.write_bytes(p.read_bytes()[: len(p.read_bytes()) // 2]),  # truncated
    "faulty-00001": lambda p: p.write_text("{}"),
    "faulty-00002": lambda p: p.write_text("[]"),
    "faulty-00003": lambda p: p.write_bytes(b"\xff\xfe\x00garbage"),
    "fault_free-00000": _other_run,
    "fault_free-00001": _wrong_type,
    "fault_free-00002": _altered,
}


def test_damaged_run_files_are_set_aside_and_redone(
    reference: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "resumed"
    shutil.copytree(reference / "ref", out)
    want = _rows(reference / "ref")
    assert len(want) == 7
    for rid, damage in DAMAGE.items():
        damage(out / "runs" / f"{rid}.json")
    code, err = _campaign(reference, out, capsys)
    assert code == 0, err
    assert "Traceback" not in err
    notes = sorted(line for line in err.splitlines() if line.startswith("testbed: "))
    assert len(notes) == len(DAMAGE), err
    for rid in DAMAGE:
        (note,) = (n for n in notes if f"{rid}.json " in n)
        assert note.endswith("the run will be done again") and f"set aside as {rid}.json.corrupt" in note
        assert (out / "runs" / f"{rid}.json.corrupt").is_file()  # kept for inspection
    assert _rows(out) == want  # every damaged run redone, with the same row


def test_report_names_a_damaged_run_file(
    reference: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Without the folder's lock (``testbed report``) nothing is renamed: a one-line error."""
    out = tmp_path / "ro"
    shutil.copytree(reference / "ref", out)
    (out / "runs" / "faulty-00002.json").write_text('{"row": {"run_id": "faulty-0')
    assert main(["report", str(out), "--no-plots"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "faulty-00002.json is not valid JSON" in err, err
    assert not list((out / "runs").glob("*.corrupt"))


def test_damaged_calibration_and_campaign_records_are_rebuilt(
    reference: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "records"
    shutil.copytree(reference / "ref", out)
    want = _rows(reference / "ref")
    (out / "runs" / "faulty-00001.json").unlink()  # one run to do, so the calibration is needed
    (out / "calibration.json").write_text('{"key": "x", "units": [')
    (out / "campaign.json").write_text("[]")
    code, err = _campaign(reference, out, capsys)
    assert code == 0 and "Traceback" not in err, err
    assert "campaign.json does not parse as a campaign record" in err
    assert "calibration.json is not valid JSON" in err and "calibrating again" in err
    assert (out / "calibration.json.corrupt").is_file()
    assert _rows(out) == want
