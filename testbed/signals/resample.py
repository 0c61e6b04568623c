"""Asynchronous streams on one time grid, without look-ahead: holds and gaps marked, not invented.

At each grid time ``t_k`` a channel takes its last sample at or before ``t_k`` (zero-order
hold: never a later sample, never an interpolation between two). The grid records how old
that sample is (``age``), whether a new sample arrived since the previous grid time
(``fresh``; otherwise the value is a hold) and whether the sample is too old to stand for
the present (``gap``: older than ``gap`` times the channel's median sampling period, or
before its first sample). A gap is NaN, not a held value: what the channel said then is
unknown.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .streams import Stream


@dataclass(frozen=True)
class Resampled:
    """One channel on the grid."""

    values: np.ndarray  #: NaN in gaps
    age: np.ndarray  #: seconds since the sample shown (inf before the first sample)
    fresh: np.ndarray  #: a new sample arrived in (t_(k-1), t_k]
    gap: np.ndarray  #: no sample, or the last one too old

    @property
    def hold(self) -> np.ndarray:
        """Held samples: a value shown again (not fresh, not a gap)."""
        return ~self.fresh & ~self.gap


def resample(stream: Stream, grid: np.ndarray, *, gap: float = 3.0, offset: float = 0.0) -> Resampled:
    """``stream`` on ``grid`` (module docstring); ``offset`` [s] is added to the stream's times
    (a file that starts later than the grid's).

    Examples
    --------
    >>> s = Stream("x", np.array([0.0, 1.0, 2.0, 6.0]), np.array([1.0, 2.0, 3.0, 4.0]))
    >>> r = resample(s, np.arange(0.0, 7.0, 0.5), gap=3.0)
    >>> r.values.tolist()[:6], bool(r.gap[10]), bool(r.gap[11]), float(r.values[12])
    ([1.0, 1.0, 2.0, 2.0, 3.0, 3.0], False, True, 4.0)
    """
    t = stream.time + offset
    g = np.asarray(grid, dtype=float)
    n = len(g)
    if len(t) == 0:
        inf = np.full(n, np.inf)
        return Resampled(np.full(n, np.nan), inf, np.zeros(n, bool), np.ones(n, bool))
    # a sample stamped within a nanosecond after a grid time is at it (offsets of files
    # aligned on absolute time are not exact in binary floating point)
    idx = np.searchsorted(t, g + 1e-9, side="right") - 1
    before = idx < 0
    safe = np.where(before, 0, idx)
    age = np.where(before, np.inf, np.maximum(g - t[safe], 0.0))
    limit = gap * stream.period if len(t) > 1 else np.inf
    is_gap = before | (age > limit + 1e-9)
    values = np.where(is_gap, np.nan, stream.values[safe])
    fresh = np.zeros(n, dtype=bool)
    if n:
        prev = np.concatenate(([-1], safe[:-1]))
        fresh = ~before & (safe != prev)
        fresh[0] = not before[0]
    return Resampled(values.astype(float), age, fresh, is_gap)


def uniform_grid(start: float, end: float, rate: float) -> np.ndarray:
    """``start, start + 1/rate, ...`` up to ``end`` (included within 1e-9 s)."""
    k = int(np.floor((end - start) * rate + 1e-9)) + 1
    return start + np.arange(k) / rate
