"""One calibration per FDI unit, from dispersed fault-free flights of that unit.

Each unit's ``calibration_flights`` are fault-free flights drawn like the runs (wind,
turbulence, sensor scales) and evaluated with the unit's FDI parameters, so its thresholds
cover the nuisance spread its runs will see, for its own model error (as a deployed FDI
system is calibrated on its own fault-free data). Each flight is a task
(:func:`calibration_flight`) returning its conditioned residuals; the main process pools a
unit's flights in flight order and applies the pipeline's own threshold rule
(:func:`testbed.run.calibration.thresholds`, drift screening with
:func:`~testbed.run.calibration.drift_ratio`), so the result does not depend on which worker
flew what. A calibration flight that diverges is left out and reported. The numerical fault
sensitivity used by isolation (:func:`testbed.run.sensitivity.emulate`) is then computed on
the unit's first flight that completed (:func:`sensitivity_task`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from testbed.errors import SimulationError
from testbed.run.calibration import Calibration, drift_ratio, fly, thresholds
from testbed.run.detection import exceedance_ratio, filtered_alarm, rising_edges
from testbed.run.sensitivity import emulate

from .config import Campaign, FdiUnit
from .setup import worker_setup

#: Below this share of completed calibration flights the campaign stops.
MIN_COMPLETED_SHARE = 0.5


@dataclass(frozen=True)
class CalibrationFlight:
    """A fault-free calibration flight's conditioned residuals (or why it failed)."""

    unit: int
    index: int
    flight_seed: int
    time: np.ndarray | None
    residuals: dict[str, np.ndarray] | None
    failure: str | None = None


def calibration_flight(campaign: Campaign, unit: int, index: int) -> CalibrationFlight:
    """Fly calibration flight ``index`` of FDI unit ``unit`` and evaluate its bank (a worker task)."""
    draw = campaign.calibration_draw(unit, index)
    scenario = campaign.scenario(draw)
    setup = worker_setup(campaign)
    fdi = setup.fdi_for(scenario, draw.parameter_seed)
    log = fly(scenario, draw.flight_seed)
    if log.diverged:
        return CalibrationFlight(unit, index, draw.flight_seed, None, None, f"flight {log.divergence}")
    residuals = fdi.conditioned(fdi.evaluate(log), log.time, scenario.fdi.thresholds)
    return CalibrationFlight(unit, index, draw.flight_seed, np.asarray(log.time), residuals)


def pooled_calibration(campaign: Campaign, flights: Sequence[CalibrationFlight], *, key: str) -> Calibration:
    """Thresholds of one unit from its completed flights (in flight order), as
    :func:`testbed.run.calibration.calibrate` computes them for one scenario.

    Raises
    ------
    SimulationError
        When fewer than half of the calibration flights completed.
    """
    t0 = time.perf_counter()
    policy = campaign.base.fdi.thresholds
    done = sorted((f for f in flights if f.failure is None), key=lambda f: f.index)
    if len(done) < max(1, MIN_COMPLETED_SHARE * len(flights)):
        reasons = "; ".join(f"{f.index}: {f.failure}" for f in flights if f.failure)
        raise SimulationError(
            f"only {len(done)} of {len(flights)} calibration flights completed ({reasons}): the dispersions "
            "make the fault-free scenario unflyable"
        )
    assert done[0].residuals is not None
    names = list(done[0].residuals)
    pooled: dict[str, list[np.ndarray]] = {n: [] for n in names}
    after: dict[str, list[np.ndarray]] = {n: [] for n in names}
    tare = None
    for f in done:
        assert f.time is not None and f.residuals is not None
        live = f.time >= policy.live_from
        settled = f.time >= policy.settling
        tare = f.time[settled] < policy.live_from
        for n in names:
            pooled[n].append(f.residuals[n][live])
            after[n].append(f.residuals[n][settled])
    assert tare is not None
    drift = {n: drift_ratio(after[n], tare) for n in names}
    level, table = thresholds({n: np.concatenate(v) for n, v in pooled.items()}, policy, drift)
    in_sample = dict.fromkeys(names, 0)
    for f in done:
        assert f.time is not None and f.residuals is not None
        for n in names:
            c = table[n]
            u = exceedance_ratio(f.residuals[n], c.mean, c.std, c.threshold)
            alarm, _ = filtered_alarm(u, f.time, policy.filter, policy.live_from)
            in_sample[n] += len(rising_edges(alarm))
    return Calibration(
        key=key,
        level=level,
        seeds=tuple(f.flight_seed for f in done),
        residuals=table,
        in_sample_alarms=in_sample,
        seconds=round(time.perf_counter() - t0, 3),
    )


def sensitivity_task(
    campaign: Campaign, unit: int, index: int, calibration: Calibration
) -> dict[str, dict[str, float]]:
    """Emulated fault responses on calibration flight ``index`` of ``unit`` (a worker task)."""
    draw = campaign.calibration_draw(unit, index)
    scenario = campaign.scenario(draw)
    fdi = worker_setup(campaign).fdi_for(scenario, draw.parameter_seed)
    log = fly(scenario, draw.flight_seed)
    return emulate(fdi, log, calibration, settling=scenario.fdi.thresholds.settling)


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
