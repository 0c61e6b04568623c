"""Calibration of the sequential detector: the bias filter and rate-set CUSUM thresholds.

The unit's bias filter is calibrated on fault-free flights' frames, the innovations whitened
by an AR noise model, and the thresholds of its CUSUM tests set for a false-alarm rate per
flight hour (:func:`testbed.run.calibrate.extremes.rate_thresholds`). Residuals whose
innovations are not stationary on these flights are not tested.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import TypedDict

import numpy as np

from testbed.config import ThresholdPolicy
from testbed.errors import SimulationError

from ..detect.compensation import Frames, calibrate_tracker, track, whiten_tracker
from ..detect.sequential import SequentialCalibration
from ..unit import FdiUnit
from .extremes import rate_thresholds

#: A residual is tested only when its innovations' correlation time is under 1 / MEMORY of the
#: monitored calibration flight: then a flight holds at least MEMORY independent stretches of
#: it, and its maxima over the flight are what the calibration saw.
MEMORY = 10.0


class _Timing(TypedDict):
    """When the filter's monitoring starts (keyword arguments of the tracker's calibration)."""

    settling: float
    live_from: float


class _Whitening(TypedDict):
    """The keyword arguments of :func:`whiten_tracker` beyond :class:`_Timing`."""

    max_order: int
    noise_window: float
    adapt: bool
    gate: float


def calibrate_sequential(
    fr: Sequence[Frames], unit: FdiUnit, policy: ThresholdPolicy, *, exclude: Mapping[str, str] | None = None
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
    excluded: dict[str, str] = dict(exclude or {})
    for n in unit.names:
        if n not in excluded and not all(np.isfinite(f.residuals[n]).mean() > 0.99 for f in fr):
            excluded[n] = "not finite"
    biases = unit.biases
    kw: _Timing = {"settling": policy.settling, "live_from": policy.live_from}
    wk: _Whitening = {
        "max_order": max(1, cfg.whiten),
        "noise_window": cfg.noise_window,
        "adapt": cfg.adapt_noise,
        "gate": cfg.gate,
    }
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
    for _ in range(len(unit.names) + 1):
        tracker = calibrate_tracker(fr, biases, exclude=list(excluded), **kw)
        for n in unit.names:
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
