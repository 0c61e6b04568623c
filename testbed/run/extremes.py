"""Thresholds for a false-alarm rate per flight hour, from fault-free flights.

A residual bank alarms when any residual's test statistic exceeds its threshold. For a rate
``lambda`` per hour, the thresholds are ``h_i = kappa * m_i``: ``m_i`` puts the residuals on a
common scale (the median of residual ``i``'s block maxima) and ``kappa`` is the level the
bank-wide statistic ``U = max_i g_i / m_i`` exceeds in a block of ``B`` seconds with
probability ``p = lambda B / 3600`` (at most one alarm event per block when alarms are rare).
Taking the maximum over the bank, not splitting the rate over the residuals, keeps the rate
right when residuals alarm together.

``kappa`` is the empirical quantile of the block maxima when the calibration holds enough
blocks for it (at least 10 blocks at or above it); otherwise the tail is extrapolated by a
generalised extreme value fit to the block maxima (Coles 2001, ch. 3) and the result says
so, with the exposure that would be needed to verify the rate directly.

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
    """Thresholds of a bank for a false-alarm rate, and how they were found."""

    thresholds: dict[str, float]  #: residual -> h_i
    kappa: float  #: the common level on the normalised scale
    scale: dict[str, float]  #: residual -> m_i
    rate_per_hour: float  #: what was asked
    block_s: float
    blocks: int  #: block maxima in the calibration
    exposure_h: float  #: monitored calibration hours
    method: str  #: "empirical" or "gev"
    gev: tuple[float, float, float] | None  #: (shape c as scipy.stats.genextreme, loc, scale)
    warnings: tuple[str, ...] = ()

    @property
    def extrapolated(self) -> bool:
        return self.method == "gev"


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
    """The level a block maximum exceeds with probability ``p``, from a GEV fit (the shape
    bounded to |xi| <= 0.5, where the maximum-likelihood fit is regular)."""
    from scipy.stats import genextreme

    c, loc, scale = genextreme.fit(maxima)
    if not (math.isfinite(c) and abs(c) <= 0.5 and scale > 0):
        c = max(-0.5, min(0.5, c)) if math.isfinite(c) else 0.0
        c, loc, scale = genextreme.fit(maxima, f0=c)
    return float(genextreme.isf(p, c, loc=loc, scale=scale)), (float(c), float(loc), float(scale))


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
    if not (isinstance(rate_per_hour, (int, float)) and math.isfinite(rate_per_hour) and rate_per_hour > 0):
        raise ValueError(f"the false-alarm rate must be a positive number per hour, got {rate_per_hour!r}")
    if not statistics:
        raise ValueError("no calibration flight to set thresholds on")
    names = list(statistics[0][1])
    per: dict[str, list[np.ndarray]] = {n: [] for n in names}
    exposure = 0.0
    for t, g in statistics:
        live = np.asarray(t) >= live_from
        if live.any():
            exposure += float(np.asarray(t)[live][-1] - np.asarray(t)[live][0])
        for n in names:
            per[n].append(block_maxima(g[n], t, live_from, block_s))
    scale = {}
    for n in names:
        m = np.concatenate(per[n]) if per[n] else np.zeros(0)
        med = float(np.median(m)) if len(m) else 0.0
        scale[n] = med if med > 1e-9 else max(float(m.max()) if len(m) else 0.0, 1e-9)
    bank = np.concatenate(
        [np.max(np.array([per[n][k] / scale[n] for n in names]), axis=0) for k in range(len(statistics))]
    )
    p = rate_per_hour * block_s / 3600.0
    warnings = []
    n_blocks = len(bank)
    exposure_h = exposure / 3600.0
    gev = None
    if n_blocks and n_blocks * p >= 10:
        kappa = float(np.quantile(bank, 1.0 - p, method="higher"))
        method = "empirical"
    else:
        if n_blocks < 20:
            warnings.append(
                f"only {n_blocks} blocks of {block_s:g} s ({exposure_h:.2f} h) of fault-free calibration: "
                f"the extreme-value fit for {rate_per_hour:g} false alarms per hour is unreliable"
            )
        kappa, gev = _gev_level(bank, p) if n_blocks >= 3 else (float(bank.max(initial=1.0)) * 2.0, None)
        kappa = max(kappa, float(bank.max(initial=0.0)))  # never below what was seen fault-free
        method = "gev"
        needed = 3.0 / rate_per_hour
        warnings.append(
            f"a rate of {rate_per_hour:g} per hour is extrapolated from {exposure_h:.2f} monitored hours "
            f"(GEV on {n_blocks} block maxima); about {needed:.0f} fault-free hours would show it directly"
        )
    return RateThresholds(
        thresholds={n: kappa * scale[n] for n in names},
        kappa=kappa,
        scale=scale,
        rate_per_hour=float(rate_per_hour),
        block_s=block_s,
        blocks=n_blocks,
        exposure_h=exposure_h,
        method=method,
        gev=gev,
        warnings=tuple(warnings),
    )
