"""Parameter identification of a residual bank from fault-free data.

The residuals of a consistent model are noise. With parameters off, each residual carries an
offset that moves with the operating point, which no threshold can separate from a fault.
:func:`identify` estimates the parameters by prediction-error identification, regularised by
the parameters' prior (their nominal values and uncertainty):

    minimise   sum_i sum_k (r_ik(p) - c_is)^2 / (sigma_i^2 tau_i)  +  sum_j ((p_j - p0_j) / s_j)^2

over the parameters ``p`` (``p0``: prior values, ``s``: prior standard deviations). ``r_ik``
is residual ``i`` at sample ``k`` of the fit segments after ``skip`` seconds, ``c_is`` its
median on segment ``s`` (a free offset per segment, as the tare removes sensor turn-on biases),
``sigma_i`` its robust spread at the prior and ``tau_i`` its integrated autocorrelation time in
samples, so that the data count with their effective number of independent samples and the
posterior spread of an estimate is honest. The minimisation is Levenberg-Marquardt on the
Jacobian computed by finite differences over the compiled bank (its kernel takes its parameters
at run time), restricted to the generators that contain each parameter.

A parameter is *informed* when its posterior standard deviation is below ``informed`` times
its prior one. Parameters the data do not inform keep their prior value and are flagged; the
others are re-estimated with the uninformed ones held, so nothing is fitted to noise.
The residual spread before and after is reported on held-out segments.

References
----------
L. Ljung, *System Identification: Theory for the User*, 2nd ed., Prentice Hall, 1999
(prediction-error methods, parameter covariance from the Jacobian).
A. D. Sokal, "Monte Carlo methods in statistical mechanics", 1997 (integrated autocorrelation
time and effective sample size).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from .errors import AnalysisError, did_you_mean

#: A stretch of data: its time [s] and the bank's known signals on it.
Segment = tuple[np.ndarray, Mapping[str, np.ndarray]]


@dataclass(frozen=True)
class ParameterEstimate:
    """One parameter: prior, estimate, posterior standard deviation, and whether data inform it."""

    name: str
    prior: float
    prior_std: float
    estimate: float
    std: float
    informed: bool

    @property
    def shift(self) -> float:
        """Estimate minus prior, in prior standard deviations."""
        return (self.estimate - self.prior) / self.prior_std if self.prior_std > 0 else 0.0


@dataclass(frozen=True)
class Identification:
    """What :func:`identify` found (see the module docstring)."""

    estimates: dict[str, ParameterEstimate]
    parameters: dict[str, float]  #: every bank parameter, the informed ones at their estimates
    spread_before: dict[str, float]  #: residual -> RMS on the held-out segments, prior parameters
    spread_after: dict[str, float]  #: ... with the identified parameters
    cost_before: float
    cost_after: float
    iterations: int
    evaluations: int
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def informed(self) -> tuple[str, ...]:
        return tuple(n for n, e in self.estimates.items() if e.informed)

    @property
    def uninformed(self) -> tuple[str, ...]:
        return tuple(n for n, e in self.estimates.items() if not e.informed)

    def spread_ratio(self) -> dict[str, float]:
        """Residual -> held-out RMS after over before (below 1: identification helped)."""
        return {
            n: (self.spread_after[n] / b if b > 0 else 1.0)
            for n, b in self.spread_before.items()
            if n in self.spread_after
        }

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "parameters": {
                n: {
                    "prior": e.prior,
                    "prior_std": e.prior_std,
                    "estimate": e.estimate,
                    "std": e.std,
                    "informed": e.informed,
                }
                for n, e in self.estimates.items()
            },
            "spread_before": self.spread_before,
            "spread_after": self.spread_after,
            "cost_before": self.cost_before,
            "cost_after": self.cost_after,
            "iterations": self.iterations,
            "evaluations": self.evaluations,
            "notes": list(self.notes),
        }


def _robust_std(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    if len(x) < 2:
        return math.nan
    mad = float(np.median(np.abs(x - np.median(x))))
    return 1.4826 * mad if mad > 0 else float(np.std(x))


def autocorrelation_time(x: np.ndarray, *, window: float = 5.0) -> float:
    """Integrated autocorrelation time of ``x`` in samples (at least 1), with Sokal's
    self-consistent window ``M >= window * tau``.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> round(autocorrelation_time(rng.standard_normal(20000)), 1)
    1.0
    >>> e = rng.standard_normal(200000); ar = np.empty_like(e); ar[0] = 0.0
    >>> for k in range(1, len(e)): ar[k] = 0.8 * ar[k - 1] + e[k]
    >>> 8.0 < autocorrelation_time(ar) < 10.0  # (1 + 0.8) / (1 - 0.8) = 9
    True
    """
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n < 8:
        return 1.0
    x = x - x.mean()
    var = float(x @ x) / n
    if var <= 0:
        return 1.0
    f = np.fft.rfft(x, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n] / (var * n)
    tau = 1.0
    for m in range(1, n):
        tau += 2.0 * float(acf[m])
        if m >= window * tau:
            break
    return max(1.0, tau)


def _segment_rms(res: Mapping[str, list[np.ndarray]], names: Sequence[str]) -> list[dict[str, float]]:
    """Per segment: residual -> RMS of its finite samples."""
    count = max((len(res[n]) for n in names), default=0)
    out: list[dict[str, float]] = [{} for _ in range(count)]
    for n in names:
        for si, x in enumerate(res[n]):
            x = x[np.isfinite(x)]
            out[si][n] = float(np.sqrt(np.mean(x**2))) if len(x) else math.nan
    return out


def _misfit_notes(rms: list[dict[str, float]], kind: str, outlier: float) -> list[str]:
    """Segments a residual fits far worse on than on the others: with the parameters right,
    the fault-free segments' residuals are alike, so one that stands out ``outlier`` times
    above the median of the other segments likely holds a fault (or a sensor the model lacks)."""
    notes: list[str] = []
    if len(rms) < 2:
        return notes
    for si, seg in enumerate(rms):
        worst, ratio = None, 0.0
        for n, v in seg.items():
            others = [r[n] for j, r in enumerate(rms) if j != si and math.isfinite(r.get(n, math.nan))]
            ref = float(np.median(others)) if others else math.nan
            if math.isfinite(v) and ref > 0 and v / ref > ratio:
                worst, ratio = n, v / ref
        if worst is not None and ratio > outlier:
            notes.append(
                f"{kind} segment {si}: residual {worst} is {ratio:.1f} times its RMS on the other "
                f"segments after the fit; does this segment hold a fault?"
            )
    return notes


def _wrap(x: np.ndarray) -> np.ndarray:
    return np.angle(np.exp(1j * x))


class _Problem:
    """The stacked, weighted residual vector of one identification."""

    def __init__(
        self,
        bank: Any,
        segments: Sequence[Segment],
        skip: float,
        wrap: frozenset[str],
        remove_offset: bool,
        decimate: int,
    ) -> None:
        self.bank = bank
        self.segments = list(segments)
        self.skip = skip
        self.wrap = wrap
        self.remove_offset = remove_offset
        self.decimate = max(1, int(decimate))
        self.evaluations = 0
        self.names: list[str] = []
        self.scale: dict[str, float] = {}
        self.rescaled_factors: dict[str, float] = {}

    def residuals(
        self,
        parameters: Mapping[str, float],
        biases: Mapping[tuple[int, str], float] | None = None,
        *,
        only: int | None = None,
        base: dict[str, list[np.ndarray]] | None = None,
    ) -> dict[str, list[np.ndarray]]:
        """Residual -> its offset-free samples after ``skip`` on every segment, with the
        segments' signals shifted by ``biases`` ((segment, signal) -> bias). With ``only``,
        just that segment is evaluated and spliced into ``base``."""
        bank = self.bank.with_parameters(parameters)
        biases = biases or {}
        out: dict[str, list[np.ndarray]] = {n: [] for n in bank.names}
        for si, (t, signals) in enumerate(self.segments):
            if only is not None and si != only:
                assert base is not None
                for n in bank.names:
                    out[n].append(base[n][si])
                continue
            shifted = {k: v for (seg, k), v in biases.items() if seg == si and v != 0.0}
            if shifted:
                signals = {**signals, **{k: np.asarray(signals[k]) + v for k, v in shifted.items()}}
            res = bank.run(t, signals)
            keep = np.asarray(t) >= self.skip
            for n in bank.names:
                x = np.asarray(res.residuals[n], dtype=float)
                if n in self.wrap:
                    x = _wrap(x)
                x = x[keep]
                if self.remove_offset:
                    finite = x[np.isfinite(x)]
                    if len(finite):
                        c = float(np.median(finite))
                        x = _wrap(x - c) if n in self.wrap else x - c
                out[n].append(x)
        self.evaluations += 1
        return out

    def calibrate_weights(self, at_prior: dict[str, list[np.ndarray]]) -> None:
        """Scale and effective-sample weight of each usable residual, from the prior fit."""
        for n, parts in at_prior.items():
            # a segment on which the residual is nowhere finite (a signal it reads is not
            # logged there) does not count; its entries stay zero in the cost
            parts = [p for p in parts if np.isfinite(p).any()]
            x = np.concatenate(parts) if parts else np.zeros(0)
            if len(x) == 0 or np.isfinite(x).mean() < 0.99:
                continue
            s = _robust_std(x)
            if not (math.isfinite(s) and s > 0):
                continue
            tau = float(np.median([autocorrelation_time(p) for p in parts if len(p) > 8] or [1.0]))
            self.names.append(n)
            # each decimated sample stands for `decimate` samples; tau of them make one independent one
            self.scale[n] = math.sqrt(min(1.0, self.decimate / tau)) / s

    def rescaled(self, at_estimate: dict[str, list[np.ndarray]]) -> np.ndarray:
        """Per entry of :meth:`vector`: the factor that turns the prior weights into weights
        measured at the estimate (the noise that is left once the parameters fit)."""
        old = dict(self.scale)
        new = _Problem(self.bank, [], self.skip, self.wrap, self.remove_offset, self.decimate)
        new.calibrate_weights({n: at_estimate[n] for n in self.names})
        self.rescaled_factors = {n: new.scale.get(n, old[n]) / old[n] for n in self.names}
        out = []
        for n in self.names:
            f = self.rescaled_factors[n]
            for x in at_estimate[n]:
                out.append(np.full(len(x[:: self.decimate]), f))
        return np.concatenate(out) if out else np.zeros(0)

    def vector(self, res: dict[str, list[np.ndarray]]) -> np.ndarray:
        out = []
        for n in self.names:
            for x in res[n]:
                v = x[:: self.decimate] * self.scale[n]
                out.append(np.where(np.isfinite(v), v, 0.0))
        return np.concatenate(out) if out else np.zeros(0)


def identify(
    bank: Any,
    fit: Sequence[Segment],
    *,
    prior_std: Mapping[str, float],
    held_out: Sequence[Segment] = (),
    skip: float = 0.0,
    wrap: Sequence[str] = (),
    remove_offset: bool = True,
    decimate: int = 10,
    iterations: int = 6,
    informed: float = 0.5,
    max_shift: float = 3.0,
    residuals: Sequence[str] | None = None,
    segment_biases: Mapping[str, float] | None = None,
    step: float = 1e-3,
    outlier: float = 3.0,
    solver: Literal["lm", "scipy"] = "lm",
    progress: Callable[[str], None] | None = None,
) -> Identification:
    """Identify the parameters of a residual bank on fault-free segments (module docstring).

    Parameters
    ----------
    bank
        A :class:`~fdi.numeric.ResidualBank`; its parameter values are the prior ``p0``.
    fit
        Segments ``(time, signals)`` to fit on.
    prior_std
        Parameter -> prior standard deviation (same unit as the parameter). Only these are
        identified; a zero or missing standard deviation holds a parameter at its value.
    held_out
        Segments to report the residual spread on (not fitted).
    skip
        Samples before this time [s] of each segment are left out (initial transients).
    wrap
        Residuals that are differences of angles (wrapped to (-pi, pi]).
    remove_offset
        Remove each residual's median on each segment (a free offset per segment).
    decimate
        Use every ``decimate``-th sample in the fit (the bank still runs at full rate).
    iterations
        Levenberg-Marquardt iterations per stage (two stages: all, then the informed ones).
    informed
        A parameter is informed when its posterior std is below this share of its prior std.
    max_shift
        An estimate more than this many prior standard deviations from its prior says the
        model cannot fit the data with plausible values (a mismatch the parameters should not
        absorb): such parameters keep their prior and are flagged, and the rest is refitted.
    residuals
        The residuals to fit (default: all). Leave out residuals that drift without bound
        (open-loop integrators): their drift would drive the parameters.
    segment_biases
        Signal -> prior std of a constant bias that each segment has of its own (a sensor's
        turn-on bias changes from flight to flight): estimated per segment as nuisance
        parameters, so the model parameters do not absorb them.
    step
        Finite-difference step, in prior standard deviations.
    outlier
        A segment on which some residual's RMS after the fit exceeds this many times its
        median over the other segments (of the same kind, fit or held out) is named in the
        notes: fault-free segments fit alike, a fault in one does not.
    solver
        ``lm``: the Levenberg-Marquardt below, which reuses its finite-difference Jacobian
        while the steps improve (a Jacobian costs one bank run per parameter);
        ``scipy``: :func:`scipy.optimize.least_squares` (trust region reflective) with the
        same Jacobian, recomputed at every iteration. Measured on the prop_blade unit, two
        50 s flights, in one run (``tests/benchmarks/bench_identify.py``, 2 cores): ``lm``
        235 bank runs, ``scipy`` 1571 (6.7 times, 4.3 times the wall time) for a cost within
        13 %, so the hand-written one stays the default.

    Raises
    ------
    AnalysisError
        No segment, a prior for a parameter the bank does not have, or no usable residual.
    """
    if not fit:
        raise AnalysisError("identification needs at least one fit segment")
    if solver not in ("lm", "scipy"):
        raise AnalysisError(f"unknown solver '{solver}'{did_you_mean(str(solver), ['lm', 'scipy'])}")
    params0 = dict(bank.parameters)
    for p in prior_std:
        if p not in params0:
            raise AnalysisError(f"no parameter '{p}' in the bank{did_you_mean(p, params0)}")
    used = set(bank.used_parameters) if hasattr(bank, "used_parameters") else set(params0)
    names = [p for p in params0 if prior_std.get(p, 0.0) > 0 and p in used]
    prob = _Problem(bank, fit, skip, frozenset(wrap), remove_offset, decimate)
    at_prior = prob.residuals(params0)
    if residuals is not None:
        unknown = [n for n in residuals if n not in at_prior]
        if unknown:
            raise AnalysisError(f"no residual '{unknown[0]}' in the bank{did_you_mean(unknown[0], at_prior)}")
        at_prior = {n: at_prior[n] for n in residuals}
    prob.calibrate_weights(at_prior)
    if not prob.names:
        raise AnalysisError("no residual is finite and varies on the fit segments: nothing to identify")
    nm = len(names)  # model parameters come first in z, then the segments' biases
    nuisance = [
        (si, sig, float(std))
        for si in range(len(fit))
        for sig, std in (segment_biases or {}).items()
        if std > 0 and sig in fit[si][1]
    ]
    sd = np.array([float(prior_std[p]) for p in names] + [std for *_, std in nuisance])
    p0 = np.array([params0[p] for p in names] + [0.0] * len(nuisance))
    notes: list[str] = []

    def params_at(z: np.ndarray, active: np.ndarray) -> dict[str, float]:
        vals = dict(params0)
        for j, name in enumerate(names):
            if active[j]:
                vals[name] = float(p0[j] + sd[j] * z[j])
        return vals

    def biases_at(z: np.ndarray) -> dict[tuple[int, str], float]:
        return {(si, sig): float(sd[nm + k] * z[nm + k]) for k, (si, sig, _) in enumerate(nuisance)}

    def evaluate(z: np.ndarray, active: np.ndarray) -> dict[str, list[np.ndarray]]:
        return prob.residuals(params_at(z, active), biases_at(z))

    def objective(z: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, float]:
        e = prob.vector(evaluate(z, active))
        zz = z[active]
        return e, float(e @ e + zz @ zz)

    def jacobian(z: np.ndarray, e: np.ndarray, active: np.ndarray) -> np.ndarray:
        J = np.zeros((len(e), len(z)))
        base = evaluate(z, active)
        for j in np.flatnonzero(active):
            zj = z.copy()
            zj[j] += step
            if j < nm:
                res = evaluate(zj, active)
            else:  # a segment's bias moves that segment only
                res = prob.residuals(
                    params_at(zj, active), biases_at(zj), only=nuisance[j - nm][0], base=base
                )
            J[:, j] = (prob.vector(res) - e) / step
        return J

    def solve_scipy(
        z: np.ndarray, J: np.ndarray, active: np.ndarray, stage: str
    ) -> tuple[np.ndarray, np.ndarray, int]:
        """:func:`scipy.optimize.least_squares` on the active parameters (``solver="scipy"``)."""
        from scipy.optimize import least_squares

        idx = np.flatnonzero(active)

        def full(za: np.ndarray) -> np.ndarray:
            zz = z.copy()
            zz[idx] = za
            return zz

        def fun(za: np.ndarray) -> np.ndarray:
            e, _ = objective(full(za), active)
            return np.concatenate((e, za))

        def jac(za: np.ndarray) -> np.ndarray:
            zz = full(za)
            e, _ = objective(zz, active)
            return np.vstack((jacobian(zz, e, active)[:, idx], np.eye(len(idx))))

        out = least_squares(fun, z[idx], jac=jac, method="trf", max_nfev=max(2, iterations))
        zz = full(out.x)
        e, cost = objective(zz, active)
        if progress:
            progress(f"identification ({stage}): scipy least_squares, {out.nfev} steps, cost {cost:.6g}")
        return zz, jacobian(zz, e, everything), int(out.nfev)

    def solve(
        z: np.ndarray, J: np.ndarray, active: np.ndarray, stage: str
    ) -> tuple[np.ndarray, np.ndarray, int]:
        """Levenberg-Marquardt on the active parameters, accepted on the true cost. The
        Jacobian is reused while steps keep improving (parameters off by a few per cent make
        the residuals nearly linear in them) and recomputed when they stall."""
        if solver == "scipy":
            return solve_scipy(z, J, active, stage)
        e, cost = objective(z, active)
        lam = 1e-3
        its = 0
        fresh = True
        while its < iterations:
            its += 1
            Ja = J[:, active]
            A = Ja.T @ Ja + np.eye(int(active.sum()))
            g = Ja.T @ e + z[active]
            improved = False
            dz = np.zeros(int(active.sum()))
            for _ in range(10):
                dz = np.linalg.solve(A + lam * np.diag(np.diag(A)), -g)
                trial = z.copy()
                trial[active] += dz
                e_new, cost_new = objective(trial, active)
                if cost_new < cost:
                    gain = cost - cost_new
                    z, e, cost, improved = trial, e_new, cost_new, True
                    lam = max(lam / 3.0, 1e-7)
                    break
                lam *= 4.0
            if progress:
                progress(f"identification ({stage}): iteration {its}, cost {cost:.6g}")
            if improved and (float(np.abs(dz).max()) < 1e-4 or gain < 1e-9 * cost):
                break
            if not improved:
                if fresh:
                    break  # no descent even on a fresh Jacobian: a minimum
                J = jacobian(z, e, everything)
                fresh, lam = True, 1e-3
            else:
                fresh = False
        return z, J, its

    everything = np.ones(len(sd), dtype=bool)
    z0 = np.zeros(len(sd))
    e0, cost0 = objective(z0, everything)
    if progress:
        progress(
            f"identification: Jacobian over {len(names)} parameters ({prob.evaluations} evaluations so far)"
        )
    J = jacobian(z0, e0, everything)
    post = np.linalg.inv(J.T @ J + np.eye(len(sd)))
    ratio = np.sqrt(np.clip(np.diag(post), 0.0, None))
    active = ratio < informed
    active[nm:] = True  # the segments' biases are nuisance: always estimated
    z, J, its1 = solve(z0, J, active, "informed parameters") if active.any() else (z0, J, 0)
    its2 = 0
    held: list[str] = []

    def hold_implausible(z: np.ndarray, J: np.ndarray, active: np.ndarray, stage: str) -> tuple:
        for _ in range(len(names)):
            shifted = active & (np.abs(z) > max_shift)
            shifted[nm:] = False
            if not shifted.any():
                break
            held.extend(names[j] for j in np.flatnonzero(shifted))
            active = active & ~shifted
            z = np.where(active, z, 0.0)
            if active.any():
                z, J, _ = solve(z, J, active, stage)
        return z, J, active

    z, J, active = hold_implausible(z, J, active, "plausible parameters")
    if active.any():
        # re-weight with the noise measured at the estimate (at the prior the weights saw the
        # model mismatch, which makes the data look weaker than they are) and refine
        factor = prob.rescaled(prob.residuals(params_at(z, active)))
        prob.scale = {n: prob.scale[n] * f for n, f in prob.rescaled_factors.items()}
        J = J * factor[:, None]
        z, J, its2 = solve(z, J, active, "informed parameters, re-weighted")
        z, J, active = hold_implausible(z, J, active, "plausible parameters, re-weighted")
    if held:
        notes.append(
            f"held at their prior (the fit moved them more than {max_shift:g} prior std: a model "
            f"mismatch they should not absorb): {', '.join(held)}"
        )
    Ja = J[:, active]
    post_a = np.linalg.inv(Ja.T @ Ja + np.eye(int(active.sum()))) if active.any() else np.zeros((0, 0))
    _, cost1 = objective(z, active)
    _, cost0 = objective(z0, active)  # both under the final weights
    estimates: dict[str, ParameterEstimate] = {}
    ai = 0
    for j, name in enumerate(names):
        if active[j]:
            std = float(sd[j] * math.sqrt(max(post_a[ai, ai], 0.0)))
            ai += 1
            estimates[name] = ParameterEstimate(
                name, float(p0[j]), float(sd[j]), float(p0[j] + sd[j] * z[j]), std, True
            )
        else:
            estimates[name] = ParameterEstimate(
                name, float(p0[j]), float(sd[j]), float(p0[j]), float(sd[j]), False
            )
    final = params_at(z, active)
    if not active[:nm].any():
        notes.append("no parameter is informed by the fit data: every parameter keeps its prior")
    fit_rms = _segment_rms(prob.residuals(final, biases_at(z)), prob.names)
    notes.extend(_misfit_notes(fit_rms, "fit", outlier))
    spread_before: dict[str, float] = {}
    spread_after: dict[str, float] = {}
    if held_out:
        check = _Problem(bank, held_out, skip, frozenset(wrap), remove_offset, 1)
        for store, vals in ((spread_before, params0), (spread_after, final)):
            for n, parts in check.residuals(vals).items():
                x = np.concatenate(parts) if parts else np.zeros(0)
                x = x[np.isfinite(x)]
                store[n] = float(np.sqrt(np.mean(x**2))) if len(x) else math.nan
        notes.extend(_misfit_notes(_segment_rms(check.residuals(final), prob.names), "held-out", outlier))
    return Identification(
        estimates=estimates,
        parameters=final,
        spread_before=spread_before,
        spread_after=spread_after,
        cost_before=cost0,
        cost_after=cost1,
        iterations=its1 + its2,
        evaluations=prob.evaluations,
        notes=tuple(notes),
    )
