"""Issue 17, finding 11a: the calibration cache is keyed by content and checked, never trusted.

* The entry was named after the scenario, so a renamed scenario flew its calibration again
  although the key excludes the name.
* A damaged entry gave a traceback (a list, binary bytes, a missing field) or was silently
  re-flown; now each one is rebuilt with a one-line note on stderr, and the rebuilt entry is
  used by the next run.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from testbed.cli import main

pytestmark = pytest.mark.slow

SCENARIO = """name: {name}
seed: 5
flight: {{duration: 25.0}}
faults:
  - {{kind: propeller_damage, target: propeller, start: 20.0, magnitude: 0.5}}
fdi:
  thresholds: {{calibration_flights: 2}}
"""


def _run(path: Path, out: Path, capsys: pytest.CaptureFixture[str]) -> str:
    """``testbed run``; its stderr (progress lines and notes)."""
    assert main(["run", str(path), "--out", str(out), "--no-plot"]) in (0, 1)  # 1: the verdict
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return err


def _content(entry: Path) -> dict:
    """The calibration of an entry without its wall-clock field."""
    d = json.loads(entry.read_text())
    cal = d.get("calibration", d)  # the old layout had the calibration at the top
    cal.pop("seconds")
    return cal


def _entry(results: Path) -> Path:
    """The one calibration entry of the test's cache folder (beside its results root)."""
    (entry,) = (p for p in _calibrations(results).iterdir() if p.suffix == ".json")
    return entry


def _calibrations(results: Path) -> Path:
    return results.parent / "cache" / "calibrations"


def _cache(root: Path, kernels: Path) -> Path:
    (root / "cache").mkdir(exist_ok=True)
    (root / "cache" / "kernels").symlink_to(kernels.resolve(), target_is_directory=True)
    return root / "cache"


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory: pytest.TempPathFactory, session_cache: Path) -> Path:
    """A folder holding one run of scenario 'first' (``results/``) and the cache folder
    (``cache/``) with its calibration, the one entry there."""
    root = tmp_path_factory.mktemp("cal")
    (root / "first.yaml").write_text(SCENARIO.format(name="first"), encoding="utf-8")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("FDI_CACHE_DIR", str(_cache(root, session_cache / "kernels")))
        assert main(
            ["run", str(root / "first.yaml"), "--out", str(root / "results"), "--no-plot", "--quiet"]
        ) in (0, 1)
    return root


@pytest.fixture
def results(calibrated: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, session_cache: Path) -> Path:
    """A copy of ``calibrated``'s results root, its cache folder the test's FDI_CACHE_DIR."""
    shutil.copytree(calibrated / "results", tmp_path / "results", symlinks=True)
    shutil.copytree(
        calibrated / "cache" / "calibrations", _cache(tmp_path, session_cache / "kernels") / "calibrations"
    )
    monkeypatch.setenv("FDI_CACHE_DIR", str(tmp_path / "cache"))
    (tmp_path / "first.yaml").write_text(SCENARIO.format(name="first"), encoding="utf-8")
    return tmp_path / "results"


def test_a_renamed_scenario_reuses_its_calibration(results: Path, capsys: pytest.CaptureFixture[str]) -> None:
    renamed = results.parent / "renamed.yaml"
    renamed.write_text(SCENARIO.format(name="renamed"), encoding="utf-8")
    err = _run(renamed, results, capsys)
    assert "calibration: cached (2 flights" in err and "calibration flight" not in err
    assert len(list(_calibrations(results).iterdir())) == 1  # one entry, named by its key
    assert not (results / ".calibration").exists()  # nothing cached in the results root
    summary = json.loads((results / "renamed" / "latest" / "summary.json").read_text())
    first = json.loads((results / "first" / "latest" / "summary.json").read_text())
    assert summary["calibration"] == first["calibration"]  # the same thresholds


def _truncate(p: Path) -> None:
    p.write_bytes(p.read_bytes()[:200])


def _alter_a_number(p: Path) -> None:
    d = json.loads(p.read_text())
    cal = d.get("calibration", d)  # the old layout had the calibration at the top
    cal["level"] = cal["level"] * 0.5
    p.write_text(json.dumps(d))


def _drop_a_field(p: Path) -> None:
    d = json.loads(p.read_text())
    cal = d.get("calibration", d)
    del cal["residuals"]
    p.write_text(json.dumps(d))


DAMAGE = {
    "truncated": _truncate,
    "a_list": lambda p: p.write_text("[1, 2]"),
    "binary": lambda p: p.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00"),
    "altered_number": _alter_a_number,
    "missing_field": _drop_a_field,
}


@pytest.mark.parametrize("damage", list(DAMAGE.values()), ids=list(DAMAGE))
def test_a_damaged_entry_is_rebuilt_with_a_note(
    damage, results: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    entry = _entry(results)
    good = _content(entry)
    damage(entry)
    err = _run(results.parent / "first.yaml", results, capsys)
    notes = [line for line in err.splitlines() if line.startswith("testbed: calibration cache entry")]
    assert len(notes) == 1 and notes[0].endswith("calibrating again"), err
    assert "calibration flight 2/2" in err  # flown again
    assert _content(_entry(results)) == good  # rebuilt: the same calibration
    err = _run(results.parent / "first.yaml", results, capsys)
    assert "calibration: cached" in err and "testbed:" not in err  # the rebuilt entry is used


def test_unusable_entries_are_told_apart(results: Path) -> None:
    """Why an entry is unusable, for each kind of damage (no flight needed)."""
    from testbed.run.cache import Unusable, write_checked_json
    from testbed.run.pipeline import cached_calibration

    entry = _entry(results)
    key = json.loads(entry.read_text())["key"]
    names = tuple(json.loads(entry.read_text())["calibration"]["residuals"])
    good = entry.read_bytes()
    assert cached_calibration(entry, key, names).cached
    assert cached_calibration(entry.with_name("missing.json"), key, names) is None
    cases = {
        "is not valid JSON": _truncate,
        "has no checksum": lambda p: p.write_text("{}"),
        "holds a JSON list": DAMAGE["a_list"],
        "is not UTF-8": DAMAGE["binary"],
        "fails its checksum": _alter_a_number,
    }
    for why, damage in cases.items():
        entry.write_bytes(good)
        damage(entry)
        with pytest.raises(Unusable, match=why):
            cached_calibration(entry, key, names)
    entry.write_bytes(good)
    with pytest.raises(Unusable, match="holds calibration"):
        cached_calibration(entry, "another-key", names)
    with pytest.raises(Unusable, match="this bank's residuals"):
        cached_calibration(entry, key, names[:-1])
    d = json.loads(good)
    del d["sha256"], d["calibration"]["seeds"]
    write_checked_json(entry, d)  # a correct checksum over a wrong structure
    with pytest.raises(Unusable, match="is not a calibration"):
        cached_calibration(entry, key, names)
