"""Critical threshold multipliers reproduce the pipeline's filtered alarms at any multiplier."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.lib.stride_tricks import sliding_window_view

from testbed.campaign.critical import critical_multipliers, max_kth_largest
from testbed.config import Cusum, Persistence
from testbed.run.detect.bands import filtered_alarm

LIVE = 1.0


def kth_largest_windows(u: np.ndarray, k: int, n: int) -> np.ndarray:
    """Reference: k-th largest value of each trailing window of ``n`` samples (zero-padded)."""
    x = np.concatenate((np.zeros(n - 1), np.asarray(u, dtype=float)))
    return np.partition(sliding_window_view(x, n), n - k, axis=1)[:, n - k]


@given(st.lists(st.floats(0.0, 10.0), min_size=1, max_size=40), st.integers(1, 8), st.integers(0, 7))
def test_kth_largest_of_trailing_windows(u: list[float], n: int, dk: int) -> None:
    k = max(1, n - dk)
    got = kth_largest_windows(np.array(u), k, n)
    for t in range(len(u)):
        window = sorted([0.0] * n + u[max(0, t - n + 1) : t + 1], reverse=True)
        assert got[t] == window[k - 1]


@given(
    st.lists(st.floats(0.0, 10.0), min_size=1, max_size=60),
    st.integers(1, 8),
    st.integers(0, 7),
    st.integers(0, 2**32 - 1),
)
def test_bisection_equals_the_window_maximum(u: list[float], n: int, dk: int, seed: int) -> None:
    k = max(1, n - dk)
    x = np.array(u)
    mask = np.random.default_rng(seed).random(len(u)) < 0.5
    want = float(kth_largest_windows(x, k, n)[mask].max()) if mask.any() else 0.0
    assert max_kth_largest(x, k, n, mask) == want


def series(seed: int, n: int = 600) -> tuple[np.ndarray, np.ndarray, float]:
    """A noisy exceedance ratio with a step after the onset."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.01
    onset = float(t[n // 2])
    u = np.abs(rng.normal(0.0, 0.5, n)) + np.where(t >= onset, rng.uniform(0.2, 1.5), 0.0)
    u[rng.integers(0, n, 5)] = rng.uniform(1.0, 4.0, 5)  # isolated spikes
    return t, u, onset


def alarms(t: np.ndarray, u: np.ndarray, flt: object, m: float, onset: float | None) -> tuple[bool, bool]:
    """(alarm before the onset, alarm on from the onset on) with thresholds scaled by m."""
    on, _ = filtered_alarm(u / m, t, flt, LIVE)  # type: ignore[arg-type]
    before = t < onset - 1e-9 if onset is not None else np.ones(len(t), bool)
    return bool(on[before].any()), bool(on[~before].any())


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.integers(2, 30), st.integers(0, 20))
def test_persistence_critical_multiplier_is_exact(seed: int, n: int, dk: int) -> None:
    flt = Persistence(k=max(1, n - dk), n=n)
    t, u, onset = series(seed)
    pre, post = critical_multipliers(t, {"r": u}, flt, live_from=LIVE, onset=onset)
    assert post is not None
    for c in (pre["r"], post["r"]):
        for m in (c * 0.999, c, c * 1.001, 0.5, 1.0, 2.0):
            if m <= 0:
                continue
            a_pre, a_post = alarms(t, u, flt, m, onset)
            assert a_pre == (pre["r"] > m)
            assert a_post == (post["r"] > m)


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 10_000), st.floats(0.5, 2.0), st.floats(0.05, 1.0))
def test_cusum_critical_multiplier_brackets_the_alarm(seed: int, drift: float, h: float) -> None:
    flt = Cusum(drift=drift, h=h)
    t, u, onset = series(seed)
    pre, post = critical_multipliers(t, {"r": u}, flt, live_from=LIVE, onset=onset)
    assert post is not None
    for seg, c in ((0, pre["r"]), (1, post["r"])):
        if c == 0.0:
            assert not alarms(t, u, flt, 1e-2, onset)[seg]
            continue
        assert alarms(t, u, flt, c, onset)[seg]  # a lower bound: still alarming at c
        assert not alarms(t, u, flt, c * 1.003, onset)[seg]  # ... and within 0.3 %


def test_fault_free_run_has_no_post_segment_and_nothing_counts_before_live() -> None:
    t = np.arange(300) * 0.01
    u = np.zeros(300)
    u[:50] = 9.0  # before live_from: never exceeds
    u[200:230] = 2.0
    pre, post = critical_multipliers(t, {"r": u}, Persistence(k=25, n=50), live_from=LIVE, onset=None)
    assert post is None
    assert pre["r"] == 2.0
