"""The band rule: per-residual thresholds from pooled fault-free samples, and the drift rule.

Per residual ``i`` of a bank of ``m``, over the pooled samples after the settling window:

    mean_i, std_i                     of r_i
    z_i = (r_i - mean_i) / std_i      normalised residual
    level = 1 - false_alarm_budget / m                  (budget split across residuals)
    J_i = margin * Q(|z_i|, level)    empirical quantile (or the normal one)

The threshold band is ``mean_i +- J_i std_i``. A residual with no spread (identically
constant: a degenerate generator) gets an infinite threshold and never alarms; one whose
tared value drifts across the calibration flights by more than ``drift_limit`` times its
noise is excluded (:func:`drift_ratio`).

References
----------
M. Basseville and I. Nikiforov, *Detection of Abrupt Changes: Theory and Application*,
Prentice Hall, 1993 (the false-alarm budget of a bank of tests).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import norm

from testbed.config import ThresholdPolicy
from testbed.errors import SimulationError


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
    excluded: str = ""  #: why the residual is not used ("degenerate", "drifting", ...; '' when used)
    drift_ratio: float = 0.0  #: largest late-flight offset across calibration flights / noise

    @property
    def band(self) -> tuple[float, float]:
        """Threshold band in residual units."""
        if not math.isfinite(self.threshold):
            return (-math.inf, math.inf)
        return (self.mean - self.threshold * self.std, self.mean + self.threshold * self.std)

    def triple(self) -> tuple[float, float, float]:
        return (self.mean, self.std, self.threshold)

    @classmethod
    def unused(cls, name: str, why: str, samples: int = 0) -> ResidualCalibration:
        """A residual that never alarms: ``why`` says why it is left out."""
        return cls(name, 0.0, 1.0, math.inf, math.inf, 0.0, samples, why)


def drift_ratio(flights: Sequence[np.ndarray], baselines: Sequence[np.ndarray] | np.ndarray) -> float:
    """Largest |mean of the last 10 % of a flight| over the noise (the median of the flights'
    std in their tare windows; ``baselines``: each flight's tare mask, or one for all)."""
    masks = [baselines] * len(flights) if isinstance(baselines, np.ndarray) else list(baselines)
    # a flight on which the residual cannot run (NaN throughout: a channel it reads is not
    # logged) says nothing about its drift
    tared = [f[b][np.isfinite(f[b])] for f, b in zip(flights, masks, strict=True)]
    noise = [float(np.std(x)) for x in tared if len(x)]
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
