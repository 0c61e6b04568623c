"""Observer-based residual generators: output injection into a generator's state equations.

A generator of a semi-explicit index-1 MSO integrates its dynamic equations open loop,
``x' = f(x, z)``, and evaluates its residual ``r = h(x, z)`` on the integrated states. Any model
error or sensor bias that reaches ``f`` then drifts, without bound where ``f`` has an integrator
(heading, course, position). The observer form feeds the residual back::

    x' = f(x, z) - K r,        r = h(x, z)

so the states track the measurements and the residual is the innovation (the observer residual
generator of Frisk, Krysander and Jung, IFAC 2017, doi:10.1016/j.ifacol.2017.08.504, whose K the
user supplies). Here K is designed: the steady-state Kalman gain of the generator linearised
about an operating point, ``K = P H' / R`` with ``P`` from the continuous algebraic Riccati
equation (:func:`scipy.linalg.solve_continuous_are`).

The trade-off is explicit. An injection strong enough to stop a drift also absorbs a fault: for
each fault of the generator, :func:`fault_retention` gives the fraction of its open-loop step
response that the observer keeps after 1 s and 5 s. :func:`design_observer` takes the strongest
Kalman injection that keeps a given fraction of every fault at a given time, and uses it only
where the open-loop generator drifts (a marginal or unstable linearised mode).

Semantics are those of :func:`observer_plan`: a plan transform, so the C kernel, the numpy
backend, the streaming step and the C export all evaluate the same steps. The gains are
parameters of the compiled kernel (:func:`gain_name`), so a new design never recompiles.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np
import sympy as sp

from ..errors import SolverError
from ..model.structural import StructuralModel
from .ir import Assign, FiniteOrZero, GeneratorPlan, Step, step_inputs, step_outputs
from .pyback import _MATH, _compile, _CompiledStep, _solve
from .solvers import FLAG_PREVIOUS

GAIN_PREFIX = "K__"
"""Reserved prefix of the gain parameters of observer generators."""
INNOVATION = "obs__r"
"""The plan variable holding the residual inside the observer's right-hand side."""


def gain_name(generator: str, state: str) -> str:
    """The kernel parameter holding the gain of ``state`` in generator ``generator``."""
    return f"{GAIN_PREFIX}{generator}__{state}"


def _injected(derivative: str) -> str:
    return f"obs__{derivative}"


def observer_plan(plan: GeneratorPlan) -> GeneratorPlan:
    """The observer form of a dynamic generator's plan: ``x' = f - K r``, gains as parameters.

    The steps the residual needs move from ``post`` into the right-hand side, the residual is
    evaluated there as :data:`INNOVATION`, and each derivative gets one injected step
    ``obs__dx = dx - K__<name>__<x> * FiniteOrZero(obs__r)``: an innovation that is not finite
    (a dropped-out measurement) injects nothing. With every gain zero the states are those of
    the open-loop plan, bit for bit (the residual is then computed at every stage for nothing).

    Raises
    ------
    SolverError
        For a plan without states, or whose residual does not depend on them (no output to inject).
    """
    if not plan.states:
        raise SolverError(f"generator {plan.name} has no dynamic states: an observer needs some")
    dependent = set(plan.states)
    for st in (*plan.rhs, *plan.post):
        if step_inputs(st) & dependent:
            dependent.update(step_outputs(st))
    if not {str(s) for s in plan.residual.free_symbols} & dependent:
        raise SolverError(
            f"generator {plan.name}: its residual does not depend on its states, nothing to inject"
        )
    needed = {str(s) for s in plan.residual.free_symbols}
    moved_rev: list[Step] = []
    for st in reversed(plan.post):
        if set(step_outputs(st)) & needed:
            moved_rev.append(st)
            needed.update(step_inputs(st))
    moved = list(reversed(moved_rev))
    post = tuple(st for st in plan.post if st not in moved)
    r = sp.Symbol(INNOVATION, real=True)
    steps: list[Step] = [*plan.rhs, *moved, Assign(INNOVATION, plan.residual, plan.generator.residual)]
    derivs = []
    for s, d in zip(plan.states, plan.derivatives, strict=True):
        k = sp.Symbol(gain_name(plan.name, s), real=True)
        steps.append(Assign(_injected(d), sp.Symbol(d, real=True) - k * FiniteOrZero(r), "observer"))
        derivs.append(_injected(d))
    gains = tuple(gain_name(plan.name, s) for s in plan.states)
    return replace(
        plan,
        rhs=tuple(steps),
        post=post,
        derivatives=tuple(derivs),
        parameters=tuple(sorted({*plan.parameters, *gains})),
    )


def state_probes(plan: GeneratorPlan) -> list[GeneratorPlan]:
    """One plan per state of ``plan`` whose "residual" is that state: a bank of them returns
    the generator's integrated state trajectories (the same integration, the same numbers)."""
    return [
        replace(plan, name=f"{plan.name}.{s}", post=(), residual=sp.Symbol(s, real=True)) for s in plan.states
    ]


# ---------------------------------------------------------------------------- linearisation
@dataclass(frozen=True)
class LinearGenerator:
    """A generator linearised about one operating point.

    ``x' = A x + E f``, ``r = H x + F f`` for small deviations of the states ``x`` and of the
    faults ``f`` (one per fault-able equation of the MSO, as a deviation of the variable that
    equation is solved for; of the residual itself for the residual equation).

    Attributes
    ----------
    name : str
    states : tuple of str
    A : ndarray (n, n)
    H : ndarray (n,)
    E : ndarray (n, m)
    F : ndarray (m,)
    faults : tuple of str
        The fault-able equations, the columns of ``E`` and ``F``.
    """

    name: str
    states: tuple[str, ...]
    A: np.ndarray
    H: np.ndarray
    E: np.ndarray
    F: np.ndarray
    faults: tuple[str, ...]

    @property
    def poles(self) -> np.ndarray:
        """Eigenvalues of the open-loop generator's linearisation."""
        return np.linalg.eigvals(self.A)


_SCALAR: dict[Step, _CompiledStep] = {}
"""Scalar-compiled steps by content: the generators of a bank share most of their steps."""


def _scalar_step(step: Step, guesses: Mapping[str, float]) -> _CompiledStep:
    hit = _SCALAR.get(step)
    if hit is None:
        if isinstance(step, Assign):
            args = sorted({str(a) for a in step.expr.free_symbols})
            fn = sp.lambdify([sp.Symbol(a, real=True) for a in args], step.expr, modules=_MATH, cse=True)
            hit = _CompiledStep(step, args, scal=fn, outputs=(step.var,))
        else:
            hit = _compile(step, guesses)
        if len(_SCALAR) > 50_000:
            _SCALAR.clear()
        _SCALAR[step] = hit
    return hit


class _PlanEvaluator:
    """Scalar evaluation of one plan at one sample, with an optional bump on one variable."""

    def __init__(self, plan: GeneratorPlan) -> None:
        self.plan = plan
        self.steps = [_scalar_step(s, plan.guesses) for s in (*plan.free, *plan.rhs, *plan.post)]
        syms = sorted({str(s) for s in plan.residual.free_symbols})
        self.res_args = syms
        self.res = sp.lambdify([sp.Symbol(a, real=True) for a in syms], plan.residual, modules=_MATH)

    def __call__(
        self,
        base: Mapping[str, float],
        x: Sequence[float] | np.ndarray,
        bump: tuple[str, float] | None = None,
    ) -> tuple[np.ndarray, float]:
        env = dict(base)
        env.update(zip(self.plan.states, (float(v) for v in x), strict=True))
        name, delta = bump if bump is not None else ("", 0.0)
        if name in env:
            env[name] += delta
        try:
            for cs in self.steps:
                if cs.scal is not None:
                    env[cs.outputs[0]] = float(cs.scal(*[env[a] for a in cs.args]))
                elif _solve(cs.fresh(), env) & FLAG_PREVIOUS:  # every evaluation starts from the same guess
                    raise SolverError(f"generator {self.plan.name}: {cs.outputs} cannot be solved here")
                if name in cs.outputs:
                    env[name] += delta
            r = float(self.res(*[env[a] for a in self.res_args]))
        except (ValueError, ZeroDivisionError, OverflowError) as exc:
            raise SolverError(
                f"generator {self.plan.name}: not defined at this operating point ({exc})"
            ) from None
        if name == INNOVATION:
            r += delta
        return np.array([env[d] for d in self.plan.derivatives], dtype=float), r


class Linearizer:
    """Linearise one open-loop plan at many operating points (its steps compiled once)."""

    def __init__(self, model: StructuralModel, plan: GeneratorPlan, *, rel_step: float = 1e-6) -> None:
        self.plan = plan
        self.rel_step = rel_step
        self._eval = _PlanEvaluator(plan)
        can_fail = {e.name for e in model.equations if e.faults}
        self.faults = tuple(e for e in plan.generator.mso if e in can_fail)

    def __call__(
        self,
        parameters: Mapping[str, float],
        sample: Mapping[str, float],
        state: Sequence[float] | None = None,
    ) -> LinearGenerator:
        """The linearisation at one sample (see :func:`linearize`)."""
        plan, ev, rel = self.plan, self._eval, self.rel_step
        missing = [p for p in plan.parameters if p not in parameters] + [
            i for i in plan.inputs if i not in sample
        ]
        if missing:
            raise SolverError(f"generator {plan.name}: no value for {missing}")
        base = {
            **{p: float(parameters[p]) for p in plan.parameters},
            **{i: float(sample[i]) for i in plan.inputs},
        }
        x0 = np.array(state if state is not None else [plan.initial[s] for s in plan.states], dtype=float)
        n = len(x0)
        A = np.zeros((n, n))
        H = np.zeros(n)
        for j in range(n):
            d = rel * max(1.0, abs(x0[j]))
            xp, xm = x0.copy(), x0.copy()
            xp[j] += d
            xm[j] -= d
            fp, rp = ev(base, xp)
            fm, rm = ev(base, xm)
            A[:, j] = (fp - fm) / (2 * d)
            H[j] = (rp - rm) / (2 * d)
        g = plan.generator
        matching = dict(g.matching or {})
        _, r0 = ev(base, x0)
        E = np.zeros((n, len(self.faults)))
        F = np.zeros(len(self.faults))
        for k, e in enumerate(self.faults):
            var = INNOVATION if e == g.residual else matching[e]
            d = rel * max(1.0, abs(base.get(var, r0 if var == INNOVATION else 1.0)))
            fp, rp = ev(base, x0, (var, d))
            fm, rm = ev(base, x0, (var, -d))
            E[:, k] = (fp - fm) / (2 * d)
            F[k] = (rp - rm) / (2 * d)
        if not all(np.all(np.isfinite(a)) for a in (A, H, E, F)):
            raise SolverError(
                f"generator {plan.name}: the linearisation is not finite at this operating point"
            )
        return LinearGenerator(plan.name, tuple(plan.states), A, H, E, F, self.faults)


def linearize(
    model: StructuralModel,
    plan: GeneratorPlan,
    parameters: Mapping[str, float],
    sample: Mapping[str, float],
    state: Sequence[float] | None = None,
    *,
    rel_step: float = 1e-6,
) -> LinearGenerator:
    """Linearise an open-loop generator plan at one sample (central differences).

    Parameters
    ----------
    model : StructuralModel
        The model of the plan (it says which equations can fail).
    plan : GeneratorPlan
        An open-loop plan (:func:`fdi.numeric.ir.build_plan`).
    parameters : mapping of str to float
        Values of the plan's parameters.
    sample : mapping of str to float
        Values of the plan's known signals at the operating point.
    state : sequence of float, optional
        The states there; default the plan's initial values.

    Raises
    ------
    SolverError
        For a missing parameter or signal, or a non-finite linearisation.
    """
    return Linearizer(model, plan, rel_step=rel_step)(parameters, sample, state)


# ---------------------------------------------------------------------------- design
def kalman_gain(A: np.ndarray, H: np.ndarray, Q: np.ndarray, R: float, *, check: bool = True) -> np.ndarray:
    """Steady-state Kalman gain of ``x' = A x + w``, ``r = H x + v`` (``E[w w'] = Q``,
    ``E[v v] = R``, spectral densities): ``K = P H' / R`` with ``A P + P A' - P H' H P / R + Q = 0``.

    Raises
    ------
    SolverError
        When ``(A, H)`` is not detectable (a mode with Re >= 0 that the residual does not see)
        or the Riccati equation has no stabilising solution.
    """
    from scipy.linalg import solve_continuous_are

    A = np.atleast_2d(np.asarray(A, dtype=float))
    Hm = np.asarray(H, dtype=float).reshape(1, -1)
    n = A.shape[0]
    for lam in np.linalg.eigvals(A) if check else ():
        if lam.real >= -1e-9 and np.linalg.matrix_rank(np.vstack([lam * np.eye(n) - A, Hm]), tol=1e-9) < n:
            raise SolverError(f"mode {lam:.4g} is not seen by the residual: (A, H) is not detectable")
    try:
        P = solve_continuous_are(A.T, Hm.T, np.asarray(Q, dtype=float), np.array([[float(R)]]))
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise SolverError(f"no stabilising Riccati solution ({exc})") from None
    return (P @ Hm.T).ravel() / float(R)


OBSERVABLE_TOL = 0.05
"""A direction the residual sees more weakly than this share of the strongest one, through
``H, HA, ..., HA^(n-1)``, is left alone by :func:`observable_kalman_gain` (a body-velocity
error across the measured direction, seen only through rotation rates of a few 0.01 rad/s)."""


def observable_subspace(A: np.ndarray, H: np.ndarray, tol: float = OBSERVABLE_TOL) -> np.ndarray:
    """An orthonormal basis (n, k) of the directions the residual sees (the row space of the
    observability matrix, singular values above ``tol`` of the largest)."""
    A = np.atleast_2d(np.asarray(A, dtype=float))
    rows = [np.asarray(H, dtype=float).reshape(1, -1)]
    for _ in range(A.shape[0] - 1):
        rows.append(rows[-1] @ A)
    _, sv, vt = np.linalg.svd(np.vstack(rows))
    if not len(sv) or sv[0] == 0.0:
        return np.zeros((A.shape[0], 0))
    return vt[sv > tol * sv[0]].T


def observable_kalman_gain(
    A: np.ndarray, H: np.ndarray, Q: np.ndarray, R: float, *, tol: float = OBSERVABLE_TOL
) -> np.ndarray:
    """The Kalman gain of the part of ``(A, H)`` the residual sees (:func:`observable_subspace`),
    zero across it: ``K = V K_o`` with ``K_o`` the Kalman gain of ``(V' A V, H V)``. Where a
    drifting mode is not seen, :func:`kalman_gain` has no stabilising solution; this one leaves
    that mode as it is (it cannot move the residual).

    Raises
    ------
    SolverError
        When the residual sees nothing, or the reduced Riccati equation has no stabilising
        solution.
    """
    A = np.atleast_2d(np.asarray(A, dtype=float))
    V = observable_subspace(A, H, tol)
    if V.shape[1] == 0:
        raise SolverError("the residual does not depend on the states: nothing to inject")
    Ko = kalman_gain(
        V.T @ A @ V, np.asarray(H, dtype=float) @ V, V.T @ np.asarray(Q, dtype=float) @ V, R, check=False
    )
    return V @ Ko


def gradient_gain(H: np.ndarray, rate: float) -> np.ndarray:
    """The output injection along the residual's gradient, ``K = rate H' / |H|^2``: the error
    component the residual sees decays at ``rate`` [1/s], the others are left alone. Where the
    linearised dynamics conserve the error norm (the skew-symmetric rotation coupling of body
    velocities, ``A = -A'``), ``d|e|^2/dt = -2 rate (H e)^2 / |H|^2 <= 0`` at every operating
    point: the injection never destabilises, whatever the flight's rates.

    Raises
    ------
    SolverError
        When the residual does not depend on the states (H = 0).
    """
    h = np.asarray(H, dtype=float).ravel()
    nn = float(h @ h)
    if nn == 0.0 or not math.isfinite(nn):
        raise SolverError("the residual does not depend on the states: nothing to inject")
    return float(rate) * h / nn


GROWTH = 1e-3
"""A closed-loop mode growing slower than this [1/s] (e^0.3 over a five-minute flight) is
marginal, not unstable: a weakly seen velocity error across the measured direction."""


def seen_stable(lin: LinearGenerator, K: np.ndarray, *, growth: float = GROWTH) -> bool:
    """Does the injection keep the residual from diverging? No closed-loop mode the residual
    sees (``|H v|`` above 1e-6 of ``|H| |v|``) grows faster than ``growth``, and after 60 s a
    unit error in a state equation moves the residual no more than it does open loop."""
    K = np.asarray(K, dtype=float)
    closed = lin.A - K.reshape(-1, 1) @ lin.H.reshape(1, -1)
    lam, vecs = np.linalg.eig(closed)
    h = lin.H.astype(complex)
    scale = float(np.linalg.norm(lin.H))
    for i, v in enumerate(lam):
        if v.real > growth and abs(h @ vecs[:, i]) > 1e-6 * scale * float(np.linalg.norm(vecs[:, i])):
            return False
    return drift_gain(lin, K) <= drift_gain(lin, None) * (1 + 1e-9)


MAX_RATE_DT = 0.5
"""The fastest closed-loop mode times the sample period: RK4 is stable on the negative real
axis up to 2.79; half of one keeps it accurate."""


def fast_enough(lin: LinearGenerator, K: np.ndarray, dt: float | None) -> bool:
    """Is every closed-loop mode slow enough for a fixed step ``dt`` (:data:`MAX_RATE_DT`)?"""
    if dt is None:
        return True
    closed = lin.A - np.asarray(K, dtype=float).reshape(-1, 1) @ lin.H.reshape(1, -1)
    return float(np.max(np.abs(np.linalg.eigvals(closed)))) * float(dt) <= MAX_RATE_DT


def observer_gain(
    lin: LinearGenerator,
    form: str,
    q: float,
    noise: float,
    *,
    scale2: np.ndarray | None = None,
    check: bool = False,
) -> np.ndarray:
    """The gain of a design ``form`` ("kalman" and "observable": process-noise weight ``q``,
    ``Q = q scale2``, default ``q I``; "gradient": rate ``q``). ``check`` tests the full
    Kalman design's detectability first (:func:`kalman_gain`)."""
    if form == "gradient":
        return gradient_gain(lin.H, q)
    Q = q * (scale2 if scale2 is not None else np.eye(len(lin.states)))
    if form == "observable":
        return observable_kalman_gain(lin.A, lin.H, Q, noise)
    return kalman_gain(lin.A, lin.H, Q, noise, check=check)


def _integral_expm(M: np.ndarray, t: float) -> np.ndarray:
    """``int_0^t expm(M s) ds`` (Van Loan's block exponential; M may be singular)."""
    from scipy.linalg import expm

    n = M.shape[0]
    big = np.zeros((2 * n, 2 * n))
    big[:n, :n] = M
    big[:n, n:] = np.eye(n)
    return expm(big * t)[:n, n:]


def step_response(lin: LinearGenerator, K: np.ndarray | None, t: float) -> np.ndarray:
    """The residual at time ``t`` after a unit step of each fault at 0 (zero initial error),
    open loop (``K`` None) or with the observer gain ``K``: one value per fault."""
    if K is None:
        M, B = lin.A, lin.E
    else:
        k = np.asarray(K, dtype=float).reshape(-1, 1)
        M = lin.A - k @ lin.H.reshape(1, -1)
        B = lin.E - k @ lin.F.reshape(1, -1)
    return lin.F + lin.H @ _integral_expm(M, t) @ B


def fault_retention(
    lin: LinearGenerator, K: np.ndarray, times: Sequence[float] = (1.0, 5.0)
) -> dict[str, tuple[float, ...]]:
    """Per fault, the fraction of its open-loop step response the observer keeps at ``times``.

    A fault whose open-loop response is zero at a time (it does not reach the residual
    there) gets NaN at that time.
    """
    out: dict[str, list[float]] = {f: [] for f in lin.faults}
    for t in times:
        ol = step_response(lin, None, t)
        ob = step_response(lin, K, t)
        scale = max(1e-300, float(np.max(np.abs(ol))) if ol.size else 0.0)
        for f, a, b in zip(lin.faults, ol, ob, strict=True):
            out[f].append(float(b / a) if abs(a) > 1e-9 * scale else math.nan)
    return {f: tuple(v) for f, v in out.items()}


def drift_gain(lin: LinearGenerator, K: np.ndarray | None, t: float = 60.0) -> float:
    """The largest residual, after ``t`` s, that a unit constant error in one state equation
    gives (a model error or an integrated sensor bias): the bound on the fault-free drift per
    unit of such an error. Open loop it grows with ``t`` where the generator integrates."""
    n = len(lin.states)
    if K is None:
        M = lin.A
    else:
        M = lin.A - np.asarray(K, dtype=float).reshape(-1, 1) @ lin.H.reshape(1, -1)
    return float(np.max(np.abs(lin.H @ _integral_expm(M, t) @ np.eye(n))))


@dataclass(frozen=True)
class ObserverDesign:
    """The observer (or the reason for open loop) of one residual.

    Attributes
    ----------
    name : str
    states : tuple of str
    gain : tuple of float
        K, one per state; all zero when the residual stays open loop.
    use : bool
        True when the observer is used.
    reason : str
        Why (a drift that the observer bounds, or why it stays open loop).
    q : float
        Process-noise weight of the Kalman design, or the rate of the gradient injection
        (0 for open loop).
    form : {"kalman", "observable", "gradient"}
    open_poles, closed_poles : tuple of complex
    retention : mapping of str to (float, float)
        Per fault, the fraction of the open-loop step response kept at ``times``.
    times : tuple of float
    drift_open, drift_closed : float
        :func:`drift_gain` after 60 s, open loop and with the gain.
    """

    name: str
    states: tuple[str, ...]
    gain: tuple[float, ...]
    use: bool
    reason: str
    q: float = 0.0
    form: str = "kalman"  #: "kalman", "observable" or "gradient"
    open_poles: tuple[complex, ...] = ()
    closed_poles: tuple[complex, ...] = ()
    retention: Mapping[str, tuple[float, ...]] = field(default_factory=dict)
    times: tuple[float, ...] = (1.0, 5.0)
    drift_open: float = math.nan
    drift_closed: float = math.nan

    def gains(self) -> dict[str, float]:
        """The kernel parameters (:func:`gain_name`) of this design."""
        return {gain_name(self.name, s): float(k) for s, k in zip(self.states, self.gain, strict=True)}

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready summary."""
        return {
            "name": self.name,
            "use": self.use,
            "reason": self.reason,
            "gain": dict(zip(self.states, self.gain, strict=True)),
            "q": self.q,
            "form": self.form,
            "open_poles": [[p.real, p.imag] for p in self.open_poles],
            "closed_poles": [[p.real, p.imag] for p in self.closed_poles],
            "retention": {f: list(v) for f, v in self.retention.items()},
            "times": list(self.times),
            "drift_open": self.drift_open,
            "drift_closed": self.drift_closed,
        }


def design_observer(
    lin: LinearGenerator,
    *,
    noise: float,
    keep: float = 0.5,
    at: float = 5.0,
    scale: Sequence[float] | None = None,
    times: Sequence[float] = (1.0, 5.0),
    slow: float | None = None,
    form: Literal["kalman", "observable", "gradient"] = "kalman",
    dt: float | None = None,
) -> ObserverDesign:
    """The strongest Kalman injection that keeps ``keep`` of every fault's response at ``at`` s.

    Parameters
    ----------
    lin : LinearGenerator
    noise : float
        Spectral density R of the residual's noise (variance times sample period).
    keep : float
        Least fraction of every fault's open-loop step response kept ``at`` s after its onset.
    at : float
    scale : sequence of float, optional
        Per-state scale of the process noise, ``Q = q diag(scale^2)``; default 1.
    times : sequence of float
        Where :attr:`ObserverDesign.retention` is reported.
    form : {"kalman", "observable", "gradient"}
        The steady-state Kalman gain (:func:`kalman_gain`, ``Q = q diag(scale^2)``), the same
        on the directions the residual sees (:func:`observable_kalman_gain`), or the gradient
        injection (:func:`gradient_gain`, rate ``q``), with ``q`` the largest that keeps ``keep``.
    dt : float, optional
        The sample period the generator is integrated at: no closed-loop mode may be faster
        than ``MAX_RATE_DT / dt`` (fixed-step RK4 would go unstable or ring).
    slow : float, optional
        A mode with real part above ``-slow`` [1/s] drifts (its time constant is longer than
        ``1 / slow``); default ``1 / (4 at)``, a time constant four times the detection horizon.

    Returns
    -------
    ObserverDesign
        ``use`` is False when every open-loop mode is asymptotically stable (the generator
        forgets its initial state and does not drift), when the residual does not see an
        unstable or marginal mode, or when no injection keeps ``keep``.
    """
    n = len(lin.states)
    zero = tuple(0.0 for _ in range(n))
    poles = tuple(complex(p) for p in lin.poles)
    d_open = drift_gain(lin, None)
    base: dict[str, Any] = dict(
        name=lin.name, states=lin.states, open_poles=poles, times=tuple(times), drift_open=d_open
    )
    if noise <= 0 or not math.isfinite(noise):
        raise SolverError(f"generator {lin.name}: the residual's noise density must be positive, got {noise}")
    rate = 1.0 / (4.0 * at) if slow is None else float(slow)
    drifting = [p for p in poles if p.real > -rate]
    if not drifting:
        return ObserverDesign(
            gain=zero,
            use=False,
            reason=f"open loop is stable (every time constant below {1 / rate:.3g} s)",
            **base,
        )
    s2 = np.diag(np.asarray(scale if scale is not None else np.ones(n), dtype=float) ** 2)

    def attempt(q: float) -> tuple[np.ndarray, float] | None:
        try:
            K = observer_gain(lin, form, q, noise, scale2=s2)
        except SolverError:
            return None
        if not seen_stable(lin, K) or not fast_enough(lin, K, dt):
            return None
        ret = fault_retention(lin, K, (at,))
        vals = [v[0] for v in ret.values() if math.isfinite(v[0])]
        return K, (min(vals) if vals else 1.0)

    try:
        observer_gain(lin, form, 1.0 if form == "gradient" else 1e-12, noise, scale2=s2, check=True)
    except SolverError as exc:
        return ObserverDesign(gain=zero, use=False, reason=f"open loop: {exc}", **base)
    lo, hi = (-14.0, 8.0) if form == "kalman" else (-6.0, 4.0)  # log10 q
    best = attempt(10.0**lo)
    if best is None or best[1] < keep:
        return ObserverDesign(
            gain=zero,
            use=False,
            reason=f"open loop: even the weakest {form} injection keeps less than {keep:g} at {at:g} s",
            **base,
        )
    top = attempt(10.0**hi)
    if top is not None and top[1] >= keep:
        lo, best = hi, top
    else:
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            got = attempt(10.0**mid)
            if got is not None and got[1] >= keep:
                lo, best = mid, got
            else:
                hi = mid
            if hi - lo < 1e-3:
                break
    K = best[0]
    closed = lin.A - K.reshape(-1, 1) @ lin.H.reshape(1, -1)
    return ObserverDesign(
        gain=tuple(float(k) for k in K),
        use=True,
        reason=(
            f"open loop drifts (pole {max(drifting, key=lambda p: p.real):.3g}); {form} observer keeps "
            f">= {keep:g} at {at:g} s"
        ),
        q=10.0**lo,
        form=form,
        closed_poles=tuple(complex(p) for p in np.linalg.eigvals(closed)),
        retention=fault_retention(lin, K, times),
        drift_closed=drift_gain(lin, K),
        **base,
    )
