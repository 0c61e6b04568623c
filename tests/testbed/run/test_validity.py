"""Data-validity monitoring on simulated flights (issue 15): a dropout, a frozen channel and an
out-of-range value each raise their own alarm on the right sensor, scored as a detection and
isolated to that sensor, with the channel left out of the residuals; fault-free flights raise
none; a bad ``validity`` section of a binding is refused in one line.

Real JSBSim flights of the compact propulsion and air-data model (25 s, 2 calibration flights:
a second each) and of the full UAV model's 22 sensor channels.
"""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from testbed.cli import main
from testbed.config import Scenario, load_scenario
from testbed.run import RunResult
from testbed.run.calibrate.calibration import Calibration
from testbed.run.detect.validity import validity_alarms
from testbed.run.flights import fly, fly_flight, sensor_stream, simulated
from testbed.run.isolate.isolation import hypotheses
from testbed.run.pipeline import calibrate_unit, score_flight
from testbed.run.results import human_summary, summary
from testbed.run.unit import FdiUnit, scenario_unit
from testbed.truth.faults import FaultSpec
from testbed.truth.faults.profiles import Profile

ROOT = Path(__file__).resolve().parents[3]
MODELS = ROOT / "fdi" / "models"
ONSET = 15.0
SEEDS = {"flight": 5, "parameters": 1, "calibration": (11, 12)}


@pytest.fixture(scope="module")
def unit() -> tuple[Scenario, FdiUnit, Calibration]:
    base = load_scenario(ROOT / "scenarios" / "propulsion_blade.yaml")
    base = replace(base, truth=replace(base.truth, duration=25.0, faults=()))
    fdi = scenario_unit(base, seed=1)
    flights = [fly_flight(base, fdi, s) for s in (11, 12)]
    cal, _ = calibrate_unit(fdi, flights, base.fdi.thresholds, key="test")
    return base, fdi, cal


def _scored(
    unit: tuple[Scenario, FdiUnit, Calibration], fault: FaultSpec | None, fdi: FdiUnit | None = None
) -> RunResult:
    """The flight with ``fault`` scored by the unit (``fdi``: another FDI setup of it)."""
    base, own, cal = unit
    fdi = fdi or own
    sc = replace(base, truth=replace(base.truth, faults=(fault,) if fault else ()))
    result = RunResult(
        name=sc.name,
        fdi=fdi,
        calibration=cal,
        policy=sc.fdi.thresholds,
        scenario=sc,
        seeds=SEEDS,
        hypotheses=hypotheses(fdi.model, fdi.declared),
    )
    result.flight = fly_flight(sc, fdi, SEEDS["flight"])
    score_flight(result)
    return result


def _first_out_of_range(result: RunResult, channel: str, low: float, high: float) -> float:
    """The first sensor sample outside [low, high], read from the raw log (the reference)."""
    assert result.log is not None
    stream, _ = sensor_stream(result.log, channel)
    bad = (stream.values < low) | (stream.values > high)
    return float(stream.time[np.argmax(bad)])


CASES = {
    "dropout": (FaultSpec(kind="sensor_dropout", target="n_m", start=ONSET), "n_m", (ONSET, ONSET + 0.1)),
    # stuck at the last sample before the onset (14.99 s): frozen once it has lasted 1 s
    "frozen": (
        FaultSpec(kind="sensor_stuck", target="Pt_m", start=ONSET),
        "Pt_m",
        (ONSET + 0.95, ONSET + 1.0),
    ),
    # a 150 K ramp over 5 s (30 K/s, below the 50 K/s rate limit) leaves the -40..+85 degC range
    "out_of_range": (
        FaultSpec(
            kind="sensor_bias",
            target="T_m",
            start=ONSET,
            magnitude=150.0,
            profile=Profile(shape="ramp", duration=5.0),
        ),
        "T_m",
        None,
    ),
}


@pytest.mark.parametrize("check", list(CASES))
def test_each_check_alarms_on_its_sensor(unit: tuple[Scenario, FdiUnit, Calibration], check: str) -> None:
    fault, channel, window = CASES[check]
    result = _scored(unit, fault)
    det, iso = result.detection, result.isolation
    assert det is not None and iso is not None and result.validity is not None
    assert [(a.kind, a.channel) for a in det.validity] == [(f"validity:{check}", channel)]
    alarm = det.validity[0]
    if window is None:  # the first reading outside the binding's range, found in the raw log
        lim = result.fdi.declared.validity.channels[channel]
        assert lim.range is not None
        expected = _first_out_of_range(result, channel, *lim.range)
        assert ONSET + 2.0 < expected and alarm.first_alarm == pytest.approx(expected, abs=1e-6)
    else:
        assert window[0] <= alarm.first_alarm <= window[1], alarm.first_alarm
    # scored like a detection: no false alarm, detected no later than the check fired
    assert alarm.false_alarms == 0 and alarm.first_alarm_after_onset == alarm.first_alarm
    assert det.detected and det.detection_time <= alarm.first_alarm
    # isolated to that sensor, and the run's verdict says so
    assert iso.rule == "validity" and iso.candidates == (f"sensor:{channel}",)
    assert iso.time == alarm.first_alarm
    assert result.verdict()["isolation"]["correct"]
    # every residual that reads the channel (its sensor equation is in the residual's set) is
    # left out wherever the channel is marked invalid
    invalid = result.validity.channels[channel].invalid
    assert invalid.any() and not invalid[result.log.time < ONSET].any()
    equation = result.fdi.declared.sensors[channel].equation
    reading = [n for n, eqs in result.fdi.sensitivity.items() if equation in eqs]
    assert reading
    for name in reading:
        assert not np.isfinite(result.residuals[name][invalid]).any(), name
    # summary.json carries it (valid against the shipped schema) and the terminal lines say it
    s = json.loads(json.dumps(summary(result)))
    schema = json.loads((ROOT / "testbed" / "schemas" / "run-summary.schema.json").read_text())
    jsonschema.validate(s, schema)
    assert s["validity"][0]["kind"] == f"validity:{check}" and s["validity"][0]["sensor"] == channel
    assert s["isolation"]["hypotheses"] == [f"sensor:{channel}"] and s["isolation"]["rule"] == "validity"
    assert f"data validity: validity:{check} on sensor {channel} at " in human_summary(s)


def test_fault_free_flights_raise_no_validity_alarm(unit: tuple[Scenario, FdiUnit, Calibration]) -> None:
    # the full UAV model: all 22 sensor channels, in light turbulence with climbs and turns
    patrol = load_scenario(ROOT / "scenarios" / "patrol.yaml").fault_free()
    fdi = scenario_unit(patrol, seed=1)
    for seed in (1, 2, 3):
        log = fly(patrol, seed)
        flight = simulated(log, fdi)
        v = validity_alarms(flight, onset=None)
        assert len(v.channels) == 22 and v.alarms == (), [(a.kind, a.channel) for a in v.alarms]
        # nothing marked: the unit reads the log's channels unchanged
        assert all(
            np.array_equal(flight.signals[var], log[fdi.binding.mapping[var]]) for var in flight.signals
        )
    result = _scored(unit, None)
    assert result.detection is not None and result.detection.validity == ()
    assert summary(result)["validity"] == []


def test_a_validity_alarm_on_a_fault_free_flight_is_a_false_alarm(
    unit: tuple[Scenario, FdiUnit, Calibration],
) -> None:
    # a thermometer range that excludes the day's 288 K: every reading is out of range
    fdi = unit[1]
    v = fdi.declared.validity
    tight = replace(v, channels={**v.channels, "T_m": replace(v.channels["T_m"], range=(233.15, 287.0))})
    result = _scored(unit, None, replace(fdi, declared=replace(fdi.declared, validity=tight)))
    det = result.detection
    assert det is not None
    (alarm,) = det.validity
    assert alarm.kind == "validity:out_of_range" and alarm.channel == "T_m" and alarm.first_alarm == 0.0
    assert alarm.false_alarms == 1 and alarm.first_alarm_after_onset is None
    assert det.false_alarms == 1 + sum(d.false_alarms for d in det.residuals)
    verdict = result.verdict()
    assert not verdict["pass"] and "false alarm" in verdict["reason"]


def test_an_intermittent_dropout_marks_only_the_missing_samples(
    unit: tuple[Scenario, FdiUnit, Calibration],
) -> None:
    result = _scored(unit, FaultSpec(kind="sensor_dropout", target="n_m", start=ONSET, end=ONSET + 2.0))
    assert result.detection is not None and result.validity is not None and result.log is not None
    (alarm,) = result.detection.validity
    assert alarm.kind == "validity:dropout" and alarm.alarm_times == (alarm.first_alarm,)
    invalid = result.validity.channels["n_m"].invalid
    t = result.log.time
    assert invalid[(t > ONSET + 0.1) & (t < ONSET + 2.0)].all()
    assert not invalid[t < ONSET].any() and not invalid[t > ONSET + 2.05].any()


# ----------------------------------------------------------------------- bad configuration

SCENARIO = """name: checks
seed: 3
model: {model}
flight: {{duration: 25.0}}
fdi:
  bank: selected
  thresholds: {{calibration_flights: 2}}
"""


def _refused(tmp_path: Path, capsys: pytest.CaptureFixture[str], validity: str) -> str:
    params = ROOT / "aircraft" / "skywalker2013" / "parameters.yaml"
    text = (MODELS / "fixed_wing_uav.yaml").read_text()
    (tmp_path / "m.yaml").write_text(
        text.replace("file: ../../aircraft/skywalker2013/parameters.yaml", f"file: {params}")
    )
    binding = (MODELS / "fixed_wing_uav.binding.yaml").read_text()
    head, sep, _ = binding.partition("\nvalidity:\n")
    assert sep
    (tmp_path / "m.binding.yaml").write_text(head + "\n" + validity)
    shutil.copy(MODELS / "fixed_wing_uav.bank.json", tmp_path / "m.bank.json")
    (tmp_path / "s.yaml").write_text(SCENARIO.format(model=tmp_path / "m.yaml"))
    assert main(["run", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("testbed run: error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    assert "m.binding.yaml" in err
    return err


def test_a_validity_range_of_negative_width_is_refused(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    err = _refused(tmp_path, capsys, "validity:\n  channels:\n    n_m: {range: [500.0, -5.0]}\n")
    assert "validity" in err and "n_m" in err and "low < high" in err


def test_an_unknown_validity_channel_is_refused(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    err = _refused(tmp_path, capsys, "validity:\n  channels:\n    n_mm: {range: [-5.0, 500.0]}\n")
    assert "validity.channels.n_mm" in err and "did you mean 'n_m'" in err


def test_a_negative_rate_limit_is_refused(
    tmp_path: Path, no_setup: None, capsys: pytest.CaptureFixture[str]
) -> None:
    err = _refused(tmp_path, capsys, "validity:\n  channels:\n    n_m: {max_rate: -1.0}\n")
    assert "max_rate" in err and "n_m" in err
