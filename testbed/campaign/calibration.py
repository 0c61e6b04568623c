"""One calibration per FDI unit, from dispersed fault-free flights of that unit.

Each unit's ``calibration_flights`` are fault-free flights drawn like the runs (wind,
turbulence, sensor scales) and evaluated with the unit's FDI parameters, so its thresholds
cover the nuisance spread its runs will see, for its own model error (as a deployed FDI
system is calibrated on its own fault-free data). The campaign only decides where the
flights fly: each flight is a task (:func:`calibration_flight`) running the pipeline's own
:func:`testbed.run.calibrate.calibration.calibration_flight`; the main process pools a unit's flights
with the pipeline's own rule, :func:`testbed.run.calibrate.calibration.calibrate_from`, so the result
does not depend on which worker flew what, and a unit calibrated here has exactly the
thresholds a single run would compute from the same flights. The numerical fault
sensitivity used by isolation comes from the pipeline's one entry point,
:func:`testbed.run.calibrate.sensitivity.emulate`, on the unit's first flight that completed
(:func:`sensitivity_task`).

With ``fdi.identify`` a unit's first ``fit_flights`` calibration flights identify its
parameters (:func:`identify_task`, the pipeline's :func:`testbed.run.calibrate.identification.identify_unit`)
and the rest, evaluated with the identified parameters, set its thresholds, as in a single run.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from testbed.config.campaign import Campaign, UnitDraw
from testbed.errors import SimulationError
from testbed.run.calibrate import calibration as pipeline
from testbed.run.calibrate.calibration import Calibration, CalibrationFlight, calibrate_from
from testbed.run.calibrate.identification import identify_unit, scenario_spec
from testbed.run.calibrate.observers import ObserverCalibration, design_observers
from testbed.run.calibrate.sensitivity import emulate
from testbed.run.flights import fly_flight
from testbed.run.isolate.estimation import estimation_for_unit
from testbed.run.unit import FdiUnit

from .setup import worker_setup


def unit_setup(
    campaign: Campaign,
    unit: int,
    parameters: dict[str, float] | None = None,
    observers: ObserverCalibration | None = None,
) -> FdiUnit:
    """FDI unit ``unit`` in this worker, with its identified ``parameters`` and its designed
    ``observers`` when given."""
    draw = campaign.calibration_draw(unit, 0)
    fdi = worker_setup(campaign).fdi_for(campaign.scenario(draw), draw.parameter_seed)
    fdi = fdi.with_parameters(parameters or {})
    return fdi.with_observers(observers.gains) if observers is not None else fdi


def observer_task(
    campaign: Campaign, unit: int, parameters: dict[str, float] | None = None
) -> ObserverCalibration | dict[str, str]:
    """Design the observer gains of FDI unit ``unit`` on its calibration flight 0 (a worker
    task; the flight a single run designs on: the first fit flight, else the first threshold
    flight), with its identified ``parameters``; ``{"failure": reason}`` when it diverged."""
    policy = campaign.base.fdi.observer
    assert policy is not None
    draw = campaign.calibration_draw(unit, 0)
    fdi = unit_setup(campaign, unit, parameters)
    flight = fly_flight(campaign.scenario(draw).fault_free(), fdi, draw.flight_seed)
    if flight.diverged:
        return {"failure": f"observer design flight (seed {draw.flight_seed}): {flight.log.divergence}"}
    return design_observers(fdi, flight, policy)


def identify_task(campaign: Campaign, unit: int) -> dict[str, Any]:
    """Identify FDI unit ``unit`` on its first ``fit_flights`` calibration flights (a worker
    task): ``{"parameters": {...}, "report": {...}}``, or ``{"failure": reason}``."""
    ident = campaign.base.fdi.identify
    assert ident is not None
    first = campaign.calibration_draw(unit, 0)
    scenario = campaign.scenario(first)
    fdi = worker_setup(campaign).fdi_for(scenario, first.parameter_seed)
    flights = []
    for j in range(ident.fit_flights):
        draw = campaign.calibration_draw(unit, j)
        flight = fly_flight(campaign.scenario(draw).fault_free(), fdi, draw.flight_seed)
        if flight.diverged:
            return {
                "failure": f"identification flight {j} (seed {draw.flight_seed}): {flight.log.divergence}"
            }
        flights.append(flight)
    spec = scenario_spec(fdi, scenario, ident)
    identified, out = identify_unit(fdi, flights, spec, scenario.fdi.thresholds)
    return {"parameters": dict(identified.parameters), "report": out}


def threshold_flights(campaign: Campaign) -> range:
    """Indices of the calibration flights that set the thresholds (after the fit flights)."""
    ident = campaign.base.fdi.identify
    return range(ident.fit_flights if ident is not None else 0, campaign.calibration_flights)


def calibration_flight(
    campaign: Campaign,
    unit: int,
    index: int,
    parameters: dict[str, float] | None = None,
    observers: ObserverCalibration | None = None,
) -> CalibrationFlight:
    """Fly calibration flight ``index`` of FDI unit ``unit`` and evaluate its bank (a worker task)."""
    draw = campaign.calibration_draw(unit, index)
    scenario = campaign.scenario(draw)
    fdi = unit_setup(campaign, unit, parameters, observers)
    flight, _ = pipeline.calibration_flight(scenario, fdi, draw.flight_seed, index=index, unit_index=unit)
    return flight


def pooled_calibration(
    campaign: Campaign,
    flights: Sequence[CalibrationFlight],
    *,
    key: str,
    unit: int = 0,
    identification: dict[str, Any] | None = None,
    observers: ObserverCalibration | None = None,
) -> Calibration:
    """Thresholds of one unit from its flights (:func:`~testbed.run.calibrate.calibration.calibrate_from`)."""
    params = dict((identification or {}).get("parameters", {}))
    fdi = unit_setup(campaign, unit, params, observers) if campaign.base.fdi.thresholds.sequential else None
    cal = calibrate_from(flights, campaign.base.fdi.thresholds, key=key, unit=fdi)
    if identification:
        cal = replace(cal, parameters=params, identification=identification.get("report"))
    return replace(cal, observers=observers)


def identification_failure(unit: int, result: dict[str, Any]) -> SimulationError:
    return SimulationError(f"FDI unit {unit}: {result['failure']}")


def sensitivity_task(campaign: Campaign, unit: int, index: int, calibration: Calibration) -> dict[str, Any]:
    """Emulated fault responses and the fault-estimation block (noise levels, margin level)
    on calibration flight ``index`` of ``unit`` (a worker task), as a single run makes them."""
    draw = campaign.calibration_draw(unit, index)
    scenario = campaign.scenario(draw)
    fdi = unit_setup(campaign, unit, calibration.parameters, calibration.observers)
    flight = fly_flight(scenario, fdi, draw.flight_seed)
    sens = emulate(fdi, flight, calibration, scenario.fdi.thresholds)
    est = estimation_for_unit(scenario, fdi, flight, replace(calibration, sensitivity=sens), draw.flight_seed)
    return {"sensitivity": sens, "estimation": est}


def with_sensitivity(cal: Calibration, task: dict[str, Any]) -> Calibration:
    """The unit's calibration with what :func:`sensitivity_task` computed."""
    return replace(cal, sensitivity=task["sensitivity"], estimation=task["estimation"])


def calibration_record(
    cal: Calibration, flights: Sequence[CalibrationFlight], unit: UnitDraw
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
