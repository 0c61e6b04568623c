"""Low-order noise models of residuals: autoregressive fits and whitening.

A residual's fault-free noise is seldom white: turbulence, unmodelled dynamics and the
filters it passes through colour it, and a change-detection test tuned for white noise
(CUSUM, GLR) then alarms far more often than designed. The remedy is to fit a low-order
model of the noise on fault-free data and test its innovations (Basseville and Nikiforov,
1993, sec. 8.2): for an AR(p) model

    x_k = a_1 x_{k-1} + ... + a_p x_{k-p} + sigma * w_k,

the whitened series ``w_k = (x_k - sum_j a_j x_{k-j}) / sigma`` is white with unit
variance, and a change in the mean of ``x`` by ``delta`` is a change in the mean of ``w``
by ``delta (1 - sum_j a_j) / sigma``.

:func:`fit_ar` estimates the coefficients by the Yule-Walker equations (the Levinson-Durbin
recursion over the pooled autocovariance of several segments; Box, Jenkins and Reinsel,
*Time Series Analysis*, ch. 7), choosing the order by BIC; :meth:`ARModel.whiten` and
:meth:`ARModel.stream` apply it, in batch or one sample at a time, restarting after gaps.

Examples
--------
>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> x = np.zeros(20000)
>>> for k in range(1, len(x)):
...     x[k] = 0.8 * x[k - 1] + rng.standard_normal()
>>> m = fit_ar([x], max_order=3)
>>> m.order, round(m.coefficients[0], 2), round(m.sigma, 2)
(1, 0.8, 1.0)
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np

from .errors import SolverError


@dataclass(frozen=True)
class ARModel:
    """An AR(p) noise model: ``x_k = mean + sum_j a_j (x_{k-j} - mean) + sigma w_k``."""

    coefficients: tuple[float, ...]  #: a_1 ... a_p
    sigma: float  #: innovation standard deviation
    mean: float = 0.0
    samples: int = 0  #: samples the fit used

    @property
    def order(self) -> int:
        return len(self.coefficients)

    @property
    def gain(self) -> float:
        """``(1 - sum a_j) / sigma``: how a step in the mean shows in the whitened series."""
        return (1.0 - sum(self.coefficients)) / self.sigma

    def whiten(self, x: np.ndarray) -> np.ndarray:
        """The whitened series; NaN where ``x`` is NaN, and the recursion restarts after a gap
        (the first ``p`` samples after it use the shorter history available)."""
        s = self.stream()
        return np.array([s.step(float(v)) for v in np.asarray(x, dtype=float)])

    def stream(self) -> ARWhitener:
        """A one-sample-at-a-time whitener (for on-board use)."""
        return ARWhitener(self)

    def to_json(self) -> dict[str, object]:
        return {
            "coefficients": list(self.coefficients),
            "sigma": self.sigma,
            "mean": self.mean,
            "samples": self.samples,
        }

    @classmethod
    def from_json(cls, d: dict[str, object]) -> ARModel:
        # the values are what to_json wrote: JSON numbers and a list of them
        return cls(
            tuple(float(a) for a in cast("Iterable[float]", d["coefficients"])),
            float(cast(float, d["sigma"])),
            float(cast(float, d["mean"])),
            int(cast(int, d["samples"])),
        )


class ARWhitener:
    """Streaming whitening by an :class:`ARModel`."""

    def __init__(self, model: ARModel) -> None:
        self.model = model
        self._history: list[float] = []

    def step(self, x: float) -> float:
        """Whiten one sample (NaN in, NaN out; a NaN clears the history)."""
        m = self.model
        if not math.isfinite(x):
            self._history.clear()
            return math.nan
        d = x - m.mean
        pred = sum(a * h for a, h in zip(m.coefficients, reversed(self._history), strict=False))
        self._history.append(d)
        if len(self._history) > m.order:
            self._history.pop(0)
        return (d - pred) / m.sigma


def _autocovariance(segments: Sequence[np.ndarray], mean: float, lags: int) -> tuple[np.ndarray, int]:
    """Pooled biased autocovariance over finite runs of each segment (gaps split a segment)."""
    acc = np.zeros(lags + 1)
    n = 0
    for seg in segments:
        x = np.asarray(seg, dtype=float)
        finite = np.isfinite(x)
        edges = np.flatnonzero(np.diff(np.concatenate(([0], finite.astype(int), [0]))))
        for a, b in zip(edges[::2], edges[1::2], strict=True):
            d = x[a:b] - mean
            n += len(d)
            for k in range(min(lags, len(d) - 1) + 1):
                acc[k] += float(d[k:] @ d[: len(d) - k])
    return acc / max(n, 1), n


def _yule_walker(r: np.ndarray, order: int) -> tuple[list[np.ndarray], list[float]]:
    """The Yule-Walker AR(p) coefficients and innovation variances for p = 0..order, each from
    its Toeplitz system (:func:`scipy.linalg.solve_toeplitz`, Levinson's recursion); stops at
    the first order whose innovation variance is not positive."""
    from scipy.linalg import solve_toeplitz

    coefs = [np.zeros(0)]
    variances = [float(r[0])]
    for p in range(1, order + 1):
        try:
            a = np.asarray(solve_toeplitz(r[:p], r[1 : p + 1]), dtype=float)
        except np.linalg.LinAlgError:  # a singular system: the series is exactly predictable
            break
        v = float(r[0] - a @ r[1 : p + 1])
        if not v > 0:
            break
        coefs.append(a)
        variances.append(v)
    return coefs, variances


def fit_ar(
    segments: Sequence[np.ndarray], *, max_order: int = 4, order: int | None = None, demean: bool = True
) -> ARModel:
    """Fit an AR(p) noise model to fault-free segments (pooled), by Yule-Walker.

    Parameters
    ----------
    segments : sequence of 1-D arrays
        Fault-free samples, one array per flight (NaN samples split a segment).
    max_order : int
        The largest order considered; the order is chosen by BIC.
    order : int, optional
        A fixed order instead of BIC.
    demean : bool
        Estimate and remove the pooled mean (else the mean is zero).

    Raises
    ------
    SolverError
        Fewer than ``10 (p + 1)`` finite samples, or a constant series.
    """
    top = order if order is not None else max_order
    if top < 0:
        raise SolverError(f"AR order must be >= 0, got {top}")
    finite = [np.asarray(s, dtype=float)[np.isfinite(s)] for s in segments]
    total = sum(len(f) for f in finite)
    if total < 10 * (top + 1):
        raise SolverError(f"an AR({top}) fit needs at least {10 * (top + 1)} finite samples, got {total}")
    mean = float(np.mean(np.concatenate(finite))) if demean else 0.0
    r, n = _autocovariance(segments, mean, top)
    if not r[0] > 0:
        raise SolverError("an AR fit needs a series that varies (its variance is zero)")
    coefs, variances = _yule_walker(r, top)
    if order is not None:
        p = min(order, len(coefs) - 1)
    else:
        bic = [n * math.log(max(v, 1e-300)) + k * math.log(n) for k, v in enumerate(variances)]
        p = int(np.argmin(bic))
    return ARModel(tuple(float(a) for a in coefs[p]), math.sqrt(variances[p]), mean, n)


__all__ = ["ARModel", "ARWhitener", "fit_ar"]
