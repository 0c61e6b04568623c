"""Initial states of the dynamic residual generators, fitted to the start of a log.

A generator in integral causality integrates its states from initial values. The defaults are
the middle of each variable's declared envelope (an airspeed of 20 m/s for an aircraft flying
at 15): an open-loop integrator keeps that error for the whole flight, and a rotation or a
kinematic chain turns it into a residual that moves with every manoeuvre (a body-velocity
error rotates into the position residuals in a turn). The generators integrate the same
physical states (each its own copy), so :func:`fit_initial_states` estimates one initial value
per state for the whole bank, from every residual at once over a window at the start of the
log, assumed fault-free (one residual alone cannot tell a velocity's components apart; the
bank can):

    min over x0   sum_i N_i / 2 log sum_k (r_ik(x0) - c_i)^2 + 1/2 sum_s ((x0_s - x0_s^prior) / sigma_s)^2

the negative log-likelihood with each residual's noise variance unknown (profiled out), so a
residual that blows up away from its own optimum does not outweigh the others; ``c_i`` is each
residual's unknown constant offset (projected out: an offset is not an initial-state error),
``sigma_s`` a prior spread of each state (a quarter of its declared range): a direction the
window does not show stays at its prior. Gauss-Newton (reweighted by each residual's current
spread) with a halving line search, the Jacobian by finite differences of the bank itself (one
run per state).
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping
from dataclasses import dataclass

import numpy as np

from ..errors import SolverError
from .bank import ResidualBank


@dataclass(frozen=True)
class InitialStateFit:
    """The fitted initial states of a bank's dynamic generators.

    Attributes
    ----------
    initial : dict of str to float
        ``"<residual>.<state>"`` -> fitted initial value (for :meth:`ResidualBank.with_initial`).
    moved : dict of str to float
        The same keys: how far each state moved from its starting value, in prior spreads.
    rms_before, rms_after : dict of str to float
        Per residual, the rms about its mean over the window before and after the fit.
    window : float
        The fitted window [s] from the first sample.
    """

    initial: dict[str, float]
    moved: dict[str, float]
    rms_before: dict[str, float]
    rms_after: dict[str, float]
    window: float

    def bank(self, bank: ResidualBank) -> ResidualBank:
        """``bank`` starting from the fitted states."""
        return bank.with_initial(self.initial)


def _spread(bank: ResidualBank, state: str) -> float:
    sym = bank.model.symbolic
    assert sym is not None
    lo, hi = sym.variables[state].range
    return 0.25 * (hi - lo) if math.isfinite(lo) and math.isfinite(hi) and hi > lo else 1.0


def _centred(x: np.ndarray, angle: bool) -> np.ndarray:
    """An angle residual about its circular mean, wrapped (no 2 pi jumps); others as they are."""
    if not angle:
        return x
    ok = np.isfinite(x)
    c = np.angle(np.mean(np.exp(1j * x[ok]))) if ok.any() else 0.0
    return np.angle(np.exp(1j * (x - c)))


def _rms(x: np.ndarray, angle: bool = False) -> float:
    """Spread about the mean (the circular mean for an angle)."""
    x = _centred(x, angle)
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean((x - x.mean()) ** 2))) if len(x) else math.nan


def fit_initial_states(
    bank: ResidualBank,
    time: np.ndarray,
    signals: Mapping[str, np.ndarray],
    *,
    until: float,
    angles: Collection[str] = (),
    spread: Mapping[str, float] | None = None,
    iterations: int = 8,
) -> InitialStateFit:
    """Fit the initial states of ``bank``'s dynamic generators to ``[t_0, until)`` of a log.

    Parameters
    ----------
    bank
        The residual bank (its current initial states are the prior).
    time, signals
        The log.
    until
        End of the window [s] (absolute time, as ``time``).
    angles
        Residuals that are angles (their differences are wrapped to (-pi, pi]).
    spread
        Prior spread of a state (by state name); default a quarter of its declared range.
    iterations
        Most Gauss-Newton iterations (it stops once a step is under 1e-6 prior spreads).

    Raises
    ------
    SolverError
        A window of fewer than 10 samples.
    """
    t = np.asarray(time, dtype=float)
    keep = t < until
    if int(keep.sum()) < 10:
        raise SolverError(f"an initial-state fit needs at least 10 samples before {until:g} s")
    tw = t[keep]
    sw = {k: np.asarray(v)[keep] for k, v in signals.items()}
    window = float(until - t[0])
    order = bank.state_order
    if not order:
        return InitialStateFit({}, {}, {}, {}, window)
    names = list(dict.fromkeys(n for n, _ in order))
    states = list(dict.fromkeys(s for _, s in order))
    start = bank.initial_states
    prior = {s: next(start[f"{n}.{st}"] for n, st in order if st == s) for s in states}
    sig = {s: (spread or {}).get(s, _spread(bank, s)) for s in states}
    wrap = set(angles)

    def run(values: Mapping[str, float]) -> dict[str, np.ndarray]:
        res = bank.with_initial(values).run(tw, sw, only=names).residuals
        return {n: _centred(np.asarray(res[n], dtype=float), n in wrap) for n in names}

    x = dict(prior)
    base = run(x)
    before = {n: _rms(base[n]) for n in names}
    # the floor of a residual's spread (no log of zero): a billionth of its size at the prior
    floor = {
        n: 1e-9 * max(1.0, float(np.nanmax(np.abs(base[n]))) if np.isfinite(base[n]).any() else 1.0)
        for n in names
    }
    used = [n for n in names if np.isfinite(base[n]).sum() >= 10]

    def rss(r: np.ndarray, n: str) -> float:
        k = int(np.isfinite(r).sum())
        return max(_rms(r) ** 2 * k, k * floor[n] ** 2)

    def objective(res: Mapping[str, np.ndarray], values: Mapping[str, float]) -> float:
        # each residual's noise variance unknown and profiled out: sum of N_i / 2 log(rss_i),
        # so no residual that blows up far from its own optimum outweighs the others
        data = sum(0.5 * np.isfinite(res[n]).sum() * math.log(rss(res[n], n)) for n in used)
        return float(data + 0.5 * sum(((values[s] - prior[s]) / sig[s]) ** 2 for s in states))

    f0 = objective(base, x)
    for _ in range(iterations):
        rows: list[dict[str, np.ndarray]] = []
        for s in states:
            h = 1e-3 * sig[s]
            moved = run({**x, s: x[s] + h})
            rows.append({n: _wrapped(moved[n] - base[n], n in wrap) / h for n in used})
        A_blocks, e_blocks = [], []
        for n in used:
            ok = np.isfinite(base[n]) & np.all([np.isfinite(r[n]) for r in rows], axis=0)
            if ok.sum() < 10:
                continue
            J = np.column_stack([r[n][ok] for r in rows])
            e = base[n][ok]
            scale = math.sqrt(ok.sum() / rss(base[n], n))  # Gauss-Newton on the log-likelihood
            A_blocks.append((J - J.mean(axis=0)) * scale)  # the offset c_i projected out
            e_blocks.append((e - e.mean()) * scale)
        if not A_blocks:
            break
        A = np.vstack(A_blocks)
        e = np.concatenate(e_blocks)
        w2 = np.array([1.0 / sig[s] ** 2 for s in states])
        d = np.array([x[s] - prior[s] for s in states])
        try:
            delta = np.linalg.solve(A.T @ A + np.diag(w2), -(A.T @ e) - w2 * d)
        except np.linalg.LinAlgError:
            break
        if not np.all(np.isfinite(delta)):
            break
        taken = 0.0
        for alpha in (1.0, 0.5, 0.25, 0.125):
            trial = {s: x[s] + alpha * float(v) for s, v in zip(states, delta, strict=True)}
            out = run(trial)
            f1 = objective(out, trial)
            if math.isfinite(f1) and f1 < f0:
                x, base, f0, taken = trial, out, f1, alpha
                break
        # converged: no step lowers the objective, or the step is a millionth of a prior spread
        if (
            not taken
            or max(abs(taken * float(v)) / sig[s] for s, v in zip(states, delta, strict=True)) < 1e-6
        ):
            break
    after = {n: _rms(base[n]) for n in names}
    initial = {f"{n}.{st}": x[st] for n, st in order}
    moved_by = {k: (initial[k] - start[k]) / sig[k.split(".", 1)[1]] for k in initial}
    return InitialStateFit(initial, moved_by, before, after, window)


def _wrapped(d: np.ndarray, angle: bool) -> np.ndarray:
    return np.angle(np.exp(1j * d)) if angle else d
