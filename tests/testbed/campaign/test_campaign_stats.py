"""Campaign statistics: interval formulas against known values and exactness, and a summary
of hand-made rows with hand-computed answers."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import binom, poisson

from testbed.campaign import Row, campaign_from_text, campaign_summary, format_summary
from testbed.campaign.stats import poisson_rate
from testbed.intervals import auc, ecdf, poisson_interval, roc_curve, wilson

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"
CAMPAIGN = """\
name: s
base: prop_blade.yaml
root_seed: 1
runs: {faulty: 8, fault_free: 5}
faults:
  - kind: propeller_damage
    magnitude: [0.1, 0.3]
    onset: 20.0
"""


def row(i: int, group: str, **kw: object) -> Row:
    base: dict[str, object] = dict(
        run_id=f"{group}-{i:05d}",
        group=group,
        index=i,
        unit=0,
        status="ok",
        reason="",
        flight_seed=i,
        parameter_seed=0,
        family="propeller_damage:propeller" if group == "faulty" else None,
        fault_kind="propeller_damage" if group == "faulty" else None,
        fault_target="propeller" if group == "faulty" else None,
        magnitude=None,
        onset_s=20.0 if group == "faulty" else None,
        wind_north=0.0,
        wind_east=0.0,
        turbulence="none",
        turbulence_w20=0.0,
        parameter_error=0.1,
        bias_scale=1.0,
        noise_scale=1.0,
        flown_s=40.0,
        exposure_s=5.0 if group == "faulty" else 25.0,
        detected=False if group == "faulty" else None,
        false_alarms=0,
        injected=("propeller",) if group == "faulty" else (),
        injected_components=("propeller",) if group == "faulty" else (),
        critical_pre=0.5,
        critical_post=0.5 if group == "faulty" else None,
    )
    base.update(kw)
    return Row(**base)  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def rows() -> list[Row]:
    p = ("propeller",)
    out = [
        # magnitude 0.1: one detected of four
        row(
            0,
            "faulty",
            magnitude=0.1,
            detected=True,
            detection_delay_s=2.0,
            candidates=p,
            components=p,
            isolation_correct=True,
            critical_post=1.5,
        ),
        row(1, "faulty", magnitude=0.1, critical_post=0.9),
        row(
            2,
            "faulty",
            magnitude=0.1,
            critical_post=0.7,
            false_alarms=1,
            critical_pre=1.2,
            candidates=("sensor:n_m",),
            components=("sensor:n_m",),
        ),
        row(3, "faulty", magnitude=0.1, critical_post=0.4),
        # magnitude 0.3: three detected of four
        row(
            4,
            "faulty",
            magnitude=0.3,
            detected=True,
            detection_delay_s=1.0,
            candidates=p,
            components=p,
            isolation_correct=True,
            critical_post=3.0,
        ),
        row(
            5,
            "faulty",
            magnitude=0.3,
            detected=True,
            detection_delay_s=2.0,
            candidates=("motor", "propeller"),
            components=("motor", "propeller"),
            isolation_correct=False,
            critical_post=2.5,
        ),
        row(
            6,
            "faulty",
            magnitude=0.3,
            detected=True,
            detection_delay_s=3.0,
            candidates=("motor",),
            components=("motor",),
            isolation_correct=False,
            critical_post=1.1,
        ),
        row(7, "faulty", magnitude=0.3, critical_post=0.8),
    ]
    out += [row(i, "fault_free", critical_pre=c) for i, c in enumerate([0.3, 0.6, 0.8, 0.4])]
    out.append(
        row(4, "fault_free", false_alarms=2, critical_pre=1.3, components=("rudder",), candidates=("rudder",))
    )
    out.append(row(8, "faulty", status="diverged", reason="flight ground impact at 30 s", magnitude=0.3))
    return out


@pytest.fixture(scope="module")
def summary(rows: list[Row]) -> dict:
    c = campaign_from_text(CAMPAIGN, source="s.yaml", base_dir=SCENARIOS)
    c = replace(c, faulty_runs=9)
    return campaign_summary({"fingerprint": "f", "campaign": c.to_dict()}, rows)


def test_wilson_known_values() -> None:
    assert wilson(8, 10) == pytest.approx((0.4902, 0.9433), abs=1e-4)
    assert wilson(0, 10)[0] == 0.0 and wilson(10, 10)[1] == 1.0
    assert wilson(0, 0) is None
    lo, hi = wilson(50, 100, 0.99)
    assert (lo, hi) == pytest.approx((0.3753, 0.6247), abs=1e-4)


@given(st.integers(1, 400), st.floats(0.0, 1.0))
def test_wilson_contains_the_estimate_and_stays_in_unit_interval(n: int, frac: float) -> None:
    k = round(frac * n)
    lo, hi = wilson(k, n)
    assert 0.0 <= lo <= k / n <= hi <= 1.0


def test_wilson_coverage_is_close_to_nominal() -> None:
    n, p = 60, 0.2
    ks = np.arange(n + 1)
    covered = [(lambda c: c[0] <= p <= c[1])(wilson(int(k), n)) for k in ks]
    coverage = float(binom.pmf(ks, n, p)[np.array(covered)].sum())
    assert 0.93 <= coverage <= 0.97


@settings(max_examples=50)
@given(st.integers(0, 200))
def test_poisson_interval_is_exact(k: int) -> None:
    lo, hi = poisson_interval(k)
    assert poisson.cdf(k, hi) == pytest.approx(0.025, rel=1e-6)
    if k:
        assert poisson.sf(k - 1, lo) == pytest.approx(0.025, rel=1e-6)
    else:
        assert lo == 0.0


def test_poisson_rate_per_hour() -> None:
    r = poisson_rate(2, 0.5)
    assert r["rate_per_hour"] == 4.0
    lo, hi = poisson_interval(2)
    assert r["ci"] == pytest.approx([2 * lo, 2 * hi])
    assert poisson_rate(0, 0.0)["rate_per_hour"] is None


@given(
    st.lists(st.integers(0, 6), min_size=1, max_size=12), st.lists(st.integers(0, 6), min_size=1, max_size=12)
)
def test_auc_is_the_trapezoid_of_the_roc_curve(neg: list[int], pos: list[int]) -> None:
    _, fpr, tpr = roc_curve(neg, pos)
    x = [0.0, *fpr, 1.0]
    y = [0.0, *tpr, 1.0]
    trapezoid = sum((x[i + 1] - x[i]) * (y[i + 1] + y[i]) / 2 for i in range(len(x) - 1))
    assert auc(neg, pos) == pytest.approx(trapezoid)
    brute = np.mean([1.0 if p > q else 0.5 if p == q else 0.0 for p in pos for q in neg])
    assert auc(neg, pos) == pytest.approx(brute)


def test_roc_curve_starts_at_the_origin() -> None:
    ms, fpr, tpr = roc_curve([0.2, 0.5], [0.4, 0.9])
    assert (ms[0], fpr[0], tpr[0]) == (0.9, 0.0, 0.0)
    assert (fpr[-1], tpr[-1]) == (1.0, 1.0)


def test_ecdf() -> None:
    assert ecdf([3.0, 1.0, 2.0]) == ([1.0, 2.0, 3.0], pytest.approx([1 / 3, 2 / 3, 1.0]))
    assert ecdf([2.0, 2.0, 5.0]) == ([2.0, 5.0], pytest.approx([2 / 3, 1.0]))  # ties: one step
    assert ecdf([]) == ([], [])


def test_detection_probability_per_magnitude_bin(summary: dict) -> None:
    (d,) = summary["detection"]
    assert (d["k"], d["n"]) == (4, 8)  # the diverged run is not scored
    b01, b03 = d["bins"]
    assert (b01["label"], b01["k"], b01["n"]) == ("0.1", 1, 4)
    assert (b03["label"], b03["k"], b03["n"]) == ("0.3", 3, 4)
    assert b03["ci"] == pytest.approx(list(wilson(3, 4)))


def test_false_alarms_per_hour(summary: dict) -> None:
    fa = summary["false_alarms"]
    free = fa["fault_free"]
    hours = 5 * 25.0 / 3600
    assert free["alarms"] == 2 and free["hours"] == pytest.approx(hours)
    assert free["rate_per_hour"] == pytest.approx(2 / hours)
    assert free["ci"] == pytest.approx([x / hours for x in poisson_interval(2)])
    assert free["runs_with_false_alarm"]["k"] == 1
    pre = fa["pre_onset"]
    assert pre["alarms"] == 1 and pre["hours"] == pytest.approx(8 * 5.0 / 3600)
    assert fa["combined"]["alarms"] == 3
    chance = 1 - math.exp(-free["rate_per_hour"] * 20.0 / 3600)  # 20 s after the onset
    assert summary["detection"][0]["chance"] == pytest.approx(chance)


def test_delays(summary: dict) -> None:
    d = summary["delay"]["all"]
    assert (d["n"], d["median"], d["max"]) == (4, 2.0, 3.0)
    assert d["p90"] == pytest.approx(np.quantile([1.0, 2.0, 2.0, 3.0], 0.9))
    fam = summary["delay"]["families"][0]
    assert fam["ecdf"]["delay"] == [1.0, 2.0, 3.0]  # the distinct delays: a step function
    assert fam["ecdf"]["fraction_of_faulty"] == pytest.approx([1 / 8, 3 / 8, 4 / 8])


def test_confusion_matrix(summary: dict) -> None:
    iso = summary["isolation"]
    assert iso["injected"] == ["propeller", "none (fault-free)"]
    assert iso["runs"] == [8, 5]
    m = dict(zip(iso["diagnosed"], iso["matrix"][0]))
    assert m == {"motor": 2, "propeller": 3, "rudder": 0, "sensor:n_m": 1, "(no alarm)": 3}
    free = dict(zip(iso["diagnosed"], iso["matrix"][1]))
    assert free["(no alarm)"] == 4 and free["rudder"] == 1
    assert (iso["accuracy"]["k"], iso["accuracy"]["n"]) == (2, 4)
    assert iso["injected_among_candidates"]["k"] == 3


def test_roc_from_critical_multipliers(summary: dict) -> None:
    (r,) = summary["roc"]
    neg = [0.3, 0.6, 0.8, 0.4, 1.3]
    pos = [1.5, 0.9, 0.7, 0.4, 3.0, 2.5, 1.1, 0.8]
    assert r["negatives_from"] == "fault-free runs"
    assert r["auc"] == pytest.approx(auc(neg, pos))
    assert r["operating_point"] == {"multiplier": 1.0, "fpr": 0.2, "tpr": 0.5}
    sweep = dict(zip(r["sweep"]["multiplier"], zip(r["sweep"]["fpr"], r["sweep"]["tpr"])))
    m = min(sweep, key=lambda x: abs(x - 0.5))
    assert sweep[m] == (np.mean(np.array(neg) > m), np.mean(np.array(pos) > m))
    b03 = r["bins"][1]
    assert b03["auc"] == pytest.approx(auc(neg, [3.0, 2.5, 1.1, 0.8]))


def test_failures_listed_and_text(summary: dict) -> None:
    runs = summary["runs"]
    assert runs["diverged"] == 1 and runs["failures"][0]["run_id"] == "faulty-00008"
    text = format_summary(summary)
    assert "3/4    0.750" in text and "2 alarm(s) in 0.035 h: 57.60 /h" in text
    assert "faulty-00008: diverged: flight ground impact" in text
