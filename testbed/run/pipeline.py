"""One scenario run, end to end: calibrate, fly, evaluate, detect, isolate, score.

    scenario --scenario_unit--> model, binding, bank (perturbed parameters)
             --calibrate (cached)--> thresholds + numerical fault sensitivity
             --fly--> FlightLog --validity--> checked log --bank--> residuals --detect--> alarms
             --isolate--> candidates --score--> RunResult (summary, time series, plot)

Seeds: the root seed (the scenario's, or ``seed=``) spawns, with ``SeedSequence``, the FDI
parameter errors, the run's flight and one seed per calibration flight.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from fdi.model import StructuralModel
from testbed.config import Scenario
from testbed.config.binding import binding_digest
from testbed.errors import SimulationError
from testbed.truth import FlightLog

from .cache import Unusable, cache_dir, code_version, note, read_checked_json, write_checked_json
from .calibrate.calibration import Calibration, calibrate, read_calibration
from .calibrate.identification import identify_unit, scenario_spec
from .calibrate.sensitivity import direction_consistent, emulate, first_responders, one_way, prebuild
from .detect.bands import RunDetection, detect
from .detect.sequential import detect_sequential, flight_frames
from .detect.validity import FlightValidity, validity_alarms
from .flights import SimulatedFlight, fly_flight
from .isolate.estimation import EstimatedIsolation, estimate_isolation, estimation_for_unit, fault_models
from .isolate.isolation import (
    Hypothesis,
    Isolation,
    hypotheses,
    isolate,
    isolation_verdict,
    validity_isolation,
)
from .unit import FdiUnit, scenario_unit, seed_streams

Progress = Callable[[str], None]


@dataclass
class RunResult:
    """Everything a run produced (see :mod:`testbed.run.results` for the files)."""

    scenario: Scenario
    seeds: dict[str, Any]
    fdi: FdiUnit
    calibration: Calibration | None
    log: FlightLog | None
    flight: SimulatedFlight | None = None  #: the flight as the FDI unit saw it
    residuals: dict[str, np.ndarray] = field(default_factory=dict)
    flags: dict[str, np.ndarray] = field(default_factory=dict)
    ratios: dict[str, np.ndarray] = field(default_factory=dict)
    alarms: dict[str, np.ndarray] = field(default_factory=dict)
    detection: RunDetection | None = None
    isolation: Isolation | None = None
    estimation: EstimatedIsolation | None = None  #: the fault estimates behind the isolation
    validity: FlightValidity | None = None  #: the data-validity monitor's findings
    hypotheses: tuple[Hypothesis, ...] = ()
    failure: str | None = None  #: why the run could not be scored (divergence)
    timings: dict[str, float] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)  #: what the scoring could not vouch for

    @property
    def diverged(self) -> bool:
        return self.failure is not None

    def injected(self) -> list[dict[str, Any]]:
        out = []
        names = {h.name for h in self.hypotheses}
        declared = self.fdi.declared
        for i, f in enumerate(self.scenario.faults):
            comp = declared.fault_component(f)
            eqs = declared.fault_equations(f)
            hyp = comp if comp in names else (f"sensor:{f.target}" if f"sensor:{f.target}" in names else None)
            if hyp is None:  # a whole-sensor target: one hypothesis per channel
                hyp_list = [h.name for h in self.hypotheses if set(h.equations) & set(eqs)]
            else:
                hyp_list = [hyp]
            out.append(
                {
                    "id": f"f{i}",
                    "kind": f.kind,
                    "target": f.target,
                    "onset": f.start,
                    "magnitude": f.magnitude,
                    "profile": f.profile.shape,
                    "end": f.end,
                    "equations": list(eqs),
                    "component": comp,
                    "hypotheses": hyp_list,
                }
            )
        return out

    def verdict(self) -> dict[str, Any]:
        """Did the run do what the scenario expects (detect and isolate, or stay silent)?"""
        if self.failure is not None or self.detection is None:
            return {"expected": "a scored run", "pass": False, "reason": self.failure or "not scored"}
        det = self.detection
        if not self.scenario.faults:
            return {
                "expected": "no alarm (fault-free)",
                "pass": det.false_alarms == 0,
                "reason": "" if det.false_alarms == 0 else f"{det.false_alarms} false alarm(s)",
            }
        assert self.isolation is not None
        inj = [h for f in self.injected() for h in f["hypotheses"]]
        iso = isolation_verdict(self.isolation, inj, self.hypotheses, self.fdi.sensitivity)
        reasons = []
        if not det.detected:
            reasons.append("not detected")
        if det.false_alarms:
            reasons.append(f"{det.false_alarms} false alarm(s) before the onset")
        if not iso["correct"]:
            reasons.append(
                "isolation missed the injected fault"
                if not iso["injected_is_candidate"]
                else f"isolation also blames {iso['other_components']}"
            )
        return {
            "expected": "detected, no false alarm, isolated to the injected component",
            "pass": not reasons,
            "reason": "; ".join(reasons),
            "isolation": iso,
        }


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


def calibration_file(results: Path, key: str) -> Path:
    """The cache entry of calibration ``key``: named by the key alone (the content), so a
    renamed scenario, or another scenario with the same fault-free flight, reuses it."""
    return cache_dir(results) / f"calibration-{key}.json"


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


def calibration_for(
    scenario: Scenario, fdi: FdiUnit, seeds: tuple[int, ...], results: Path, progress: Progress | None
) -> Calibration:
    """The scenario's calibration: from the cache when a usable entry exists, else flown
    (and stored). A damaged entry is rebuilt, with a note on stderr."""
    key = scenario.calibration_key(
        fdi.model_hash, fdi.bank_hash(), binding_digest(scenario.model), code_version()
    )
    path = calibration_file(results, key)
    try:
        cal = cached_calibration(path, key, fdi.names)
    except Unusable as why:  # rebuilt below, replacing the entry
        cal = None
        note(f"calibration cache entry {path} {why}; calibrating again")
    if cal is not None:
        if progress:
            progress(f"calibration: cached ({len(cal.seeds)} flights, {path})")
        return cal
    if progress:
        progress(f"calibration: {len(seeds)} fault-free flights (key {key})")
    ident = scenario.fdi.identify
    report = None
    if ident is not None:
        fit_seeds, seeds = seeds[: ident.fit_flights], seeds[ident.fit_flights :]
        fit = [fly_flight(scenario.fault_free(), fdi, s) for s in fit_seeds]
        bad = [f.log.divergence for f in fit if f.diverged]
        if bad:
            raise SimulationError(f"an identification flight diverged: {bad[0]}")
        if progress:
            progress(f"identification: {len(fit)} fault-free flights")
        spec = scenario_spec(fdi, scenario, ident)
        fdi, out = identify_unit(fdi, fit, spec, scenario.fdi.thresholds, progress=progress)
        report = out
        if progress:
            progress(
                f"identification: {len(out.informed)} of {len(out.estimates)} parameters informed, "
                f"{out.evaluations} bank evaluations"
            )
            for remark in out.notes:
                progress(f"identification: warning: {remark}")
    banks = prebuild(fdi)
    cal, first = calibrate(scenario, fdi, seeds, key=key, progress=with_eta(progress, len(seeds)))
    if progress and cal.sequential is not None:
        for w in cal.sequential.warnings:
            progress(f"calibration: warning: {w}")
    sens = emulate(fdi, first, cal, scenario.fdi.thresholds, banks=banks, progress=progress)
    params = dict(fdi.parameters) if ident is not None else {}
    cal = replace(cal, sensitivity=sens, parameters=params, identification=report)
    est = estimation_for_unit(scenario, fdi, first, cal, cal.seeds[0])
    if progress:
        flown = est.reference_flights
        progress(
            f"fault estimation: margin level {est.level:.1f} from {len(est.trials)} trials"
            + (f" (reference faults flown in the truth model: {', '.join(flown)})" if flown else "")
        )
    cal = replace(cal, estimation=est)
    write_checked_json(path, {"key": key, "calibration": cal.to_json()})
    return cal


def unit_of(fdi: FdiUnit, cal: Calibration) -> FdiUnit:
    """The FDI unit a calibration belongs to: with its identified parameters, when it has any."""
    return fdi.with_parameters(cal.parameters)


def evaluate_and_detect(result: RunResult, fdi: FdiUnit, cal: Calibration, scenario: Scenario, flight: Any) -> None:
    """Residuals of ``flight`` (wrapped and tared), their flags and the detection, into ``result``."""
    policy = scenario.fdi.thresholds
    res = fdi.evaluate(flight)
    result.residuals = fdi.conditioned(res, flight.time, policy)
    result.flags = {n: np.asarray(v) for n, v in res.flags.items()}
    result.detection, result.ratios, result.alarms = detect(
        flight.time,
        result.residuals,
        cal.table(),
        policy.filter,
        settling=policy.live_from,
        onset=scenario.onset,
        flags=result.flags,
    )


def score_flight(result: RunResult, cal: Calibration) -> None:
    """Residuals, detection and isolation of ``result.log`` against ``cal``: the one scoring
    path of single runs and campaign runs.

    Data validity (:mod:`testbed.run.detect.validity`) checks every sensor channel first; its alarms
    count as detections (or false alarms), the samples it marks are left out of the residuals,
    and an alarm isolates to its sensor (rule ``validity``, over the isolation below).

    Isolation: the structural rules with the numerical fault sensitivity of the calibration
    (the first responders of each hypothesis and the direction in which they moved), then
    fault estimation over the structurally consistent hypotheses after the first alarm
    (:mod:`testbed.run.isolate.estimation`), which names one when the data support one.
    """
    fdi, scenario = result.fdi, result.scenario
    if result.flight is None:
        assert result.log is not None
        from .flights import simulated

        result.flight = simulated(result.log, fdi, name=scenario.name, onset=scenario.onset)
    log = result.flight
    # data validity first: the producer left NaN where its checks marked; its alarms count
    result.validity = validity_alarms(log, onset=scenario.onset)
    policy = scenario.fdi.thresholds
    if policy.sequential is not None:
        sc = cal.sequential
        assert sc is not None
        fr = flight_frames(fdi, log, policy.sequential)
        run = detect_sequential(fr, log.time, sc, fdi, policy, onset=scenario.onset)
        long = sc.length_warning(float(log.time[-1] - log.time[0]) if len(log.time) else 0.0)
        if long:
            result.warnings.append(long)
        result.detection, result.residuals, result.ratios, result.alarms = (
            run.detection,
            run.residuals,
            run.ratios,
            run.alarms,
        )
        result.flags = {}
    else:
        evaluate_and_detect(result, fdi, cal, scenario, log)
    assert result.detection is not None
    det = result.detection = result.detection.with_validity(result.validity.alarms)
    first = first_responders(cal.sensitivity)
    observed = observed_signs(log.time, result.residuals, cal, det)
    ways = one_way(fdi)
    first_alarms = {d.name: d.first_alarm for d in det.residuals}
    structural = isolate(
        first_alarms,
        result.hypotheses,
        fdi.sensitivity,
        first,
        lambda h: direction_consistent(h, cal.sensitivity, observed, ways),
    )
    result.estimation = estimate_isolation(fdi, log, cal, first_alarms, result.hypotheses, structural)
    result.isolation = result.estimation.isolation
    # a sensor whose own check fired is named by it (the estimates stay in the result)
    by_validity = validity_isolation(result.validity.alarms, result.hypotheses)
    if by_validity is not None:
        result.isolation = by_validity
    elif result.estimation.note and result.estimation.note != "no alarm":
        result.warnings.append(f"isolation by fault estimation not used: {result.estimation.note}")


def run_scenario(
    scenario: Scenario,
    *,
    seed: int | None = None,
    results: Path = Path("results"),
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
    cal = calibration_for(scenario, fdi, streams["calibration"], results, progress)
    fdi = unit_of(fdi, cal)
    t2 = time.perf_counter()
    hyps = hypotheses(fdi.model, fdi.declared)
    result = RunResult(scenario=scenario, seeds=streams, fdi=fdi, calibration=cal, log=None, hypotheses=hyps)
    flight = fly_flight(scenario, fdi, streams["flight"])
    log = flight.log
    result.log, result.flight = log, flight
    t3 = time.perf_counter()
    if progress:
        progress(f"flight: {log.time[-1]:.1f} s flown in {t3 - t2:.2f} s (seed {streams['flight']})")
    if log.diverged:
        result.failure = f"flight {log.divergence}"
        result.timings = {"setup": t1 - t0, "calibration": t2 - t1, "flight": t3 - t2, "total": t3 - t0}
        return result
    score_flight(result, cal)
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


__all__ = ["RunResult", "run_scenario", "score_flight"]
