"""Detection: normalised residuals, per-sample exceedance, temporal filter, alarm scoring.

For residual ``i`` with calibration (mean ``mu_i``, std ``s_i``, threshold ``J_i``):

    z_i(t) = (r_i(t) - mu_i) / s_i          normalised residual
    u_i(t) = |z_i(t)| / J_i                 > 1: outside the threshold band mu_i +- J_i s_i

The per-sample exceedances ``u > 1`` then pass a temporal filter, because per-sample
thresholds alone raise hundreds of false alarms per hour (at 100 Hz, a per-sample false-alarm
probability of 1e-3 is 360 alarms an hour). The filters are elementary change detectors
(Basseville and Nikiforov [1]_, ch. 2):

* persistence k-of-n: the alarm is on while at least k of the last n samples exceed;
* CUSUM: ``g = max(0, g + (u - drift) dt)``, the alarm is on while ``g > h``.

Samples before the settling window, and samples that are not finite (sensor dropout,
solver domain error), never exceed. An *alarm* is a rising edge of the filtered signal.
Scoring follows the DX / DAMADICS conventions: a false alarm is an alarm before the fault
onset (or any alarm in a fault-free run); the detection time is the first alarm at or
after the onset; the delay is detection time minus onset.

References
----------
.. [1] M. Basseville and I. V. Nikiforov, *Detection of Abrupt Changes: Theory and
   Application*, Prentice Hall, 1993.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.signal import lfilter

from testbed.config import Cusum, Persistence, TemporalFilter, ThresholdPolicy

if TYPE_CHECKING:  # pragma: no cover
    from fdi.numeric import BankResult

    from ..unit import FdiUnit


def persistence(exceed: np.ndarray, k: int, n: int) -> np.ndarray:
    """True where at least ``k`` of the last ``n`` samples (this one included) exceed.

    Examples
    --------
    >>> persistence(np.array([1, 1, 0, 1, 1, 1, 0, 0], bool), 2, 3).astype(int).tolist()
    [0, 1, 1, 1, 1, 1, 1, 0]
    """
    x = np.asarray(exceed, dtype=np.int64)
    c = np.cumsum(x)
    window = c.copy()
    window[n:] = c[n:] - c[:-n]
    return window >= k


def cusum(u: np.ndarray, drift: float, h: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided CUSUM of ``u``: (alarm mask ``g > h``, statistic ``g``).

    Examples
    --------
    >>> alarm, g = cusum(np.array([0.0, 3.0, 3.0, 0.0, 0.0]), drift=1.0, h=2.5, dt=1.0)
    >>> g.tolist(), alarm.astype(int).tolist()
    ([0.0, 2.0, 4.0, 3.0, 2.0], [0, 0, 1, 1, 0])
    """
    inc = (np.asarray(u, dtype=float) - drift) * dt
    g = np.empty(len(inc))
    acc = 0.0
    for i, x in enumerate(inc.tolist()):
        acc = acc + x
        if acc < 0.0:
            acc = 0.0
        g[i] = acc
    return g > h, g


def wrap(x: np.ndarray) -> np.ndarray:
    """Angles wrapped to (-pi, pi] (NaN stays NaN)."""
    return np.angle(np.exp(1j * np.asarray(x, dtype=float)))


def condition(
    r: np.ndarray,
    time: np.ndarray,
    *,
    settling: float,
    baseline: float,
    angle: bool = False,
    lowpass: float = 0.0,
) -> np.ndarray:
    """Tare a residual: subtract its median over ``[settling, settling + baseline)``.

    ``angle`` residuals (differences of two angles) are wrapped to (-pi, pi] and tared by
    their circular mean. With ``lowpass`` > 0 the tared residual then passes
    :func:`lowpass_filter`.
    """
    x = np.asarray(r, dtype=float)
    w = (time >= settling) & (time < settling + baseline) & np.isfinite(x)
    if angle:
        x = wrap(x)
        if baseline > 0 and w.any():
            x = wrap(x - float(np.angle(np.mean(np.exp(1j * x[w])))))
    elif baseline > 0 and w.any():
        x = x - float(np.median(x[w]))
    return lowpass_filter(x, time, lowpass) if lowpass > 0 else x


def sample_period(time: np.ndarray) -> float:
    """The time step of a log: its first step (known after two samples, so an on-board
    implementation has the same number); 1 for a single sample."""
    return float(time[1] - time[0]) if len(time) > 1 else 1.0


def lowpass_coefficients(time: np.ndarray, tau: float) -> np.ndarray:
    """Per-sample gains ``a_k = h / (tau + h)`` of :func:`lowpass_filter`.

    On a uniform grid (every step within 1e-9 of the first) every sample uses the first
    step's gain, as an on-board filter running at a fixed rate does; otherwise each sample
    uses its own step (the first sample the second's).
    """
    t = np.asarray(time, dtype=float)
    if len(t) < 2:
        return np.ones(len(t))
    h0 = sample_period(t)
    h = np.diff(t)
    if np.all(np.abs(h - h0) <= 1e-9 * abs(h0)):
        return np.full(len(t), h0 / (tau + h0))
    a = h / (tau + h)
    return np.concatenate(([a[0]], a))


def lowpass_filter(x: np.ndarray, time: np.ndarray, tau: float) -> np.ndarray:
    """Causal first-order low-pass, ``y_k = a_k x_k + (1 - a_k) y_(k-1)``, ``y_(-1) = x_0``.

    The gains are :func:`lowpass_coefficients`. The filter starts at the first finite sample;
    a non-finite sample stays non-finite in the output (flagged) and leaves the filter state
    unchanged. The same recursion runs on board, sample by sample, with the same numbers.

    Examples
    --------
    >>> lowpass_filter(np.array([0.0, 1.0, 1.0, np.nan, 1.0]), np.arange(5.0), 1.0).tolist()
    [0.0, 0.5, 0.75, nan, 0.875]
    """
    x = np.asarray(x, dtype=float)
    if len(x) == 0:
        return x.copy()
    a = lowpass_coefficients(time, tau)
    if np.isfinite(x).all() and np.all(a == a[0]):
        a0 = float(a[0])  # one IIR call: the same recursion, the same rounding
        return lfilter([a0], [1.0, -(1.0 - a0)], x, zi=[(1.0 - a0) * x[0]])[0]
    y = np.empty_like(x)
    state = math.nan
    for k, (xk, ak) in enumerate(zip(x.tolist(), a.tolist(), strict=True)):
        if not math.isfinite(xk):
            y[k] = math.nan
            continue
        if state != state:
            state = xk
        state = ak * xk + (1.0 - ak) * state
        y[k] = state
    return y


def exceedance_ratio(r: np.ndarray, mean: float, std: float, threshold: float) -> np.ndarray:
    """``u = |r - mean| / (std * threshold)``, with non-finite samples set to 0."""
    u = np.abs(np.asarray(r, dtype=float) - mean) / (std * threshold)
    return np.where(np.isfinite(u), u, 0.0)


def filtered_alarm(
    u: np.ndarray, time: np.ndarray, flt: TemporalFilter, settling: float
) -> tuple[np.ndarray, np.ndarray]:
    """(alarm mask, filter statistic) of an exceedance ratio; nothing before ``settling``."""
    u = np.where(time >= settling, u, 0.0)
    if isinstance(flt, Persistence):
        exceed = u > 1.0
        alarm = persistence(exceed, flt.k, flt.n)
        stat = np.convolve(exceed.astype(float), np.ones(flt.n), mode="full")[: len(u)] / flt.k
        return alarm & (time >= settling), stat
    assert isinstance(flt, Cusum)
    alarm, g = cusum(u, flt.drift, flt.h, sample_period(time))
    return alarm & (time >= settling), g / flt.h


def rising_edges(mask: np.ndarray) -> np.ndarray:
    """Indices where ``mask`` turns on."""
    m = np.asarray(mask, dtype=bool)
    prev = np.concatenate(([False], m[:-1]))
    return np.flatnonzero(m & ~prev)


@dataclass(frozen=True)
class ResidualDetection:
    """Alarms of one residual over a run."""

    name: str
    alarm_times: tuple[float, ...]  #: rising edges of the filtered alarm [s]
    first_alarm: float | None
    first_alarm_after_onset: float | None
    false_alarms: int  #: alarms before the onset (all of them when fault-free)
    peak_ratio: float  #: max of |z| / J after settling (1 = band edge)
    peak_ratio_before_onset: float
    flagged: int  #: samples the solver flagged (fallback, domain error)

    @property
    def triggered(self) -> bool:
        return self.first_alarm is not None


def detect_residual(
    name: str,
    time: np.ndarray,
    u: np.ndarray,
    alarm: np.ndarray,
    *,
    settling: float,
    onset: float | None,
    flags: np.ndarray | None = None,
) -> ResidualDetection:
    """Score one residual's alarm mask against the fault onset (None: fault-free)."""
    edges = time[rising_edges(alarm)]
    times = tuple(round(float(t), 6) for t in edges)
    after = [t for t in times if onset is not None and t >= onset - 1e-9]
    before = [t for t in times if onset is None or t < onset - 1e-9]
    live = time >= settling
    pre = live & (time < onset) if onset is not None else live
    return ResidualDetection(
        name=name,
        alarm_times=times,
        first_alarm=times[0] if times else None,
        first_alarm_after_onset=after[0] if after else None,
        false_alarms=len(before),
        peak_ratio=float(u[live].max()) if live.any() else 0.0,
        peak_ratio_before_onset=float(u[pre].max()) if pre.any() else 0.0,
        flagged=int(np.count_nonzero(flags[live])) if flags is not None else 0,
    )


@dataclass(frozen=True)
class RunDetection:
    """Detection over the whole bank."""

    residuals: tuple[ResidualDetection, ...]
    onset: float | None
    detection_time: float | None
    false_alarms: int
    false_alarm_window: float  #: seconds in which an alarm is false: settling to onset (or end)
    #: data-validity alarms (testbed.run.detect.validity.ValidityAlarm), counted in the detection
    #: time and the false alarms like residual alarms
    validity: tuple[Any, ...] = ()

    @property
    def detected(self) -> bool:
        return self.detection_time is not None

    @property
    def detection_delay(self) -> float | None:
        if self.detection_time is None or self.onset is None:
            return None
        return round(self.detection_time - self.onset, 6)

    @property
    def false_alarms_per_hour(self) -> float:
        w = self.false_alarm_window
        return self.false_alarms / (w / 3600.0) if w > 0 else 0.0

    def with_validity(self, alarms: Sequence[Any]) -> RunDetection:
        """This detection with the data-validity ``alarms`` scored in: the first alarm from the
        onset on, of a residual or a check, is the detection; every one before it is false."""
        firsts = [a.first_alarm_after_onset for a in alarms if a.first_alarm_after_onset is not None]
        times = [t for t in (self.detection_time, *firsts) if t is not None]
        return replace(
            self,
            validity=(*self.validity, *alarms),
            detection_time=min(times) if times and self.onset is not None else None,
            false_alarms=self.false_alarms + sum(a.false_alarms for a in alarms),
        )

    def by_name(self) -> dict[str, ResidualDetection]:
        return {r.name: r for r in self.residuals}

    def triggered(self, until: float | None = None) -> tuple[str, ...]:
        """Residuals with an alarm at or before ``until`` (all alarms by default)."""
        return tuple(
            r.name
            for r in self.residuals
            if r.first_alarm is not None and (until is None or r.first_alarm <= until)
        )


def score_run(
    detections: Sequence[ResidualDetection], *, onset: float | None, settling: float, end: float
) -> RunDetection:
    """Aggregate residual detections into run-level detection time and false alarms."""
    firsts = [d.first_alarm_after_onset for d in detections if d.first_alarm_after_onset is not None]
    scored_end = onset if onset is not None else end
    return RunDetection(
        residuals=tuple(detections),
        onset=onset,
        detection_time=min(firsts) if firsts and onset is not None else None,
        false_alarms=sum(d.false_alarms for d in detections),
        false_alarm_window=max(0.0, scored_end - settling),
    )


def detect(
    time: np.ndarray,
    residuals: Mapping[str, np.ndarray],
    calibration: Mapping[str, tuple[float, float, float]],
    flt: TemporalFilter,
    *,
    settling: float,
    onset: float | None,
    flags: Mapping[str, np.ndarray] | None = None,
) -> tuple[RunDetection, dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Run detection on every residual.

    ``calibration`` maps a residual to (mean, std, threshold). Returns the run detection
    and, per residual, the exceedance ratio ``u`` and the alarm mask.
    """
    dets, us, alarms = [], {}, {}
    for name, r in residuals.items():
        mean, std, thr = calibration[name]
        u = exceedance_ratio(r, mean, std, thr)
        alarm, _ = filtered_alarm(u, time, flt, settling)
        us[name], alarms[name] = u, alarm
        dets.append(
            detect_residual(
                name,
                time,
                u,
                alarm,
                settling=settling,
                onset=onset,
                flags=None if flags is None else flags[name],
            )
        )
    end = float(time[-1]) if len(time) else 0.0
    return score_run(dets, onset=onset, settling=settling, end=end), us, alarms


def conditioned(
    unit: FdiUnit, result: BankResult, time: np.ndarray, policy: ThresholdPolicy
) -> dict[str, np.ndarray]:
    """A unit's residuals wrapped (angles), tared over the policy's baseline and low-passed
    (:func:`condition`): what calibration and detection read."""
    angles = unit.angle_residuals
    return {
        n: condition(
            result.residuals[n],
            time,
            settling=policy.settling,
            baseline=policy.baseline,
            angle=n in angles,
            lowpass=policy.lowpass,
        )
        for n in unit.names
    }
