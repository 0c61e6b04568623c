"""One replay: a recorded flight through the calibrated bank, detector and isolation.

    flight --bank (identified parameters)--> residuals --condition--> wrapped, tared, low-passed
           --detect (calibrated thresholds, temporal filter)--> alarms
           --isolate (fault signature matrix, strong exoneration)--> candidates

Only residuals the flight can evaluate take part: a residual that reads a variable the flight
does not log, or a channel the validity monitor reports as failed, is left out (and says
why). Detection is :func:`testbed.run.detect.bands.detect`, the same as a simulated run's.
Isolation is :func:`testbed.run.isolate.isolation.isolate` with every residual of a hypothesis'
signature as its first responder (the single-fault column test: a hypothesis whose sensitive,
evaluated residual stays silent is exonerated). Every alarm names its residual, the equations
it checks and the log columns it reads.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from testbed.run.detect.bands import RunDetection, detect, rising_edges
from testbed.run.isolate.isolation import Hypothesis, Isolation, hypotheses, isolate, signatures

from .calibrate import ReplayCalibration
from .flight import Flight
from .unit import ReplayUnit


@dataclass
class ReplayResult:
    """Everything a replay produced (:mod:`testbed.replay.results` writes it)."""

    unit: ReplayUnit
    flight: Flight
    calibration: ReplayCalibration
    active: tuple[str, ...]  #: residuals evaluated and calibrated on this flight
    excluded: dict[str, str]  #: residual -> why it is left out
    residuals: dict[str, np.ndarray] = field(default_factory=dict)
    flags: dict[str, np.ndarray] = field(default_factory=dict)
    ratios: dict[str, np.ndarray] = field(default_factory=dict)
    alarms: dict[str, np.ndarray] = field(default_factory=dict)
    detection: RunDetection | None = None
    isolation: Isolation | None = None
    hypotheses: tuple[Hypothesis, ...] = ()
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def onset(self) -> float | None:
        return self.flight.onset

    def bank_alarm(self) -> np.ndarray:
        """The bank's alarm: any active residual's filtered alarm on."""
        n = len(self.flight.time)
        out = np.zeros(n, dtype=bool)
        for a in self.alarms.values():
            out |= a[:n]
        return out

    def alarm_events(self) -> list[float]:
        """Rising edges of the bank's alarm [s]."""
        return [float(self.flight.time[k]) for k in rising_edges(self.bank_alarm())]

    def named_alarms(self) -> list[dict[str, Any]]:
        """Every residual that alarmed: when, what it checks, which log columns it reads."""
        assert self.detection is not None
        gens = dict(zip(self.unit.names, self.unit.generators, strict=True))
        reads = self.unit.reads
        out = []
        for d in sorted(
            (d for d in self.detection.residuals if d.first_alarm is not None),
            key=lambda d: d.first_alarm or 0.0,
        ):
            g = gens[d.name]
            out.append(
                {
                    "residual": d.name,
                    "first_alarm_s": d.first_alarm,
                    "alarms_s": list(d.alarm_times[:20]),
                    "equations": list(g.mso),
                    "residual_equation": g.residual,
                    "sensitive_to": list(g.faults),
                    "channels": [
                        {
                            "variable": v,
                            "file": self.flight.sources[v][0],
                            "column": self.flight.sources[v][1],
                        }
                        for v in reads[d.name]
                        if v in self.flight.sources
                    ],
                }
            )
        return out


def replay_flight(unit: ReplayUnit, flight: Flight, cal: ReplayCalibration) -> ReplayResult:
    """Evaluate, detect and isolate one flight with a calibrated unit (module docstring)."""
    t0 = _time.perf_counter()
    policy = unit.policy
    tuned = unit.with_parameters(cal.parameters)
    why = tuned.evaluable(flight)
    table = cal.table()
    excluded = {n: w for n, w in why.items() if w}
    for n, c in cal.calibration.residuals.items():
        if not excluded.get(n) and c.excluded:
            excluded[n] = f"{c.excluded} in calibration"
    active = tuple(n for n in unit.names if n not in excluded)
    res = tuned.evaluate(flight)
    t1 = _time.perf_counter()
    conditioned = tuned.conditioned(res, flight.time, policy)
    result = ReplayResult(
        tuned, flight, cal, active, excluded, hypotheses=hypotheses(unit.model, unit.declared)
    )
    result.residuals = conditioned
    result.flags = {n: np.asarray(v) for n, v in res.flags.items()}
    sub = {n: conditioned[n] for n in active}
    det, ratios, alarms = detect(
        flight.time,
        sub,
        {n: table[n] for n in active},
        policy.filter,
        settling=policy.live_from,
        onset=flight.onset,
        flags={n: result.flags[n] for n in active},
    )
    result.detection, result.ratios, result.alarms = det, ratios, alarms
    sens = {n: unit.sensitivity[n] for n in active}
    sigs = signatures(result.hypotheses, sens)
    result.isolation = isolate(
        {d.name: d.first_alarm for d in det.residuals}, result.hypotheses, sens, first=dict(sigs)
    )
    result.timings = {"bank": t1 - t0, "detection": _time.perf_counter() - t1}
    return result
