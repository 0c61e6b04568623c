"""Thresholds for a false-alarm rate per flight hour, from fault-free flights.

A residual bank alarms when any residual's test statistic exceeds its threshold. For a rate
``lambda`` per hour over ``m`` residuals, residual ``i`` gets the threshold its statistic
exceeds ``lambda / m`` times per hour (the rates of rare, separate alarm events add up, so the
bank's rate is at most ``lambda`` whatever the residuals' dependence): with block maxima over
blocks of ``B`` seconds, the level exceeded in a block with probability
``p = lambda B / (3600 m)`` (at most one alarm event per block when alarms are rare).

That level is the empirical quantile of the block maxima when the calibration holds enough
blocks for it (at least 10 blocks at or above it); otherwise the tail is extrapolated by a
generalised extreme value fit to the residual's block maxima (Coles 2001, ch. 3), never
below the largest maximum seen when the return period exceeds the calibration, and the
result says so, with the exposure that would be
needed to verify the rate directly.

References
----------
S. Coles, *An Introduction to Statistical Modeling of Extreme Values*, Springer, 2001
(block maxima, the GEV distribution, return levels).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class RateThresholds:
    """Thresholds of a bank for a false-alarm rate, and how each was found."""

    thresholds: dict[str, float]  #: residual -> h_i
    rate_per_hour: float  #: what was asked, for the whole bank
    block_s: float
    blocks: int  #: block maxima per residual in the calibration
    exposure_h: float  #: monitored calibration hours
    methods: dict[str, str]  #: residual -> "empirical" or "gev"
    gev: dict[str, tuple[float, float, float]]  #: residual -> (shape c as scipy.stats.genextreme, loc, scale)
    warnings: tuple[str, ...] = ()
    #: residual -> 95 % interval of its false-alarm rate per hour at its threshold
    rate_intervals: dict[str, tuple[float, float]] = field(default_factory=dict)

    @property
    def rate_interval(self) -> tuple[float, float]:
        """A 95 % interval of the bank's rate per hour at these thresholds: the sums of the
        residuals' bounds (conservative: each bound holds with 95 %, and the rates add up)."""
        lo = sum(v[0] for v in self.rate_intervals.values())
        hi = sum(v[1] for v in self.rate_intervals.values())
        return lo, hi

    @property
    def extrapolated(self) -> bool:
        return any(m == "gev" for m in self.methods.values())


def block_maxima(g: np.ndarray, time: np.ndarray, live_from: float, block_s: float) -> np.ndarray:
    """Maxima of ``g`` over consecutive blocks of ``block_s`` seconds after ``live_from``
    (a last partial block counts when it holds at least half a block)."""
    t = np.asarray(time, dtype=float)
    x = np.asarray(g, dtype=float)
    keep = t >= live_from
    t, x = t[keep], x[keep]
    if len(t) == 0:
        return np.zeros(0)
    idx = np.floor((t - t[0]) / block_s).astype(int)
    span = t[-1] - t[0]
    starts = np.flatnonzero(np.diff(idx, prepend=-1))  # first sample of each non-empty block
    blocks = idx[starts]
    x = np.where(np.isfinite(x), x, -np.inf)
    m = np.maximum.reduceat(x, starts)
    m = np.where(np.isfinite(m), m, 0.0)  # a block with no finite sample counts as 0
    # a last partial block counts when it holds at least half a block
    full = ~(((blocks + 1) * block_s > span + 1e-9) & ((span - blocks * block_s) < 0.5 * block_s))
    return m[full].astype(float)


def _gev_level(maxima: np.ndarray, p: float) -> tuple[float, tuple[float, float, float]]:
    """The level a block maximum exceeds with probability ``p``, from a GEV fit.

    The Gumbel model (shape 0: an exponential tail, the tail of a CUSUM statistic on light-tailed
    innovations, Siegmund 1985) is kept unless the likelihood-ratio test rejects it at 5 %
    (deviance above 3.84, Coles 2001, sec. 3.3.3) in favour of a heavier tail, whose fitted shape
    (bounded to |xi| <= 0.5, where the maximum-likelihood fit is regular) is then used.
    """
    from scipy.stats import genextreme

    _c0, loc0, sc0 = genextreme.fit(maxima, f0=0.0)
    fit = (0.0, float(loc0), float(sc0))
    free, loc, scale = genextreme.fit(maxima)
    if math.isfinite(free) and scale > 0:
        c = max(-0.5, min(0.5, free))
        if c != free:
            c, loc, scale = genextreme.fit(maxima, f0=c)
        ll = float(np.sum(genextreme.logpdf(maxima, c, loc=loc, scale=scale)))
        ll0 = float(np.sum(genextreme.logpdf(maxima, 0.0, loc=loc0, scale=sc0)))
        if c < 0 and 2.0 * (ll - ll0) > 3.84:  # scipy's c = -xi: a heavier tail than Gumbel
            fit = (float(c), float(loc), float(scale))
    return float(genextreme.isf(p, fit[0], loc=fit[1], scale=fit[2])), fit


def _nll(maxima: np.ndarray, theta: np.ndarray, c: float | None) -> float:
    from scipy.stats import genextreme

    shape, loc, log_scale = (c, theta[0], theta[1]) if c is not None else (theta[0], theta[1], theta[2])
    v = genextreme.logpdf(maxima, shape, loc=loc, scale=math.exp(log_scale))
    return float(-np.sum(v)) if np.all(np.isfinite(v)) else math.inf


def _gev_rate_interval(
    maxima: np.ndarray, fit: tuple[float, float, float], level: float, per_hour: float
) -> tuple[float, float]:
    """95 % interval of the rate ``per_hour * P(block maximum > level)`` under the GEV fit,
    by the delta method on log P with the observed information of the fit (Coles 2001,
    sec. 3.3.3); the shape is held when the Gumbel model was kept."""
    from scipy.stats import genextreme

    gumbel = fit[0] == 0.0
    theta = np.array([fit[1], math.log(fit[2])] if gumbel else [fit[0], fit[1], math.log(fit[2])])
    c = 0.0 if gumbel else None
    k = len(theta)
    step = 1e-4 * np.maximum(1.0, np.abs(theta))
    hess = np.zeros((k, k))
    f0 = _nll(maxima, theta, c)
    for i in range(k):
        for j in range(i, k):
            ei, ej = np.eye(k)[i] * step[i], np.eye(k)[j] * step[j]
            v = (
                _nll(maxima, theta + ei + ej, c)
                - _nll(maxima, theta + ei - ej, c)
                - _nll(maxima, theta - ei + ej, c)
                + _nll(maxima, theta - ei - ej, c)
            ) / (4 * step[i] * step[j])
            hess[i, j] = hess[j, i] = v

    def log_p(th: np.ndarray) -> float:
        shape, loc, ls = (0.0, th[0], th[1]) if gumbel else (th[0], th[1], th[2])
        return float(genextreme.logsf(level, shape, loc=loc, scale=math.exp(ls)))

    p0 = log_p(theta)
    if not (math.isfinite(f0) and math.isfinite(p0)):
        return 0.0, math.inf
    grad = np.array(
        [
            (log_p(theta + np.eye(k)[i] * step[i]) - log_p(theta - np.eye(k)[i] * step[i])) / (2 * step[i])
            for i in range(k)
        ]
    )
    try:
        cov = np.linalg.inv(hess)
    except np.linalg.LinAlgError:
        return 0.0, math.inf
    var = float(grad @ cov @ grad)
    if not (math.isfinite(var) and var >= 0):
        return 0.0, math.inf
    half = 1.96 * math.sqrt(var)
    return per_hour * math.exp(p0 - half), per_hour * math.exp(p0 + half)


def _binomial_rate_interval(hits: int, blocks: int, per_hour: float) -> tuple[float, float]:
    """Clopper-Pearson 95 % interval of a block exceedance probability, as a rate."""
    from scipy.stats import beta

    lo = float(beta.ppf(0.025, hits, blocks - hits + 1)) if hits > 0 else 0.0
    hi = float(beta.ppf(0.975, hits + 1, blocks - hits)) if hits < blocks else 1.0
    return per_hour * lo, per_hour * hi


def rate_thresholds(
    statistics: Sequence[tuple[np.ndarray, Mapping[str, np.ndarray]]],
    *,
    rate_per_hour: float,
    live_from: float,
    block_s: float = 30.0,
) -> RateThresholds:
    """Thresholds for ``rate_per_hour`` alarm events of the whole bank, from the test
    statistics of fault-free flights (``(time, residual -> g)`` per flight).

    Raises
    ------
    ValueError
        A rate that is not a positive finite number, or no statistic at all.
    """
    if isinstance(rate_per_hour, bool) or not (
        isinstance(rate_per_hour, (int, float)) and math.isfinite(rate_per_hour) and rate_per_hour > 0
    ):
        raise ValueError(f"the false-alarm rate must be a positive number per hour, got {rate_per_hour!r}")
    if not statistics:
        raise ValueError("no calibration flight to set thresholds on")
    names = list(statistics[0][1])
    exposure = 0.0
    for t, _ in statistics:
        tt = np.asarray(t)
        live = tt >= live_from
        if live.any():
            exposure += float(tt[live][-1] - tt[live][0])
    exposure_h = exposure / 3600.0
    p = rate_per_hour * block_s / 3600.0 / max(1, len(names))
    thresholds: dict[str, float] = {}
    methods: dict[str, str] = {}
    gevs: dict[str, tuple[float, float, float]] = {}
    intervals: dict[str, tuple[float, float]] = {}
    n_blocks = 0
    for n in names:
        m = np.concatenate([block_maxima(g[n], t, live_from, block_s) for t, g in statistics])
        n_blocks = len(m)
        per_hour = 3600.0 / block_s
        if n_blocks and n_blocks * p >= 10:
            thresholds[n] = float(np.quantile(m, 1.0 - p, method="higher"))
            methods[n] = "empirical"
            hits = int(np.sum(m > thresholds[n]))
            intervals[n] = _binomial_rate_interval(hits, n_blocks, per_hour)
        elif n_blocks >= 3 and float(m.max()) > float(m.min()):
            level, fit = _gev_level(m, p)
            # beyond the calibration's own return period, never below what it has seen
            thresholds[n] = max(level, float(m.max())) if n_blocks * p < 1 else level
            methods[n], gevs[n] = "gev", fit
            lo, hi = _gev_rate_interval(m, fit, thresholds[n], per_hour)
            if not math.isfinite(hi):
                # the level lies beyond the fit's support (or the fit is degenerate): what the
                # blocks themselves bound, no exceedance in n_blocks
                lo, hi = _binomial_rate_interval(int(np.sum(m > thresholds[n])), n_blocks, per_hour)
            intervals[n] = (lo, hi)
        else:
            thresholds[n] = 2.0 * float(m.max(initial=1.0))
            methods[n] = "gev"
            intervals[n] = _binomial_rate_interval(0, n_blocks, per_hour) if n_blocks else (0.0, math.inf)
    warnings = []
    if n_blocks < 20:
        warnings.append(
            f"only {n_blocks} blocks of {block_s:g} s ({exposure_h:.2f} h) of fault-free calibration: the "
            f"extreme-value fit for {rate_per_hour:g} false alarms per hour is unreliable"
        )
    if any(v == "gev" for v in methods.values()):
        warnings.append(
            f"a rate of {rate_per_hour:g} per hour is extrapolated from {exposure_h:.2f} monitored hours (GEV on "
            f"{n_blocks} block maxima per residual); about {3.0 / rate_per_hour:.0f} fault-free hours would "
            "show it directly"
        )
    return RateThresholds(
        thresholds=thresholds,
        rate_per_hour=float(rate_per_hour),
        block_s=block_s,
        blocks=n_blocks,
        exposure_h=exposure_h,
        methods=methods,
        gev=gevs,
        warnings=tuple(warnings),
        rate_intervals=intervals,
    )
