"""From a classified residual generator to an evaluation plan (the numeric IR).

Every matched equation is solved symbolically for its matched variable
(:func:`fdi.model.solve.isolate`; var_s guarantees a unique solution on the declared domain).
Where the solver cannot invert an equation the user declared solvable, a scalar Newton step is
planned instead; algebraic loops become a Newton solve with the symbolic Jacobian.

Steps are then split by their dependence on the dynamic states x_d:

* ``free``: independent of the states, evaluated vectorised over the whole log;
* ``rhs``: state-dependent steps needed for the derivatives (the integrator's right-hand side);
* ``post``: the other state-dependent steps; with the residual they are evaluated after the
  state trajectory is known.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import sympy as sp

from ..errors import SolverError
from ..model.solve import isolate
from ..model.structural import StructuralModel
from ..model.symbolic import Role
from ..resgen.generator import GeneratorBlock, ResidualGenerator


class FiniteOrZero(sp.Function):
    """``x`` where it is finite, else 0 (an observer's innovation that is not finite, a
    dropped-out measurement, injects nothing: the states carry on open loop)."""

    nargs = 1

    @classmethod
    def eval(cls, x: sp.Expr) -> sp.Expr | None:
        if x.is_Number:
            return x if x.is_finite else sp.Integer(0)
        return None


@dataclass(frozen=True)
class Assign:
    """``var = expr``."""

    var: str
    expr: sp.Expr
    equation: str


@dataclass(frozen=True)
class ScalarSolve:
    """Solve ``f(var) = 0`` for one variable by Newton (guarded, warm-started)."""

    var: str
    f: sp.Expr
    df: sp.Expr
    equation: str


@dataclass(frozen=True)
class LoopSolve:
    """Solve ``F(vars) = 0`` for an algebraic loop by Newton with the symbolic Jacobian."""

    vars: tuple[str, ...]
    f: tuple[sp.Expr, ...]
    jac: tuple[tuple[sp.Expr, ...], ...]
    equations: tuple[str, ...]


Step = Assign | ScalarSolve | LoopSolve


def step_outputs(step: Step) -> tuple[str, ...]:
    """Variables a step computes."""
    return step.vars if isinstance(step, LoopSolve) else (step.var,)


def step_inputs(step: Step) -> set[str]:
    """Symbols a step reads (its outputs excluded)."""
    if isinstance(step, Assign):
        names = {str(s) for s in step.expr.free_symbols}
    elif isinstance(step, ScalarSolve):
        names = {str(s) for s in step.f.free_symbols}
    else:
        names = {str(s) for e in step.f for s in e.free_symbols}
    return names - set(step_outputs(step))


@dataclass(frozen=True)
class GeneratorPlan:
    """Everything needed to evaluate one residual generator numerically.

    Attributes
    ----------
    name : str
    generator : ResidualGenerator
    inputs : tuple of str
        Known signals read (measured and input variables).
    parameters : tuple of str
        Parameters read.
    states : tuple of str
        Dynamic variables x_d, integrated.
    derivatives : tuple of str
        ``derivatives[k]`` is d/dt ``states[k]``.
    free, rhs, post : tuple of Step
    residual : sympy.Expr
    initial : dict of str to float
        Default initial state values (mid-range of the declared envelope).
    guesses : dict of str to float
        Initial guesses for Newton-solved variables.
    """

    name: str
    generator: ResidualGenerator
    inputs: tuple[str, ...]
    parameters: tuple[str, ...]
    states: tuple[str, ...]
    derivatives: tuple[str, ...]
    free: tuple[Step, ...]
    rhs: tuple[Step, ...]
    post: tuple[Step, ...]
    residual: sp.Expr
    initial: dict[str, float] = field(default_factory=dict)
    guesses: dict[str, float] = field(default_factory=dict)


def _symbol_map(model: StructuralModel) -> dict[str, sp.Symbol]:
    sym = model.symbolic
    assert sym is not None
    out: dict[str, sp.Symbol] = {}
    for pe in sym.equations.values():
        for s in pe.residual.free_symbols:
            out[str(s)] = s
    return out


_ISOLATE_CACHE: dict[tuple[int, str, str], object] = {}


def _isolate_cached(sym: object, expr: sp.Expr, eq: str, var: str):
    """isolate() memoised per (model, equation, variable): banks share most equations."""
    key = (id(sym), eq, var)
    hit = _ISOLATE_CACHE.get(key)
    if hit is None or hit[0] is not sym:  # type: ignore[index]
        hit = (sym, isolate(expr, var, sym.domain))  # type: ignore[attr-defined]
        _ISOLATE_CACHE[key] = hit
    return hit[1]  # type: ignore[index]


def _steps_for(model: StructuralModel, block: GeneratorBlock, symbols: Mapping[str, sp.Symbol]) -> list[Step]:
    sym = model.symbolic
    assert sym is not None
    if block.kind == "scalar":
        (eq,), (var,) = block.equations, block.variables
        expr = sym.residual(eq)
        iso = _isolate_cached(sym, expr, eq, var)
        if iso.solution is not None:
            return [Assign(var, iso.solution, eq)]
        x = symbols[var]
        return [ScalarSolve(var, expr, sp.diff(expr, x), eq)]
    if block.kind == "algebraic-loop":
        f = tuple(sym.residual(e) for e in block.equations)
        xs = [symbols[v] for v in block.variables]
        jac = tuple(tuple(sp.diff(fi, x) for x in xs) for fi in f)
        return [LoopSolve(tuple(block.variables), f, jac, tuple(block.equations))]
    steps: list[Step] = []
    for inner in block.inner:
        steps.extend(_steps_for(model, inner, symbols))
    return steps


def build_plan(
    model: StructuralModel, generator: ResidualGenerator, *, name: str | None = None
) -> GeneratorPlan:
    """Compile a classified generator into a :class:`GeneratorPlan`.

    Raises
    ------
    SolverError
        For a model without symbolic equations, a generator without a valid matching, or a
        DAE that is not semi-explicit (repair the model with ``testbed lint --fix``).
    """
    sym = model.symbolic
    if sym is None:
        raise SolverError(
            f"model '{model.name}' has no symbolic equations (a neutral JSON model cannot be evaluated)"
        )
    if not generator.valid:
        raise SolverError(f"generator {generator.name}: no valid matching ({generator.reason})")
    if generator.klass == "dae-not-semi-explicit":
        raise SolverError(
            f"generator {generator.name} is a DAE that is not semi-explicit (paper eq. 12b); "
            "repair the model for Propositions 1 and 2 (testbed lint --fix)"
        )
    symbols = _symbol_map(model)
    steps: list[Step] = []
    for block in generator.blocks:
        steps.extend(_steps_for(model, block, symbols))
    states = tuple(generator.dynamic)
    derivs = tuple(model.derivatives[s] for s in states)
    computed: set[str] = set()
    for st in steps:
        computed.update(step_outputs(st))
    missing = [d for d in derivs if d not in computed]
    if missing:
        raise SolverError(f"generator {generator.name}: derivatives {missing} are not computed by any block")
    # state dependence
    dependent: set[str] = set(states)
    dep_steps: list[Step] = []
    free: list[Step] = []
    for st in steps:
        if step_inputs(st) & dependent:
            dependent.update(step_outputs(st))
            dep_steps.append(st)
        else:
            free.append(st)
    needed: set[str] = set(derivs)
    rhs_rev: list[Step] = []
    for st in reversed(dep_steps):
        if set(step_outputs(st)) & needed:
            rhs_rev.append(st)
            needed.update(step_inputs(st))
    rhs = list(reversed(rhs_rev))
    post = [st for st in dep_steps if st not in rhs]
    residual = sym.residual(generator.residual)
    known_roles = {n: v.role for n, v in sym.variables.items()}
    used: set[str] = {str(s) for s in residual.free_symbols}
    for st in steps:
        used |= step_inputs(st)
    inputs = tuple(sorted(n for n in used if known_roles.get(n) in (Role.MEASURED, Role.INPUT)))
    params = tuple(sorted(n for n in used if known_roles.get(n) is Role.PARAMETER))
    unresolved = sorted(
        n for n in used if n not in inputs and n not in params and n not in computed and n not in states
    )
    if unresolved:
        raise SolverError(
            f"generator {generator.name}: variables {unresolved} are neither known nor computed"
        )
    initial = {s: sym.variables[s].nominal for s in states}
    guesses = {}
    for st in steps:
        if not isinstance(st, Assign):
            for v in step_outputs(st):
                guesses[v] = sym.variables[v].nominal if v in sym.variables else 0.0
    return GeneratorPlan(
        name=name or generator.name,
        generator=generator,
        inputs=inputs,
        parameters=params,
        states=states,
        derivatives=derivs,
        free=tuple(free),
        rhs=tuple(rhs),
        post=tuple(post),
        residual=residual,
        initial=initial,
        guesses=guesses,
    )
