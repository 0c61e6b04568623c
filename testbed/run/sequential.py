"""The FDI unit with identified parameters and sequential, rate-calibrated detection.

Two policy keys change how a unit is calibrated and how it detects, for single runs and
campaigns alike (the campaign only decides where the flights fly):

* ``fdi.identify``: the unit's parameters are identified on its first calibration flights
  (:func:`identify_unit`, after :func:`fdi.identify.identify`), each flight's sensor biases
  estimated as nuisance; the remaining flights set the thresholds;
* ``fdi.thresholds.sequential``: each flight is reduced to frames of raw residuals and their
  bias sensitivities (:func:`testbed.run.compensation.frames`); the unit's bias filter is
  calibrated on the fault-free flights and the thresholds of its CUSUM tests are set for a
  false-alarm rate per flight hour (:func:`calibrate_sequential`); a flight is scored by
  :func:`detect_sequential`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

from fdi.identify import Identification, identify
from fdi.noise import ARModel
from testbed.config import Identify, Scenario, Sequential, ThresholdPolicy
from testbed.errors import SimulationError

from .bank import FdiSetup
from .calibration import drift_ratio
from .compensation import (
    Frames,
    TrackerCalibration,
    bias_states,
    calibrate_tracker,
    frames,
    track,
    whiten_tracker,
)
from .detection import ResidualDetection, RunDetection, condition, score_run
from .extremes import rate_thresholds

Progress = Callable[[str], None]


# --------------------------------------------------------------------------- identification


def prior_std(fdi: FdiSetup, scenario: Scenario) -> dict[str, float]:
    """Prior standard deviation of each parameter the unit is uncertain about: the parameter
    error margin ``e`` of a factor U[1 - e, 1 + e] has a standard deviation of ``e / sqrt(3)``."""
    e = scenario.fdi.parameter_error
    nominal = fdi.model.symbolic.parameters if fdi.model.symbolic is not None else {}
    return {
        p: e / math.sqrt(3.0) * abs(float(nominal[p]))
        for p, f in fdi.factors.items()
        if f != 1.0 and p in nominal and nominal[p] != 0
    }


def identify_unit(
    fdi: FdiSetup,
    logs: Sequence[Any],
    scenario: Scenario,
    cfg: Identify,
    *,
    held_out: Sequence[Any] = (),
    progress: Progress | None = None,
) -> tuple[FdiSetup, Identification]:
    """The unit with its parameters identified on fault-free flight logs.

    Residuals that drift without bound on these flights (the calibration's drift rule) are
    not fitted; every sensor with a datasheet bias gets a bias per flight as nuisance.

    Raises
    ------
    SimulationError
        When no prior uncertainty is declared (``parameter_error`` 0): nothing to identify.
    """
    prior = prior_std(fdi, scenario)
    if not prior:
        raise SimulationError(
            "fdi.identify: the unit has no uncertain parameter (fdi.parameter_error is 0): nothing to identify"
        )
    policy = scenario.fdi.thresholds
    segments = [(np.asarray(log.time), fdi.binding.signals_from(log, fdi.bank.inputs)) for log in logs]
    kept = [n for n in fdi.names if _bounded(fdi, n, logs, policy)]
    out = identify(
        fdi.bank,
        segments,
        prior_std=prior,
        held_out=[(np.asarray(log.time), fdi.binding.signals_from(log, fdi.bank.inputs)) for log in held_out],
        skip=policy.settling,
        wrap=sorted(fdi.angle_residuals),
        decimate=cfg.decimate,
        iterations=cfg.iterations,
        informed=cfg.informed,
        max_shift=cfg.max_shift,
        residuals=kept,
        segment_biases={b.variable: b.std for b in bias_states(fdi)},
        progress=progress,
    )
    values = dict(fdi.parameters)
    values.update({p: e.estimate for p, e in out.estimates.items() if e.informed})
    nominal = fdi.model.symbolic.parameters if fdi.model.symbolic is not None else {}
    factors = {k: (v / nominal[k] if nominal.get(k) else 1.0) for k, v in values.items()}
    return replace(fdi, bank=fdi.bank.with_parameters(values), parameters=values, factors=factors), out


def _bounded(fdi: FdiSetup, name: str, logs: Sequence[Any], policy: ThresholdPolicy) -> bool:
    series, tare = [], None
    for log in logs:
        r = condition(
            fdi.bank.run(log.time, fdi.binding.signals_from(log, fdi.bank.inputs)).residuals[name],
            log.time,
            settling=policy.settling,
            baseline=policy.baseline,
            angle=name in fdi.angle_residuals,
        )
        settled = log.time >= policy.settling
        series.append(r[settled])
        tare = log.time[settled] < policy.live_from
    if tare is None or not all(np.isfinite(s).mean() > 0.99 for s in series):
        return False
    return drift_ratio(series, tare) <= policy.drift_limit


# --------------------------------------------------------------------------- calibration

#: A residual is tested only when its innovations' correlation time is under 1 / MEMORY of the
#: monitored calibration flight: then a flight holds at least MEMORY independent stretches of
#: it, and its maxima over the flight are what the calibration saw.
MEMORY = 10.0


@dataclass(frozen=True)
class SequentialCalibration:
    """A unit's sequential detector: its bias filter, its thresholds and how they were set."""

    tracker: TrackerCalibration
    thresholds: dict[str, float]  #: residual -> CUSUM threshold h
    excluded: dict[str, str]  #: residual -> why it is not tested
    rate_per_hour: float
    methods: dict[str, str]  #: residual -> "empirical" or "gev"
    exposure_h: float
    blocks: int
    warnings: tuple[str, ...]
    peak: dict[str, float]  #: residual -> largest fault-free statistic seen in calibration
    rate_interval: tuple[float, float] = (0.0, math.inf)  #: 95 % interval of the bank's rate [1/h]
    flight_s: float = math.inf  #: longest calibration flight [s]: the rule of exclusion holds that long

    def length_warning(self, duration: float) -> str | None:
        """A warning when a flight outlasts the calibration flights (a residual the
        stationarity rule kept may still drift beyond what they showed)."""
        if math.isfinite(self.flight_s) and duration > 1.05 * self.flight_s:
            return (
                f"the flight lasts {duration:.0f} s, longer than the calibration flights ({self.flight_s:.0f} s): "
                "the exclusion of drifting residuals and the false-alarm rate were shown only that long"
            )
        return None

    def to_json(self) -> dict[str, Any]:
        d = asdict(self)
        d["tracker"]["residuals"] = list(self.tracker.residuals)
        d["tracker"]["ar"] = {n: m.to_json() for n, m in self.tracker.ar.items()}
        d["warnings"] = list(self.warnings)
        d["rate_interval"] = [v if math.isfinite(v) else "inf" for v in self.rate_interval]
        d["flight_s"] = self.flight_s if math.isfinite(self.flight_s) else "inf"
        return d

    @classmethod
    def from_json(cls, d: Mapping[str, Any]) -> SequentialCalibration:
        t = d["tracker"]
        tracker = TrackerCalibration(
            tuple(t["residuals"]),
            dict(t["noise_var"]),
            dict(t["spread"]),
            dict(t["offset_std"]),
            {n: ARModel.from_json(m) for n, m in t.get("ar", {}).items()},
        )
        return cls(
            tracker=tracker,
            thresholds=dict(d["thresholds"]),
            excluded=dict(d["excluded"]),
            rate_per_hour=float(d["rate_per_hour"]),
            methods=dict(d["methods"]),
            exposure_h=float(d["exposure_h"]),
            blocks=int(d["blocks"]),
            warnings=tuple(d["warnings"]),
            peak=dict(d["peak"]),
            rate_interval=tuple(float(v) for v in d.get("rate_interval", (0.0, math.inf))),  # type: ignore[arg-type]
            flight_s=float(d.get("flight_s", math.inf)),
        )


def flight_frames(fdi: FdiSetup, log: Any, cfg: Sequential) -> Frames:
    """The frames of one flight log under the unit's bank."""
    return frames(fdi, np.asarray(log.time), fdi.binding.signals_from(log, fdi.bank.inputs), cfg.rate)


def calibrate_sequential(
    fr: Sequence[Frames], fdi: FdiSetup, policy: ThresholdPolicy
) -> SequentialCalibration:
    """The bias filter and rate-set CUSUM thresholds of a unit, from fault-free flights' frames.

    Residuals that are not finite, or whose normalised innovations are not stationary on these
    flights (an AR unit root, ``sequential.stationarity_limit``; the calibration flights are as
    long as the flights the unit scores) are excluded.

    Raises
    ------
    SimulationError
        No flight, or no residual left to test.
    """
    cfg = policy.sequential
    assert cfg is not None
    if not fr:
        raise SimulationError("sequential calibration needs fault-free flights")
    excluded: dict[str, str] = {}
    for n in fdi.names:
        if not all(np.isfinite(f.residuals[n]).mean() > 0.99 for f in fr):
            excluded[n] = "not finite"
    biases = bias_states(fdi)
    kw = dict(settling=policy.settling, live_from=policy.live_from)
    wk = dict(
        max_order=max(1, cfg.whiten), noise_window=cfg.noise_window, adapt=cfg.adapt_noise, gate=cfg.gate
    )
    # the innovations' noise model whitens them and tells the residuals whose drift the filter
    # cannot hold (a unit root: integrating residuals on flights this long); the filter is
    # calibrated again without those, until none is left. A correlation time tau = frame /
    # (1 - sum a) is only shown stationary by flights many times longer: over a tenth of the
    # monitored calibration flight (or the fixed limit), the residual is not tested
    frame_s = float(np.median([np.median(np.diff(f.time)) for f in fr if len(f.time) > 1]))
    monitored = float(np.median([f.time[-1] - max(policy.live_from, f.time[0]) for f in fr]))
    by_length = 1.0 - frame_s / (monitored / MEMORY) if monitored > 0 else 0.0
    limit = min(cfg.stationarity_limit, by_length)
    limit_why = (
        f"a tenth of the {monitored:.0f} s monitored on the calibration flights"
        if by_length < cfg.stationarity_limit
        else f"the stationarity limit {cfg.stationarity_limit:g}"
    )
    # each pass excludes at least one residual, so it ends within len(names) + 1 passes
    for _ in range(len(fdi.names) + 1):
        tracker = calibrate_tracker(fr, biases, exclude=list(excluded), **kw)
        for n in fdi.names:
            if n not in excluded and n not in tracker.residuals:
                excluded[n] = "degenerate"
        if not tracker.residuals:
            raise SimulationError(
                "sequential calibration: every residual is excluded (drifting, degenerate or not finite)"
            )
        tracker = whiten_tracker(fr, tracker, biases, **kw, **wk)
        drifting = {n: sum(m.coefficients) for n, m in tracker.ar.items() if sum(m.coefficients) > limit}
        if not drifting:
            break
        for n, a in drifting.items():
            tau = frame_s / (1.0 - a) if a < 1 else math.inf
            excluded[n] = (
                f"drifting (innovations' AR coefficients sum to {a:.3f}: a correlation time of "
                f"{tau:.0f} s, over {limit_why})"
            )
    else:
        raise SimulationError(
            "sequential calibration: residuals kept drifting after every pass of the stationarity rule"
        )
    if not cfg.whiten:
        tracker = replace(tracker, ar={})
    stats = []
    for f in fr:
        run = track(
            f,
            tracker,
            biases,
            settling=policy.settling,
            live_from=policy.live_from,
            drift=cfg.drift,
            noise_window=cfg.noise_window,
            adapt=cfg.adapt_noise,
            gate=cfg.gate,
        )
        stats.append((f.time, run.g))
    th = rate_thresholds(
        stats, rate_per_hour=cfg.false_alarms_per_hour, live_from=policy.live_from, block_s=cfg.block
    )
    peak = {n: float(max(np.max(g[n]) for _, g in stats)) for n in tracker.residuals}
    return SequentialCalibration(
        tracker=tracker,
        thresholds=th.thresholds,
        excluded=excluded,
        rate_per_hour=th.rate_per_hour,
        methods=th.methods,
        exposure_h=th.exposure_h,
        blocks=th.blocks,
        warnings=th.warnings,
        peak=peak,
        rate_interval=th.rate_interval,
        flight_s=max(float(f.time[-1] - f.time[0]) for f in fr if len(f.time)),
    )


# --------------------------------------------------------------------------- detection


@dataclass
class SequentialRun:
    """A flight scored by the sequential detector, at the log's own rate for the outputs."""

    detection: RunDetection
    residuals: dict[str, np.ndarray]  #: normalised innovation, held between frames
    ratios: dict[str, np.ndarray]  #: CUSUM statistic over its threshold, held
    alarms: dict[str, np.ndarray]  #: filtered alarm, held
    frozen_at: float | None


def _hold(frame_time: np.ndarray, values: np.ndarray, time: np.ndarray, fill: float) -> np.ndarray:
    idx = np.searchsorted(frame_time, time, side="right") - 1
    out = np.full(len(time), fill, dtype=float)
    ok = idx >= 0
    out[ok] = np.asarray(values, dtype=float)[idx[ok]]
    return out


def detect_sequential(
    fr: Frames,
    time: np.ndarray,
    cal: SequentialCalibration,
    fdi: FdiSetup,
    policy: ThresholdPolicy,
    *,
    onset: float | None,
) -> SequentialRun:
    """Run the unit's bias filter and CUSUM tests over one flight and score the alarms."""
    cfg = policy.sequential
    assert cfg is not None
    run = track(
        fr,
        cal.tracker,
        bias_states(fdi),
        settling=policy.settling,
        live_from=policy.live_from,
        drift=cfg.drift,
        thresholds=cal.thresholds,
        noise_window=cfg.noise_window,
        adapt=cfg.adapt_noise,
        gate=cfg.gate,
    )
    t = np.asarray(time, dtype=float)
    live = t >= policy.live_from
    pre = live & (t < onset) if onset is not None else live
    dets, residuals, ratios, alarms = [], {}, {}, {}
    for n in fdi.names:
        if n in run.alarms:
            a = run.alarms[n]
            edges = fr.time[np.flatnonzero(a & ~np.concatenate(([False], a[:-1])))]
            h = cal.thresholds[n]
            ratio_f = run.g[n] / h if h > 0 and math.isfinite(h) else np.zeros(len(fr.time))
            residuals[n] = _hold(fr.time, np.nan_to_num(run.z[n], nan=0.0), t, 0.0)
            ratios[n] = _hold(fr.time, ratio_f, t, 0.0)
            alarms[n] = _hold(fr.time, a.astype(float), t, 0.0) > 0.5
        else:
            edges = np.zeros(0)
            residuals[n] = np.zeros(len(t))
            ratios[n] = np.zeros(len(t))
            alarms[n] = np.zeros(len(t), dtype=bool)
        times = tuple(round(float(x), 6) for x in edges)
        after = [x for x in times if onset is not None and x >= onset - 1e-9]
        before = [x for x in times if onset is None or x < onset - 1e-9]
        dets.append(
            ResidualDetection(
                name=n,
                alarm_times=times,
                first_alarm=times[0] if times else None,
                first_alarm_after_onset=after[0] if after else None,
                false_alarms=len(before),
                peak_ratio=float(ratios[n][live].max()) if live.any() else 0.0,
                peak_ratio_before_onset=float(ratios[n][pre].max()) if pre.any() else 0.0,
                flagged=0,
            )
        )
    end = float(t[-1]) if len(t) else 0.0
    detection = score_run(dets, onset=onset, settling=policy.live_from, end=end)
    return SequentialRun(detection, residuals, ratios, alarms, run.frozen_at)
