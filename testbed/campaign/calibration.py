"""One calibration per FDI unit, from dispersed fault-free flights of that unit.

Each unit's ``calibration_flights`` are fault-free flights drawn like the runs (wind,
turbulence, sensor scales) and evaluated with the unit's FDI parameters, so its thresholds
cover the nuisance spread its runs will see, for its own model error (as a deployed FDI
system is calibrated on its own fault-free data). The campaign only decides where the
flights fly: each flight is a task (:func:`calibration_flight`) running the pipeline's own
:func:`testbed.run.calibration.calibration_flight`; the main process pools a unit's flights
with the pipeline's own rule, :func:`testbed.run.calibration.calibrate_from`, so the result
does not depend on which worker flew what, and a unit calibrated here has exactly the
thresholds a single run would compute from the same flights. The numerical fault
sensitivity used by isolation comes from the pipeline's one entry point,
:func:`testbed.run.sensitivity.emulate`, on the unit's first flight that completed
(:func:`sensitivity_task`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from testbed.config.campaign import Campaign, FdiUnit
from testbed.run import calibration as pipeline
from testbed.run.calibration import Calibration, CalibrationFlight, calibrate_from, fly
from testbed.run.sensitivity import emulate

from .setup import worker_setup


def calibration_flight(campaign: Campaign, unit: int, index: int) -> CalibrationFlight:
    """Fly calibration flight ``index`` of FDI unit ``unit`` and evaluate its bank (a worker task)."""
    draw = campaign.calibration_draw(unit, index)
    scenario = campaign.scenario(draw)
    fdi = worker_setup(campaign).fdi_for(scenario, draw.parameter_seed)
    flight, _ = pipeline.calibration_flight(scenario, fdi, draw.flight_seed, index=index, unit=unit)
    return flight


def pooled_calibration(campaign: Campaign, flights: Sequence[CalibrationFlight], *, key: str) -> Calibration:
    """Thresholds of one unit from its flights (:func:`~testbed.run.calibration.calibrate_from`)."""
    return calibrate_from(flights, campaign.base.fdi.thresholds, key=key)


def sensitivity_task(
    campaign: Campaign, unit: int, index: int, calibration: Calibration
) -> dict[str, dict[str, float]]:
    """Emulated fault responses on calibration flight ``index`` of ``unit`` (a worker task)."""
    draw = campaign.calibration_draw(unit, index)
    scenario = campaign.scenario(draw)
    fdi = worker_setup(campaign).fdi_for(scenario, draw.parameter_seed)
    log = fly(scenario, draw.flight_seed)
    return emulate(fdi, log, calibration, scenario.fdi.thresholds)


def with_sensitivity(cal: Calibration, sensitivity: dict[str, dict[str, float]]) -> Calibration:
    return replace(cal, sensitivity=sensitivity)


def calibration_record(
    cal: Calibration, flights: Sequence[CalibrationFlight], unit: FdiUnit
) -> dict[str, Any]:
    """One unit's entry of ``calibration.json``: the pipeline's calibration format plus the
    unit's parameter draw and its failed flights."""
    d = cal.to_json()
    d["unit"] = {
        "index": unit.index,
        "parameter_seed": unit.parameter_seed,
        "parameter_error": unit.parameter_error,
    }
    d["campaign_flights"] = {
        "planned": len(flights),
        "completed": sum(f.failure is None for f in flights),
        "failed": [
            {"index": f.index, "seed": f.flight_seed, "reason": f.failure} for f in flights if f.failure
        ],
    }
    return d
