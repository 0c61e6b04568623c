"""flight / sensors / faults sections: validated, errors located at file:line: key.path."""

from __future__ import annotations

import math
import textwrap

import pytest

from fdi.yamlio import parse_yaml
from testbed.config import truth_scenario
from testbed.errors import ScenarioError
from testbed.truth import TruthConfig
from testbed.truth.config import Command, InitialState

VALID = """\
name: demo
seed: 3
flight:
  duration: 120
  dt: 0.005
  log_rate: 100
  warmup: 10
  initial: {altitude: 150, airspeed: 16, heading: 0.5}
  wind: {north: 2.0, east: -1.0}
  turbulence: {level: light, wind_speed_20ft: 5.0}
  mission:
    commands:
      - {time: 10, altitude: 160}
      - {time: 40, heading: 1.0, airspeed: 17}
    waypoints:
      - {north: 500, east: 0}
      - {north: 500, east: 500, altitude: 140}
    waypoint_start: 60
    acceptance_radius: 40
  limits: {airspeed_min: 7}
sensors:
  gps: {rate: 10, noise: {north: 0.5, east: 0.5}, bias_tau: 900}
  accelerometer: {noise: 0.05}
faults:
  - {kind: propeller_damage, start: 31.5, magnitude: 0.3}
  - kind: sensor_bias
    target: a_m_x
    start: 20
    magnitude: 0.4
    profile: {shape: ramp, duration: 5}
  - {kind: sensor_dropout, target: gps, start: 50, profile: {shape: intermittent, period: 4, duty: 0.25}, end: 80}
"""


def doc(text: str):
    return parse_yaml(textwrap.dedent(text), "scenario.yaml", error=ScenarioError)


def parse_truth_config(d) -> TruthConfig:
    """The truth sections of a scenario document."""
    return truth_scenario(d).truth


def test_valid_sections_build_a_frozen_config() -> None:
    cfg = parse_truth_config(doc(VALID))
    assert isinstance(cfg, TruthConfig)
    assert cfg.duration == 120 and cfg.warmup == 10 and cfg.frames_per_sample == 2
    assert cfg.initial == InitialState(altitude=150, airspeed=16, heading=0.5)
    assert cfg.turbulence.resolved == (5.0, 3)
    assert cfg.mission.commands[1] == Command(time=40, heading=1.0, airspeed=17)
    assert len(cfg.mission.waypoints) == 2 and cfg.mission.waypoints[1].altitude == 140
    gps = cfg.sensor("gps")
    assert gps.rate == 10 and gps.error("north").noise == 0.5 and gps.error("down").noise == 0.4
    assert gps.error("north").bias_tau == 900
    assert cfg.sensor("accelerometer").error("a_m_y").noise == 0.05
    assert [f.kind for f in cfg.faults] == ["propeller_damage", "sensor_bias", "sensor_dropout"]
    assert cfg.faults[0].target == "propeller"
    assert cfg.faults[1].profile.duration == 5
    assert cfg.faults[2].end == 80
    with pytest.raises(AttributeError):
        cfg.duration = 5  # type: ignore[misc]


def test_empty_sections_give_the_defaults() -> None:
    cfg = parse_truth_config(doc("flight: {}\n"))
    assert cfg == TruthConfig()
    assert math.isclose(cfg.dt, 0.005)


def _error(text: str) -> str:
    with pytest.raises(ScenarioError) as exc:
        parse_truth_config(doc(text))
    return str(exc.value)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "flight:\n  duration: -5\n",
            r"scenario.yaml:2: flight.duration: must be within \(0, 7200\], got -5",
        ),
        (
            "flight:\n  duraton: 50\n",
            r"scenario.yaml:2: flight.duraton: unknown key 'duraton' \(did you mean 'duration'\?\)",
        ),
        (
            "flight:\n  duration: 40\nfaults:\n  - {kind: propeller_damage, start: 45, magnitude: 0.3}\n",
            r"scenario.yaml:4: faults\[0\].start: onset 45 s is after the end of the flight \(40 s\)",
        ),
        (
            "sensors:\n  gyro: {rate: 50}\n",
            r"scenario.yaml:2: sensors.gyro: unknown key 'gyro' \(did you mean 'gyroscope'\?\)",
        ),
        (
            "faults:\n  - {kind: propeler_damage, start: 5, magnitude: 0.3}\n",
            r"scenario.yaml:2: faults\[0\].kind: unknown fault kind 'propeler_damage' \(did you mean 'propeller_damage'\?\)",
        ),
        (
            "faults:\n  - {kind: sensor_bias, target: a_m_q, start: 5, magnitude: 1}\n",
            r"scenario.yaml:2: faults\[0\].target: unknown target 'a_m_q'",
        ),
        (
            "faults:\n  - {kind: surface_loss, start: 5, magnitude: 0.5}\n",
            r"scenario.yaml:2: faults\[0\]: fault 'surface_loss' needs a target",
        ),
        (
            "faults:\n  - {kind: propeller_damage, start: 5, magnitude: 1.5}\n",
            r"scenario.yaml:2: faults\[0\].magnitude: .*magnitude must be <= 0.99",
        ),
        (
            "faults:\n  - {kind: propeller_damage, start: 5}\n",
            r"scenario.yaml:2: faults\[0\]: fault 'propeller_damage' needs a magnitude",
        ),
        (
            "faults:\n  - {kind: motor_resistance, start: 5, magnitude: 0.5, profile: ramp}\n",
            r"scenario.yaml:2: faults\[0\].profile: a ramp profile needs a duration",
        ),
        (
            "faults:\n  - {kind: motor_resistance, start: 5, magnitude: 0.5, profile: {shape: intermittent, period: 2}}\n",
            r"scenario.yaml:2: faults\[0\].profile: an intermittent profile needs a duty",
        ),
        (
            "faults:\n  - {kind: surface_stuck, target: rudder, start: 5, profile: {shape: ramp, duration: 2}}\n",
            r"faults\[0\].profile: fault 'surface_stuck' does not support a 'ramp' profile",
        ),
        (
            "faults:\n  - {kind: sensor_bias, target: P_bar, start: 20, end: 10, magnitude: 5}\n",
            r"scenario.yaml:2: faults\[0\].end: must be after start",
        ),
        (
            "flight:\n  turbulence: moderat\n",
            r"scenario.yaml:2: flight.turbulence: unknown value 'moderat' \(did you mean 'moderate'\?\)",
        ),
        (
            "flight:\n  log_rate: 70\n",
            r"scenario.yaml:2: flight.log_rate: the log rate must divide the frame rate",
        ),
        (
            "sensors:\n  gps:\n    rate: 500\n",
            r"scenario.yaml:3: sensors.gps.rate: 500 Hz exceeds the log rate",
        ),
        (
            "sensors:\n  gps:\n    noise: {nroth: 1}\n",
            r"scenario.yaml:3: sensors.gps.noise.nroth: unknown key 'nroth' \(did you mean 'north'\?\)",
        ),
        ("sensors:\n  barometer:\n    bias: -3\n", r"scenario.yaml:3: sensors.barometer.bias: must be >= 0"),
        (
            "flight:\n  mission:\n    commands:\n      - {time: 30, altitude: 120}\n      - {time: 10, altitude: 100}\n",
            r"scenario.yaml:5: flight.mission.commands\[1\].time: commands must be in time order",
        ),
        (
            "flight:\n  duration: 50\n  mission:\n    commands:\n      - {time: 60, altitude: 120}\n",
            r"scenario.yaml:5: flight.mission.commands\[0\].time: 60 s is after the end of the flight",
        ),
        (
            "flight:\n  mission:\n    commands:\n      - {time: 10}\n",
            r"scenario.yaml:4: flight.mission.commands\[0\]: a mission command needs",
        ),
        (
            "flight:\n  initial: {altitude: -10}\n",
            r"scenario.yaml:2: flight.initial.altitude: must be within \(0, 11000\]",
        ),
        (
            "flight:\n  initial: {altitude: 50000}\n",
            r"scenario.yaml:2: flight.initial.altitude: must be within \(0, 11000\], got 50000",
        ),
        ("flight:\n  wind: {north: 20}\n", r"scenario.yaml:2: flight.wind: mean wind above 12 m/s"),
        (
            "flight:\n  raise_on_divergence: yes please\n",
            r"scenario.yaml:2: flight.raise_on_divergence: expected true or false",
        ),
        ("faults: {kind: sensor_bias}\n", r"scenario.yaml:1: faults: expected a list"),
    ],
)
def test_bad_sections_are_located(text: str, expected: str) -> None:
    import re

    msg = _error(text)
    assert re.search(expected, msg), msg


def test_python_construction_is_validated_too() -> None:
    from testbed.truth import FaultSpec

    with pytest.raises(ScenarioError, match=r"TruthConfig.duration: must be within \(0, 7200\]"):
        TruthConfig(duration=0)
    with pytest.raises(ScenarioError, match="after the end of the flight"):
        TruthConfig(duration=10, faults=(FaultSpec("propeller_damage", "propeller", 20.0, 0.2),))
    with pytest.raises(ScenarioError, match="unknown fault kind 'prop'"):
        FaultSpec("prop", "propeller", 1.0, 0.2)
