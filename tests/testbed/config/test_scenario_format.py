"""The scenario format: shipped files parse and match the schema; bad files fail clearly."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from testbed.config import Cusum, Persistence, load_scenario, scenario_from_text, scenario_schema
from testbed.errors import ScenarioError


def validate(doc: object, schema: dict) -> list[str]:
    """Every error of ``doc`` against ``schema``, by a real JSON Schema validator."""
    import jsonschema

    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    return [f"{list(e.absolute_path)}: {e.message}" for e in cls(schema).iter_errors(doc)]


ROOT = Path(__file__).resolve().parents[3]
SHIPPED = sorted((ROOT / "scenarios").glob("*.yaml"))

GOOD = """
name: t
seed: 3
flight: {duration: 30.0}
faults: [{kind: sensor_bias, target: I_mot_m, start: 20.0, magnitude: 1.0}]
fdi:
  bank: selected
  thresholds: {calibration_flights: 2, filter: {kind: cusum, drift: 1.0, h: 0.3}}
"""


def test_shipped_scenarios_parse_and_match_the_schema() -> None:
    names = {p.stem for p in SHIPPED}
    assert {
        "prop_blade",
        "cruise_nominal",
        "motor_winding",
        "current_bias",
        "pitot_bias",
        "elevator_stuck",
    } <= names
    schema = scenario_schema()
    for p in SHIPPED:
        s = load_scenario(p)
        assert s.name == p.stem
        assert validate(yaml.safe_load(p.read_text()), schema) == [], p


def test_prop_blade_is_the_papers_experiment() -> None:
    s = load_scenario(ROOT / "scenarios" / "prop_blade.yaml")
    assert s.truth.duration == 40.0
    (f,) = s.faults
    assert (f.kind, f.start) == ("propeller_damage", 31.5)
    assert s.fdi.parameter_error == pytest.approx(0.1)
    assert all(e.bias > 0 for spec in s.truth.sensors for _, e in spec.errors)  # non-zero-mean errors


def test_parsed_objects_are_frozen_and_typed() -> None:
    s = scenario_from_text(GOOD)
    assert isinstance(s.fdi.thresholds.filter, Cusum)
    assert s.fdi.thresholds.calibration_flights == 2
    with pytest.raises(AttributeError):
        s.seed = 4  # type: ignore[misc]
    assert scenario_from_text(
        GOOD.replace("cusum, drift: 1.0, h: 0.3", "persistence, k: 3, n: 5")
    ).fdi.thresholds.filter == Persistence(3, 5)


def test_calibration_key_ignores_faults_but_not_the_seed() -> None:
    a = scenario_from_text(GOOD)
    b = scenario_from_text(GOOD.replace("magnitude: 1.0", "magnitude: 2.0"))
    c = scenario_from_text(GOOD.replace("seed: 3", "seed: 4"))
    assert a.calibration_key("m") == b.calibration_key("m")
    assert a.calibration_key("m") != c.calibration_key("m")
    assert a.calibration_key("m") != a.calibration_key("other model")
    d = scenario_from_text(GOOD.replace("calibration_flights: 2,", "calibration_flights: 2, lowpass: 1.0,"))
    assert d.fdi.thresholds.lowpass == 1.0 and a.fdi.thresholds.lowpass == 0.0
    assert a.calibration_key("m") != d.calibration_key("m")  # filtered residuals, other thresholds


BAD = {
    "typo in a key": (
        GOOD.replace("duration:", "duraton:"),
        "flight.duraton: unknown key 'duraton' (did you mean 'duration'?)",
    ),
    "fault on an unknown sensor": (
        GOOD.replace("target: I_mot_m", "target: I_mot_x"),
        "unknown target 'I_mot_x'",
    ),
    "negative duration": (
        GOOD.replace("duration: 30.0", "duration: -5.0"),
        "flight.duration: must be within (0, 7200], got -5",
    ),
    "onset after the end": (GOOD.replace("start: 20.0", "start: 45.0"), "after the end of the flight"),
    "missing model file": (GOOD + "model: ../nowhere/model.yaml\n", "model: model file not found"),
    "malformed YAML": ("name: t\nflight: {duration: 30\n", "malformed YAML"),
    "onset inside the tare window": (
        GOOD.replace("start: 20.0", "start: 10.0"),
        "inside the FDI settling and tare",
    ),
    "wrong type": (GOOD.replace("calibration_flights: 2", "calibration_flights: two"), "expected an integer"),
    "out of range": (
        GOOD.replace("bank: selected", "parameter_error: 1.5"),
        "fdi.parameter_error: must be within [0, 1), got 1.5",
    ),
    "unknown filter": (GOOD.replace("kind: cusum", "kind: cusun"), "did you mean 'cusum'?"),
    "negative low-pass": (
        GOOD.replace("calibration_flights: 2,", "calibration_flights: 2, lowpass: -1.0,"),
        "fdi.thresholds.lowpass: must be within [0, 60], got -1",
    ),
    "binding to a missing channel": (
        GOOD + "  binding: {n_m: n_pp}\n",
        "which the flight log does not have (did you mean 'n_p'?)",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_scenarios_name_file_line_and_key(case: str, tmp_path: Path) -> None:
    text, message = BAD[case]
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(ScenarioError) as exc:
        load_scenario(p)
    msg = str(exc.value)
    assert msg.startswith(f"{p}:"), msg
    assert message in msg, msg


@pytest.mark.parametrize(
    "case",
    [
        "typo in a key",
        "fault on an unknown sensor",
        "negative duration",
        "onset after the end",
        "missing model file",
        "malformed YAML",
    ],
)
def test_bad_scenarios_exit_2_without_traceback(case: str, tmp_path: Path) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text(BAD[case][0])
    out = subprocess.run(
        [sys.executable, "-m", "testbed.cli", "run", str(p), "--out", str(tmp_path / "results")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr
    assert BAD[case][1] in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1, out.stderr  # one clear line


def test_missing_scenario_file_exits_2(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "testbed.cli", "run", str(tmp_path / "none.yaml")],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2 and "file not found" in out.stderr and "Traceback" not in out.stderr


def test_schema_rejects_what_the_parser_rejects() -> None:
    schema = scenario_schema()
    doc = yaml.safe_load(GOOD)
    assert validate(doc, schema) == []
    doc["flight"]["duraton"] = 3
    assert any("duraton" in e for e in validate(doc, schema))
