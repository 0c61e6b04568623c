"""The bias filter and rate-set CUSUM of :mod:`testbed.run.detect.compensation` on synthetic frames
whose bias, offsets, noise and faults are known.

Three residuals at 5 Hz over five-minute flights. The operating point ``u(t)`` wanders as on a
manoeuvring flight; a sensor bias ``b`` (one per flight, datasheet 1-sigma 0.5) enters

    r1 = c1 + 2 u b + AR(1) noise,   r2 = c2 - u b + white noise,   r3 = c3 + white noise,

so taring at one operating point leaves ``2 (u - u0) b`` in r1, eight times its noise.
"""

from __future__ import annotations

import numpy as np
import pytest

from testbed.run.calibrate.extremes import rate_thresholds
from testbed.run.detect.compensation import Frames, calibrate_tracker, track, whiten_tracker
from testbed.run.unit import BiasState

RATE, DURATION, NOISE = 5.0, 300.0, 0.1
BIAS = (BiasState("I", 0.5),)
SETTLE, LIVE = 5.0, 20.0


def _flight(seed: int, *, step: tuple[str, float, float] | None = None) -> tuple[Frames, float]:
    rng = np.random.default_rng(seed)
    t = np.arange(1, int(DURATION * RATE) + 1) / RATE
    u = 1.0 + 0.5 * np.sin(2 * np.pi * t / 60.0 + rng.uniform(0, 6.3)) + 0.3 * np.sin(2 * np.pi * t / 23.0)
    b = rng.normal(0.0, BIAS[0].std)
    c = rng.normal(0.0, 0.3, 3)
    e = rng.normal(0.0, NOISE, (3, len(t)))
    ar = np.zeros(len(t))
    for k in range(1, len(t)):
        ar[k] = 0.6 * ar[k - 1] + e[0, k] * np.sqrt(1 - 0.36)
    r = {"r1": c[0] + 2.0 * u * b + ar, "r2": c[1] - u * b + e[1], "r3": c[2] + e[2]}
    if step is not None:
        name, onset, size = step
        r[name] = r[name] + size * (t >= onset)
    spread = {n: np.full(len(t), NOISE) for n in r}
    sens = {"r1": {"I": 2.0 * u}, "r2": {"I": -u}, "r3": {}}  # d r / d b
    return Frames(time=t, residuals=r, spread=spread, sensitivity=sens, samples=10), b


KW = dict(settling=SETTLE, live_from=LIVE)


@pytest.fixture(scope="module")
def calibrated():
    flights = [_flight(s)[0] for s in range(100, 108)]
    cal = calibrate_tracker(flights, BIAS, **KW)
    cal = whiten_tracker(flights, cal, BIAS, **KW, max_order=3, adapt=False)
    stats = [(f.time, track(f, cal, BIAS, **KW, drift=2.0, adapt=False).g) for f in flights]
    th = rate_thresholds(stats, rate_per_hour=2.0, live_from=LIVE, block_s=30.0)
    return cal, th


def test_the_filter_recovers_the_flights_bias_and_leaves_unit_innovations(calibrated) -> None:
    cal, _ = calibrated
    assert set(cal.residuals) == {"r1", "r2", "r3"}
    for seed in (1, 2, 3):
        fr, b = _flight(seed)
        run = track(fr, cal, BIAS, **KW, drift=2.0, adapt=False)
        assert run.biases["I"][-1] == pytest.approx(b, abs=0.05)
        for n in ("r1", "r2", "r3"):
            z = run.z[n][fr.time >= LIVE]
            assert 0.6 < float(np.std(z)) < 1.6, (n, float(np.std(z)))
    # the AR(1) noise of r1 is found and whitened
    assert cal.ar["r1"].order >= 1 and 0.3 < sum(cal.ar["r1"].coefficients) < 0.8


def test_rate_set_thresholds_hold_on_fresh_fault_free_flights(calibrated) -> None:
    cal, th = calibrated
    assert all(np.isfinite(v) and v > 0 for v in th.thresholds.values())
    alarms, hours = 0, 0.0
    for seed in range(200, 216):
        fr, _ = _flight(seed)
        run = track(fr, cal, BIAS, **KW, drift=2.0, adapt=False, thresholds=th.thresholds)
        alarms += run.frozen_at is not None
        hours += (DURATION - LIVE) / 3600.0
    # asked: 2 per hour for the bank; 16 flights are 1.2 h, so about 2.5 flights with an alarm
    assert alarms <= 8, (alarms, hours)


@pytest.mark.parametrize("name", ["r1", "r3"])
def test_a_step_is_detected_quickly_and_not_explained_away_as_a_bias(calibrated, name) -> None:
    cal, th = calibrated
    onset = 150.0
    for seed in (7, 8, 9):
        fr, _ = _flight(seed, step=(name, onset, 5 * NOISE))
        run = track(fr, cal, BIAS, **KW, drift=2.0, adapt=False, thresholds=th.thresholds)
        assert run.frozen_at is not None and onset <= run.frozen_at <= onset + 10.0, (seed, run.frozen_at)
        assert run.alarms[name][fr.time >= onset].any()
