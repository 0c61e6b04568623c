"""Units of the run pipeline: temporal filters, tare, thresholds, isolation logic."""

from __future__ import annotations

import numpy as np
import pytest

from testbed.config import Cusum, Persistence, ThresholdPolicy
from testbed.run.calibrate.bands import thresholds
from testbed.run.detect.bands import condition, cusum, detect, lowpass_filter, persistence
from testbed.run.isolate.isolation import Hypothesis, candidates, isolate, isolation_verdict, signatures


def test_persistence_needs_k_of_the_last_n() -> None:
    x = np.zeros(100, bool)
    x[10:14] = True  # 4 samples: not enough for 5 of 8
    x[50:56] = True  # 6 in a row: alarm from the 5th
    a = persistence(x, 5, 8)
    assert not a[:50].any()
    assert np.flatnonzero(a)[0] == 54


def test_cusum_accumulates_small_persistent_excess() -> None:
    u = np.full(1000, 1.2)  # 20 % over the band, every sample
    alarm, _ = cusum(u, drift=1.0, h=0.5, dt=0.01)
    assert np.flatnonzero(alarm)[0] in (249, 250)  # 0.2 * 0.01 per sample -> 0.5 after 250 samples
    alarm, _ = cusum(np.full(1000, 0.9), drift=1.0, h=0.5, dt=0.01)
    assert not alarm.any()


def test_tare_and_angle_wrap() -> None:
    t = np.arange(0, 30, 0.01)
    r = 5.0 + np.where(t > 20, 1.0, 0.0)
    x = condition(r, t, settling=5.0, baseline=10.0)
    assert abs(x[(t >= 5) & (t < 15)]).max() == 0.0 and x[-1] == pytest.approx(1.0)
    a = condition(
        np.full_like(t, np.pi - 0.01) + np.where(t > 20, 0.05, 0.0), t, settling=5, baseline=10, angle=True
    )
    assert a[-1] == pytest.approx(0.05)  # crossing +-pi does not jump by 2 pi


def test_thresholds_split_the_budget_and_apply_the_margin() -> None:
    rng = np.random.default_rng(0)
    samples = {f"r{i}": rng.standard_normal(200_000) for i in range(10)}
    policy = ThresholdPolicy(false_alarm_budget=0.01, margin=1.0, quantile="gaussian")
    level, tab = thresholds(samples, policy)
    assert level == pytest.approx(1 - 0.001)
    assert tab["r0"].threshold == pytest.approx(3.29, abs=0.01)  # two-sided 1e-3 normal quantile
    _, emp = thresholds(samples, ThresholdPolicy(false_alarm_budget=0.01, margin=1.5))
    assert emp["r0"].threshold == pytest.approx(1.5 * 3.29, rel=0.05)
    _, deg = thresholds({"flat": np.ones(100)}, policy)
    assert deg["flat"].excluded == "degenerate"


def test_detect_scores_false_alarms_and_delay() -> None:
    t = np.arange(0, 40, 0.01)
    r = np.zeros_like(t)
    r[(t > 17) & (t < 18)] = 10.0  # an excursion before the onset
    r[t > 31.5] = 10.0
    cal = {"a": (0.0, 1.0, 4.0)}
    det, _, _ = detect(t, {"a": r}, cal, Persistence(10, 20), settling=15.0, onset=30.0)
    assert det.false_alarms == 1 and det.detected
    assert det.detection_delay == pytest.approx(1.6, abs=0.02)
    det, _, _ = detect(t, {"a": r}, cal, Cusum(1.0, 0.05), settling=15.0, onset=None)
    assert det.false_alarms == 2 and not det.detected


HYPS = (
    Hypothesis("propeller", ("c93", "c95"), "propeller"),
    Hypothesis("sensor:I_mot_m", ("s21",), "sensor:I_mot_m"),
    Hypothesis("sensor:Pt_m", ("s17",), "sensor:Pt_m"),
    Hypothesis("c94", ("c94",), "propeller"),
)
SENS = {
    "power": ("c94", "c95", "s17", "s21"),
    "thrust": ("c93", "s17"),
    "airspeed": ("s17",),
    "motor": ("s21",),
}


def test_candidates_explain_every_alarm_and_use_first_responders() -> None:
    sigs = signatures(HYPS, SENS)
    assert sigs["propeller"] == {"power", "thrust"}
    # power alone: everything in it explains it; no emulation -> structural only
    cand, rule = candidates(frozenset({"power"}), HYPS, sigs)
    assert set(cand) == {"propeller", "sensor:I_mot_m", "sensor:Pt_m", "c94"} and rule == "consistent"
    first = {
        "propeller": frozenset({"power", "thrust"}),
        "sensor:I_mot_m": frozenset({"power", "motor"}),
        "sensor:Pt_m": frozenset({"airspeed"}),
    }
    cand, rule = candidates(frozenset({"power", "thrust"}), HYPS, sigs, first)
    assert cand == ("propeller",) and rule == "confirmed"
    cand, rule = candidates(frozenset({"power", "motor"}), HYPS, sigs, first)
    assert cand == ("sensor:I_mot_m",)
    # a wrong direction keeps a hypothesis from being confirmed
    cand, rule = candidates(frozenset({"power", "thrust"}), HYPS, sigs, first, lambda h: h != "propeller")
    assert "propeller" not in cand or rule != "confirmed"


def test_isolation_time_is_when_the_candidates_settle() -> None:
    first = {"propeller": frozenset({"power", "thrust"})}
    iso = isolate({"power": 32.0, "thrust": 34.5, "airspeed": None, "motor": None}, HYPS, SENS, first)
    assert iso.candidates == ("propeller",) and iso.time == 34.5
    assert iso.equations == ("c93", "c95")
    assert iso.history[0][1] != ("propeller",)
    v = isolation_verdict(iso, ["propeller"], HYPS, SENS)
    assert v["correct"]
    assert not isolation_verdict(iso, ["sensor:Pt_m"], HYPS, SENS)["correct"]


def test_lowpass_is_the_sample_by_sample_recursion() -> None:
    """Batch filtering (one IIR call on a uniform grid) equals the on-board recursion."""
    rng = np.random.default_rng(4)
    t = np.arange(2000) * 0.01
    x = rng.normal(size=2000)
    tau = 0.7
    a = 0.01 / (tau + 0.01)
    y, want = lowpass_filter(x, t, tau), np.empty(2000)
    want[0] = x[0]
    for k in range(1, 2000):
        want[k] = a * x[k] + (1 - a) * want[k - 1]
    np.testing.assert_allclose(y, want, rtol=0, atol=1e-12)
    # a non-uniform grid uses each sample's own step; a step input reaches 1 - e^-1 after tau
    tn = np.cumsum(rng.uniform(0.005, 0.015, 4000))
    yn = lowpass_filter(np.r_[0.0, np.ones(3999)], tn, 1.0)
    assert abs(np.interp(tn[0] + 1.0, tn, yn) - (1 - np.exp(-1))) < 0.01
    # gaps stay gaps and do not disturb the state
    xg = x.copy()
    xg[100:110] = np.nan
    yg = lowpass_filter(xg, t, tau)
    assert np.isnan(yg[100:110]).all() and np.array_equal(np.isnan(yg), np.isnan(xg))
    np.testing.assert_allclose(yg[:100], y[:100], rtol=0, atol=1e-12)


def test_condition_applies_the_lowpass_after_the_tare() -> None:
    t = np.arange(3000) * 0.01
    r = 2.0 + np.sin(t) + np.random.default_rng(1).normal(0, 0.3, 3000)
    tared = condition(r, t, settling=5.0, baseline=10.0)
    both = condition(r, t, settling=5.0, baseline=10.0, lowpass=1.0)
    np.testing.assert_allclose(both, lowpass_filter(tared, t, 1.0), rtol=0, atol=1e-12)
    assert np.std(both[t > 15]) < np.std(tared[t > 15])  # the noise is filtered
