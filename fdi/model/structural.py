"""The typed structural model every algorithm in :mod:`fdi` works on.

A :class:`StructuralModel` is the paper's partially directed bipartite graph
``G = (C, X, E)`` (Sec. II-A): equations ``C``, unknowns ``X_U`` (known variables are kept for
reference but carry no structure), an undirected edge for every ``x in var(c)`` and a
*solvable* (directed, realizable) edge for every ``x in var_s(c)``. Differentiation equations
``d_i: dx = d/dt x`` of eq. (3) are ordinary equations with ``derivative_of = (x, dx)``.

Algorithms are free functions taking the model first (networkx style), e.g.
``dulmage_mendelsohn(model)`` or ``mso_sets(model)``; the model itself only stores and indexes.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.sparse as sps

from ..errors import ModelError, did_you_mean

if TYPE_CHECKING:  # pragma: no cover
    from .symbolic import SymbolicData


@dataclass(frozen=True)
class Equation:
    """One constraint of the structural model.

    Parameters
    ----------
    name : str
        Unique id, e.g. ``"c45"``.
    unknowns : sequence of str
        Unknown variables in ``var(c)`` (derivative variables included).
    knowns : sequence of str
        Known variables (measurements, inputs) in the equation; they carry no structure.
    faults : sequence of str
        Faults that violate this equation when present.
    solvable : sequence of str, optional
        ``var_s(c)``: the unknowns the equation can be solved for. Defaults to all unknowns.
    derivative_of : (str, str), optional
        ``(x, dx)`` marks this as the differentiation equation ``dx = d/dt x``.
    group : str
        Subsystem, for reports and plots.
    """

    name: str
    unknowns: tuple[str, ...]
    knowns: tuple[str, ...] = ()
    faults: tuple[str, ...] = ()
    solvable: tuple[str, ...] | None = None
    derivative_of: tuple[str, str] | None = None
    group: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "unknowns", tuple(dict.fromkeys(self.unknowns)))
        object.__setattr__(self, "knowns", tuple(dict.fromkeys(self.knowns)))
        object.__setattr__(self, "faults", tuple(dict.fromkeys(self.faults)))
        solv = self.unknowns if self.solvable is None else tuple(dict.fromkeys(self.solvable))
        object.__setattr__(self, "solvable", solv)
        if self.derivative_of is not None:
            object.__setattr__(self, "derivative_of", tuple(self.derivative_of))

    @property
    def is_differential(self) -> bool:
        """True for an explicit differentiation equation ``d_i``."""
        return self.derivative_of is not None


@dataclass(frozen=True)
class StructuralModel:
    """A structural model: equations with their unknowns, var_s, faults and derivative links.

    Parameters
    ----------
    equations : sequence of Equation
        The constraints, differentiation equations included.
    name : str
        Model name.
    symbolic : SymbolicData, optional
        The symbolic side (sympy equations, variable domains, parameter values) when the model
        came from a native model file.

    Raises
    ------
    ModelError
        On duplicate names, solvable variables outside the equation, inconsistent derivative
        links, or a variable used both as known and unknown.

    Examples
    --------
    >>> m = StructuralModel([Equation("e1", ("x",), ("y1",)), Equation("e2", ("x",), ("y2",))])
    >>> m.unknowns, m.equation_names
    (('x',), ('e1', 'e2'))
    """

    equations: tuple[Equation, ...]
    name: str = "model"
    symbolic: SymbolicData | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "equations", tuple(self.equations))
        self._validate()

    # ------------------------------------------------------------------ validation
    def _validate(self) -> None:
        seen: set[str] = set()
        for eq in self.equations:
            if not isinstance(eq, Equation):
                raise ModelError(f"expected Equation objects, got {type(eq).__name__}")
            if not eq.name:
                raise ModelError("an equation has an empty name")
            if eq.name in seen:
                raise ModelError(f"duplicate equation name '{eq.name}'")
            seen.add(eq.name)
            extra = [v for v in eq.solvable or () if v not in eq.unknowns]
            if extra:
                raise ModelError(
                    f"equation '{eq.name}': solvable variable(s) {extra} are not unknowns of the equation "
                    f"{list(eq.unknowns)}{did_you_mean(extra[0], eq.unknowns)}"
                )
            if eq.derivative_of is not None:
                if len(eq.derivative_of) != 2 or eq.derivative_of[0] == eq.derivative_of[1]:
                    raise ModelError(
                        f"equation '{eq.name}': derivative_of must be [x, dx], got {eq.derivative_of}"
                    )
                if set(eq.unknowns) != set(eq.derivative_of):
                    raise ModelError(
                        f"equation '{eq.name}': a differentiation equation must contain exactly its variable "
                        f"and derivative {list(eq.derivative_of)}, not {list(eq.unknowns)}"
                    )
        unknown = set(self.unknowns)
        clash = sorted(unknown.intersection(self.knowns))
        if clash:
            raise ModelError(f"variable(s) {clash} are used both as unknown and as known")
        owners: dict[str, str] = {}
        for eq in self.equations:
            if eq.derivative_of is None:
                continue
            _x, dx = eq.derivative_of
            if dx in owners:
                raise ModelError(f"derivative '{dx}' is defined twice, by '{owners[dx]}' and '{eq.name}'")
            owners[dx] = eq.name

    # ------------------------------------------------------------------ names and indices
    @cached_property
    def equation_names(self) -> tuple[str, ...]:
        """Equation names in model order."""
        return tuple(e.name for e in self.equations)

    @cached_property
    def unknowns(self) -> tuple[str, ...]:
        """Unknown variables in order of first appearance."""
        return tuple(dict.fromkeys(v for e in self.equations for v in e.unknowns))

    @cached_property
    def knowns(self) -> tuple[str, ...]:
        """Known variables (measurements, inputs) in order of first appearance."""
        return tuple(dict.fromkeys(v for e in self.equations for v in e.knowns))

    @cached_property
    def faults(self) -> tuple[str, ...]:
        """Fault names in order of first appearance."""
        return tuple(dict.fromkeys(f for e in self.equations for f in e.faults))

    @cached_property
    def eq_index(self) -> Mapping[str, int]:
        """Equation name to row index."""
        return {n: i for i, n in enumerate(self.equation_names)}

    @cached_property
    def var_index(self) -> Mapping[str, int]:
        """Unknown name to column index."""
        return {n: j for j, n in enumerate(self.unknowns)}

    @cached_property
    def derivatives(self) -> Mapping[str, str]:
        """Differentiated variable ``x`` to its derivative ``dx``."""
        return {e.derivative_of[0]: e.derivative_of[1] for e in self.equations if e.derivative_of}

    @cached_property
    def derivative_variables(self) -> frozenset[str]:
        """The set X_D of derivative variables."""
        return frozenset(self.derivatives.values())

    @cached_property
    def differential_equations(self) -> tuple[int, ...]:
        """Row indices of the differentiation equations D."""
        return tuple(i for i, e in enumerate(self.equations) if e.derivative_of)

    @cached_property
    def fault_equations(self) -> Mapping[str, tuple[int, ...]]:
        """Fault name to the rows it affects."""
        out: dict[str, list[int]] = {f: [] for f in self.faults}
        for i, e in enumerate(self.equations):
            for f in e.faults:
                out[f].append(i)
        return {f: tuple(rows) for f, rows in out.items()}

    @cached_property
    def eq_vars(self) -> tuple[tuple[int, ...], ...]:
        """For each row, the sorted column indices of its unknowns."""
        vi = self.var_index
        return tuple(tuple(sorted(vi[v] for v in e.unknowns)) for e in self.equations)

    @cached_property
    def eq_solvable(self) -> tuple[frozenset[int], ...]:
        """For each row, the columns it can be solved for (var_s)."""
        vi = self.var_index
        return tuple(frozenset(vi[v] for v in e.solvable or ()) for e in self.equations)

    @cached_property
    def var_eqs(self) -> tuple[tuple[int, ...], ...]:
        """For each column, the sorted rows containing it."""
        out: list[list[int]] = [[] for _ in self.unknowns]
        for i, cols in enumerate(self.eq_vars):
            for j in cols:
                out[j].append(i)
        return tuple(tuple(r) for r in out)

    @property
    def n_equations(self) -> int:
        """Number of equations."""
        return len(self.equations)

    @property
    def n_unknowns(self) -> int:
        """Number of unknowns."""
        return len(self.unknowns)

    def incidence(self, *, realizable: bool = False) -> sps.csr_matrix:
        """Boolean equation-by-unknown incidence; ``realizable=True`` keeps only var_s edges."""
        rows, cols = [], []
        for i, vars_ in enumerate(self.eq_vars):
            keep = self.eq_solvable[i] if realizable else vars_
            for j in vars_:
                if j in keep:
                    rows.append(i)
                    cols.append(j)
        data = np.ones(len(rows), dtype=np.int8)
        return sps.csr_matrix((data, (rows, cols)), shape=(self.n_equations, self.n_unknowns))

    def rows(self, equations: Iterable[str | int]) -> list[int]:
        """Row indices of ``equations`` given by name or index, validated."""
        out = []
        for e in equations:
            if isinstance(e, (int, np.integer)):
                if not 0 <= int(e) < self.n_equations:
                    raise ModelError(f"equation index {e} out of range")
                out.append(int(e))
            elif e in self.eq_index:
                out.append(self.eq_index[e])
            else:
                raise ModelError(f"unknown equation '{e}'{did_you_mean(str(e), self.equation_names)}")
        return out

    def names(self, rows: Iterable[int]) -> list[str]:
        """Equation names of ``rows``, in the given order."""
        return [self.equation_names[i] for i in rows]

    def submodel(self, equations: Iterable[str | int], *, name: str | None = None) -> StructuralModel:
        """The model restricted to ``equations`` (in model order)."""
        keep = sorted(set(self.rows(equations)))
        return StructuralModel(
            tuple(self.equations[i] for i in keep), name=name or f"{self.name}[sub]", symbolic=self.symbolic
        )

    def equation(self, name: str) -> Equation:
        """The equation called ``name``."""
        return self.equations[self.rows([name])[0]]

    # ------------------------------------------------------------------ conversions
    def to_dict(self) -> dict[str, Any]:
        """The neutral structural JSON form (see :mod:`fdi.model.neutral`)."""
        return {
            "name": self.name,
            "equations": [
                {
                    "name": e.name,
                    "unknowns": list(e.unknowns),
                    "knowns": list(e.knowns),
                    "faults": list(e.faults),
                    "derivative_of": list(e.derivative_of) if e.derivative_of else None,
                    "solvable": list(e.solvable or ()),
                    **({"group": e.group} if e.group else {}),
                }
                for e in self.equations
            ],
        }

    def with_all_solvable(self) -> StructuralModel:
        """A copy in which every unknown of every equation is solvable (FDT's view)."""
        eqs = tuple(
            Equation(e.name, e.unknowns, e.knowns, e.faults, None, e.derivative_of, e.group)
            for e in self.equations
        )
        return StructuralModel(eqs, name=self.name, symbolic=self.symbolic)


def model_from_rows(
    rows: Sequence[Sequence[str]],
    *,
    faults: Mapping[int, str] | None = None,
    names: Sequence[str] | None = None,
    name: str = "model",
) -> StructuralModel:
    """Build an all-solvable model from lists of unknown names, one list per equation.

    A convenience for tests and textbook examples.

    Examples
    --------
    >>> m = model_from_rows([["x"], ["x"]], faults={0: "f1"})
    >>> m.faults
    ('f1',)
    """
    faults = faults or {}
    names = names or [f"e{i + 1}" for i in range(len(rows))]
    eqs = [
        Equation(n, tuple(r), faults=(faults[i],) if i in faults else ())
        for i, (n, r) in enumerate(zip(names, rows))
    ]
    return StructuralModel(tuple(eqs), name=name)
