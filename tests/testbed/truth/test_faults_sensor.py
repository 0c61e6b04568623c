"""Sensor faults, one kind at a time, on plain arrays."""

from __future__ import annotations

import numpy as np
import pytest

from testbed.truth import FaultSpec, Profile
from testbed.truth.faults import build_fault

t = np.arange(0, 10.0, 0.1)
y = np.sin(t)
rng = np.random.default_rng(0)


def apply(kind: str, magnitude=None, profile: Profile | None = None, end=None) -> np.ndarray:
    f = build_fault(FaultSpec(kind, "a_m_x", 5.0, magnitude, profile or Profile(), end))
    return f.apply(t, y, np.random.default_rng(1))


def test_bias() -> None:
    out = apply("sensor_bias", 0.5)
    assert np.array_equal(out[t < 5], y[t < 5])
    assert np.allclose(out[t >= 5] - y[t >= 5], 0.5)


def test_bias_ramp() -> None:
    out = apply("sensor_bias", 1.0, Profile("ramp", duration=2.0))
    assert np.isclose(out[t == 6.0] - y[t == 6.0], 0.5).all()


def test_drift_grows_linearly() -> None:
    out = apply("sensor_drift", 0.2)
    d = out - y
    assert np.all(d[t < 5] == 0)
    assert d[-1] == pytest.approx(0.2 * (t[-1] - 5.0 + 0.1), rel=1e-9)


def test_stuck_at_last_value_and_at_magnitude() -> None:
    out = apply("sensor_stuck")
    k0 = np.argmax(t >= 5) - 1
    assert np.all(out[t >= 5] == y[k0])
    out = apply("sensor_stuck", 3.0)
    assert np.all(out[t >= 5] == 3.0)


def test_stuck_intermittent_releases() -> None:
    out = apply("sensor_stuck", None, Profile("intermittent", period=2.0, duty=0.5))
    on = Profile("intermittent", period=2.0, duty=0.5).active(t, 5.0)
    assert on.any() and (~on[t >= 5]).any()  # both phases occur after the onset
    assert np.array_equal(out[~on], y[~on])  # released: the healthy signal
    # stuck: each active stretch holds the last sample before it, whatever the signal does
    starts = np.flatnonzero(on & ~np.concatenate(([False], on[:-1])))
    for k0 in starts:
        k1 = k0 + int(np.argmin(on[k0:])) if not on[k0:].all() else len(on)
        assert np.all(out[k0:k1] == y[k0 - 1]), (t[k0], t[k1 - 1])
        assert np.ptp(y[k0:k1]) > 0.1  # the signal itself moved meanwhile: the hold is real


def test_noise_increase() -> None:
    """Added noise of 0.3: the standard deviation of many draws within 2 % (standard error of
    a std from n samples: about 1/sqrt(2n), 0.5 % here), the mean near zero, no correlation
    with the signal (issue 28: rel=0.35 on 50 samples could not fail)."""
    tt = np.arange(0, 2000.0, 0.1)
    yy = np.sin(tt)
    f = build_fault(FaultSpec("sensor_noise", "a_m_x", 5.0, 0.3, Profile(), None))
    out = f.apply(tt, yy, np.random.default_rng(1))
    assert np.array_equal(out[tt < 5], yy[tt < 5])
    d = out[tt >= 5] - yy[tt >= 5]
    assert np.std(d) == pytest.approx(0.3, rel=0.02)
    assert abs(np.mean(d)) < 4 * 0.3 / np.sqrt(len(d))
    assert abs(np.corrcoef(d, yy[tt >= 5])[0, 1]) < 0.03


def test_dropout_is_nan() -> None:
    out = apply("sensor_dropout", end=7.0)
    assert np.all(np.isnan(out[(t >= 5) & (t < 7)]))
    assert np.all(np.isfinite(out[(t < 5) | (t >= 7)]))


def test_scale() -> None:
    out = apply("sensor_scale", 0.1)
    assert np.allclose(out[t >= 5], 1.1 * y[t >= 5])


def test_fault_on_a_whole_sensor_hits_every_channel(healthy_segment) -> None:
    from dataclasses import replace

    from truth_flights import fly

    cfg = replace(healthy_segment.config, faults=(FaultSpec("sensor_bias", "gyroscope", 10.0, 0.01),))
    log = fly(cfg, seed=5)
    for ch in ("p_m", "q_m", "r_m"):
        d = log[ch] - healthy_segment[ch]
        assert np.allclose(d[log.time >= 10.0], 0.01) and np.all(d[log.time < 10.0] == 0), ch
    assert np.array_equal(log["a_m_x"], healthy_segment["a_m_x"])
