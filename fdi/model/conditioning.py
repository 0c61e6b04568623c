"""Numerical conditioning of var_s edges: where solving an equation for a variable is singular.

Solving ``e(x, y) = 0`` for ``x`` is well posed near a point only where ``de/dx != 0``
(implicit function theorem); where it vanishes the solution is not unique, and near it the
solved ``x`` amplifies every error in ``y`` by ``1 / |de/dx|``. A var_s edge is therefore
*singular in the envelope* when ``de/dx`` can vanish for some values inside the declared
variable ranges (sympy sign assumptions, then interval arithmetic, as in
:mod:`fdi.model.solve`).

The paper's var_s column lists such edges: in the UAV model ``c104``
(``pn = (R_M + z)*sin(lat - lat0)``) is declared solvable for the altitude ``z``, but
``de/dz = sin(lat - lat0)`` is zero at the home latitude, and 100 m from home it amplifies a
1 m position error into a ~6 km altitude error. A generator that uses such an edge is
realizable on paper and useless on board. :func:`well_conditioned` removes the singular edges
from var_s, so that residual-generator search and test selection only use edges that are
solvable everywhere in the envelope; the model file keeps the user's (the paper's) var_s.

Examples
--------
>>> from fdi.model import native_model_from_text
>>> m = native_model_from_text('''
... name: flat_earth
... parameters:
...   values: {lat0: 0.65, R: 6.4e6}
... variables:
...   unknown:
...     - {name: z, range: [0, 1000]}
...     - {name: pn, range: [-5000, 5000]}
...     - {name: lat, range: [0.6, 0.7]}
...   measured: [pn_m]
...   parameter: [lat0, R]
... equations:
...   - {id: e1, eq: "pn = (R + z)*sin(lat - lat0)", solvable: [pn, z]}
...   - {id: e2, eq: "pn_m = pn"}
... ''')
>>> [(s.equation, s.variable, s.derivative) for s in singular_edges(m)]
[('e1', 'z', '-sin(lat - lat0)')]
>>> well_conditioned(m).equation("e1").solvable
('pn',)
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import sympy as sp

from .solve import never_zero
from .structural import StructuralModel


@dataclass(frozen=True)
class SingularEdge:
    """A var_s edge whose partial derivative can vanish inside the declared envelope.

    Attributes
    ----------
    equation, variable : str
        The edge: ``equation`` solved for ``variable``.
    derivative : str
        ``d(lhs - rhs)/d variable``.
    declared : bool
        True when the edge comes from the user's ``solvable`` list (not derived by sympy).
    """

    equation: str
    variable: str
    derivative: str
    declared: bool

    @property
    def reason(self) -> str:
        return (
            f"{self.equation} solved for {self.variable} is singular where {self.derivative} = 0, "
            "which the declared variable ranges allow"
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "equation": self.equation,
            "variable": self.variable,
            "derivative": self.derivative,
            "declared": self.declared,
            "reason": self.reason,
        }


def singular_edges(model: StructuralModel) -> tuple[SingularEdge, ...]:
    """Every var_s edge of ``model`` that is singular somewhere in its declared envelope.

    Differentiation equations and equations without a symbolic form (neutral JSON models)
    are not checked; a model without symbolic data has none.
    """
    sym = model.symbolic
    if sym is None:
        return ()
    domain = sym.domain
    out = []
    for eq in model.equations:
        if eq.is_differential or eq.name not in sym.equations:
            continue
        residual = sym.residual(eq.name)
        by_name = {str(s): s for s in residual.free_symbols}
        for x in eq.solvable or ():
            if x not in by_name:
                continue
            d = sp.diff(residual, by_name[x])
            if not never_zero(d, domain):
                out.append(
                    SingularEdge(
                        equation=eq.name,
                        variable=x,
                        derivative=str(sp.factor_terms(d)),
                        declared=eq.name in sym.declared_solvable,
                    )
                )
    return tuple(out)


def well_conditioned(
    model: StructuralModel, edges: tuple[SingularEdge, ...] | None = None
) -> StructuralModel:
    """``model`` with the singular var_s edges (default: :func:`singular_edges`) removed.

    The result shares the symbolic data; structure, faults and derivatives are unchanged.
    """
    edges = singular_edges(model) if edges is None else edges
    if not edges:
        return model
    drop: dict[str, set[str]] = {}
    for s in edges:
        drop.setdefault(s.equation, set()).add(s.variable)
    eqs = tuple(
        replace(e, solvable=tuple(v for v in (e.solvable or ()) if v not in drop[e.name]))
        if e.name in drop
        else e
        for e in model.equations
    )
    return StructuralModel(eqs, name=model.name, symbolic=model.symbolic)


def uses_singular_edge(matching: dict[str, str] | Any, edges: tuple[SingularEdge, ...]) -> list[SingularEdge]:
    """The singular edges a generator's matching (equation -> variable) uses."""
    if not matching:
        return []
    return [s for s in edges if matching.get(s.equation) == s.variable]


__all__ = ["SingularEdge", "singular_edges", "uses_singular_edge", "well_conditioned"]
