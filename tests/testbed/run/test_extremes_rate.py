"""Thresholds for a false-alarm rate per hour give that rate on fresh i.i.d. noise."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import chi2

from testbed.run.calibrate.extremes import block_maxima, rate_thresholds

FS = 5.0  # statistic samples per second
BLOCK = 30.0


def flights(rng: np.random.Generator, hours: float, draw) -> list:
    out = []
    for _ in range(round(hours * 4)):  # 15-minute flights
        t = np.arange(0.0, 900.0, 1.0 / FS)
        out.append((t, {"r": draw(rng, len(t))}))
    return out


def poisson_interval(k: int, hours: float) -> tuple[float, float]:
    lo = chi2.ppf(0.025, 2 * k) / 2 if k else 0.0
    return lo / hours, chi2.ppf(0.975, 2 * k + 2) / 2 / hours


def achieved(rng: np.random.Generator, h: float, hours: float, draw) -> int:
    t = np.arange(0.0, 3600.0 * hours, 1.0 / FS)
    return int(np.sum(block_maxima(draw(rng, len(t)), t, 0.0, BLOCK) > h))


@pytest.mark.parametrize(
    ("rate", "method"),
    [
        (2.0, "gev"),  # 240 calibration blocks, a return period of 60 blocks: the GEV fit
        (30.0, "empirical"),  # 60 calibration blocks above the level: the empirical quantile
    ],
)
def test_requested_rate_within_the_reported_interval(rate, method):
    """Exponential noise: its block maxima are Gumbel-distributed (the tail of a CUSUM
    statistic on light-tailed innovations is exponential too)."""

    def draw(rng, n):
        return rng.exponential(size=n)

    test_hours = 100.0
    hits = 0
    for seed in range(4):
        rng = np.random.default_rng(seed)
        th = rate_thresholds(flights(rng, 2.0, draw), rate_per_hour=rate, live_from=0.0, block_s=BLOCK)
        assert th.methods["r"] == method
        lo, hi = th.rate_interval
        assert lo < rate < hi  # the interval holds the rate asked
        k = achieved(rng, th.thresholds["r"], test_hours, draw)
        plo, phi = poisson_interval(k, test_hours)
        hits += phi >= lo and plo <= hi  # the measured rate is consistent with the interval
        assert 0.33 * rate < k / test_hours < 3.0 * rate
    assert hits >= 3


def test_gaussian_noise_is_held_conservatively():
    """Gaussian maxima approach the Gumbel law slowly from a lighter tail: the Gumbel return
    level is conservative (fewer alarms than asked, never more than the interval allows)."""
    rate, test_hours = 2.0, 100.0
    for seed in range(3):
        rng = np.random.default_rng(100 + seed)
        th = rate_thresholds(
            flights(rng, 2.0, lambda r, n: r.standard_normal(n)), rate_per_hour=rate, live_from=0.0
        )
        k = achieved(rng, th.thresholds["r"], test_hours, lambda r, n: r.standard_normal(n))
        plo, _ = poisson_interval(k, test_hours)
        assert plo <= th.rate_interval[1]
        assert 0.1 * rate < k / test_hours < 1.5 * rate


def test_extrapolation_is_reported_and_never_below_the_calibration_peak():
    rng = np.random.default_rng(7)
    cal = flights(rng, 1.0, lambda r, n: r.standard_normal(n))
    th = rate_thresholds(cal, rate_per_hour=0.1, live_from=0.0, block_s=BLOCK)
    peak = max(float(g["r"].max()) for _, g in cal)
    assert th.methods["r"] == "gev" and th.thresholds["r"] >= peak
    assert any("extrapolated from 1.00 monitored hours" in w for w in th.warnings)
    assert th.exposure_h == pytest.approx(1.0, rel=0.01)


@pytest.mark.parametrize("rate", [0.0, -1.0, math.nan, math.inf, True])
def test_bad_rate(rate):
    with pytest.raises(ValueError, match="positive number per hour"):
        rate_thresholds([(np.arange(10.0), {"r": np.zeros(10)})], rate_per_hour=rate, live_from=0.0)
