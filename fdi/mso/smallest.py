"""Smallest-first MSO search by integer programming (scipy's HiGHS MILP).

An MSO is a set ``S`` of equations with one *residual* equation ``r in S`` such that
``S - r`` can be perfectly matched onto ``var(S)``: then ``S`` has exactly one more equation
than unknowns, ``S - r`` is independent, and the unique circuit of ``S`` contains ``r``. The
ILP below minimises ``|S|`` over such sets, so its optimum is an MSO (any smaller circuit
inside ``S`` would be feasible and cheaper). Adding the cut ``sum_{i in C} y_i <= |C| - 1``
for every MSO ``C`` already found removes ``C`` and all its supersets, so successive optima
are the MSOs in nondecreasing size, each once.

Side constraints make this the fault-driven search of the structural core: contain a given
equation (detect a fault), avoid one (isolate from another fault), and optionally admit only
*valid residual generators*: the matching of ``S - r`` uses var_s edges only (realizable,
Definition 2) and every differentiation equation is matched to its integrated variable
(integral causality, Sec. III-A).

Each solve is bounded by a number of branch-and-bound nodes, never by seconds, so the answer
does not depend on the machine: a solve that reaches the bound raises
:class:`~fdi.errors.SolverError` instead of reporting "no MSO" (on the UAV model every solve
of the test suite closes at the root node).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp
from scipy.sparse import coo_matrix, csr_matrix, vstack

from ..errors import SolverError
from ..model.structural import StructuralModel
from .engine import PSOEngine

#: Branch-and-bound nodes per ILP solve (HiGHS ``node_limit``).
NODE_LIMIT = 20_000


@dataclass(frozen=True)
class ILPSolution:
    """An MSO found by the ILP, with the residual equation and matching that certify it."""

    equations: frozenset[int]
    residual: int
    matching: dict[int, int]


class SmallestMSOSearch:
    """Repeatedly solve the smallest-MSO ILP with cuts.

    Parameters
    ----------
    model : StructuralModel
    valid_only : bool
        Only admit realizable, integrally causal residual generators; differentiation
        equations are then never the residual equation.
    rows : iterable of int, optional
        Restrict the search to these equations.
    node_limit : int
        Branch-and-bound nodes per ILP solve (deterministic); reaching it raises
        :class:`~fdi.errors.SolverError`.
    exclude_dependent : bool
        Exclude MSOs containing a whole declared dependent set (their residual is identically
        zero); see ``dependent_sets`` in the native model format.
    row_costs : mapping of int to float, optional
        Objective weight of a row when chosen (default 1 for every row: the smallest MSO);
        sensor placement weighs candidate sensor rows by their price.
    """

    def __init__(
        self,
        model: StructuralModel,
        *,
        valid_only: bool = False,
        rows: Iterable[int] | None = None,
        node_limit: int = NODE_LIMIT,
        exclude_dependent: bool = True,
        row_costs: Mapping[int, float] | None = None,
    ) -> None:
        self.model = model
        self.valid_only = valid_only
        self.node_limit = node_limit
        allowed_rows = set(range(model.n_equations) if rows is None else rows)
        self.rows = sorted(allowed_rows)
        vi = model.var_index
        edges: list[tuple[int, int]] = []
        for i in self.rows:
            eq = model.equations[i]
            dx_col = vi[eq.derivative_of[1]] if eq.derivative_of else -1
            for j in model.eq_vars[i]:
                if valid_only and (j not in model.eq_solvable[i] or j == dx_col):
                    continue
                edges.append((i, j))
        self.edges = edges
        self.plain_edges = [(i, j) for i in self.rows for j in model.eq_vars[i]]
        cols = sorted({j for i in self.rows for j in model.eq_vars[i]})
        self.cols = cols
        nr, ne, nc = len(self.rows), len(edges), len(cols)
        self.nr, self.ne, self.nc = nr, ne, nc
        ri = {r: k for k, r in enumerate(self.rows)}
        ci = {c: k for k, c in enumerate(cols)}
        self._ri, self._ci = ri, ci
        # variable layout: y (nr) | u (nr) | x (ne) | z (nc)
        self.ny, self.nu, self.nx = nr, nr, ne
        nvar = nr + nr + ne + nc
        self.nvar = nvar
        oy, ou, ox, oz = 0, nr, 2 * nr, 2 * nr + ne
        self._off = (oy, ou, ox, oz)
        rows_a, cols_a, vals, lo, hi = [], [], [], [], []
        k = 0
        # (1) y_i <= z_j for every structural edge (all unknowns of a chosen equation are chosen)
        for i in self.rows:
            for j in model.eq_vars[i]:
                rows_a += [k, k]
                cols_a += [oy + ri[i], oz + ci[j]]
                vals += [1.0, -1.0]
                lo.append(-np.inf)
                hi.append(0.0)
                k += 1
        # (2) every chosen unknown matched exactly once: sum_i x_ij - z_j = 0
        by_col: dict[int, list[int]] = {c: [] for c in cols}
        by_row: dict[int, list[int]] = {r: [] for r in self.rows}
        for e, (i, j) in enumerate(edges):
            by_col[j].append(e)
            by_row[i].append(e)
        for j in cols:
            for e in by_col[j]:
                rows_a.append(k)
                cols_a.append(ox + e)
                vals.append(1.0)
            rows_a.append(k)
            cols_a.append(oz + ci[j])
            vals.append(-1.0)
            lo.append(0.0)
            hi.append(0.0)
            k += 1
        # (3) every chosen equation is matched or is the residual: sum_j x_ij + u_i - y_i = 0
        for i in self.rows:
            for e in by_row[i]:
                rows_a.append(k)
                cols_a.append(ox + e)
                vals.append(1.0)
            rows_a += [k, k]
            cols_a += [ou + ri[i], oy + ri[i]]
            vals += [1.0, -1.0]
            lo.append(0.0)
            hi.append(0.0)
            k += 1
        # (4) exactly one residual equation
        for i in self.rows:
            rows_a.append(k)
            cols_a.append(ou + ri[i])
            vals.append(1.0)
        lo.append(1.0)
        hi.append(1.0)
        k += 1
        self._base = coo_matrix((vals, (rows_a, cols_a)), shape=(k, nvar)).tocsr()
        self._base_lo = np.array(lo)
        self._base_hi = np.array(hi)
        self._cuts: list[np.ndarray] = []
        self._cut_hi: list[float] = []
        self.solves = 0
        self._engine = PSOEngine(model)
        self.cost = np.zeros(nvar)
        self.cost[oy : oy + nr] = 1.0
        for r, w in (row_costs or {}).items():
            if r in ri:
                self.cost[oy + ri[r]] = float(w)
        self.lb = np.zeros(nvar)
        self.ub = np.ones(nvar)
        if valid_only:
            for i in self.rows:
                if model.equations[i].derivative_of:
                    self.ub[ou + ri[i]] = 0.0  # never differentiate a measured signal
        self.excluded_sets: list[tuple[str, ...]] = []
        if exclude_dependent and model.symbolic is not None:
            for group in model.symbolic.dependent_sets:
                # a residual over a whole dependent set is identically zero
                self.add_cut(model.rows(group))
                self.excluded_sets.append(tuple(group))

    def add_cut(self, equations: Iterable[int]) -> None:
        """Exclude ``equations`` and all its supersets from later solutions."""
        eqs = [self._ri[i] for i in equations if i in self._ri]
        v = np.zeros(self.nvar)
        v[eqs] = 1.0
        self._cuts.append(v)
        self._cut_hi.append(len(eqs) - 1.0)

    def solve(
        self,
        *,
        require: Iterable[int] = (),
        forbid: Iterable[int] = (),
        residual: int | None = None,
        any_of: Iterable[int] | None = None,
        max_size: int | None = None,
    ) -> ILPSolution | None:
        """The smallest admissible MSO under the given side constraints, or None."""
        lb, ub = self.lb.copy(), self.ub.copy()
        oy, ou, _, _ = self._off
        for i in require:
            if i not in self._ri:
                return None
            lb[oy + self._ri[i]] = 1.0
        for i in forbid:
            if i in self._ri:
                ub[oy + self._ri[i]] = 0.0
        if residual is not None:
            if residual not in self._ri or ub[ou + self._ri[residual]] == 0.0:
                return None
            lb[ou + self._ri[residual]] = 1.0
        extra_rows = list(self._cuts)
        extra_lo = [-np.inf] * len(self._cuts)
        extra_hi = list(self._cut_hi)
        if any_of is not None:
            v = np.zeros(self.nvar)
            idx = [self._ri[i] for i in any_of if i in self._ri]
            if not idx:
                return None
            v[idx] = 1.0
            extra_rows.append(v)
            extra_lo.append(1.0)
            extra_hi.append(np.inf)
        if max_size is not None:
            v = np.zeros(self.nvar)
            v[oy : oy + self.nr] = 1.0
            extra_rows.append(v)
            extra_lo.append(-np.inf)
            extra_hi.append(float(max_size))
        if extra_rows:
            a = vstack([self._base, csr_matrix(np.array(extra_rows))]).tocsr()
            lo = np.concatenate([self._base_lo, extra_lo])
            hi = np.concatenate([self._base_hi, extra_hi])
        else:
            a, lo, hi = self._base, self._base_lo, self._base_hi
        anchors = sorted(
            set(require) | (set(any_of) if any_of is not None and len(set(any_of)) == 1 else set())
        )
        if anchors:
            a, lo, hi, lb, ub = self._with_certificates(a, lo, hi, lb, ub, anchors)
        while True:
            sol = self._solve_once(a, lo, hi, lb, ub)
            if sol is None or self._is_mso(sol.equations):
                return sol
            # With a multi-row any_of the optimum can be a non-minimal set whose only circuit
            # misses the rows. No superset of it is an MSO, so cutting it loses nothing.
            self.add_cut(sol.equations)
            cut = np.zeros(a.shape[1])
            cut[: self.nvar] = self._cuts[-1]
            a = vstack([a, csr_matrix(cut[None, :])]).tocsr()
            lo = np.concatenate([lo, [-np.inf]])
            hi = np.concatenate([hi, [self._cut_hi[-1]]])

    def _with_certificates(
        self,
        a: csr_matrix,
        lo: np.ndarray,
        hi: np.ndarray,
        lb: np.ndarray,
        ub: np.ndarray,
        anchors: list[int],
    ) -> tuple[csr_matrix, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Add, per anchor row k, a perfect matching of S - k onto var(S).

        S has one more equation than unknowns, so S - k is independent iff k lies in the
        unique circuit of S: the optimum is then an MSO containing every anchor.
        """
        oy, _, _, oz = self._off
        ne = len(self.plain_edges)
        rows_a, cols_a, vals = [], [], []
        k_row = 0
        n_lo: list[float] = []
        n_hi: list[float] = []
        new_lb, new_ub = [lb], [ub]
        for t, anchor in enumerate(anchors):
            base = self.nvar + t * ne
            by_col: dict[int, list[int]] = {}
            by_row: dict[int, list[int]] = {}
            for e, (i, j) in enumerate(self.plain_edges):
                by_col.setdefault(j, []).append(e)
                by_row.setdefault(i, []).append(e)
            for j in self.cols:
                for e in by_col.get(j, []):
                    rows_a.append(k_row)
                    cols_a.append(base + e)
                    vals.append(1.0)
                rows_a.append(k_row)
                cols_a.append(oz + self._ci[j])
                vals.append(-1.0)
                n_lo.append(0.0)
                n_hi.append(0.0)
                k_row += 1
            for i in self.rows:
                for e in by_row.get(i, []):
                    rows_a.append(k_row)
                    cols_a.append(base + e)
                    vals.append(1.0)
                if i != anchor:
                    rows_a.append(k_row)
                    cols_a.append(oy + self._ri[i])
                    vals.append(-1.0)
                n_lo.append(0.0)
                n_hi.append(0.0)
                k_row += 1
            new_lb.append(np.zeros(ne))
            new_ub.append(np.ones(ne))
        nvar = self.nvar + len(anchors) * ne
        a_old = csr_matrix((a.data, a.indices, a.indptr), shape=(a.shape[0], nvar))
        a_new = coo_matrix((vals, (rows_a, cols_a)), shape=(k_row, nvar)).tocsr()
        return (
            vstack([a_old, a_new]).tocsr(),
            np.concatenate([lo, n_lo]),
            np.concatenate([hi, n_hi]),
            np.concatenate(new_lb),
            np.concatenate(new_ub),
        )

    def _is_mso(self, rows: frozenset[int]) -> bool:
        plus, phi = self._engine.plus(rows)
        return phi == 1 and plus == rows

    def _solve_once(
        self, a: csr_matrix, lo: np.ndarray, hi: np.ndarray, lb: np.ndarray, ub: np.ndarray
    ) -> ILPSolution | None:
        oy, ou, ox, _ = self._off
        self.solves += 1
        cost = np.zeros(a.shape[1])
        cost[: self.nvar] = self.cost
        res = milp(
            cost,
            constraints=LinearConstraint(a, lo, hi),
            integrality=np.ones(a.shape[1]),
            bounds=Bounds(lb, ub),
            options={"node_limit": self.node_limit, "disp": False},
        )
        if res.status == 2:  # infeasible: proven, no such MSO
            return None
        if res.status != 0 or res.x is None:  # a limit: neither a solution nor a proof that none exists
            raise SolverError(
                f"the smallest-MSO ILP stopped without an answer within {self.node_limit} branch-and-bound "
                f"nodes ({res.message}); raise node_limit"
            )
        x = np.round(res.x).astype(int)
        eqs = frozenset(self.rows[k] for k in range(self.nr) if x[oy + k])
        resid = next(self.rows[k] for k in range(self.nr) if x[ou + k])
        matching = {self.edges[e][0]: self.edges[e][1] for e in range(self.ne) if x[ox + e]}
        return ILPSolution(eqs, resid, matching)

    def enumerate(
        self,
        *,
        limit: int | None = None,
        max_size: int | None = None,
        require: Iterable[int] = (),
        forbid: Iterable[int] = (),
        any_of: Iterable[int] | None = None,
    ) -> Iterator[ILPSolution]:
        """MSOs in nondecreasing size (cuts are kept, so later calls skip them)."""
        require, forbid = list(require), list(forbid)
        any_of = None if any_of is None else list(any_of)
        count = 0
        while limit is None or count < limit:
            sol = self.solve(require=require, forbid=forbid, any_of=any_of, max_size=max_size)
            if sol is None:
                return
            self.add_cut(sol.equations)
            count += 1
            yield sol
