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
below the largest maximum seen, and the result says so, with the exposure that would be
needed to verify the rate directly.

References
----------
S. Coles, *An Introduction to Statistical Modeling of Extreme Values*, Springer, 2001
(block maxima, the GEV distribution, return levels).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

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
    out = []
    span = t[-1] - t[0]
    for b in range(int(idx.max()) + 1):
        sel = idx == b
        if not sel.any():
            continue
        if (b + 1) * block_s > span + 1e-9 and (span - b * block_s) < 0.5 * block_s:
            continue
        v = x[sel]
        v = v[np.isfinite(v)]
        out.append(float(v.max()) if len(v) else 0.0)
    return np.array(out)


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
    c, loc, scale = genextreme.fit(maxima)
    if math.isfinite(c) and scale > 0:
        c = max(-0.5, min(0.5, c))
        if c != genextreme.fit(maxima)[0]:
            c, loc, scale = genextreme.fit(maxima, f0=c)
        ll = float(np.sum(genextreme.logpdf(maxima, c, loc=loc, scale=scale)))
        ll0 = float(np.sum(genextreme.logpdf(maxima, 0.0, loc=loc0, scale=sc0)))
        if c < 0 and 2.0 * (ll - ll0) > 3.84:  # scipy's c = -xi: a heavier tail than Gumbel
            fit = (float(c), float(loc), float(scale))
    return float(genextreme.isf(p, fit[0], loc=fit[1], scale=fit[2])), fit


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
    n_blocks = 0
    for n in names:
        m = np.concatenate([block_maxima(g[n], t, live_from, block_s) for t, g in statistics])
        n_blocks = len(m)
        if n_blocks and n_blocks * p >= 10:
            thresholds[n] = float(np.quantile(m, 1.0 - p, method="higher"))
            methods[n] = "empirical"
        elif n_blocks >= 3 and float(m.max()) > float(m.min()):
            level, fit = _gev_level(m, p)
            thresholds[n] = max(level, float(m.max()))
            methods[n], gevs[n] = "gev", fit
        else:
            thresholds[n] = 2.0 * float(m.max(initial=1.0))
            methods[n] = "gev"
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
    )
