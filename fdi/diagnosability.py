"""Structural detectability and single-fault isolability, under a causality assumption.

With *mixed* causality (the Fault Diagnosis Toolbox default) a fault is detectable iff one of
its equations lies in the over-determined part M+, and fault ``i`` is isolable from fault ``j``
iff one of ``i``'s equations lies in M+ of the model without ``j``'s equations; that is the best
case over all MSO sets (the paper's Fig. 1). With *integral* causality (the one that matters
for on-board evaluation, Sec. III-A) unknowns that can only be obtained by differentiating
are excluded first; *derivative* causality is the mirror case.

References
----------
E. Frisk, A. Bregon, J. Aslund, M. Krysander, B. Pulido and G. Biswas, "Diagnosability
analysis considering causal interpretations for differential constraints", IEEE Trans.
SMC-A 42(5), 2012.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from .errors import AnalysisError
from .model.structural import StructuralModel
from .structure.core import alternating_reach_cols, alternating_reach_rows, max_matching

Causality = Literal["mixed", "int", "der"]
CAUSALITIES: tuple[str, ...] = ("mixed", "int", "der")


def _check(causality: str) -> None:
    if causality not in CAUSALITIES:
        raise AnalysisError(f"unknown causality '{causality}'; use one of {', '.join(CAUSALITIES)}")


def _dm_rows(model: StructuralModel, rows: Iterable[int], eq_vars: Sequence[Sequence[int]]) -> dict[str, Any]:
    rows = list(rows)
    member = set(rows)
    r2c, c2r = max_matching(rows, eq_vars)
    free_r = [r for r in rows if r not in r2c]
    cols = sorted({c for r in rows for c in eq_vars[r]})
    free_c = [c for c in cols if c not in c2r]
    plus_r, _ = alternating_reach_rows(free_r, eq_vars, c2r) if free_r else (set(), set())
    var_eqs: list[list[int]] = [[] for _ in range(model.n_unknowns)]
    for r in rows:
        for c in eq_vars[r]:
            var_eqs[c].append(r)
    minus_r, minus_c = alternating_reach_cols(free_c, var_eqs, r2c, member.__contains__)
    zero_r = member - plus_r - minus_r
    zero_c = {r2c[r] for r in zero_r}
    return {"plus": plus_r, "minus_rows": minus_r, "minus_cols": minus_c, "zero_cols": zero_c, "rows": member}


def _without_derivative_edges(model: StructuralModel) -> list[tuple[int, ...]]:
    """Incidence in which differentiation equations only reach their integrated variable."""
    vi = model.var_index
    out = list(model.eq_vars)
    for i in model.differential_equations:
        x, _dx = model.equations[i].derivative_of  # type: ignore[misc]
        out[i] = (vi[x],)
    return out


def _without_integral_edges(model: StructuralModel) -> list[tuple[int, ...]]:
    vi = model.var_index
    out = list(model.eq_vars)
    for i in model.differential_equations:
        _x, dx = model.equations[i].derivative_of  # type: ignore[misc]
        out[i] = (vi[dx],)
    return out


def overdetermined_rows(
    model: StructuralModel, rows: Iterable[int] | None = None, causality: Causality = "mixed"
) -> frozenset[int]:
    """Rows of the causal over-determined part M+ of ``rows`` (default: all equations)."""
    _check(causality)
    rows = set(range(model.n_equations) if rows is None else rows)
    full = model.eq_vars
    if causality == "mixed":
        return frozenset(_dm_rows(model, rows, full)["plus"])
    if causality == "int":
        reduced = _without_derivative_edges(model)
        g = set(rows)
        while True:
            g = set(_dm_rows(model, g, full)["plus"])
            if not g:
                return frozenset()
            dm = _dm_rows(model, g, reduced)
            bad_cols = dm["minus_cols"]
            if not bad_cols:
                return frozenset(g)
            g = {r for r in g if not any(c in bad_cols for c in full[r])}
    # derivative causality: unknowns computable without integrating
    no_int = _without_integral_edges(model)
    diff_rows = set(model.differential_equations)
    computed: set[int] = set()
    g = set(rows)
    while True:
        # known-so-far columns are removed; differentiation equations whose x is unknown are dropped
        sub_rows = {r for r in g if r not in diff_rows or (full[r] and _x_col(model, r) in computed)}
        sub_vars = [
            tuple(c for c in (no_int[r] if r in diff_rows else full[r]) if c not in computed)
            for r in range(model.n_equations)
        ]
        sub_rows = {r for r in sub_rows if sub_vars[r]}
        dm = _dm_rows(model, sub_rows, sub_vars)
        new_cols = {c for r in dm["plus"] for c in sub_vars[r]} | dm["zero_cols"]
        if not new_cols - computed:
            break
        computed |= new_cols
    all_cols = {c for r in g for c in full[r]}
    unreachable = all_cols - computed
    keep = {r for r in g if not any(c in unreachable for c in full[r])}
    return frozenset(_dm_rows(model, keep, full)["plus"])


class OverdeterminedPart:
    """M+ of row subsets of one model, for callers that ask many times (isolability, placement).

    The same answer as :func:`overdetermined_rows`, which is its reference; in mixed and
    integral causality it is computed by the compiled core (``dm_plus`` in
    ``fdi/mso/_core.c``) when a C compiler is available, about a hundred times faster.

    Parameters
    ----------
    model : StructuralModel
    core : {"auto", "python"}
        ``"python"`` forces :func:`overdetermined_rows`.

    Examples
    --------
    >>> from fdi.model.structural import model_from_rows
    >>> m = model_from_rows([["x"], ["x"], ["x", "y"]])
    >>> sorted(OverdeterminedPart(m)(range(3)))
    [0, 1]
    """

    def __init__(self, model: StructuralModel, *, core: str = "auto") -> None:
        self.model = model
        self._native: Any = None
        self._valid: Any = None
        self._core = core
        if core != "python":
            from .mso import native

            if native.available():
                self._native = native.NativePlus(
                    model.n_unknowns, model.eq_vars, _without_derivative_edges(model)
                )

    @property
    def compiled(self) -> bool:
        """True when the compiled core answers."""
        return self._native is not None

    def __call__(self, rows: Iterable[int] | None = None, causality: Causality = "mixed") -> frozenset[int]:
        """Rows of M+ of ``rows`` (default: all equations) in ``causality``."""
        _check(causality)
        if self._native is None or causality == "der":
            return overdetermined_rows(self.model, rows, causality)
        n = self.model.n_equations
        mask = bytearray(n) if rows is not None else bytearray(b"\x01" * n)
        if rows is not None:
            for r in rows:
                mask[r] = 1
        out = self._native.plus(bytes(mask), 1 if causality == "int" else 0)
        return frozenset(np.flatnonzero(np.frombuffer(out, dtype=np.uint8)).tolist())

    def valid(self, rows: Iterable[int] | None = None) -> frozenset[int]:
        """:func:`valid_overdetermined_rows` of ``rows`` (compiled when available)."""
        if self._native is None:
            return valid_overdetermined_rows(self.model, rows)
        if self._valid is None:
            from .mso import native

            self._valid = native.NativePlus(
                self.model.n_unknowns, self.model.eq_vars, valid_edges(self.model)
            )
        n = self.model.n_equations
        mask = bytearray(n) if rows is not None else bytearray(b"\x01" * n)
        if rows is not None:
            for r in rows:
                mask[r] = 1
        out = self._valid.plus(bytes(mask), 2)
        return frozenset(np.flatnonzero(np.frombuffer(out, dtype=np.uint8)).tolist())


def valid_edges(model: StructuralModel) -> list[tuple[int, ...]]:
    """The edges a valid residual generator may match on: var_s edges, and a differentiation
    equation to its integrated variable only (:class:`fdi.mso.SmallestMSOSearch`, ``valid_only``)."""
    vi = model.var_index
    out = []
    for i, e in enumerate(model.equations):
        dx = vi[e.derivative_of[1]] if e.derivative_of else -1
        out.append(tuple(c for c in model.eq_vars[i] if c in model.eq_solvable[i] and c != dx))
    return out


def valid_overdetermined_rows(model: StructuralModel, rows: Iterable[int] | None = None) -> frozenset[int]:
    """Rows that an MSO with a valid residual generator inside ``rows`` can hold (a superset).

    A valid generator is an MSO ``T`` with a residual equation ``r`` such that ``T - r`` is
    perfectly matched onto the unknowns of ``T`` on :func:`valid_edges` only. The loop of
    integral causality, run on the valid edges, keeps every such ``T``: ``T`` is a PSO set, so
    it lies in M+ of the rows; an unknown of ``T`` is matched to a row of ``T - r`` on a valid
    edge, so no unknown of ``T`` lies in the under-determined part of the valid edges (every
    nonempty row set of that part has more valid neighbours in it than rows, which the
    perfect matching of ``T - r`` excludes), and none is an unknown that no valid edge of the
    rows reaches. Rows holding such an unknown are dropped and the loop repeats. A fault
    outside the result has no valid residual generator: a cheap refusal before the integer
    program of the realizable basis.

    Examples
    --------
    >>> from fdi.model.structural import Equation, StructuralModel
    >>> xy = ("x", "y")
    >>> m = StructuralModel((Equation("e1", xy, solvable=("x",)), Equation("e2", xy, solvable=("x",)),
    ...                      Equation("e3", ("x",))))
    >>> sorted(valid_overdetermined_rows(m)), sorted(overdetermined_rows(m))
    ([], [0, 1, 2])
    """
    valid = valid_edges(model)
    full = model.eq_vars
    g = set(range(model.n_equations) if rows is None else rows)
    while True:
        g = set(_dm_rows(model, g, full)["plus"])
        if not g:
            return frozenset()
        dm = _dm_rows(model, g, valid)
        uncovered = {c for r in g for c in full[r]} - {c for r in g for c in valid[r]}
        bad = set(dm["minus_cols"]) | uncovered
        if not bad:
            return frozenset(g)
        g = {r for r in g if not any(c in bad for c in full[r])}


def _x_col(model: StructuralModel, r: int) -> int:
    x, _ = model.equations[r].derivative_of  # type: ignore[misc]
    return model.var_index[x]


@dataclass(frozen=True)
class Detectability:
    """Structurally detectable and undetectable faults."""

    detectable: tuple[str, ...]
    undetectable: tuple[str, ...]
    causality: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "causality": self.causality,
            "detectable": list(self.detectable),
            "undetectable": list(self.undetectable),
        }


def detectability(model: StructuralModel, *, causality: Causality = "mixed") -> Detectability:
    """Which faults are structurally detectable.

    Examples
    --------
    >>> from fdi.model.structural import model_from_rows
    >>> m = model_from_rows([["x"], ["x"], ["x", "y"]], faults={0: "f1", 2: "f3"})
    >>> detectability(m).undetectable
    ('f3',)
    """
    plus = OverdeterminedPart(model)(causality=causality)
    det = tuple(f for f in model.faults if any(r in plus for r in model.fault_equations[f]))
    return Detectability(det, tuple(f for f in model.faults if f not in det), causality)


@dataclass(frozen=True)
class Isolability:
    """Single-fault isolability: ``isolable[i, j]`` iff fault ``i`` can be isolated from ``j``."""

    faults: tuple[str, ...]
    isolable: np.ndarray
    causality: str

    def to_dict(self) -> dict[str, Any]:
        """The ``{"faults": [...], "isolable": [[bool]]}`` form."""
        return {"faults": list(self.faults), "isolable": self.isolable.astype(bool).tolist()}

    @property
    def n_isolable_pairs(self) -> int:
        """Ordered pairs (i, j), i != j, with i isolable from j."""
        m = self.isolable.copy()
        np.fill_diagonal(m, False)
        return int(m.sum())

    @property
    def n_fully_isolable_pairs(self) -> int:
        """Unordered pairs isolable both ways."""
        m = self.isolable & self.isolable.T
        np.fill_diagonal(m, False)
        return int(m.sum() // 2)

    def ambiguity_groups(self) -> list[tuple[str, ...]]:
        """Groups of faults that cannot be told apart in either direction."""
        n = len(self.faults)
        same = ~self.isolable & ~self.isolable.T
        seen: set[int] = set()
        groups = []
        for i in range(n):
            if i in seen:
                continue
            g = [j for j in range(n) if same[i, j] and same[j, i]]
            seen.update(g)
            groups.append(tuple(self.faults[j] for j in g))
        return groups

    def plot(self, ax: Any = None, *, title: str | None = None) -> Any:
        """Draw the matrix like the paper's Fig. 1 (a dot where i is NOT isolable from j)."""
        import matplotlib.pyplot as plt

        if ax is None:
            n = len(self.faults)
            _, ax = plt.subplots(figsize=(max(4.0, 0.16 * n + 2), max(4.0, 0.16 * n + 2)))
        not_iso = ~self.isolable
        ii, jj = np.nonzero(not_iso)
        ax.scatter(jj, ii, s=max(4, 900 / max(1, len(self.faults))), marker="s", color="tab:blue")
        ax.set_xticks(range(len(self.faults)))
        ax.set_xticklabels(self.faults, rotation=90, fontsize=6 if len(self.faults) > 40 else 8)
        ax.set_yticks(range(len(self.faults)))
        ax.set_yticklabels(self.faults, fontsize=6 if len(self.faults) > 40 else 8)
        ax.set_xlim(-0.5, len(self.faults) - 0.5)
        ax.set_ylim(len(self.faults) - 0.5, -0.5)
        ax.set_aspect("equal")
        ax.grid(True, linewidth=0.2)
        ax.set_title(title or f"Isolability ({self.causality} causality): marked = not isolable")
        return ax


def isolability(model: StructuralModel, *, causality: Causality = "mixed") -> Isolability:
    """Best-case single-fault isolability matrix.

    Examples
    --------
    >>> from fdi.model.structural import model_from_rows
    >>> m = model_from_rows([["x"], ["x"], ["x"]], faults={0: "f1", 1: "f2"})
    >>> isolability(m).isolable.tolist()
    [[False, True], [True, False]]
    """
    faults = model.faults
    n = len(faults)
    iso = np.zeros((n, n), dtype=bool)
    all_rows = set(range(model.n_equations))
    test = OverdeterminedPart(model)
    for j, fj in enumerate(faults):
        rows = all_rows - set(model.fault_equations[fj])
        plus = test(rows, causality)
        for i, fi in enumerate(faults):
            if i != j and any(r in plus for r in model.fault_equations[fi]):
                iso[i, j] = True
    return Isolability(faults, iso, causality)


@dataclass(frozen=True)
class FaultSignatureMatrix:
    """Which tests (equation sets) are sensitive to which faults."""

    tests: tuple[frozenset[str], ...]
    faults: tuple[str, ...]
    matrix: np.ndarray

    def isolability(self) -> Isolability:
        """Isolability achieved by exactly these tests."""
        s = self.matrix.astype(bool)
        iso = (
            (s[:, :, None] & ~s[:, None, :]).any(axis=0)
            if len(self.tests)
            else np.zeros((len(self.faults),) * 2, bool)
        )
        return Isolability(self.faults, iso, "tests")

    def detectable(self) -> tuple[str, ...]:
        """Faults some test is sensitive to."""
        hit: list[bool] = np.asarray(self.matrix, dtype=bool).any(axis=0).tolist()  # type: ignore[assignment]
        return tuple(f for f, h in zip(self.faults, hit, strict=True) if h)


def fault_signature_matrix(model: StructuralModel, tests: Iterable[Iterable[str]]) -> FaultSignatureMatrix:
    """The fault signature matrix of residuals built from ``tests`` (sets of equation names).

    Examples
    --------
    >>> from fdi.model.structural import model_from_rows
    >>> m = model_from_rows([["x"], ["x"], ["x"]], faults={0: "f1", 1: "f2"})
    >>> fault_signature_matrix(m, [["e1", "e3"]]).matrix.tolist()
    [[True, False]]
    """
    ts = tuple(frozenset(t) for t in tests)
    eq_faults = {e.name: e.faults for e in model.equations}
    for t in ts:
        for e in t:
            if e not in eq_faults:
                raise AnalysisError(f"unknown equation '{e}' in a test")
    faults = model.faults
    col = {f: k for k, f in enumerate(faults)}
    mat = np.zeros((len(ts), len(faults)), dtype=bool)
    for i, t in enumerate(ts):
        for e in t:
            for f in eq_faults[e]:
                mat[i, col[f]] = True
    return FaultSignatureMatrix(ts, faults, mat)
