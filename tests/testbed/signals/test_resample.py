"""Resampling without look-ahead, holds and gaps marked; data-validity checks; unit conversion."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from testbed.signals.readers import Stream
from testbed.signals.resample import resample, uniform_grid
from testbed.signals.units import conversion, rate_of
from testbed.signals.validity import check_channel, frozen_runs


@settings(max_examples=60, deadline=None)
@given(
    gaps=st.lists(st.floats(0.01, 0.7), min_size=3, max_size=40),
    cut=st.integers(1, 38),
    seed=st.integers(0, 2**32 - 1),
)
def test_no_look_ahead(gaps: list[float], cut: int, seed: int) -> None:
    """Changing (or dropping) every sample after time T changes nothing on the grid up to T."""
    t = np.cumsum(gaps)
    rng = np.random.default_rng(seed)
    x = rng.standard_normal(len(t))
    cut = min(cut, len(t) - 1)
    grid = uniform_grid(0.0, float(t[-1]) + 0.5, 20.0)
    full = resample(Stream("x", t, x), grid, gap=3.0)
    y = x.copy()
    y[cut:] = rng.standard_normal(len(t) - cut) * 100.0
    other = resample(Stream("x", t, y), grid, gap=3.0)
    before = grid < t[cut]
    np.testing.assert_array_equal(full.values[before], other.values[before])
    # every value shown is a sample taken at or before the grid time
    shown = ~full.gap
    idx = np.searchsorted(t, grid[shown], side="right") - 1
    assert np.all(t[idx] <= grid[shown] + 1e-12)
    np.testing.assert_array_equal(full.values[shown], x[idx])


def test_holds_and_gaps_are_marked_not_invented() -> None:
    t = np.array([0.0, 0.4, 0.8, 1.2, 4.0, 4.4])
    s = Stream("imu", t, np.arange(6.0))
    grid = uniform_grid(0.0, 4.6, 20.0)
    r = resample(s, grid, gap=3.0)  # median period 0.4 s: older than 1.2 s is a gap
    assert r.fresh.sum() == 6  # one fresh grid point per sample
    assert r.hold[(grid > 0.0) & (grid < 0.4)].all()
    gap = (grid > 1.2 + 1.2 + 1e-9) & (grid < 4.0)
    assert r.gap[gap].all() and np.isnan(r.values[gap]).all()
    assert not r.gap[(grid >= 1.2) & (grid <= 2.4)].any()
    np.testing.assert_array_equal(r.values[grid >= 4.4], [5.0, 5.0, 5.0, 5.0, 5.0])


def test_own_grid_is_the_identity() -> None:
    t = np.arange(0.0, 2.0, 0.01)
    x = np.sin(t)
    r = resample(Stream("x", t, x), t)
    np.testing.assert_array_equal(r.values, x)
    assert r.fresh.all() and not r.gap.any()


def test_a_later_file_is_shifted_onto_the_grid() -> None:
    r = resample(
        Stream("x", np.array([0.0, 0.1, 0.2]), np.array([1.0, 2.0, 3.0])),
        np.array([0.0, 0.05, 0.1, 0.15]),
        offset=0.05,
    )
    assert math.isnan(r.values[0])
    np.testing.assert_array_equal(r.values[1:], [1.0, 1.0, 2.0])


def test_validity_checks() -> None:
    t = np.arange(0.0, 20.0, 0.1)
    x = np.sin(t)
    x[50:120] = 0.25  # frozen from 5 s to 11.9 s
    x[150] = 40.0  # out of range and a rate jump
    grid = t.copy()
    gap = np.zeros(len(t), bool)
    gap[180:] = True  # a dropout from 18 s
    v = check_channel(
        "v", "col", Stream("v", t, x), grid, gap, value_range=(-2.0, 2.0), max_rate=50.0, frozen=3.0
    )
    assert v.reasons["frozen"] == 8.0  # known only after 3 s of the same value
    assert (
        v.invalid[(grid >= 8.0) & (grid <= 11.9)].all() and not v.invalid[(grid > 6.0) & (grid < 7.9)].any()
    )
    assert v.reasons["out_of_range"] == 15.0 and v.invalid[150]
    assert "rate_jump" in v.reasons and v.invalid[150]
    assert v.reasons["dropout"] == 18.0
    assert not v.failed
    dead = check_channel(
        "a",
        "airspeed",
        Stream("a", t, np.zeros(len(t))),
        grid,
        np.zeros(len(t), bool),
        value_range=(3.0, 50.0),
        frozen=5.0,
    )
    assert dead.failed and set(dead.reasons) == {"out_of_range", "frozen"}


def test_frozen_runs_need_the_duration() -> None:
    s = Stream("x", np.arange(6.0), np.array([1.0, 1.0, 1.0, 2.0, 2.0, 3.0]))
    assert frozen_runs(s, 2.0) == [(2.0, 2.0)]
    assert frozen_runs(s, 3.0) == []


def test_units() -> None:
    assert conversion("cm/s", "m/s") == (0.01, 0.0)
    assert conversion("degC", "K") == (1.0, 273.15)
    assert conversion("-", "") == (1.0, 0.0)
    assert conversion("ft", "m/s") is None and conversion("furlong", "m") is None
    assert rate_of("m/s") == "m" and rate_of("m/s^2") == "m/s" and rate_of("rad") is None
