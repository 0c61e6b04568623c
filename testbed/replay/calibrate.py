"""Calibration of a replay from fault-free logs: the pipeline's own orchestrator on recorded flights.

:func:`calibrate_replay` runs :func:`testbed.run.pipeline.calibrate_unit`, the one calibration
of runs, campaigns and replays, on the fault-free segments of recorded flights:

1. **Identification**: the parameters the binding gives a prior standard deviation
   (``logs.identify``; the model's parameter file holds the prior means) are estimated on the
   segments (:func:`testbed.run.calibrate.identification.identify_unit`). A residual enters
   the fit on the segments whose flights log what it reads; when none of the residuals the
   binding fits can run on any segment (they read a channel these logs do not hold), the
   parameters keep their prior values, with a warning.
2. **Thresholds** under the binding's replay policy (``logs.thresholds``: per-sample bands or
   the sequential, rate-set tests), each residual from the segments it can run on; a
   residual needs data from :data:`MIN_LOGS` logs. ``only`` names the residuals the replayed
   flight can run: the false-alarm budget is split over those.
3. **Fault sensitivity and estimation**: the binding's reference faults emulated on the first
   segment (the first responders and their direction, for isolation), and the estimation
   block (noise levels, margin level) with ``logs.model_error`` as the model error. No truth
   model flies reference faults for a recorded aircraft.

A segment is a flight without a fault label, or the part of a labelled flight before its
onset minus :data:`ONSET_GUARD` seconds (the label is published by its own topic and may lag
the failure). The result is cached in the cache folder's ``calibrations/`` (checksummed, as a run's),
keyed by everything it depends on: the unit (model structure, bank, binding, priors), the
code, the policy, the residuals calibrated and the bytes and segments of every log.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Sequence
from dataclasses import asdict

from fdi.errors import AnalysisError
from testbed.config import ThresholdPolicy
from testbed.errors import ScenarioError, SimulationError
from testbed.run.cache import cache_dir, code_version
from testbed.run.calibrate.calibration import Calibration, EstimationCalibration
from testbed.run.calibrate.identification import IdentifySpec, fitted_residuals, log_spec
from testbed.run.isolate.estimation import calibrate_estimation
from testbed.run.isolate.isolation import hypotheses
from testbed.run.pipeline import cached, calibrate_unit
from testbed.run.unit import FdiUnit
from testbed.signals.flight import Flight

from .flight import LoggedFlight, log_map

#: Seconds before a labelled onset that calibration leaves out.
ONSET_GUARD = 1.0
#: Fewest calibration logs a residual's threshold may rest on.
MIN_LOGS = 2

Progress = Callable[[str], None]


def replay_policy(unit: FdiUnit) -> ThresholdPolicy:
    """The threshold policy of a unit's replays: its binding's ``logs.thresholds``."""
    return log_map(unit.declared).thresholds


def fault_free(flight: Flight) -> Flight:
    """The fault-free part of a flight (module docstring)."""
    if flight.onset is None:
        return flight
    return flight.segment(max(0.0, flight.onset - ONSET_GUARD))


def _file_digest(flight: Flight) -> str:
    h = hashlib.sha256()
    for path, fmt in getattr(flight, "files", ()):
        h.update(fmt.encode())
        with open(path, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 20), b""):
                h.update(chunk)
    return h.hexdigest()[:16]


def calibration_key(
    unit: FdiUnit,
    segments: Sequence[Flight],
    policy: ThresholdPolicy,
    identify: bool,
    only: Sequence[str] | None = None,
) -> str:
    """Hash of everything a replay calibration depends on."""
    payload = [
        unit.digest(),
        code_version(),
        json.dumps(asdict(policy), sort_keys=True, default=str),
        identify,
        sorted(only) if only is not None else None,
        [(_file_digest(f), round(float(f.time[-1]), 6) if len(f.time) else 0.0) for f in segments],
    ]
    return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:20]


def _fittable(unit: FdiUnit, spec: IdentifySpec, segments: Sequence[Flight]) -> bool:
    """Can any residual the identification fits run on at least one segment?"""
    chosen = fitted_residuals(unit, spec)
    names = unit.names if chosen is None else chosen
    runnable = {n for f in segments for n, why in unit.evaluable(f).items() if not why}
    return any(n in runnable for n in names)


def calibrate_replay(
    unit: FdiUnit,
    flights: Sequence[LoggedFlight],
    *,
    cache: bool = True,
    identify: bool = True,
    only: Sequence[str] | None = None,
    progress: Progress | None = None,
) -> Calibration:
    """Identify ``unit`` on the fault-free parts of ``flights`` and calibrate it (module
    docstring); cached, unless ``cache`` is false, in the cache folder's ``calibrations/``
    (:func:`testbed.run.cache.cache_dir`). The unit the calibration belongs to is
    ``unit.with_parameters(calibration.parameters)``.

    Raises
    ------
    ScenarioError
        No flight, no fault-free time after the settling window, nothing to identify on, or
        no residual that the calibration logs can evaluate.
    """
    policy = replay_policy(unit)
    segments = [fault_free(f) for f in flights]
    segments = [s for s in segments if len(s.time) > 1 and s.time[-1] > policy.live_from]
    if not segments:
        raise ScenarioError(
            f"calibration: no fault-free log time after the first {policy.live_from:g} s (settling and tare)"
        )
    key = calibration_key(unit, segments, policy, identify, only)
    spec = log_spec(log_map(unit.declared).identify, policy) if identify else None
    model_error = log_map(unit.declared).model_error
    hyps = hypotheses(unit.model, unit.declared)

    def estimation(u: FdiUnit, first: Flight, cal: Calibration) -> EstimationCalibration:
        return calibrate_estimation(u, first, cal, policy, hyps, model_error=model_error)

    def make() -> Calibration:
        ident = spec
        if ident is not None and not _fittable(unit, ident, segments):
            # the residuals that inform the parameters read channels these logs do not hold
            # (the throttle of the vfr_hud export, say): the parameters keep their prior values
            if progress:
                progress(
                    "identification: warning: no residual of logs.identify can run on the calibration logs "
                    "(they do not log what those residuals read); the parameters keep their prior values"
                )
            ident = None
        try:
            cal, _ = calibrate_unit(
                unit,
                segments,
                policy,
                key=key,
                identify=ident,
                fit=segments,
                estimation=estimation,
                only=only,
                min_flights=MIN_LOGS,
                count=len(segments),
                progress=progress,
            )
        except AnalysisError as exc:
            raise ScenarioError(f"calibration: identification failed: {exc}") from None
        except SimulationError as exc:
            raise ScenarioError(str(exc)) from None
        return cal

    if not cache:
        return make()
    return cached(cache_dir() / f"calibration-{key}.json", key, unit.names, make, progress)


__all__ = ["MIN_LOGS", "ONSET_GUARD", "calibrate_replay", "fault_free", "replay_policy"]
