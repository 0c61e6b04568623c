"""Data-validity monitoring of logged channels: dropout, frozen value, out of range, rate jump.

Each check runs on a channel's own samples (in the model's unit) and marks, on the replay
grid, where the channel cannot be trusted; the replay then feeds NaN there, so every residual
that reads the channel is left out from that moment on instead of raising an alarm. A check
marks a sample only when it is already known to be bad at that sample (causal):

* **dropout**: no sample for longer than the log format's ``gap`` (the resampler's gaps);
* **frozen**: the same value for ``frozen`` seconds while new samples keep arriving (a dead
  sensor whose driver still publishes, like the ALFA airspeed of 2018-09-11): marked from the
  moment the run has lasted ``frozen`` seconds to its end;
* **out of range**: a value outside the binding's ``range`` (physically implausible);
* **rate jump**: a step between consecutive samples faster than ``max_rate`` per second.

A channel marked on more than :data:`FAILED_SHARE` of the grid after its first sample is
reported as a failed sensor.

References
----------
R. Isermann, *Fault-Diagnosis Systems*, Springer, 2006, sec. 6 (limit and trend checking of
single signals).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .streams import Stream

#: Share of a channel's flight time marked invalid beyond which it is a failed sensor.
FAILED_SHARE = 0.5


@dataclass(frozen=True)
class ChannelValidity:
    """What the monitor found on one channel."""

    variable: str
    column: str
    invalid: np.ndarray  #: on the grid: the value is not used
    reasons: dict[str, float] = field(default_factory=dict)  #: check -> first time it fired [s]
    share: float = 0.0  #: invalid share of the grid after the first sample
    failed: bool = False
    checks: dict[str, np.ndarray] = field(default_factory=dict)  #: check -> its marks on the grid

    def to_dict(self) -> dict[str, object]:
        return {
            "column": self.column,
            "status": "failed" if self.failed else ("flagged" if self.reasons else "ok"),
            "invalid_share": round(self.share, 4),
            "first_flagged_s": {k: round(v, 3) for k, v in self.reasons.items()},
        }


def frozen_runs(stream: Stream, seconds: float) -> list[tuple[float, float]]:
    """(from, to) [s] where the value has been constant for at least ``seconds``: from the
    moment that is known (run start + ``seconds``) to the run's last sample.

    Examples
    --------
    >>> s = Stream("x", np.arange(10.0), np.array([1, 2, 3, 3, 3, 3, 3, 3, 4, 5.0]))
    >>> frozen_runs(s, 3.0)
    [(5.0, 7.0)]
    """
    x, t = stream.values, stream.time
    if len(x) < 2 or seconds <= 0:
        return []
    change = np.flatnonzero(np.diff(x) != 0) + 1
    starts = np.concatenate(([0], change))
    ends = np.concatenate((change - 1, [len(x) - 1]))
    out = []
    for a, b in zip(starts, ends, strict=True):
        if t[b] - t[a] >= seconds - 1e-9:
            out.append((float(t[a] + seconds), float(t[b])))
    return out


def check_channel(
    variable: str,
    column: str,
    stream: Stream,
    grid: np.ndarray,
    gap: np.ndarray,
    *,
    offset: float = 0.0,
    value_range: tuple[float, float] | None = None,
    max_rate: float | None = None,
    frozen: float = 0.0,
    angle: bool = False,
    start: float | None = None,
) -> ChannelValidity:
    """Run the checks on one channel (its ``stream`` in the model's unit) and mark ``grid``.

    ``gap`` is the resampler's gap mask of the channel; ``offset`` shifts the stream's time
    onto the grid; ``angle``: the channel is wrapped to (-pi, pi], so its steps are too;
    ``start``: the grid time from which the channel is expected (default: its first sample,
    so a gap before it is not a dropout).
    """
    t = stream.time + offset
    x = stream.values
    checks: dict[str, np.ndarray] = {}
    reasons: dict[str, float] = {}
    seen = grid >= (start if start is not None else t[0] if len(t) else np.inf)
    drop = gap & seen
    if drop.any():
        reasons["dropout"] = float(grid[np.argmax(drop)])
        checks["dropout"] = drop

    def mark_samples(bad: np.ndarray, why: str) -> None:
        if not bad.any():
            return
        reasons.setdefault(why, float(t[np.argmax(bad)]))
        # a bad sample stays shown until the next sample: mark the grid while it is shown
        idx = np.searchsorted(t, grid, side="right") - 1
        ok = idx >= 0
        mark = np.zeros(len(grid), dtype=bool)
        mark[ok] = bad[idx[ok]]
        checks[why] = mark

    if value_range is not None and len(x):
        lo, hi = value_range
        mark_samples((x < lo) | (x > hi), "out_of_range")
    if max_rate is not None and len(x) > 1:
        step = np.diff(x)
        if angle:
            step = np.angle(np.exp(1j * step))
        rate = np.abs(step) / np.diff(t)
        mark_samples(np.concatenate(([False], rate > max_rate)), "rate_jump")
    still = np.zeros(len(grid), dtype=bool)
    for a, b in frozen_runs(Stream(stream.name, t, x), frozen):
        w = (grid >= a - 1e-9) & (grid <= b + 1e-9)
        if w.any():
            reasons.setdefault("frozen", a)
            still |= w
        # the grid after the run's last sample keeps showing it until the next sample
        nxt = t[t > b]
        tail = (grid > b) & (grid < (nxt[0] if len(nxt) else np.inf))
        still |= tail & (grid >= a)
    if still.any():
        checks["frozen"] = still
    invalid = np.zeros(len(grid), dtype=bool)
    for mark in checks.values():
        invalid |= mark
    share = float(invalid[seen].mean()) if seen.any() else 1.0
    return ChannelValidity(variable, column, invalid, reasons, share, share > FAILED_SHARE, checks)


def gap_mask(t: np.ndarray, grid: np.ndarray, limit: float) -> np.ndarray:
    """True on the grid where the last sample (at or before it) is older than ``limit`` [s],
    or there is none yet: the resampler's gaps (:func:`testbed.signals.resample.resample`),
    with the sensor's known period instead of the stream's median one.

    Examples
    --------
    >>> gap_mask(np.array([0.0, 1.0, 5.0]), np.arange(7.0), 2.5).astype(int).tolist()
    [0, 0, 0, 0, 1, 0, 0]
    """
    if len(t) == 0:
        return np.ones(len(grid), dtype=bool)
    idx = np.searchsorted(t, grid + 1e-9, side="right") - 1
    age = grid - t[np.maximum(idx, 0)]
    return (idx < 0) | (age > limit + 1e-9)
