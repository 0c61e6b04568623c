"""The symbolic side of a model: sympy equations, variable roles and domains, parameter values."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import Enum
from functools import cached_property

import sympy as sp

from .expressions import ParsedEquation
from .solve import Isolation


class Role(str, Enum):
    """What a variable is."""

    UNKNOWN = "unknown"
    DERIVATIVE = "derivative"
    MEASURED = "measured"
    INPUT = "input"
    PARAMETER = "parameter"

    @property
    def known(self) -> bool:
        """Measurements, inputs and parameters are known."""
        return self in (Role.MEASURED, Role.INPUT, Role.PARAMETER)


@dataclass(frozen=True)
class Variable:
    """A declared variable.

    Attributes
    ----------
    name : str
    role : Role
    unit : str
    range : (float, float)
        Operating envelope; used for var_s decisions, sympy branch choice and as default
        initial value (mid-range) of dynamic states.
    description : str
    derivative_of : str or None
        For a derivative variable, the variable it differentiates.
    """

    name: str
    role: Role
    unit: str = ""
    range: tuple[float, float] = (-float("inf"), float("inf"))
    description: str = ""
    derivative_of: str | None = None

    @property
    def nominal(self) -> float:
        """Mid-range value (0 for an unbounded range)."""
        lo, hi = self.range
        if lo == -float("inf") or hi == float("inf"):
            return 0.0 if lo == -float("inf") and hi == float("inf") else (lo if hi == float("inf") else hi)
        return 0.5 * (lo + hi)


@dataclass(frozen=True)
class SymbolicData:
    """Symbolic information attached to a :class:`~fdi.model.structural.StructuralModel`.

    Attributes
    ----------
    variables : mapping of str to Variable
    equations : mapping of str to ParsedEquation
        The algebraic and dynamic equations as written (differentiation equations excluded).
    parameters : mapping of str to float
        Nominal values of the parameter variables.
    solvability : mapping of str to mapping of str to Isolation
        For every equation without a user ``solvable`` list, the derived decision per unknown.
    declared_solvable : mapping of str to tuple of str
        The user's explicit ``solvable`` lists.
    source : str
        The model file.
    dependent_sets : tuple of tuple of str
        Declared sets of algebraically dependent equations (see the native format).
    """

    variables: Mapping[str, Variable]
    equations: Mapping[str, ParsedEquation]
    parameters: Mapping[str, float]
    solvability: Mapping[str, Mapping[str, Isolation]] = field(default_factory=dict)
    declared_solvable: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    source: str = ""
    dependent_sets: tuple[tuple[str, ...], ...] = ()

    @cached_property
    def domain(self) -> Mapping[str, tuple[float, float]]:
        """Ranges of all variables; parameters get their nominal value as a point range."""
        out = {n: v.range for n, v in self.variables.items()}
        for p, val in self.parameters.items():
            out[p] = (val, val)
        return out

    @cached_property
    def symbols(self) -> Mapping[str, sp.Symbol]:
        """One real sympy symbol per variable name."""
        return {n: sp.Symbol(n, real=True) for n in self.variables}

    def residual(self, equation: str) -> sp.Expr:
        """``lhs - rhs`` of an equation."""
        return self.equations[equation].residual

    def equation_unit(self, equation: str) -> str:
        """The unit of an equation's residual ``lhs - rhs`` ('' when it cannot be told).

        A dimensionally homogeneous equation has the unit of each of its terms, so the unit of
        the first term that is a (scaled) non-parameter variable of declared unit is the
        equation's (the model declares no parameter units, so ``J*dw`` tells nothing).

        Examples
        --------
        >>> from fdi.model import native_model_from_text
        >>> m = native_model_from_text(
        ...     "name: t\\nvariables: {unknown: [{name: w, unit: rev/s}], measured: [{name: y, unit: rev/s}]}\\n"
        ...     "equations: [{id: e1, eq: 'y = 2*w'}]"
        ... )
        >>> m.symbolic.equation_unit("e1")
        'rev/s'
        """
        for term in sp.Add.make_args(self.equations[equation].residual):
            _, rest = term.as_coeff_Mul()
            var = self.variables.get(str(rest)) if isinstance(rest, sp.Symbol) else None
            if var is not None and var.role is not Role.PARAMETER and var.unit:
                return var.unit
        return ""
