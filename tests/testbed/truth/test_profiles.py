"""Fault profiles: step, ramp, intermittent, optional end."""

from __future__ import annotations

import numpy as np
import pytest

from testbed.errors import ScenarioError
from testbed.truth import Profile

t = np.arange(0, 20.0, 0.5)


def test_step() -> None:
    lv = Profile().level(t, 5.0)
    assert np.all(lv[t < 5] == 0) and np.all(lv[t >= 5] == 1)


def test_ramp_rises_linearly() -> None:
    p = Profile("ramp", duration=4.0)
    lv = p.level(t, 5.0)
    assert lv[t == 7.0] == 0.5 and lv[t == 9.0] == 1.0 and lv[t == 19.5] == 1.0
    assert p.active(t, 5.0)[t == 5.0]  # present from the onset, level 0 at the onset


def test_intermittent_period_and_duty() -> None:
    p = Profile("intermittent", period=4.0, duty=0.25)
    on = p.active(t, 2.0)
    assert list(t[on][:4]) == [2.0, 2.5, 6.0, 6.5]


def test_end_clears_the_fault() -> None:
    lv = Profile().level(t, 5.0, end=10.0)
    assert np.all(lv[(t >= 5) & (t < 10)] == 1) and np.all(lv[t >= 10] == 0)


@pytest.mark.parametrize(
    ("kwargs", "msg"),
    [
        ({"shape": "ramp"}, "needs a duration"),
        ({"shape": "intermittent", "period": 1.0}, "needs a duty"),
        (
            {"shape": "intermittent", "period": 1.0, "duty": 1.5},
            r"Profile.duty: must be within \(0, 1\], got 1.5",
        ),
        ({"shape": "step", "duration": 2.0}, "only used by ramp"),
        ({"shape": "saw"}, "Profile.shape: unknown profile 'saw'; allowed: step, ramp, intermittent"),
    ],
)
def test_invalid_profiles(kwargs, msg) -> None:
    with pytest.raises(ScenarioError, match=msg):
        Profile(**kwargs)
