"""Calibration of an FDI unit on fault-free flights: one rule, whoever flew them.

    fault-free Flight (simulated or recorded) --record_flight--> CalibrationFlight
        (the conditioned residuals; under the sequential policy the flight's frames)
    CalibrationFlight x N --calibrate_from--> Calibration
        (band thresholds, :mod:`~testbed.run.calibrate.bands`, or the sequential detector,
        :mod:`~testbed.run.calibrate.sequential`)

A single run flies its scenario without faults with ``calibration_flights`` seeds derived
from the root seed (:func:`calibrate`); a campaign flies each unit's flights in its workers
and pools them here; a replay records the fault-free parts of its logs. All three pool with
:func:`calibrate_from`, so a unit's thresholds do not depend on who flew what. The conductor
that adds identification, the numerical fault sensitivity and the estimation block is
:func:`testbed.run.pipeline.calibrate_unit`.

A :class:`Calibration` is typed throughout (its bands, the sequential detector, the
identification report, the estimation block) and stored as JSON (:meth:`Calibration.to_json`),
read back by :func:`read_calibration` through the loader's type-checked path.

References
----------
M. Basseville and I. Nikiforov, *Detection of Abrupt Changes: Theory and Application*,
Prentice Hall, 1993 (CUSUM, the false-alarm budget of a bank of tests).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from fdi.fault_estimation import NoiseLevel, ResidualCorrelation
from fdi.identify import Identification
from testbed.config import Scenario, ThresholdPolicy
from testbed.config.loader import from_data, jsonable
from testbed.errors import SimulationError
from testbed.signals.flight import Flight

from ..detect.bands import conditioned, exceedance_ratio, filtered_alarm, rising_edges
from ..detect.compensation import Frames
from ..detect.sequential import SequentialCalibration, flight_frames
from ..flights import SimulatedFlight, fly_flight
from ..unit import FdiUnit
from .bands import ResidualCalibration, drift_ratio, thresholds
from .observers import ObserverCalibration

Progress = Callable[[str], None]


@dataclass(frozen=True)
class EstimationTrial:
    """One trial of the margin level's calibration: a pseudo alarm on a fault-free flight,
    with or without a reference fault (``truth``), and how the ranking came out."""

    alarm: float
    truth: str | None = None  #: the reference fault's hypothesis (None: fault-free)
    source: str | None = None  #: "emulated" in the FDI bank, or "truth" (flown in the truth model)
    best: str | None = None  #: the best-ranked hypothesis
    margin: float | None = None
    pool: int | None = None  #: structurally consistent hypotheses ranked
    confident_error: float | None = None  #: by how much a wrong hypothesis beat the true one
    note: str | None = None


@dataclass(frozen=True)
class EstimationCalibration:
    """The estimation block of a calibration (:mod:`testbed.run.isolate.estimation`): each
    residual's noise level over the fit window, their correlation, the margin level and the
    unit's model error."""

    level: float
    model_error: float
    noise: dict[str, tuple[float, float]] = field(default_factory=dict)  #: residual -> (std, tau [s])
    correlation_names: tuple[str, ...] = ()
    correlation: tuple[tuple[float, ...], ...] = ()  #: lag-0 correlation matrix (4 decimals)
    effective_residuals: float | None = None
    trials: tuple[EstimationTrial, ...] = ()
    window: dict[str, float] = field(default_factory=dict)  #: reference, lead and fit window [s]
    note: str = ""
    reference_flights: tuple[str, ...] = ()  #: components whose reference fault was flown

    @property
    def levels(self) -> dict[str, NoiseLevel]:
        return {n: NoiseLevel(float(s), float(t)) for n, (s, t) in self.noise.items()}

    @property
    def residual_correlation(self) -> ResidualCorrelation | None:
        if not self.correlation_names:
            return None
        m = np.asarray(self.correlation, dtype=float).reshape(len(self.correlation_names), -1)
        return ResidualCorrelation(self.correlation_names, m)


@dataclass(frozen=True)
class Calibration:
    """A unit's calibration: its thresholds and what isolation needs (what is cached)."""

    key: str
    level: float
    seeds: tuple[int, ...]
    residuals: dict[str, ResidualCalibration]
    in_sample_alarms: dict[str, int]  #: filtered alarms on the calibration flights themselves
    seconds: float
    sensitivity: dict[str, dict[str, float]] = field(
        default_factory=dict
    )  #: hypothesis -> residual -> response
    parameters: dict[str, float] = field(default_factory=dict)  #: identified values (empty: none)
    identification: Identification | None = None
    sequential: SequentialCalibration | None = None  #: the sequential detector, when used
    estimation: EstimationCalibration | None = None
    flights: tuple[str, ...] = ()  #: the calibration flights' names (recorded logs)
    monitored_s: float = 0.0  #: fault-free seconds calibrated on, after the settling and tare
    observers: ObserverCalibration | None = None  #: designed observer gains (scenario fdi.observer)
    cached: bool = field(default=False, compare=False)

    def table(self) -> dict[str, tuple[float, float, float]]:
        return {n: c.triple() for n, c in self.residuals.items()}

    @property
    def excluded(self) -> dict[str, str]:
        """Residual -> why it is not used for detection."""
        return {n: c.excluded for n, c in self.residuals.items() if c.excluded}

    def to_json(self) -> dict[str, Any]:
        """JSON data (:func:`read_calibration` reads it back)."""
        d = jsonable(self)
        d.pop("cached")
        return d


def read_calibration(data: Any) -> Calibration:
    """A stored calibration (:meth:`Calibration.to_json`), type-checked.

    Raises
    ------
    ValueError
        When the data are not a calibration.
    """
    return replace(from_data(Calibration, data), cached=True)


#: Below this share of completed calibration flights, calibration stops.
MIN_COMPLETED_SHARE = 0.5


@dataclass(frozen=True)
class CalibrationFlight:
    """A fault-free calibration flight's conditioned residuals (or why it failed).

    ``unit`` and ``index`` say which FDI unit it calibrates and where it stands in that
    unit's flight order (a campaign has several units; a single run has unit 0). Under the
    sequential policy it carries the flight's frames instead
    (:func:`testbed.run.detect.compensation.frames`).
    """

    index: int
    flight_seed: int
    time: np.ndarray | None
    residuals: dict[str, np.ndarray] | None
    failure: str | None = None
    unit: int = 0
    frames: Frames | None = None
    name: str = ""


def record_flight(
    unit: FdiUnit,
    flight: Flight,
    policy: ThresholdPolicy,
    *,
    index: int = 0,
    seed: int = 0,
    unit_index: int = 0,
) -> CalibrationFlight:
    """What :func:`calibrate_from` pools of one fault-free flight."""
    t = np.asarray(flight.time)
    if policy.sequential is not None:
        fr = flight_frames(unit, flight, policy.sequential)
        return CalibrationFlight(index, int(seed), t, None, None, unit_index, fr, flight.name)
    residuals = conditioned(unit, unit.evaluate(flight), t, policy)
    return CalibrationFlight(index, int(seed), t, residuals, None, unit_index, None, flight.name)


def calibration_flight(
    scenario: Scenario, unit: FdiUnit, seed: int, *, index: int = 0, unit_index: int = 0
) -> tuple[CalibrationFlight, SimulatedFlight]:
    """Fly ``scenario`` without its faults and record it (:func:`record_flight`).

    Returns the flight's record and the flight.
    """
    flight = fly_flight(scenario.fault_free(), unit, seed)
    if flight.diverged:
        return CalibrationFlight(
            index, int(seed), None, None, f"flight {flight.log.divergence}", unit_index
        ), flight
    return record_flight(
        unit, flight, scenario.fdi.thresholds, index=index, seed=seed, unit_index=unit_index
    ), flight


def calibrate_from(
    flights: Sequence[CalibrationFlight],
    policy: ThresholdPolicy,
    *,
    key: str = "",
    unit: FdiUnit | None = None,
    only: Sequence[str] | None = None,
    min_flights: int = 1,
) -> Calibration:
    """Thresholds of one FDI unit from its calibration flights: the one calibration rule,
    used by single runs, campaigns and replays alike.

    Flights are pooled in ``index`` order; flights that failed are left out. ``only`` names
    the residuals to calibrate (the others never alarm: a replayed flight's bank is what its
    channels can run); a residual needs finite data from ``min_flights`` flights.

    Raises
    ------
    SimulationError
        When fewer than half of the flights completed (the fault-free scenario is not
        flyable as configured), or no residual can be calibrated.
    """
    t0 = time.perf_counter()
    done = sorted((f for f in flights if f.failure is None), key=lambda f: f.index)
    if not flights or len(done) < max(1, MIN_COMPLETED_SHARE * len(flights)):
        reasons = "; ".join(f"{f.index}: {f.failure}" for f in flights if f.failure)
        raise SimulationError(
            f"only {len(done)} of {len(flights)} calibration flights completed ({reasons}): the fault-free "
            "scenario is not flyable as configured"
        )
    monitored = float(
        sum(
            max(0.0, float(f.time[-1]) - policy.live_from) for f in done if f.time is not None and len(f.time)
        )
    )
    names_of = [*(unit.names if unit is not None else ())]
    if policy.sequential is not None:
        if unit is None:
            raise SimulationError("the sequential calibration needs the FDI unit (unit=)")
        skip = {
            n: "not evaluable on the replayed flight"
            for n in unit.names
            if only is not None and n not in only
        }
        cal = _sequential_calibration(done, unit, policy, key, t0, skip)
        return replace(cal, flights=tuple(f.name for f in done), monitored_s=round(monitored, 3))
    assert done[0].residuals is not None
    names = names_of or list(done[0].residuals)
    unused: dict[str, str] = {}
    for n in names:
        if only is not None and n not in only:
            unused[n] = "not evaluable on the replayed flight"
            continue
        finite = 0  # flights with finite data on the residual
        for f in done:
            assert f.time is not None and f.residuals is not None
            finite += int(np.isfinite(f.residuals[n][f.time >= policy.live_from]).sum() >= 2)
        if finite < min_flights:
            unused[n] = f"not calibrated (data from fewer than {min_flights} flights)"
    usable = [n for n in names if n not in unused]
    if not usable:
        few = len(done) < min_flights
        raise SimulationError(
            f"calibration: no residual of the bank has data from {min_flights} calibration flights"
            + (
                f" (only {len(done)} given: a threshold from one flight is no calibration; give at least {min_flights})"
                if few
                else " (none can run on what they log)"
            )
        )
    pooled: dict[str, list[np.ndarray]] = {n: [] for n in usable}
    after: dict[str, list[np.ndarray]] = {n: [] for n in usable}
    tares: list[np.ndarray] = []
    for f in done:
        assert f.time is not None and f.residuals is not None
        live = f.time >= policy.live_from
        settled = f.time >= policy.settling
        tares.append(f.time[settled] < policy.live_from)
        for n in usable:
            pooled[n].append(f.residuals[n][live])
            after[n].append(f.residuals[n][settled])
    with np.errstate(all="ignore"):
        drift = {n: drift_ratio(after[n], tares) for n in usable}
    level, table = thresholds({n: np.concatenate(v) for n, v in pooled.items()}, policy, drift)
    table.update({n: ResidualCalibration.unused(n, why) for n, why in unused.items()})
    table = {n: table[n] for n in names}
    in_sample = dict.fromkeys(names, 0)
    for f in done:
        assert f.time is not None and f.residuals is not None
        for n in usable:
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
        flights=tuple(f.name for f in done),
        monitored_s=round(monitored, 3),
    )


def _sequential_calibration(
    done: Sequence[CalibrationFlight],
    unit: FdiUnit,
    policy: ThresholdPolicy,
    key: str,
    t0: float,
    skip: Mapping[str, str],
) -> Calibration:
    from .sequential import calibrate_sequential

    fr = [f.frames for f in done]
    assert all(x is not None for x in fr)
    sc = calibrate_sequential(fr, unit, policy, exclude=skip)  # type: ignore[arg-type]
    table = {}
    for n in unit.names:
        r = sc.tracker.noise_var.get(n)
        h = sc.thresholds.get(n, math.inf)
        table[n] = ResidualCalibration(
            name=n,
            mean=0.0,
            std=math.sqrt(r) if r else 1.0,
            quantile=h,
            threshold=h,
            peak=sc.peak.get(n, 0.0),
            samples=sum(len(f.frames.time) for f in done if f.frames is not None),
            excluded=sc.excluded.get(n, ""),
        )
    return Calibration(
        key=key,
        level=1.0 - sc.rate_per_hour / 3600.0,
        seeds=tuple(f.flight_seed for f in done),
        residuals=table,
        in_sample_alarms=dict.fromkeys(unit.names, 0),
        seconds=round(time.perf_counter() - t0, 3),
        sequential=sc,
    )


def calibrate(
    scenario: Scenario,
    unit: FdiUnit,
    seeds: Sequence[int],
    *,
    key: str = "",
    progress: Progress | None = None,
) -> tuple[Calibration, SimulatedFlight]:
    """Fly the fault-free scenario with each seed (in this process) and calibrate.

    Returns the calibration and the first completed flight (on which the fault sensitivity is
    emulated).

    Raises
    ------
    SimulationError
        If fewer than half of the calibration flights complete.
    """
    t0 = time.perf_counter()
    flights = []
    first: SimulatedFlight | None = None
    for i, seed in enumerate(seeds):
        t1 = time.perf_counter()
        record, flight = calibration_flight(scenario, unit, seed, index=i)
        flights.append(record)
        if record.failure is None and first is None:
            first = flight
        if progress:
            what = (
                f"{flight.time[-1]:.0f} s flown and evaluated" if record.failure is None else record.failure
            )
            progress(
                f"calibration flight {i + 1}/{len(seeds)} (seed {seed}): {what} in {time.perf_counter() - t1:.2f} s"
            )
    cal = calibrate_from(flights, scenario.fdi.thresholds, key=key, unit=unit)
    assert first is not None
    return replace(cal, seconds=round(time.perf_counter() - t0, 3)), first


__all__ = [
    "Calibration",
    "CalibrationFlight",
    "EstimationCalibration",
    "EstimationTrial",
    "calibrate",
    "calibrate_from",
    "calibration_flight",
    "read_calibration",
    "record_flight",
]
