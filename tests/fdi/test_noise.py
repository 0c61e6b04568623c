"""AR noise models: a known AR process is recovered and whitened."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fdi.errors import SolverError
from fdi.noise import ARModel, fit_ar


def ar_process(a: list[float], sigma: float, n: int, seed: int, mean: float = 0.0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x = np.zeros(n + 500)
    w = sigma * rng.standard_normal(len(x))
    for k in range(len(x)):
        x[k] = w[k] + sum(c * x[k - j - 1] for j, c in enumerate(a) if k - j - 1 >= 0)
    return x[500:] + mean


def autocorrelation(x: np.ndarray, lags: int) -> np.ndarray:
    x = x[np.isfinite(x)] - np.nanmean(x)
    return np.array([x[k:] @ x[: len(x) - k] for k in range(1, lags + 1)]) / (x @ x)


def test_known_ar2_is_recovered_and_whitened():
    a, sigma = [1.2, -0.5], 0.3  # stationary: roots of 1 - 1.2 z + 0.5 z^2 outside the unit circle
    segments = [ar_process(a, sigma, 4000, seed) for seed in range(5)]
    m = fit_ar(segments, max_order=6)
    assert m.order == 2  # BIC picks the true order
    # asymptotic std of Yule-Walker estimates for AR(2): sqrt((1 - a2^2) / n)
    se = math.sqrt((1 - a[1] ** 2) / m.samples)
    assert abs(m.coefficients[0] - a[0]) < 4 * se
    assert abs(m.coefficients[1] - a[1]) < 4 * se
    assert abs(m.sigma - sigma) < 0.02 * sigma
    # the raw series is strongly correlated, the whitened one is white with unit variance
    x = ar_process(a, sigma, 20000, 99)
    assert autocorrelation(x, 1)[0] > 0.7
    w = m.whiten(x)
    rho = autocorrelation(w[10:], 10)
    assert np.all(np.abs(rho) < 3.5 / math.sqrt(len(w)))
    assert abs(np.std(w[10:]) - 1.0) < 0.03
    # a step of delta in the mean shows as delta * gain in the whitened series
    step = m.whiten(x + 0.5)
    assert abs(np.mean(step[10:] - w[10:]) - 0.5 * m.gain) < 1e-9


def test_white_noise_gets_order_zero_and_a_mean():
    rng = np.random.default_rng(3)
    m = fit_ar([2.0 + 0.1 * rng.standard_normal(5000)], max_order=4)
    assert m.order == 0
    assert abs(m.mean - 2.0) < 0.01 and abs(m.sigma - 0.1) < 0.005


def test_streaming_equals_batch_and_gaps_restart_the_recursion():
    x = ar_process([0.6], 1.0, 300, 1)
    x[100:103] = np.nan
    m = ARModel((0.6,), 1.0)
    w = m.whiten(x)
    s = m.stream()
    assert np.array_equal(np.array([s.step(v) for v in x]), w, equal_nan=True)
    assert np.isnan(w[100:103]).all()
    assert w[103] == pytest.approx(x[103])  # no history after the gap
    assert w[104] == pytest.approx(x[104] - 0.6 * x[103])
    assert ARModel.from_json(m.to_json()) == m


def test_fit_on_segments_with_gaps_does_not_bridge_them():
    a = ar_process([0.9], 1.0, 6000, 5)
    b = a.copy()
    b[::50] = np.nan  # many gaps: the pooled autocovariance must not pair samples across them
    ma, mb = fit_ar([a], order=1), fit_ar([b], order=1)
    assert abs(ma.coefficients[0] - mb.coefficients[0]) < 0.02


def test_bad_input():
    with pytest.raises(SolverError, match="needs at least"):
        fit_ar([np.ones(5)], max_order=2)
    with pytest.raises(SolverError, match="varies"):
        fit_ar([np.ones(100)], max_order=2)
    with pytest.raises(SolverError, match=">= 0"):
        fit_ar([np.ones(100)], order=-1)
