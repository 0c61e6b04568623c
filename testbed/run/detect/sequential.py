"""Sequential detection: the unit's bias filter and CUSUM tests over a flight's frames.

Under ``fdi.thresholds.sequential`` each flight is reduced to frames of raw residuals and
their bias sensitivities (:func:`testbed.run.detect.compensation.frames`); the unit's bias
filter and the thresholds of its CUSUM tests, set for a false-alarm rate per flight hour, are
its :class:`SequentialCalibration` (computed by :mod:`testbed.run.calibrate.sequential`); a
flight is scored by :func:`detect_sequential`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from testbed.config import Sequential, ThresholdPolicy

from .bands import ResidualDetection, RunDetection, score_run
from .compensation import Frames, TrackerCalibration, frames, track

if TYPE_CHECKING:  # pragma: no cover
    from testbed.signals.flight import Flight

    from ..unit import FdiUnit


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


def flight_frames(unit: FdiUnit, flight: Flight, cfg: Sequential) -> Frames:
    """The frames of one flight under the unit's bank."""
    return frames(
        unit, np.asarray(flight.time), flight.inputs(unit.bank.inputs), cfg.rate, initial_fit=cfg.initial_fit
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
    unit: FdiUnit,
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
        unit.biases,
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
    for n in unit.names:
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
