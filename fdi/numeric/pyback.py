"""The reference (pure Python / numpy) evaluator of a bank program.

State-free steps are evaluated vectorised over the log (numpy); Newton-solved steps run per
sample with a warm start; each generator's states are integrated sample by sample with
explicit Euler, classical RK4, or the implicit trapezoidal rule or backward Euler, the known signals being
interpolated inside a step (RK4 stages at ``t + h/2`` use a causal cubic midpoint of the
samples). Batch and streaming execute the same arithmetic in the same order.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import partial
from typing import Any, Literal

import numpy as np
import sympy as sp

from .ir import Assign, LoopSolve, ScalarSolve, Step
from .program import BankProgram, GeneratorProgram
from .solvers import COND_MAX, FLAG_NONFINITE, FLAG_PREVIOUS, FLAG_STEP, newton_solve

Integrator = Literal["euler", "rk4", "trapezoidal", "backward-euler"]
INTEGRATORS: tuple[str, ...] = ("rk4", "euler", "trapezoidal", "backward-euler")
IMPLICIT_THETA = {"trapezoidal": 0.5, "backward-euler": 1.0}
"""theta of the implicit rules x1 = x + h ((1 - theta) f(x) + theta f(x1))."""

IMPLICIT_MAX_ITER = 10
"""Newton iterations of one implicit step."""
IMPLICIT_TOL = 1e-10
"""An implicit step has converged when every update is below IMPLICIT_TOL * (1 + |x|)."""
IMPLICIT_FD = 1e-7
"""Relative forward-difference step of the implicit-step Jacobian."""

_MATH = [
    {
        "atan2": math.atan2,
        "sign": lambda x: math.copysign(1.0, x) if x else 0.0,
        "FiniteOrZero": lambda x: x if math.isfinite(x) else 0.0,
    },
    "math",
]
_NUMPY = [{"FiniteOrZero": lambda x: np.where(np.isfinite(x), x, 0.0)}, "numpy"]


def midpoints(u: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Input values at the midpoints of consecutive samples, causally.

    The midpoint of [t_k, t_k+1] uses samples k-2 .. k+1 (cubic Lagrange weights 1/16, -5/16,
    15/16, 5/16) on a uniform grid, so RK4 keeps fourth order with sampled inputs; the first
    two intervals, and non-uniform grids, use the linear midpoint. Only samples up to k+1 are
    used, so the streaming evaluator gets the same numbers.
    """
    lin = 0.5 * (u[:-1] + u[1:])
    n = len(u)
    if n < 4:
        return lin
    h = np.diff(t)
    if not np.all(np.abs(h - h[0]) <= 1e-9 * abs(h[0])):
        return lin
    out = lin.copy()
    out[2:] = (u[:-3] - 5.0 * u[1:-2] + 15.0 * u[2:-1] + 5.0 * u[3:]) / 16.0
    return out


def _args(exprs: Sequence[sp.Expr]) -> list[str]:
    return sorted({str(s) for e in exprs for s in e.free_symbols})


@dataclass
class _CompiledStep:
    step: Step
    args: list[str]
    vec: Callable[..., Any] | None = None
    scal: Callable[..., Any] | None = None
    jac: Callable[..., Any] | None = None
    fun: Callable[..., Any] | None = None
    outputs: tuple[str, ...] = ()
    unknowns: tuple[str, ...] = ()
    guess: list[float] = field(default_factory=list)
    guess0: tuple[float, ...] = ()

    def fresh(self) -> _CompiledStep:
        """A copy with the warm start reset to the initial guess."""
        import copy

        c = copy.copy(self)
        c.guess = list(self.guess0)
        return c


def _compile(step: Step, guesses: Mapping[str, float]) -> _CompiledStep:
    if isinstance(step, Assign):
        args = _args([step.expr])
        syms = [sp.Symbol(a, real=True) for a in args]
        return _CompiledStep(
            step,
            args,
            vec=sp.lambdify(syms, step.expr, modules=_NUMPY, cse=True),
            scal=sp.lambdify(syms, step.expr, modules=_MATH, cse=True),
            outputs=(step.var,),
        )
    unknowns: tuple[str, ...]
    if isinstance(step, ScalarSolve):
        unknowns = (step.var,)
        f_exprs, jac_exprs = [step.f], [[step.df]]
    else:
        assert isinstance(step, LoopSolve)
        unknowns = step.vars
        f_exprs, jac_exprs = list(step.f), [list(r) for r in step.jac]
    all_exprs = [*f_exprs, *[e for r in jac_exprs for e in r]]
    args = [a for a in _args(all_exprs) if a not in unknowns]
    syms = [sp.Symbol(a, real=True) for a in [*unknowns, *args]]
    return _CompiledStep(
        step,
        args,
        fun=sp.lambdify(syms, f_exprs, modules=_MATH, cse=True),
        jac=sp.lambdify(syms, jac_exprs, modules=_MATH, cse=True),
        outputs=unknowns,
        unknowns=unknowns,
        guess=[float(guesses.get(u, 0.0)) for u in unknowns],
        guess0=tuple(float(guesses.get(u, 0.0)) for u in unknowns),
    )


def _solve(cs: _CompiledStep, env: Mapping[str, float]) -> int:
    """Per-sample Newton solve, warm-started from the previous sample; returns flags."""
    vals = [env[a] for a in cs.args]
    f, j = cs.fun, cs.jac
    assert f is not None and j is not None
    x, flags = newton_solve(
        lambda x: np.asarray(f(*x, *vals), dtype=float),
        lambda x: np.asarray(j(*x, *vals), dtype=float),
        np.asarray(cs.guess, dtype=float),
    )
    if not flags & FLAG_PREVIOUS:
        cs.guess = [float(v) for v in x]
    for name, v in zip(cs.unknowns, cs.guess, strict=True):
        env[name] = v  # type: ignore[index]
    return flags


class _Generator:
    def __init__(self, g: GeneratorProgram, guesses: Mapping[str, float]) -> None:
        self.g = g
        self.rhs = [_compile(s, {**guesses, **g.guesses}) for s in g.rhs]
        self.post = [_compile(s, {**guesses, **g.guesses}) for s in g.post]
        args = _args([g.residual])
        syms = [sp.Symbol(a, real=True) for a in args]
        self.res_args = args
        self.res_vec = sp.lambdify(syms, g.residual, modules=_NUMPY, cse=True)
        self.res_scal = sp.lambdify(syms, g.residual, modules=_MATH, cse=True)

    def fresh(self) -> _Generator:
        """A copy with independent, reset warm starts."""
        import copy

        c = copy.copy(self)
        c.rhs = [cs.fresh() for cs in self.rhs]
        c.post = [cs.fresh() for cs in self.post]
        return c

    def rhs_eval(self, x: Sequence[float], env: dict[str, float]) -> tuple[list[float], int]:
        """Derivatives at state ``x``; fills ``env`` with the rhs variables."""
        flags = 0
        for name, v in zip(self.g.states, x, strict=True):
            env[name] = v
        with np.errstate(all="ignore"):
            for cs in self.rhs:
                if cs.scal is not None:
                    try:
                        env[cs.outputs[0]] = float(cs.scal(*[env[a] for a in cs.args]))
                    except (ValueError, ZeroDivisionError, OverflowError):
                        env[cs.outputs[0]] = math.nan
                        flags |= FLAG_NONFINITE
                else:
                    flags |= _solve(cs, env)
        return [env[d] for d in self.g.derivatives], flags


def _implicit_step(
    gen: _Generator, x: list[float], f0: list[float], h: float, env: Mapping[str, float], theta: float
) -> tuple[list[float], int]:
    """One implicit step ``x1 = x + h ((1 - theta) f(x) + theta f(x1))``.

    theta = 1/2 is the trapezoidal rule (A-stable, second order; a very stiff mode rings,
    decaying by (1 - h|l|/2) / (1 + h|l|/2) per step), theta = 1 backward Euler (L-stable,
    first order: stiff modes are damped at once). Newton from ``x`` with a forward-difference
    Jacobian of the right-hand side; the flags are those of the unperturbed evaluations, plus
    FLAG_STEP when Newton does not converge (the state then keeps its previous value). The C
    backend runs the same iteration.
    """
    n = len(x)
    xn = list(x)
    flags = 0
    ok = False
    with np.errstate(all="ignore"):
        for _ in range(IMPLICIT_MAX_ITER):
            f, fl = gen.rhs_eval(xn, dict(env))
            flags |= fl
            g = np.array([xn[i] - x[i] - h * ((1.0 - theta) * f0[i] + theta * f[i]) for i in range(n)])
            if not np.all(np.isfinite(g)):
                break
            jac = np.eye(n)
            for j in range(n):
                d = IMPLICIT_FD * max(1.0, abs(xn[j]))
                xp = list(xn)
                xp[j] += d
                fp, _ = gen.rhs_eval(xp, dict(env))
                for i in range(n):
                    jac[i, j] -= theta * h * (fp[i] - f[i]) / d
            if not np.all(np.isfinite(jac)) or np.linalg.cond(jac) > COND_MAX:
                break
            try:
                step = np.linalg.solve(jac, -g)
            except np.linalg.LinAlgError:
                break
            cand = [xn[i] + float(step[i]) for i in range(n)]
            if not all(math.isfinite(c) for c in cand):
                break
            xn = cand
            if all(abs(float(step[i])) <= IMPLICIT_TOL * (1.0 + abs(xn[i])) for i in range(n)):
                ok = True
                break
    return (xn, flags) if ok else (list(x), flags | FLAG_STEP)


def _scalar_env(
    program: BankProgram,
    free: Sequence[_CompiledStep],
    sample: Mapping[str, float],
    params: Mapping[str, float],
) -> tuple[dict[str, float], dict[str, int]]:
    env: dict[str, float] = {**params, **{k: float(sample[k]) for k in program.inputs}}
    step_flags: dict[str, int] = {}
    for cs in free:
        if cs.scal is not None:
            try:
                env[cs.outputs[0]] = float(cs.scal(*[env[a] for a in cs.args]))
            except (ValueError, ZeroDivisionError, OverflowError):
                env[cs.outputs[0]] = math.nan
        else:
            fl = _solve(cs, env)
            for o in cs.outputs:
                step_flags[o] = fl
    return env, step_flags


class PythonBank:
    """Evaluate a :class:`BankProgram` with the reference Python backend."""

    def __init__(
        self, program: BankProgram, parameters: Mapping[str, float], integrator: Integrator = "rk4"
    ) -> None:
        self.program = program
        self.parameters = {k: float(parameters[k]) for k in program.parameters}
        self.integrator = integrator
        self.free = [_compile(s, program.guesses) for s in program.free]
        self.gens = [_Generator(g, program.guesses) for g in program.generators]
        self._free_flag_owner = self._flag_owners()

    def _flag_owners(self) -> list[list[str]]:
        owners = []
        for gen in self.gens:
            names = [o for cs in self.free if cs.scal is None for o in cs.outputs if o in gen.g.free_outputs]
            owners.append(names)
        return owners

    # ------------------------------------------------------------------ batch
    def _free_batch(
        self, arrays: Mapping[str, np.ndarray], n: int
    ) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
        env: dict[str, Any] = {**self.parameters, **arrays}
        flags: dict[str, np.ndarray] = {}
        for cs in self.free:
            if cs.vec is not None:
                with np.errstate(all="ignore"):
                    val = cs.vec(*[env[a] for a in cs.args])
                env[cs.outputs[0]] = np.broadcast_to(np.asarray(val, dtype=float), (n,)).copy()
            else:
                outs = {o: np.empty(n) for o in cs.outputs}
                fl = np.zeros(n, dtype=np.uint8)
                for k in range(n):
                    row = {a: float(env[a][k]) if isinstance(env[a], np.ndarray) else env[a] for a in cs.args}
                    fl[k] = _solve(cs, row)
                    for o in cs.outputs:
                        outs[o][k] = row[o]
                env.update(outs)
                for o in cs.outputs:
                    flags[o] = fl
        return env, flags

    def run(self, time: np.ndarray, signals: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """Residuals (G, N) and flags (G, N) for a whole log."""
        t = np.asarray(time, dtype=float)
        n = len(t)
        self.free = [cs.fresh() for cs in self.free]
        self.gens = [g.fresh() for g in self.gens]
        arrays = {k: np.asarray(signals[k], dtype=float) for k in self.program.inputs}
        env, free_flags = self._free_batch(arrays, n)
        need_mid = self.integrator == "rk4" and any(g.g.states for g in self.gens) and n > 1
        env_mid: dict[str, Any] = {}
        if need_mid:
            mid = {k: midpoints(v, t) for k, v in arrays.items()}
            env_mid, _ = self._free_batch(mid, n - 1)
        res = np.empty((len(self.gens), n))
        flags = np.zeros((len(self.gens), n), dtype=np.uint8)
        for gi, gen in enumerate(self.gens):
            g = gen.g
            for o in self._free_flag_owner[gi]:
                flags[gi] |= free_flags[o]
            genv = dict(env)
            if g.states:
                rec = self._integrate(gen, t, env, env_mid, flags[gi])
                genv.update(rec)
            with np.errstate(all="ignore"):
                for cs in gen.post:
                    if cs.vec is not None:
                        genv[cs.outputs[0]] = np.broadcast_to(
                            np.asarray(cs.vec(*[genv[a] for a in cs.args]), dtype=float), (n,)
                        ).copy()
                    else:
                        outs = {o: np.empty(n) for o in cs.outputs}
                        for k in range(n):
                            row = {
                                a: float(genv[a][k]) if isinstance(genv[a], np.ndarray) else genv[a]
                                for a in cs.args
                            }
                            flags[gi, k] |= _solve(cs, row)
                            for o in cs.outputs:
                                outs[o][k] = row[o]
                        genv.update(outs)
                r = np.broadcast_to(
                    np.asarray(gen.res_vec(*[genv[a] for a in gen.res_args]), dtype=float), (n,)
                )
            res[gi] = r
            flags[gi] |= np.where(np.isfinite(r), 0, FLAG_NONFINITE).astype(np.uint8)
        return res, flags

    def _integrate(
        self,
        gen: _Generator,
        t: np.ndarray,
        env: Mapping[str, Any],
        env_mid: Mapping[str, Any],
        flags: np.ndarray,
    ) -> dict[str, np.ndarray]:
        g = gen.g
        n = len(t)
        ext = sorted(
            {a for cs in gen.rhs for a in cs.args if a in env} | {d for d in g.derivatives if d in env}
        )
        rec_names = [o for cs in gen.rhs for o in cs.outputs]
        rec = {name: np.empty(n) for name in (*g.states, *rec_names)}

        def row_at(source: Mapping[str, Any], k: int) -> dict[str, float]:
            return {
                a: float(source[a][k]) if isinstance(source[a], np.ndarray) else float(source[a]) for a in ext
            }

        x = list(g.initial)
        for k in range(n):
            envk = row_at(env, k)
            dx, fl = gen.rhs_eval(x, envk)
            flags[k] |= fl
            for s, v in zip(g.states, x, strict=True):
                rec[s][k] = v
            for o in rec_names:
                rec[o][k] = envk[o]
            if k == n - 1:
                break
            h = float(t[k + 1] - t[k])
            x, fl = self._advance(gen, x, dx, h, partial(row_at, env_mid, k), partial(row_at, env, k + 1))
            flags[k + 1] |= fl
        return rec

    def _advance(
        self,
        gen: _Generator,
        x: list[float],
        k1: list[float],
        h: float,
        mid: Callable[[], dict[str, float]],
        nxt: Callable[[], dict[str, float]],
    ) -> tuple[list[float], int]:
        if self.integrator == "euler":
            return [xi + h * d for xi, d in zip(x, k1, strict=True)], 0
        if self.integrator in IMPLICIT_THETA:
            return _implicit_step(gen, x, k1, h, nxt(), IMPLICIT_THETA[self.integrator])
        em = mid()
        k2, f2 = gen.rhs_eval([xi + 0.5 * h * d for xi, d in zip(x, k1, strict=True)], dict(em))
        k3, f3 = gen.rhs_eval([xi + 0.5 * h * d for xi, d in zip(x, k2, strict=True)], dict(em))
        k4, f4 = gen.rhs_eval([xi + h * d for xi, d in zip(x, k3, strict=True)], nxt())
        xn = [
            xi + h / 6.0 * (a + 2.0 * b + 2.0 * c + d)
            for xi, a, b, c, d in zip(x, k1, k2, k3, k4, strict=True)
        ]
        return xn, f2 | f3 | f4

    # ------------------------------------------------------------------ streaming
    def run_switched(
        self, time: np.ndarray, signals: Mapping[str, np.ndarray], k: int, later: Mapping[str, float]
    ) -> tuple[np.ndarray, np.ndarray]:
        """As :meth:`run`, with the parameters ``later`` from sample ``k`` on (states carried
        over); sample by sample through :meth:`stream`."""
        t = np.asarray(time, dtype=float)
        n = len(t)
        arrays = {name: np.asarray(signals[name], dtype=float) for name in self.program.inputs}
        res = np.empty((len(self.gens), n))
        flags = np.zeros((len(self.gens), n), dtype=np.uint8)
        nominal = self.parameters
        stream = self.stream()
        try:
            for i in range(n):
                if i == k:
                    self.parameters = {**nominal, **{p: float(later[p]) for p in nominal if p in later}}
                res[:, i], flags[:, i] = stream.step(float(t[i]), {a: float(v[i]) for a, v in arrays.items()})
        finally:
            self.parameters = nominal
        return res, flags

    def stream(self) -> PythonStream:
        """A per-sample evaluator with the same numbers as :meth:`run`."""
        return PythonStream(self)


class PythonStream:
    """One sample at a time, as an on-board computer would run the bank."""

    def __init__(self, bank: PythonBank) -> None:
        self.bank = bank
        self.free = [cs.fresh() for cs in bank.free]  # independent warm starts per stream
        self.gens = [g.fresh() for g in bank.gens]
        self._x = [list(g.g.initial) for g in bank.gens]
        self._dx: list[list[float]] = [[] for _ in bank.gens]
        self._prev: dict[str, float] | None = None
        self._prev_env: dict[str, float] | None = None
        self._t: float | None = None
        self._hist: list[tuple[float, dict[str, float]]] = []

    def step(self, t: float, sample: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
        """Residuals and flags of every generator at time ``t``."""
        b = self.bank
        env, step_flags = _scalar_env(b.program, self.free, sample, b.parameters)
        out = np.empty(len(self.gens))
        flags = np.zeros(len(self.gens), dtype=np.uint8)
        now = {k: float(sample[k]) for k in b.program.inputs}
        if self._prev is not None and b.integrator == "rk4" and any(g.g.states for g in self.gens):
            self._hist.append((float(t), now))
            self._hist = self._hist[-4:]
            ts = np.array([h[0] for h in self._hist])
            mid_sample = {
                k: float(midpoints(np.array([h[1][k] for h in self._hist]), ts)[-1]) for k in b.program.inputs
            }
            env_mid, _ = _scalar_env(b.program, self.free, mid_sample, b.parameters)
        else:
            env_mid = {}
            self._hist = [(float(t), now)]
        for gi, gen in enumerate(self.gens):
            g = gen.g
            for o in b._free_flag_owner[gi]:
                flags[gi] |= step_flags.get(o, 0)
            genv = dict(env)
            if g.states:
                if self._prev is not None:
                    assert self._t is not None and self._prev_env is not None
                    h = float(t - self._t)
                    x, fl = b._advance(
                        gen, self._x[gi], self._dx[gi], h, partial(dict, env_mid), partial(dict, env)
                    )
                    self._x[gi] = x
                    flags[gi] |= fl
                dx, fl = gen.rhs_eval(self._x[gi], genv)
                self._dx[gi] = dx
                flags[gi] |= fl
            with np.errstate(all="ignore"):
                for cs in gen.post:
                    if cs.scal is not None:
                        try:
                            genv[cs.outputs[0]] = float(cs.scal(*[genv[a] for a in cs.args]))
                        except (ValueError, ZeroDivisionError, OverflowError):
                            genv[cs.outputs[0]] = math.nan
                    else:
                        flags[gi] |= _solve(cs, genv)
                try:
                    r = float(gen.res_scal(*[genv[a] for a in gen.res_args]))
                except (ValueError, ZeroDivisionError, OverflowError):
                    r = math.nan
            out[gi] = r
            if not math.isfinite(r):
                flags[gi] |= FLAG_NONFINITE
        self._prev = {k: float(sample[k]) for k in b.program.inputs}
        self._prev_env = env
        self._t = float(t)
        return out, flags
