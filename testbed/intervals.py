"""Scores with their intervals: the statistics campaigns and replays report, from scipy.

* :func:`wilson`: the Wilson score interval of a proportion (detection probability),
  :func:`scipy.stats.binomtest`'s ``proportion_ci``;
* :func:`poisson_interval`, :func:`poisson_rate`: the exact (Garwood) interval of a Poisson
  count and of a rate per unit of exposure (false alarms per flight hour), from the
  chi-square quantiles (scipy has no function of its own for it);
* :func:`ecdf`: the empirical distribution of delays, :func:`scipy.stats.ecdf`;
* :func:`auc`: the area under the ROC curve, the Mann-Whitney statistic
  (:func:`scipy.stats.mannwhitneyu`) over the pairs; :func:`roc_curve`: the curve itself.

References
----------
E. B. Wilson, "Probable inference, the law of succession, and statistical inference", JASA 22, 1927.
F. Garwood, "Fiducial limits for the Poisson distribution", Biometrika 28, 1936.
J. A. Hanley and B. J. McNeil, "The meaning and use of the area under a receiver operating
characteristic (ROC) curve", Radiology 143, 1982 (the AUC as the Mann-Whitney statistic).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.stats import binomtest, chi2, mannwhitneyu
from scipy.stats import ecdf as _ecdf


def wilson(k: int, n: int, confidence: float = 0.95) -> tuple[float, float] | None:
    """Wilson score interval of a binomial proportion ``k / n`` (None when ``n == 0``: no
    trial, no interval).

    Examples
    --------
    >>> [round(x, 4) for x in wilson(8, 10)]
    [0.4902, 0.9433]
    >>> wilson(0, 20)[0], round(wilson(0, 20)[1], 4), wilson(20, 20)[1], wilson(0, 0)
    (0.0, 0.1611, 1.0, None)
    """
    if n <= 0:
        return None
    ci = binomtest(int(k), int(n)).proportion_ci(confidence_level=confidence, method="wilson")
    return (float(ci.low), float(ci.high))


def poisson_interval(k: int, confidence: float = 0.95) -> tuple[float, float]:
    """Exact (Garwood, chi-square based) interval of a Poisson mean given ``k`` events.

    Examples
    --------
    >>> [round(x, 4) for x in poisson_interval(0)]
    [0.0, 3.6889]
    >>> [round(x, 4) for x in poisson_interval(5)]
    [1.6235, 11.6683]
    """
    a = 1.0 - confidence
    lo = 0.0 if k == 0 else float(chi2.ppf(a / 2, 2 * k)) / 2
    hi = float(chi2.ppf(1 - a / 2, 2 * k + 2)) / 2
    return (lo, hi)


def poisson_rate(k: int, exposure: float, confidence: float = 0.95) -> tuple[float, float]:
    """The exact interval of a rate: ``k`` events in ``exposure`` (hours: per hour); (0, inf)
    without exposure.

    Examples
    --------
    >>> lo, hi = poisson_rate(0, 0.5)
    >>> lo, round(hi, 2)
    (0.0, 7.38)
    """
    if not exposure > 0:
        return (0.0, math.inf)
    lo, hi = poisson_interval(k, confidence)
    return (lo / exposure, hi / exposure)


def ecdf(values: Sequence[float]) -> tuple[list[float], list[float]]:
    """Empirical CDF: the distinct values and the share of values at or below each.

    Examples
    --------
    >>> ecdf([3.0, 1.0, 2.0, 2.0])
    ([1.0, 2.0, 3.0], [0.25, 0.75, 1.0])
    """
    if not len(values):
        return [], []
    cdf = _ecdf(np.asarray(values, dtype=float)).cdf
    return [float(x) for x in cdf.quantiles], [float(p) for p in cdf.probabilities]


def auc(neg: Sequence[float], pos: Sequence[float]) -> float | None:
    """P(score of a positive > score of a negative), ties counted half (Mann-Whitney).

    Examples
    --------
    >>> auc([0.1, 0.4], [0.5, 0.4])
    0.875
    """
    if not len(neg) or not len(pos):
        return None
    p, n = np.asarray(pos, dtype=float), np.asarray(neg, dtype=float)
    if np.ptp(np.concatenate((p, n))) == 0:  # every score equal: no ordering at all
        return 0.5
    u = mannwhitneyu(p, n, alternative="two-sided", method="asymptotic").statistic
    return float(u / (len(p) * len(n)))


def roc_curve(neg: Sequence[float], pos: Sequence[float]) -> tuple[list[float], list[float], list[float]]:
    """(multiplier, FPR, TPR) at every distinct score, from (0, 0) (multiplier at the largest
    score) down to multipliers just above 0; alarm at ``m`` means score > ``m``."""
    n = np.asarray(neg, float)
    p = np.asarray(pos, float)
    levels = sorted({*n.tolist(), *p.tolist()}, reverse=True)
    ms, fpr, tpr = [], [], []
    for s in levels:
        ms.append(s)
        fpr.append(float((n > s).mean()) if len(n) else 0.0)
        tpr.append(float((p > s).mean()) if len(p) else 0.0)
    ms.append(0.0)
    fpr.append(float((n > 0).mean()) if len(n) else 0.0)
    tpr.append(float((p > 0).mean()) if len(p) else 0.0)
    return ms, fpr, tpr


__all__ = ["auc", "ecdf", "poisson_interval", "poisson_rate", "roc_curve", "wilson"]
