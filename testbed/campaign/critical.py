"""Critical threshold multipliers: the ROC without re-flying.

Scaling every threshold by a multiplier ``m`` turns a residual's exceedance ratio
``u = |z| / J`` (:mod:`testbed.run.detect.bands`) into ``u / m``. The *critical multiplier*
of a residual over a time segment is the largest ``m`` at which its filtered alarm is still
on somewhere in that segment: the alarm is on at multiplier ``m`` exactly when
``m < critical``. One number per residual and segment therefore recomputes, for any
multiplier, whether the run raised a false alarm (segment: before the onset, or the whole
monitored flight when fault-free) and whether it indicated the fault (segment: from the
onset on).

* Persistence k-of-n: the alarm is on at ``t`` when at least ``k`` of the last ``n``
  samples exceed, i.e. when the k-th largest ``u`` of that window exceeds ``m``. The
  critical multiplier is the largest such k-th order statistic over the segment's windows:
  exact.
* CUSUM: ``g`` decreases monotonically with ``m`` (a smaller input never raises a
  ``max(0, g + ...)`` recursion), so the alarm set is an interval ``m < critical``. It is
  found on a geometric grid over [1e-2, 1e3] and refined inside the bracket: a lower bound
  within 0.2 %.

At ``m = 1`` the segment "before the onset" reproduces the pipeline's false-alarm test
exactly (an alarm that rises before the onset). From the onset on it says whether the alarm
is on at all after the onset; the pipeline's detection additionally needs a *new* rising
edge, which differs only when a false alarm is still on at the onset.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from testbed.config import Cusum, Persistence, TemporalFilter

#: Geometric search grid for CUSUM (coarse pass) and the points of the refining pass.
CUSUM_RANGE = (1e-2, 1e3)
CUSUM_COARSE = 97
CUSUM_FINE = 64
ONSET_TOL = 1e-9  #: the pipeline counts an alarm at onset - 1e-9 as after the onset


def _segments(time: np.ndarray, onset: float | None) -> tuple[np.ndarray, np.ndarray | None]:
    if onset is None:
        return np.ones(len(time), bool), None
    before = time < onset - ONSET_TOL
    return before, ~before


def max_kth_largest(u: np.ndarray, k: int, n: int, mask: np.ndarray) -> float:
    """Largest k-th order statistic of the trailing ``n``-sample windows (zero-padded at the
    start) that end inside ``mask``, without forming the windows.

    The answer is one of the values of ``u`` (or 0): the largest ``v`` such that a window
    ending inside ``mask`` holds at least ``k`` samples ``>= v``. That is monotone in ``v``,
    so a bisection over the sorted values, each step one cumulative count, finds it:
    O(N log N) instead of O(N n).

    Examples
    --------
    >>> u = np.array([0.0, 2.0, 3.0, 1.0])
    >>> max_kth_largest(u, 2, 3, np.ones(4, bool)), max_kth_largest(u, 2, 3, np.array([1, 1, 0, 0], bool))
    (2.0, 0.0)
    """
    if not mask.any():
        return 0.0
    x = np.asarray(u, dtype=float)
    vals = np.unique(np.concatenate(([0.0], x[x > 0])))

    def feasible(v: float) -> bool:
        c = np.concatenate(([0], np.cumsum(x >= v)))
        counts = c[1:] - c[np.maximum(np.arange(1, len(x) + 1) - n, 0)]
        return bool((counts[mask] >= k).any()) if v > 0 else True

    lo, hi = 0, len(vals) - 1  # vals[lo] is feasible (0 always is)
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if feasible(float(vals[mid])):
            lo = mid
        else:
            hi = mid - 1
    return float(vals[lo])


def _persistence(
    u: np.ndarray, before: np.ndarray, after: np.ndarray | None, flt: Persistence
) -> tuple[float, float | None]:
    pre = max_kth_largest(u, flt.k, flt.n, before)
    post = None if after is None else max_kth_largest(u, flt.k, flt.n, after)
    return pre, post


def _cusum_max(
    u: np.ndarray, m: np.ndarray, dt: float, drift: float, masks: list[np.ndarray]
) -> list[np.ndarray]:
    """Max of the CUSUM statistic over each time mask, for every multiplier column of ``m``.

    ``u`` is (R, N); ``m`` is (R, M). Returns one (R, M) array per mask.
    """
    g = np.zeros(m.shape)
    inv = 1.0 / m
    out = [np.zeros(m.shape) for _ in masks]
    flags = np.array(masks)  # (S, N)
    for t in range(u.shape[1]):
        g = np.maximum(g + (u[:, t : t + 1] * inv - drift) * dt, 0.0)
        for s in np.flatnonzero(flags[:, t]):
            np.maximum(out[s], g, out=out[s])
    return out


def _cusum(
    u: np.ndarray, time: np.ndarray, before: np.ndarray, after: np.ndarray | None, flt: Cusum
) -> tuple[np.ndarray, np.ndarray | None]:
    """Critical multipliers of the rows of ``u`` (R, N) for the two segments."""
    dt = float(np.median(np.diff(time))) if len(time) > 1 else 1.0
    masks = [before] if after is None else [before, after]
    r = u.shape[0]
    lo, hi = CUSUM_RANGE
    grid = np.geomspace(lo, hi, CUSUM_COARSE)
    coarse = _cusum_max(u, np.broadcast_to(grid, (r, len(grid))).copy(), dt, flt.drift, masks)
    out = []
    for s, gmax in enumerate(coarse):
        alarm = gmax > flt.h  # (R, M): True for m below the critical value
        count = alarm.sum(axis=1)
        crit = np.zeros(r)
        crit[count >= len(grid)] = hi
        inside = (count > 0) & (count < len(grid))
        if inside.any():
            j = count[inside] - 1  # last grid point with an alarm
            a, b = grid[j], grid[j + 1]
            fine = a[:, None] * (b / a)[:, None] ** (np.arange(CUSUM_FINE + 1)[None, :] / CUSUM_FINE)
            (fmax,) = _cusum_max(u[inside], fine, dt, flt.drift, [masks[s]])
            last = (fmax > flt.h).sum(axis=1) - 1
            crit[inside] = fine[np.arange(len(last)), np.maximum(last, 0)]
        out.append(crit)
    return out[0], (out[1] if after is not None else None)


def critical_multipliers(
    time: np.ndarray,
    ratios: Mapping[str, np.ndarray],
    flt: TemporalFilter,
    *,
    live_from: float,
    onset: float | None,
) -> tuple[dict[str, float], dict[str, float] | None]:
    """Per residual: (critical multiplier before the onset, from the onset on).

    ``ratios`` are the exceedance ratios ``u`` of :func:`testbed.run.detect.bands.detect`;
    samples before ``live_from`` never exceed (as in the pipeline's filter). The second dict
    is None for a fault-free run.
    """
    t = np.asarray(time, dtype=float)
    before, after = _segments(t, onset)
    live = t >= live_from
    names = list(ratios)
    pre: dict[str, float] = {}
    post: dict[str, float] | None = None if after is None else {}
    if isinstance(flt, Persistence):
        for n in names:
            u = np.where(live, np.asarray(ratios[n], dtype=float), 0.0)
            p, q = _persistence(u, before, after, flt)
            pre[n] = p
            if post is not None:
                assert q is not None
                post[n] = q
        return pre, post
    assert isinstance(flt, Cusum)
    if not names:
        return pre, post
    u = np.where(live[None, :], np.array([np.asarray(ratios[n], dtype=float) for n in names]), 0.0)
    p_arr, q_arr = _cusum(u, t, before, after, flt)
    pre = {n: float(v) for n, v in zip(names, p_arr)}
    if post is not None:
        assert q_arr is not None
        post = {n: float(v) for n, v in zip(names, q_arr)}
    return pre, post


def sequential_multipliers(
    time: np.ndarray, ratios: Mapping[str, np.ndarray], *, live_from: float, onset: float | None
) -> tuple[dict[str, float], dict[str, float] | None]:
    """Critical multipliers of the sequential detector: the largest CUSUM statistic over its
    threshold, ``g / h``, before the onset and from the onset on.

    An alarm is on at multiplier ``m`` while ``g > m h``. Exact for ``m >= 1`` up to the first
    alarm; after it the filter freezes (:mod:`testbed.run.detect.compensation`), so above the
    critical value of the first alarming residual the others' values are a lower bound.
    """
    t = np.asarray(time, dtype=float)
    before, after = _segments(t, onset)
    live = t >= live_from
    pre: dict[str, float] = {}
    post: dict[str, float] | None = None if after is None else {}
    for n, r in ratios.items():
        u = np.where(live, np.asarray(r, dtype=float), 0.0)
        pre[n] = float(u[before].max()) if before.any() else 0.0
        if post is not None:
            assert after is not None
            post[n] = float(u[after].max()) if after.any() else 0.0
    return pre, post
