"""The conductor: calibrate a unit, score a flight, run a scenario.

    FdiUnit + fault-free Flights --calibrate_unit--> Calibration
        (identification, thresholds, numerical fault sensitivity, the estimation block)
    FdiUnit + Calibration + Flight --score_flight--> RunResult
        (validity alarms, residuals, detection, isolation with the direction check, estimation)
    Scenario --run_scenario--> the unit, its (cached) calibration, the flight, scored

A flight is a time base plus known signals by name (:class:`testbed.signals.flight.Flight`),
whoever produced it: a single run, a campaign worker and a replay of a recorded log all go
through :func:`calibrate_unit` and :func:`score_flight`.

Seeds: a scenario's root seed (or ``seed=``) spawns, with ``SeedSequence``, the FDI parameter
errors, the run's flight and one seed per calibration flight.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from fdi.model import StructuralModel
from testbed.config import Observer, Scenario, ThresholdPolicy
from testbed.config.binding import binding_digest
from testbed.errors import SimulationError
from testbed.signals.flight import Flight

from .cache import Unusable, cache_dir, code_version, note, read_checked_json, write_checked_json
from .calibrate.calibration import (
    Calibration,
    CalibrationFlight,
    EstimationCalibration,
    calibrate_from,
    read_calibration,
    record_flight,
)
from .calibrate.identification import IdentifySpec, identify_unit, scenario_spec
from .calibrate.observers import design_observers
from .calibrate.sensitivity import direction_consistent, emulate, first_responders, one_way
from .detect.bands import RunDetection, conditioned, detect
from .detect.sequential import detect_sequential, flight_frames
from .detect.validity import validity_alarms
from .flights import fly_flight
from .isolate.estimation import estimate_isolation, estimation_for_unit, fault_models
from .isolate.isolation import hypotheses, isolate, validity_isolation
from .results import RunResult
from .unit import FdiUnit, scenario_unit, seed_streams

Progress = Callable[[str], None]
#: The estimation block of a calibration, from the unit, its first fault-free flight and the
#: calibration so far (a scenario also flies reference faults in the truth model).
EstimationStep = Callable[[FdiUnit, Flight, Calibration], EstimationCalibration]


# --------------------------------------------------------------------------- calibration


def calibrate_unit(
    unit: FdiUnit,
    flights: Iterable[Flight],
    policy: ThresholdPolicy,
    *,
    key: str,
    identify: IdentifySpec | None = None,
    fit: Sequence[Flight] = (),
    estimation: EstimationStep | None = None,
    only: Sequence[str] | None = None,
    min_flights: int = 1,
    count: int | None = None,
    observer: Observer | None = None,
    progress: Progress | None = None,
) -> tuple[Calibration, FdiUnit]:
    """Calibrate ``unit`` on fault-free flights: the one orchestrator of single runs and
    replays (a campaign runs the same steps as tasks on its workers).

    1. with ``identify``, the unit's parameters are identified on the ``fit`` flights
       (:func:`~testbed.run.calibrate.identification.identify_unit`);
    1b. with ``observer``, the observer gains are designed on the first fit flight, else the
       first of ``flights`` (:func:`~testbed.run.calibrate.observers.design_observers`);
    2. each of ``flights`` (any producer; iterated once, so they may be flown on demand) is
       recorded and the thresholds set (:func:`~testbed.run.calibrate.calibration.calibrate_from`;
       ``only`` and ``min_flights`` as there);
    3. the numerical fault sensitivity is emulated on the first completed flight
       (:func:`~testbed.run.calibrate.sensitivity.emulate`);
    4. ``estimation`` makes the estimation block from that flight.

    Returns the calibration and the unit it belongs to (with its identified parameters).

    Raises
    ------
    SimulationError
        Fewer than half of the flights completed, or nothing could be calibrated.
    AnalysisError
        The identification had nothing to fit.
    """
    ident = None
    if identify is not None:
        if progress:
            progress(f"identification: {len(fit)} fault-free flights")
        unit, ident = identify_unit(unit, fit, identify, policy, progress=progress)
        if progress:
            progress(
                f"identification: {len(ident.informed)} of {len(ident.estimates)} parameters informed, "
                f"{ident.evaluations} bank evaluations"
            )
            for remark in ident.notes:
                progress(f"identification: warning: {remark}")
    t0 = time.perf_counter()
    observers = None
    if observer is not None:
        flights = iter(flights)
        head = next((f for f in fit if f.failure is None), None)
        ahead: list[Flight] = []
        if head is None:
            for f in flights:
                ahead.append(f)
                if f.failure is None:
                    head = f
                    break
        if head is not None:
            observers = design_observers(unit, head, observer)
            unit = unit.with_observers(observers.gains)
            if progress:
                progress(
                    f"observers: {len(observers.used)} of {len(observers.residuals)} dynamic generators "
                    f"closed by output injection (designed on {head.name or head.seed}) in "
                    f"{time.perf_counter() - t0:.2f} s"
                )
        flights = itertools.chain(ahead, flights)
    records: list[CalibrationFlight] = []
    first: Flight | None = None
    t1 = time.perf_counter()
    for i, flight in enumerate(flights):
        seed = flight.seed if flight.seed is not None else i
        if flight.failure is not None:
            records.append(CalibrationFlight(i, int(seed), None, None, flight.failure, name=flight.name))
            what = flight.failure
        else:
            records.append(record_flight(unit, flight, policy, index=i, seed=seed))
            first = first or flight
            what = f"{flight.duration:.0f} s flown and evaluated"
        if progress:
            n = f"/{count}" if count is not None else ""
            tag = f" (seed {flight.seed})" if flight.seed is not None else f" ({flight.name})"
            progress(f"calibration flight {i + 1}{n}{tag}: {what} in {time.perf_counter() - t1:.2f} s")
        t1 = time.perf_counter()
    cal = calibrate_from(records, policy, key=key, unit=unit, only=only, min_flights=min_flights)
    cal = replace(cal, seconds=round(time.perf_counter() - t0, 3))
    assert first is not None
    if progress and cal.sequential is not None:
        for w in cal.sequential.warnings:
            progress(f"calibration: warning: {w}")
    sens = emulate(unit, first, cal, policy, progress=progress)
    params = dict(unit.parameters) if ident is not None else {}
    cal = replace(cal, sensitivity=sens, parameters=params, identification=ident, observers=observers)
    if estimation is not None:
        est = estimation(unit, first, cal)
        if progress:
            flown = est.reference_flights
            progress(
                f"fault estimation: margin level {est.level:.1f} from {len(est.trials)} trials"
                + (f" (reference faults flown in the truth model: {', '.join(flown)})" if flown else "")
            )
        cal = replace(cal, estimation=est)
    return cal, unit


def with_eta(progress: Progress | None, flights: int) -> Progress | None:
    """``progress`` with the remaining time appended to each calibration-flight line (the
    mean time per flight so far times the flights left)."""
    if progress is None:
        return None
    t0 = time.perf_counter()
    done = 0

    def report(message: str) -> None:
        nonlocal done
        if message.startswith("calibration flight "):
            done += 1
            left = flights - done
            if left > 0:
                message += f"; ETA {(time.perf_counter() - t0) / done * left:.0f} s"
        progress(message)

    return report


def calibration_file(key: str) -> Path:
    """The cache entry of calibration ``key`` (in :func:`~testbed.run.cache.cache_dir`): named
    by the key alone (the content), so a renamed scenario, another scenario with the same
    fault-free flight, or another results folder reuses it."""
    return cache_dir() / f"calibration-{key}.json"


def cached_calibration(path: Path, key: str, names: tuple[str, ...]) -> Calibration | None:
    """The calibration stored at ``path`` if it is usable: None when there is none.

    Raises
    ------
    Unusable
        The entry does not parse, fails its checksum, holds another key or does not
        calibrate exactly the residuals ``names``.
    """
    data = read_checked_json(path)
    if data is None:
        return None
    if data.get("key") != key:
        raise Unusable(f"holds calibration {data.get('key')!r}, not {key!r}")
    try:
        cal = read_calibration(data["calibration"])
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise Unusable(f"is not a calibration ({type(exc).__name__}: {exc})") from None
    if cal.key != key or sorted(cal.residuals) != sorted(names):
        raise Unusable("does not calibrate this bank's residuals")
    return cal


def cached(
    path: Path, key: str, names: tuple[str, ...], make: Callable[[], Calibration], progress: Progress | None
) -> Calibration:
    """The calibration stored at ``path``, or ``make()`` stored there (a damaged entry is
    rebuilt, with a note on stderr)."""
    try:
        cal = cached_calibration(path, key, names)
    except Unusable as why:  # rebuilt below, replacing the entry
        cal = None
        note(f"calibration cache entry {path} {why}; calibrating again")
    if cal is not None:
        if progress:
            progress(f"calibration: cached ({len(cal.seeds)} flights, {path})")
        return cal
    cal = make()
    try:
        write_checked_json(path, {"key": key, "calibration": cal.to_json()})
    except OSError as exc:  # the cache is an optimisation: the calibration is kept, with a note
        note(
            f"cannot write the calibration cache {path} ({exc.strerror or exc}); it is flown again next time"
        )
    return cal


def calibration_for(
    scenario: Scenario, fdi: FdiUnit, seeds: tuple[int, ...], progress: Progress | None
) -> Calibration:
    """The scenario's calibration: from the cache when a usable entry exists, else flown
    (and stored): the first ``fdi.identify.fit_flights`` seeds identify the unit, the others
    set its thresholds."""
    key = scenario.calibration_key(
        fdi.model_hash, fdi.bank_hash(), binding_digest(scenario.model), code_version()
    )

    def make() -> Calibration:
        if progress:
            progress(f"calibration: {len(seeds)} fault-free flights (key {key})")
        ident = scenario.fdi.identify
        fit: list[Flight] = []
        rest = seeds
        if ident is not None:
            fit_seeds, rest = seeds[: ident.fit_flights], seeds[ident.fit_flights :]
            fit = [fly_flight(scenario.fault_free(), fdi, s) for s in fit_seeds]
            bad = [f.failure for f in fit if f.failure]
            if bad:
                raise SimulationError(f"an identification flight diverged: {bad[0]}")
        spec = scenario_spec(fdi, scenario, ident) if ident is not None else None
        flights = (fly_flight(scenario.fault_free(), fdi, s) for s in rest)

        def estimation(unit: FdiUnit, first: Flight, cal: Calibration) -> EstimationCalibration:
            assert first.seed is not None
            return estimation_for_unit(scenario, unit, first, cal, first.seed)

        cal, _ = calibrate_unit(
            fdi,
            flights,
            scenario.fdi.thresholds,
            key=key,
            identify=spec,
            fit=fit,
            estimation=estimation,
            count=len(rest),
            observer=scenario.fdi.observer,
            progress=with_eta(progress, len(rest)),
        )
        return cal

    return cached(calibration_file(key), key, fdi.names, make, progress)


def unit_of(fdi: FdiUnit, cal: Calibration) -> FdiUnit:
    """The FDI unit a calibration belongs to: with its identified parameters and its observer
    gains, when it has any."""
    unit = fdi.with_parameters(cal.parameters)
    return unit.with_observers(cal.observers.gains) if cal.observers is not None else unit


# --------------------------------------------------------------------------- scoring


def observed_signs(
    time: np.ndarray, residuals: dict[str, np.ndarray], cal: Calibration, det: RunDetection
) -> dict[str, float]:
    """Sign of each triggered residual's deviation from its calibrated mean over the second
    after its first alarm."""
    out = {}
    for d in det.residuals:
        if d.first_alarm is None:
            continue
        w = (time >= d.first_alarm) & (time < d.first_alarm + 1.0)
        x = residuals[d.name][w] - cal.residuals[d.name].mean
        x = x[np.isfinite(x)]
        out[d.name] = float(np.sign(np.median(x))) if len(x) else 0.0
    return out


def _detect_bands(result: RunResult, flight: Flight, cal: Calibration) -> None:
    """Residuals of ``flight`` (wrapped, tared, low-passed), their flags and the detection."""
    policy, fdi = result.policy, result.fdi
    res = fdi.evaluate(flight)
    result.residuals = conditioned(fdi, res, flight.time, policy)
    result.flags = {n: np.asarray(v) for n, v in res.flags.items()}
    result.detection, result.ratios, result.alarms = detect(
        flight.time,
        result.residuals,
        cal.table(),
        policy.filter,
        settling=policy.live_from,
        onset=flight.onset,
        flags=result.flags,
    )


def _detect_sequential(result: RunResult, flight: Flight, cal: Calibration) -> None:
    """The unit's bias filter and CUSUM tests over ``flight``."""
    policy, fdi = result.policy, result.fdi
    sc = cal.sequential
    assert policy.sequential is not None and sc is not None
    fr = flight_frames(fdi, flight, policy.sequential)
    run = detect_sequential(fr, flight.time, sc, fdi, policy, onset=flight.onset)
    long = sc.length_warning(flight.duration)
    if long:
        result.warnings.append(long)
    result.detection, result.residuals, result.ratios, result.alarms = (
        run.detection,
        run.residuals,
        run.ratios,
        run.alarms,
    )
    result.flags = {}


def score_flight(result: RunResult) -> None:
    """Validity alarms, residuals, detection and isolation of ``result.flight`` against
    ``result.calibration``: the one scoring path of single runs, campaign runs and replays.

    A residual that cannot run on the flight (it reads a signal the flight does not log, or
    one its producer judged unusable) or that calibration left out takes no part. The
    data-validity marks the flight's producer left count as detections (or false alarms); the
    samples they mark are NaN already, and an alarm isolates to its sensor (rule
    ``validity``, over the isolation below).

    Isolation: the structural rules with the numerical fault sensitivity of the calibration
    (the first responders of each hypothesis and the direction in which they moved), then
    fault estimation over the structurally consistent hypotheses after the first alarm
    (:mod:`testbed.run.isolate.estimation`), which names one when the data support one.
    """
    fdi, flight, cal = result.fdi, result.flight, result.calibration
    assert flight is not None and cal is not None
    why = fdi.evaluable(flight)
    result.excluded = {n: w for n, w in why.items() if w}
    result.excluded.update({n: c for n, c in cal.excluded.items() if n not in result.excluded})
    result.validity = validity_alarms(flight, onset=flight.onset)
    if result.policy.sequential is not None:
        _detect_sequential(result, flight, cal)
    else:
        _detect_bands(result, flight, cal)
    assert result.detection is not None
    det = result.detection = result.detection.with_validity(result.validity.alarms)
    first = first_responders(cal.sensitivity)
    observed = observed_signs(flight.time, result.residuals, cal, det)
    ways = one_way(fdi)
    first_alarms = {d.name: d.first_alarm for d in det.residuals}
    structural = isolate(
        first_alarms,
        result.hypotheses,
        fdi.sensitivity,
        first,
        lambda h: direction_consistent(h, cal.sensitivity, observed, ways),
    )
    result.estimation = estimate_isolation(fdi, flight, cal, first_alarms, result.hypotheses, structural)
    result.isolation = result.estimation.isolation
    # a sensor whose own check fired is named by it (the estimates stay in the result)
    by_validity = validity_isolation(result.validity.alarms, result.hypotheses)
    if by_validity is not None:
        result.isolation = by_validity
    elif result.estimation.note and result.estimation.note != "no alarm":
        result.warnings.append(f"isolation by fault estimation not used: {result.estimation.note}")


# --------------------------------------------------------------------------- a scenario


def run_scenario(
    scenario: Scenario,
    *,
    seed: int | None = None,
    progress: Progress | None = None,
    model: StructuralModel | None = None,
) -> RunResult:
    """Calibrate (or reuse the cached calibration), fly the scenario and score it.

    ``model`` is the scenario's model when the caller has already loaded it.

    A flight that diverges gives a result with ``failure`` set (no scores); when fewer than
    half of the calibration flights complete, :class:`~testbed.errors.SimulationError`.
    """
    t0 = time.perf_counter()
    if seed is not None:
        scenario = scenario.with_seed(seed)
    policy = scenario.fdi.thresholds
    streams = seed_streams(scenario.seed, policy.calibration_flights)
    fdi = scenario_unit(scenario, seed=streams["parameters"], model=model)
    fault_models(fdi)  # a fault parameter the bank cannot express: ScenarioError before any flight
    t1 = time.perf_counter()
    if progress:
        progress(
            f"FDI: {len(fdi.names)} residual generators ({fdi.source}), {fdi.bank.backend} backend, {t1 - t0:.1f} s"
        )
    cal = calibration_for(scenario, fdi, streams["calibration"], progress)
    fdi = unit_of(fdi, cal)
    t2 = time.perf_counter()
    result = RunResult(
        name=scenario.name,
        fdi=fdi,
        calibration=cal,
        policy=policy,
        scenario=scenario,
        seeds=streams,
        hypotheses=hypotheses(fdi.model, fdi.declared),
    )
    flight = fly_flight(scenario, fdi, streams["flight"])
    result.flight = flight
    t3 = time.perf_counter()
    if progress:
        progress(f"flight: {flight.time[-1]:.1f} s flown in {t3 - t2:.2f} s (seed {streams['flight']})")
    if flight.failure is not None:
        result.failure = flight.failure
        result.timings = {"setup": t1 - t0, "calibration": t2 - t1, "flight": t3 - t2, "total": t3 - t0}
        return result
    score_flight(result)
    t4 = time.perf_counter()
    result.timings = {
        "setup": t1 - t0,
        "calibration": t2 - t1,
        "flight": t3 - t2,
        "detection": t4 - t3,
        "total": t4 - t0,
    }
    if progress:
        progress(f"residuals, detection and isolation: {t4 - t3:.2f} s")
        for w in result.warnings:
            progress(f"warning: {w}")
    return result


__all__ = ["RunResult", "calibrate_unit", "run_scenario", "score_flight"]
