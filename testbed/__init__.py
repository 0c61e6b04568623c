"""testbed: closed-loop truth flights, residual banks, detection scoring and campaigns.

The pipeline, one package per step::

    scenario (testbed.config) -> truth flight: faults, sensors (testbed.truth)
      -> flight: a time base and known signals by name (testbed.signals; a recorded log too)
      -> FDI unit: model, binding, residual bank (testbed.run.unit)
      -> calibrate -> detect -> isolate (testbed.run.calibrate, .detect, .isolate)
      -> scores -> report (testbed.run.pipeline, testbed.campaign)

The main entry points are importable from the package itself (loaded on first use)::

    Configuration  load_scenario, scenario_from_text, Scenario, load_campaign, Campaign,
                   load_binding, ModelBinding
    Truth model    TruthModel, TruthConfig, FlightLog, FaultSpec
    FDI unit       build_unit, scenario_unit, FdiUnit, Flight, calibrate_from, calibration_flight,
                   Calibration
    Runs           run_scenario, RunResult, score_flight, write_results
    On board       OnlineFdi, fly_online
    Campaigns      run_campaign, CampaignResult
    Errors         TestbedError, ScenarioError, CampaignError, SimulationError

A scenario from file to verdict in three lines::

    scenario = testbed.load_scenario("scenarios/prop_blade.yaml")
    result = testbed.run_scenario(scenario)
    result.verdict()["pass"]

``docs/tutorial.md`` goes from a model file to a residual plot, and runs the FDI unit inside
the flight loop.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

#: Public name -> the module that defines it.
_API: dict[str, str] = {
    **dict.fromkeys(
        (
            "load_scenario",
            "scenario_from_text",
            "Scenario",
            "load_campaign",
            "Campaign",
            "load_binding",
            "ModelBinding",
        ),
        "testbed.config",
    ),
    **dict.fromkeys(("TruthModel", "TruthConfig", "FlightLog", "FaultSpec"), "testbed.truth"),
    **dict.fromkeys(("build_unit", "scenario_unit", "FdiUnit"), "testbed.run.unit"),
    "Flight": "testbed.signals.flight",
    **dict.fromkeys(
        ("calibrate_from", "calibration_flight", "Calibration"), "testbed.run.calibrate.calibration"
    ),
    **dict.fromkeys(("run_scenario", "RunResult", "score_flight"), "testbed.run.pipeline"),
    "write_results": "testbed.run.results",
    **dict.fromkeys(("OnlineFdi", "fly_online"), "testbed.run.online"),
    **dict.fromkeys(("run_campaign", "CampaignResult"), "testbed.campaign.runner"),
    **dict.fromkeys(("TestbedError", "ScenarioError", "CampaignError", "SimulationError"), "testbed.errors"),
}

__all__ = ["__version__", *sorted(_API)]


def __getattr__(name: str) -> Any:
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'testbed' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_API))
