"""A simulated flight written to CSV and replayed gives the alarms ``testbed run`` gave on it."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from testbed.cli import main
from testbed.config import scenario_from_text
from testbed.replay.flight import load_flight
from testbed.replay.run import replay_flight
from testbed.run import run_scenario
from testbed.run.flights import fly
from testbed.run.unit import build_unit

ROOT = Path(__file__).resolve().parents[3]
SCENARIO = """
name: replay_blade
seed: 11
aircraft: skywalker2013
model: propulsion_airdata
flight:
  duration: 24.0
  dt: 0.005
  log_rate: 100.0
  warmup: 10.0
  initial: {altitude: 100.0, airspeed: 15.0, heading: 0.0}
  wind: {north: 1.0, east: 0.5, down: 0.0}
  turbulence: none
faults:
  - {kind: propeller_damage, target: propeller, start: 18.0, magnitude: 0.4}
fdi:
  thresholds: {calibration_flights: 3}
"""


def _csv(log, path: Path) -> Path:
    cols = {"time_s": np.asarray(log.time)}  # the testbed's own name for time
    for group in (log.sensors, log.inputs):
        cols.update({k: np.asarray(v) for k, v in group.items()})
    pd.DataFrame(cols).to_csv(path, index=False)
    return path


@pytest.fixture(scope="module")
def flown(tmp_path_factory: pytest.TempPathFactory):
    tmp = tmp_path_factory.mktemp("sim")
    scenario = scenario_from_text(SCENARIO, base=ROOT / "scenarios")
    result = run_scenario(scenario)
    return scenario, result, _csv(result.log, tmp / "flight.csv"), tmp


def test_replayed_csv_raises_the_runs_alarms(flown) -> None:
    scenario, result, csv, _ = flown
    unit = build_unit(scenario.model)
    flight = load_flight([csv], unit.declared, unit.units, tuple(unit.model.knowns))
    np.testing.assert_array_equal(flight.time, result.log.time)  # the log's own grid, exactly
    cal = replace(result.calibration, parameters=dict(result.fdi.parameters))
    replayed = replay_flight(unit, flight, cal)
    ran = result.detection.by_name()
    assert replayed.active, "no residual took part"
    assert set(replayed.active) == {n for n, c in result.calibration.residuals.items() if not c.excluded}
    for name in replayed.active:
        np.testing.assert_array_equal(replayed.residuals[name], result.residuals[name])
        assert replayed.detection.by_name()[name].alarm_times == ran[name].alarm_times, name
    assert any(ran[n].alarm_times for n in replayed.active), "the run raised no alarm to compare"


def test_cli_replay_of_simulated_logs(flown, capsys: pytest.CaptureFixture[str], private_cache: Path) -> None:
    scenario, _, csv, tmp = flown
    calib = [_csv(fly(scenario.fault_free(), seed), tmp / f"ff{seed}.csv") for seed in (101, 102)]
    out = tmp / "replays"
    code = main(
        [
            "replay",
            str(csv),
            "--model",
            "propulsion_airdata",
            "--calibrate",
            *map(str, calib),
            "--out",
            str(out),
            "--quiet",
            "--no-plot",
        ]
    )
    folder = out / "flight" / "latest"
    s = json.loads((folder / "summary.json").read_text())
    # the CSV has no fault label, so the replay expects silence; the 40 % blade damage from
    # 18 s raises the rpm residuals within half a second: a finding, exit 1 (issue 28: the old
    # check accepted 0 or 1)
    assert code == 1 and s["onset_s"] is None and not s["verdict"]["pass"]
    first = min(a["first_alarm_s"] for a in s["alarms"])
    assert 18.0 <= first < 18.5, first
    assert {a["residual_equation"] for a in s["alarms"]} == {"y_rpm"}
    assert s["status"] == "ok" and s["calibration"]["flights"] == 2
    assert (folder / "timeseries.parquet").is_file()
    ts = pd.read_parquet(folder / "timeseries.parquet")
    assert ts.index.name == "time_s" and not [c for c in ts.columns if ":" in c]
    assert any(c.startswith("alarm_") for c in ts.columns) and any(c.startswith("hold_") for c in ts.columns)
    assert all(ts[c].dtype == bool for c in ts.columns if c.startswith(("alarm_", "hold_", "gap_")))
    from testbed.tables import units

    u = units(folder / "timeseries.parquet")
    assert all(u.values()) and u["time_s"] == "s", [c for c, x in u.items() if not x]
    assert all(u[r["id"]] not in ("", "?") for r in s["residuals"] if r["id"] in u), u
    assert s["channels"]["not_logged"] == [] and s["bank"]["active"] > 0
    assert list((private_cache / "calibrations").glob("calibration-*.json"))
    assert not (out / ".calibration").exists()  # the cache folder holds it, not --out
    # the same logs again: the calibration comes from the cache, with the same thresholds
    args = ["replay", str(csv), "--model", "propulsion_airdata", "--calibrate", *map(str, calib)]
    capsys.readouterr()
    assert main([*args, "--out", str(out), "--no-plot"]) == code
    assert "calibration: cached" in capsys.readouterr().err
    again = json.loads((folder / "summary.json").read_text())
    assert again["calibration"]["key"] == s["calibration"]["key"]
    assert again["alarms"] == s["alarms"] and again["residuals"] == s["residuals"]
    # one calibration log changed by one sample: another key (keyed by the logs' bytes)
    df = pd.read_csv(calib[-1])
    df.iloc[len(df) // 2, 1] += 1e-3
    changed = tmp / "ff102_changed.csv"
    df.to_csv(changed, index=False)
    assert main([*args[:-1], str(changed), "--out", str(out), "--quiet", "--no-plot"]) == 1
    third = json.loads((folder / "summary.json").read_text())
    assert third["calibration"]["key"] != s["calibration"]["key"]


def test_a_log_named_dot_dot_stays_inside_out_and_a_users_latest_is_kept(
    flown, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Regression (issue 28): ``./...csv`` (stem ``..``) wrote its result beside ``--out`` and
    replaced the user's own file ``latest`` with a symlink."""
    scenario, _, csv, tmp = flown
    calib = [_csv(fly(scenario.fault_free(), seed), tmp / f"ff{seed}.csv") for seed in (101, 102)]
    work = tmp_path / "work"
    work.mkdir()
    (work / "...csv").write_bytes(csv.read_bytes())
    (work / "latest").write_text("the user's notes\n")
    monkeypatch.chdir(work)
    args = ["replay", "./...csv", "--model", "propulsion_airdata", "--calibrate", *map(str, calib)]
    assert main([*args, "--out", "out", "--quiet", "--no-plot"]) == 1
    assert sorted(p.name for p in work.iterdir()) == ["...csv", "latest", "out"]
    assert (work / "latest").read_text() == "the user's notes\n" and not (work / "latest").is_symlink()
    (folder,) = [p for p in (work / "out").iterdir() if not p.name.startswith(".")]
    assert folder.name == "unnamed" and (folder / "latest" / "summary.json").is_file()
    # our own link is replaced by the next result; a user's file there is not
    user = folder / "latest"
    user.unlink()
    user.mkdir()
    assert main([*args, "--out", "out", "--quiet", "--no-plot"]) == 1
    assert user.is_dir() and not user.is_symlink()


def test_a_log_shorter_than_the_settling_and_tare_is_refused(
    flown, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Regression (issue 28): a 14 s log with its rpm channel times 5 gave ``verdict: PASS``."""
    scenario, _, csv, tmp = flown
    calib = [_csv(fly(scenario.fault_free(), seed), tmp / f"ff{seed}.csv") for seed in (101, 102)]
    df = pd.read_csv(csv)
    short = df[df["time_s"] < 14.0].copy()
    short["n_m"] *= 5.0
    log = tmp_path / "short.csv"
    short.to_csv(log, index=False)
    out = tmp_path / "out"
    args = ["replay", str(log), "--model", "propulsion_airdata", "--calibrate", *map(str, calib)]
    assert main([*args, "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert "the log lasts 14.0 s, but detection starts at 15 s" in err and "nothing would be evaluated" in err
    assert not out.exists()
