"""One replay: a recorded flight through the pipeline's own scoring path.

    LoggedFlight --score_flight (the unit with its identified parameters, the calibration,
                  the binding's replay policy)--> RunResult

The scoring is :func:`testbed.run.pipeline.score_flight`, the one path of simulated and
recorded flights: validity alarms, the per-sample bands or the sequential tests, isolation
with the first responders and their direction, isolation by fault estimation. Only residuals
the flight can evaluate take part: a residual that reads a variable the flight does not log,
or a channel the validity monitor reports as failed, is left out (and says why). Every alarm
names its residual, the equations it checks and the log columns it reads.
"""

from __future__ import annotations

import time
from typing import Any

from testbed.config import ThresholdPolicy
from testbed.errors import ScenarioError
from testbed.run.calibrate.calibration import Calibration
from testbed.run.isolate.isolation import hypotheses
from testbed.run.pipeline import score_flight
from testbed.run.results import RunResult
from testbed.run.unit import FdiUnit

from .calibrate import replay_policy
from .flight import LoggedFlight


def check_length(flight: LoggedFlight, policy: ThresholdPolicy) -> None:
    """Refuse a flight on which detection would evaluate nothing (:func:`replay_flight`)."""
    end = float(flight.time[-1]) if len(flight.time) else 0.0
    start = policy.live_from
    why = (
        f"detection starts at {start:g} s (settling {policy.settling:g} s, then a {policy.baseline:g} s tare)"
    )
    if end <= start:
        raise ScenarioError(
            f"{flight.name}: the log lasts {end:.1f} s, but {why}: nothing would be evaluated; "
            "give a longer log"
        )
    if flight.onset is not None and flight.onset < start:
        raise ScenarioError(
            f"{flight.name}: the labelled failure starts at {flight.onset:.2f} s, before {why}: "
            "it cannot be scored"
        )


def replay_flight(
    unit: FdiUnit,
    flight: LoggedFlight,
    cal: Calibration,
    *,
    label: str | None = None,
    structure: dict[str, Any] | None = None,
) -> RunResult:
    """Score one recorded flight with a calibrated unit (module docstring); ``label`` is the
    failure type the dataset names, ``structure`` what the flight's channels can show.

    Raises
    ------
    ScenarioError
        When the log ends before detection starts (nothing would be evaluated: a replay that
        saw nothing must not pass), or its labelled onset falls before that.
    """
    check_length(flight, replay_policy(unit))
    t0 = time.perf_counter()
    tuned = unit.with_parameters(cal.parameters)
    result = RunResult(
        name=flight.name,
        fdi=tuned,
        calibration=cal,
        policy=replay_policy(unit),
        flight=flight,
        hypotheses=hypotheses(unit.model, unit.declared),
        label=label,
        structure=structure,
    )
    score_flight(result)
    result.timings = {"scoring": time.perf_counter() - t0}
    return result


__all__ = ["replay_flight"]
