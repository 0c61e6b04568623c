"""Threshold calibration on fault-free flights of the same scenario.

The scenario is flown without its faults with ``calibration_flights`` seeds derived from the
root seed (``SeedSequence(root).spawn``), and the residual bank (same FDI unit: same
perturbed parameters) is evaluated on each (:func:`calibration_flight`). One rule,
:func:`calibrate_from`, turns any unit's flights into thresholds, whether a single run
flew them in this process or a campaign on a cluster. Per residual ``i`` of a bank of
``m``, over the pooled samples after the settling window:

    mean_i, std_i                     of r_i
    z_i = (r_i - mean_i) / std_i      normalised residual
    level = 1 - false_alarm_budget / m                  (budget split across residuals)
    J_i = margin * Q(|z_i|, level)    empirical quantile (or the normal one)

The threshold band is ``mean_i +- J_i std_i``. The temporal filter then acts on the
exceedances. A residual with no spread (identically constant: a degenerate generator)
gets an infinite threshold and never alarms.

References
----------
M. Basseville and I. Nikiforov, *Detection of Abrupt Changes: Theory and Application*,
Prentice Hall, 1993 (CUSUM, the false-alarm budget of a bank of tests).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np
from scipy.stats import norm

from testbed.config import Scenario, ThresholdPolicy
from testbed.errors import SimulationError
from testbed.truth import FlightLog, TruthModel

from .bank import FdiSetup
from .detection import exceedance_ratio, filtered_alarm, rising_edges

Progress = Callable[[str], None]


@dataclass(frozen=True)
class ResidualCalibration:
    """Threshold of one residual."""

    name: str
    mean: float
    std: float
    quantile: float  #: Q(|z|, level) before the margin
    threshold: float  #: J = margin * quantile, in units of std
    peak: float  #: largest |z| seen in calibration
    samples: int
    excluded: str = ""  #: why the residual is not used: "degenerate" (no spread) or "drifting"
    drift_ratio: float = 0.0  #: largest late-flight offset across calibration flights / noise

    @property
    def band(self) -> tuple[float, float]:
        """Threshold band in residual units."""
        if not math.isfinite(self.threshold):
            return (-math.inf, math.inf)
        return (self.mean - self.threshold * self.std, self.mean + self.threshold * self.std)

    def triple(self) -> tuple[float, float, float]:
        return (self.mean, self.std, self.threshold)


@dataclass(frozen=True)
class Calibration:
    """Thresholds of a bank (what is cached)."""

    key: str
    level: float
    seeds: tuple[int, ...]
    residuals: dict[str, ResidualCalibration]
    in_sample_alarms: dict[str, int]  #: filtered alarms on the calibration flights themselves
    seconds: float
    sensitivity: dict[str, dict[str, float]] = field(default_factory=dict)
    parameters: dict[str, float] = field(default_factory=dict)  #: identified values (empty: none)
    identification: dict[str, Any] = field(default_factory=dict)  #: the identification's report
    sequential: dict[str, Any] = field(default_factory=dict)  #: the sequential detector, when used
    cached: bool = False

    def table(self) -> dict[str, tuple[float, float, float]]:
        return {n: c.triple() for n, c in self.residuals.items()}

    def to_json(self) -> dict[str, Any]:
        d = asdict(self)
        d.pop("cached")
        d["residuals"] = {
            n: {
                k: (v if not (isinstance(v, float) and math.isinf(v)) else "inf")
                for k, v in asdict(c).items()
            }
            for n, c in self.residuals.items()
        }
        return d

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> Calibration:
        res = {}
        for n, c in d["residuals"].items():
            c = {k: (math.inf if v == "inf" else v) for k, v in c.items()}
            res[n] = ResidualCalibration(**c)
        return cls(
            key=d["key"],
            level=d["level"],
            seeds=tuple(d["seeds"]),
            residuals=res,
            in_sample_alarms=dict(d["in_sample_alarms"]),
            seconds=d["seconds"],
            sensitivity={k: dict(v) for k, v in d.get("sensitivity", {}).items()},
            parameters=dict(d.get("parameters", {})),
            identification=dict(d.get("identification", {})),
            sequential=dict(d.get("sequential", {})),
            cached=True,
        )


#: Below this share of completed calibration flights, calibration stops.
MIN_COMPLETED_SHARE = 0.5


@dataclass(frozen=True)
class CalibrationFlight:
    """A fault-free calibration flight's conditioned residuals (or why it failed).

    ``unit`` and ``index`` say which FDI unit it calibrates and where it stands in that
    unit's flight order (a campaign has several units; a single run has unit 0). Under the
    sequential policy it carries the flight's frames instead
    (:func:`testbed.run.compensation.frames`).
    """

    index: int
    flight_seed: int
    time: np.ndarray | None
    residuals: dict[str, np.ndarray] | None
    failure: str | None = None
    unit: int = 0
    frames: Any = None


def fly(scenario: Scenario, seed: int) -> FlightLog:
    """Fly the scenario's truth configuration with one seed."""
    with TruthModel(scenario.truth) as model:
        model.reset(seed=seed)
        return model.run()


def calibration_flight(
    scenario: Scenario, fdi: FdiSetup, seed: int, *, index: int = 0, unit: int = 0
) -> tuple[CalibrationFlight, FlightLog]:
    """Fly ``scenario`` without its faults and condition the bank's residuals on it.

    Returns the flight's record (what :func:`calibrate_from` pools) and its log.
    """
    log = fly(scenario.fault_free(), seed)
    if log.diverged:
        return CalibrationFlight(index, int(seed), None, None, f"flight {log.divergence}", unit), log
    policy = scenario.fdi.thresholds
    if policy.sequential is not None:
        from .sequential import flight_frames

        fr = flight_frames(fdi, log, policy.sequential)
        return CalibrationFlight(index, int(seed), np.asarray(log.time), None, None, unit, fr), log
    residuals = fdi.conditioned(fdi.evaluate(log), log.time, policy)
    return CalibrationFlight(index, int(seed), np.asarray(log.time), residuals, None, unit), log


def drift_ratio(flights: Sequence[np.ndarray], baseline: np.ndarray) -> float:
    """Largest |mean of the last 10 % of a flight| over the noise (std in the tare window)."""
    noise = [float(np.nanstd(f[baseline])) for f in flights if baseline.any()]
    n = float(np.median(noise)) if noise else 0.0
    late = []
    for f in flights:
        k = max(1, len(f) // 10)
        tail = f[-k:]
        tail = tail[np.isfinite(tail)]
        if len(tail):
            late.append(abs(float(tail.mean())))
    if not late:
        return 0.0
    return max(late) / n if n > 0 else (math.inf if max(late) > 0 else 0.0)


def thresholds(
    samples: dict[str, np.ndarray], policy: ThresholdPolicy, drift: dict[str, float] | None = None
) -> tuple[float, dict[str, ResidualCalibration]]:
    """Per-residual thresholds from pooled fault-free samples (after ``live_from``).

    ``drift`` gives each residual's drift ratio; those above ``policy.drift_limit`` are
    excluded. The budget is split over the residuals that are used.
    """
    drift = drift or {}
    usable = [n for n in samples if drift.get(n, 0.0) <= policy.drift_limit]
    m = max(1, len(usable))
    alpha_i = policy.false_alarm_budget / m
    level = 1.0 - alpha_i
    out = {}
    for name, x in samples.items():
        x = x[np.isfinite(x)]
        if len(x) < 2:
            raise SimulationError(f"residual '{name}': no finite calibration samples")
        mean = float(x.mean())
        std = float(x.std())
        d = round(float(drift.get(name, 0.0)), 3) if math.isfinite(drift.get(name, 0.0)) else math.inf
        if not std > 1e-9 * max(1.0, abs(mean)):
            out[name] = ResidualCalibration(name, mean, 1.0, math.inf, math.inf, 0.0, len(x), "degenerate", d)
            continue
        if name not in usable:
            out[name] = ResidualCalibration(name, mean, std, math.inf, math.inf, 0.0, len(x), "drifting", d)
            continue
        z = np.abs(x - mean) / std
        if policy.quantile == "empirical":
            q = float(np.quantile(z, level, method="higher"))
        else:
            q = float(norm.ppf(1.0 - alpha_i / 2.0))
        out[name] = ResidualCalibration(
            name=name,
            mean=mean,
            std=std,
            quantile=q,
            threshold=policy.margin * q,
            peak=float(z.max()),
            samples=len(x),
            drift_ratio=d,
        )
    return level, out


def calibrate_from(
    flights: Sequence[CalibrationFlight],
    policy: ThresholdPolicy,
    *,
    key: str = "",
    fdi: FdiSetup | None = None,
) -> Calibration:
    """Thresholds of one FDI unit from its calibration flights: the one calibration rule,
    used by single runs and campaigns alike (a campaign only decides where flights fly).

    Flights are pooled in ``index`` order; flights that failed are left out.

    Raises
    ------
    SimulationError
        When fewer than half of the flights completed (the fault-free scenario is not
        flyable as configured).
    """
    t0 = time.perf_counter()
    done = sorted((f for f in flights if f.failure is None), key=lambda f: f.index)
    if not flights or len(done) < max(1, MIN_COMPLETED_SHARE * len(flights)):
        reasons = "; ".join(f"{f.index}: {f.failure}" for f in flights if f.failure)
        raise SimulationError(
            f"only {len(done)} of {len(flights)} calibration flights completed ({reasons}): the fault-free "
            "scenario is not flyable as configured"
        )
    if policy.sequential is not None:
        if fdi is None:
            raise SimulationError("the sequential calibration needs the FDI unit (fdi=)")
        return _sequential_calibration(done, fdi, policy, key, t0)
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


def _sequential_calibration(
    done: Sequence[CalibrationFlight], fdi: FdiSetup, policy: ThresholdPolicy, key: str, t0: float
) -> Calibration:
    from .sequential import calibrate_sequential

    sc = calibrate_sequential([f.frames for f in done], fdi, policy)
    table = {}
    for n in fdi.names:
        r = sc.tracker.noise_var.get(n)
        h = sc.thresholds.get(n, math.inf)
        table[n] = ResidualCalibration(
            name=n,
            mean=0.0,
            std=math.sqrt(r) if r else 1.0,
            quantile=h,
            threshold=h,
            peak=sc.peak.get(n, 0.0),
            samples=sum(len(f.frames.time) for f in done),
            excluded=sc.excluded.get(n, ""),
        )
    return Calibration(
        key=key,
        level=1.0 - sc.rate_per_hour / 3600.0,
        seeds=tuple(f.flight_seed for f in done),
        residuals=table,
        in_sample_alarms=dict.fromkeys(fdi.names, 0),
        seconds=round(time.perf_counter() - t0, 3),
        sequential=sc.to_json(),
    )


def calibrate(
    scenario: Scenario,
    fdi: FdiSetup,
    seeds: Sequence[int],
    *,
    key: str = "",
    progress: Progress | None = None,
) -> tuple[Calibration, FlightLog]:
    """Fly the fault-free scenario with each seed (in this process) and calibrate.

    Returns the calibration and the log of the first completed flight (on which the fault
    sensitivity is emulated).

    Raises
    ------
    SimulationError
        If fewer than half of the calibration flights complete.
    """
    t0 = time.perf_counter()
    flights = []
    first: FlightLog | None = None
    for i, seed in enumerate(seeds):
        t1 = time.perf_counter()
        flight, log = calibration_flight(scenario, fdi, seed, index=i)
        flights.append(flight)
        if flight.failure is None and first is None:
            first = log
        if progress:
            what = f"{log.time[-1]:.0f} s flown and evaluated" if flight.failure is None else flight.failure
            progress(
                f"calibration flight {i + 1}/{len(seeds)} (seed {seed}): {what} in {time.perf_counter() - t1:.2f} s"
            )
    cal = calibrate_from(flights, scenario.fdi.thresholds, key=key, fdi=fdi)
    assert first is not None
    return replace(cal, seconds=round(time.perf_counter() - t0, 3)), first
