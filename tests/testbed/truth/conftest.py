"""Shared truth flights (session scope: each is flown once per test run)."""

from __future__ import annotations

from dataclasses import replace

import pytest
from truth_flights import CRUISE_TURNS, DAMAGE, DAMAGE_ONSET, fly, segment_config

from fdi.yamlio import load_yaml
from testbed.config import truth_scenario
from testbed.errors import ScenarioError
from testbed.truth import (
    Command,
    FaultSpec,
    FlightLog,
    Mission,
    TruthConfig,
    Turbulence,
)
from testbed.truth.parameters import AircraftParameters, load_parameters


@pytest.fixture(scope="session")
def params() -> AircraftParameters:
    return load_parameters()


@pytest.fixture(scope="session")
def cruise_config() -> TruthConfig:
    """The demo scenario: 300 s, turns, altitude steps, moderate turbulence."""
    doc = load_yaml(CRUISE_TURNS, error=ScenarioError)
    return truth_scenario(doc).truth


@pytest.fixture(scope="session")
def nominal_log(cruise_config: TruthConfig) -> FlightLog:
    return fly(cruise_config, seed=1)


@pytest.fixture(scope="session")
def calm_log(cruise_config: TruthConfig) -> FlightLog:
    """The same 300 s mission in still air."""
    return fly(replace(cruise_config, turbulence=Turbulence("none")), seed=1)


@pytest.fixture(scope="session")
def healthy_segment() -> FlightLog:
    return fly(segment_config(), seed=5)


@pytest.fixture(scope="session")
def damaged_segment() -> FlightLog:
    fault = FaultSpec(kind="propeller_damage", target="propeller", start=DAMAGE_ONSET, magnitude=DAMAGE)
    return fly(segment_config(faults=(fault,)), seed=5)


@pytest.fixture(scope="session")
def equation_log() -> FlightLog:
    """Fault-free 60 s in light turbulence with manoeuvres, logged at the frame rate."""
    mission = Mission(
        commands=(
            Command(5.0, altitude=110.0),
            Command(20.0, heading=1.2, airspeed=17.0),
            Command(40.0, altitude=100.0),
        )
    )
    cfg = TruthConfig(duration=60.0, log_rate=200.0, turbulence=Turbulence("light"), mission=mission)
    return fly(cfg, seed=11)
