"""Deciding placement requirements: DM tests for the structural bases, the valid-MSO ILP for
the realizable one, and the families of minimal sensor sets per requirement.

References
----------
M. Krysander and E. Frisk, "Sensor placement for fault diagnosis", IEEE Trans. SMC-A 38(6),
2008 (detectability of a fault in M+, isolability as detectability with a fault decoupled).
E. Frisk et al., "Diagnosability analysis considering causal interpretations for differential
constraints", IEEE Trans. SMC-A 42(5), 2012 (integral causality).
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from typing import Any

from ..diagnosability import OverdeterminedPart, valid_edges
from ..errors import AnalysisError, BudgetError, SolverError
from ..model.structural import StructuralModel
from ..mso.smallest import NODE_LIMIT, SmallestMSOSearch
from .requirements import Basis, Requirement, SensorCandidate, add_sensors
from .sets import minimal, minimal_true_sets


class PlacementOracle:
    """Decides requirements on the model with every candidate sensor appended (rows cached).

    Parameters
    ----------
    model : StructuralModel
    candidates : sequence of SensorCandidate
    node_limit : int
        Branch-and-bound nodes per ILP solve of the realizable basis (deterministic; reaching
        it is an error, never a silent "no valid generator").

    Attributes
    ----------
    steps : int
        Decisions computed so far (a DM test or an ILP solve each; cached answers are free):
        the unit of the deterministic budget of :func:`~fdi.placement.sensor_placement`.
    """

    def __init__(
        self,
        model: StructuralModel,
        candidates: Sequence[SensorCandidate],
        *,
        node_limit: int = NODE_LIMIT,
    ) -> None:
        self.model = model
        self.candidates = tuple(candidates)
        self.cost = {c.variable: float(c.cost) for c in self.candidates}
        self.full = add_sensors(model, [c.variable for c in self.candidates])
        n = model.n_equations
        self.sensor_row = {c.variable: n + k for k, c in enumerate(self.candidates)}
        self.base_rows = frozenset(range(n))
        self.node_limit = node_limit
        #: M+ of row subsets of ``full`` (compiled when a C compiler is available)
        self.plus = OverdeterminedPart(self.full)
        self._detected: dict[tuple[str, frozenset[str], str], frozenset[str]] = {}
        sym = model.symbolic
        #: every edge valid (each equation solvable for each of its unknowns, no
        #: differentiation, no declared dependent set): then every residual choice of every
        #: MSO is a valid generator, and the realizable basis is the mixed one, decided by DM
        #: tests instead of integer programs
        self.realizable_is_mixed = (
            not model.differential_equations
            and not (sym is not None and sym.dependent_sets)
            and [tuple(e) for e in valid_edges(self.full)] == [tuple(e) for e in self.full.eq_vars]
        )
        self._memo: dict[tuple[Requirement, frozenset[str], str], bool] = {}
        self._search: SmallestMSOSearch | None = None
        #: valid MSOs found so far: (rows, sensors used); each serves many requirements
        self.valid_msos: list[tuple[frozenset[int], frozenset[str]]] = []
        self._failed: dict[Requirement, list[frozenset[str]]] = {}
        self.ilp_solves = 0
        self.steps = 0
        self._max_steps: int | None = None
        self._deadline: float | None = None
        self._budget_text = ""

    def set_budget(self, max_steps: int | None = None, max_seconds: float | None = None) -> None:
        """Stop with :class:`~fdi.errors.BudgetError` after ``max_steps`` more steps or
        ``max_seconds`` more seconds of wall time (None: no bound; both None lifts it)."""
        self._max_steps = None if max_steps is None else self.steps + int(max_steps)
        self._deadline = None if max_seconds is None else time.perf_counter() + float(max_seconds)
        parts = ([f"{max_steps} steps"] if max_steps is not None else []) + (
            [f"{max_seconds:.3g} s"] if max_seconds is not None else []
        )
        self._budget_text = " or ".join(parts)

    def step(self) -> None:
        """Count one decision about to be computed, or raise :class:`~fdi.errors.BudgetError`
        (and count nothing) when the budget is spent."""
        if (self._max_steps is not None and self.steps >= self._max_steps) or (
            self._deadline is not None and time.perf_counter() >= self._deadline
        ):
            raise BudgetError(f"the search reached its budget of {self._budget_text}")
        self.steps += 1

    def fault_rows(self, fault: str) -> frozenset[int]:
        return frozenset(self.model.fault_equations[fault])

    def rows(self, req: Requirement, sensors: Iterable[str]) -> set[int]:
        """Rows of ``M + sensors`` without the decoupled fault's equations."""
        rows = set(self.base_rows) | {self.sensor_row[x] for x in sensors}
        if req.decoupled:
            rows -= self.fault_rows(req.decoupled)
        return rows

    def holds(self, req: Requirement, sensors: Iterable[str], basis: Basis) -> bool:
        """True if ``req`` is met with ``sensors`` added, on ``basis``."""
        s = frozenset(sensors)
        key = (req, s, basis)
        if key not in self._memo:
            if basis == "realizable" and self.realizable_is_mixed:
                self._memo[key] = self._structural(req, s, "mixed")
            else:
                self._memo[key] = (
                    self._realizable(req, s) if basis == "realizable" else self._structural(req, s, basis)
                )
        return self._memo[key]

    def detected(self, decoupled: str, sensors: frozenset[str], basis: str) -> frozenset[str]:
        """Faults detectable on a structural basis in ``M + sensors`` without the equations of
        ``decoupled`` (all faults isolable from it; one DM test serves every requirement
        ``f|decoupled``). Basis ``"valid"`` is the necessary condition of a valid residual
        generator (:func:`~fdi.diagnosability.valid_overdetermined_rows`)."""
        key = (decoupled, sensors, basis)
        got = self._detected.get(key)
        if got is None:
            self.step()
            rows = self.rows(Requirement("", decoupled), sensors)
            plus = self.plus.valid(rows) if basis == "valid" else self.plus(rows, basis)  # type: ignore[arg-type]
            got = frozenset(
                f for f, rows in self.model.fault_equations.items() if any(r in plus for r in rows)
            )
            self._detected[key] = got
        return got

    def _structural(self, req: Requirement, sensors: frozenset[str], basis: str) -> bool:
        return req.fault in self.detected(req.decoupled, sensors, basis)

    def _serves(self, rows: frozenset[int], req: Requirement) -> bool:
        if not rows & self.fault_rows(req.fault):
            return False
        return not (req.decoupled and rows & self.fault_rows(req.decoupled))

    def _realizable(self, req: Requirement, sensors: frozenset[str]) -> bool:
        for rows, used in self.valid_msos:
            if used <= sensors and self._serves(rows, req):
                return True
        if any(sensors <= bad for bad in self._failed.get(req, ())):
            return False
        if not self._structural(req, sensors, "valid"):
            return False  # no MSO with a valid matching can hold a fault row
        if self._search is None:
            self._search = SmallestMSOSearch(self.full, valid_only=True, node_limit=self.node_limit)
        forbid = set(self.full.fault_equations.get(req.decoupled, ())) if req.decoupled else set()
        forbid |= {r for x, r in self.sensor_row.items() if x not in sensors}
        sol = self._solve(self._search, req, any_of=sorted(self.fault_rows(req.fault)), forbid=sorted(forbid))
        if sol is None:
            self._failed.setdefault(req, []).append(sensors)
            return False
        self._record(sol.equations)
        return True

    def _solve(self, search: SmallestMSOSearch, req: Requirement, **kw: Any) -> Any:
        """One ILP solve; reaching the node limit is an error, never a silent "infeasible"."""
        self.step()
        self.ilp_solves += 1
        try:
            return search.solve(**kw)
        except SolverError as exc:
            raise AnalysisError(
                f"the valid-generator ILP for {req.label}: {exc} (PlacementOracle(node_limit=...)) "
                "or give fewer candidates"
            ) from None

    def _record(self, rows: frozenset[int]) -> frozenset[str]:
        inverse = {r: x for x, r in self.sensor_row.items()}
        used = frozenset(inverse[r] for r in rows if r in inverse)
        self.valid_msos.append((frozenset(rows), used))
        return used

    def realizable_family(self, req: Requirement) -> tuple[frozenset[str], ...]:
        """Every minimal sensor set giving ``req`` a valid residual generator.

        Each optimum of the priced valid-MSO program is inclusion-minimal in its sensors
        (a sensor costs more than any number of model rows); a no-good cut on its sensors
        excludes it and its supersets, and the program is solved again until infeasible.
        """
        if not self._structural(req, frozenset(self.sensor_row), "valid"):
            return ()
        if self.holds(req, (), "realizable"):
            return (frozenset(),)
        positive = [c for c in self.cost.values() if c > 0]
        tie = 1e-3 * (min(positive) if positive else 1.0)
        weight = (self.full.n_equations + 1) / tie
        row_costs = {r: weight * (self.cost[x] + tie) + 1.0 for x, r in self.sensor_row.items()}
        search = SmallestMSOSearch(
            self.full, valid_only=True, node_limit=self.node_limit, row_costs=row_costs
        )
        forbid = sorted(self.fault_rows(req.decoupled)) if req.decoupled else []
        found: list[frozenset[str]] = []
        while True:
            sol = self._solve(search, req, any_of=sorted(self.fault_rows(req.fault)), forbid=forbid)
            if sol is None:
                break
            used = self._record(sol.equations)
            if not used:  # pragma: no cover - excluded by the check above
                return (frozenset(),)
            found.append(used)
            self._memo[(req, used, "realizable")] = True
            search.add_cut([self.sensor_row[x] for x in used])
        return minimal(found)


def requirement_family(oracle: PlacementOracle, req: Requirement, basis: Basis) -> tuple[frozenset[str], ...]:
    """The minimal sensor sets meeting ``req`` on ``basis`` (empty tuple: unreachable)."""
    if basis == "realizable" and oracle.realizable_is_mixed:
        basis = "mixed"
    if basis == "realizable":
        return oracle.realizable_family(req)
    universe = [c.variable for c in oracle.candidates]
    oracle.step()
    plus = oracle.plus(oracle.rows(req, ()), basis)
    inside = {v for r in plus for v in oracle.full.equations[r].unknowns}
    outside = [x for x in universe if x not in inside]
    if basis == "mixed":
        # A sensor on an unknown of M+ lies in the span of M+ in the transversal matroid
        # whose circuits are the MSO sets: it never frees a coloop, alone or with others.
        universe = outside
    return minimal_true_sets(universe, lambda s: oracle.holds(req, s, basis), singles=outside)
