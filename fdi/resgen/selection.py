"""Test selection: a small bank of valid residual generators with the best reachable diagnosis.

Candidates come either from a given list of MSO sets (every valid (MSO, residual) generator),
or, for models whose MSO family cannot be enumerated (the UAV model has ~1e14), from a
fault-driven search: for every fault, and every fault pair that is structurally isolable
under integral causality, the smallest MSO with a valid (realizable, integrally causal)
generator that detects the fault or separates the pair is found by integer programming
(:class:`~fdi.mso.smallest.SmallestMSOSearch`). A pair for which that ILP is infeasible can
not be separated by any valid generator: that is reported as a fact. The selection is then a
set cover, solved exactly with ``scipy.optimize.milp`` (greedy beyond ``exact_limit``
candidates).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp

from ..diagnosability import Causality, Isolability, detectability, fault_signature_matrix, isolability
from ..errors import AnalysisError
from ..model.structural import StructuralModel
from ..mso.smallest import SmallestMSOSearch
from ..progress import progress_bar
from .generator import ResidualGenerator, residual_generators

_RANK = {"triangular": 0, "algebraic-loop": 1, "dae-not-semi-explicit": 2}


def best_generator(model: StructuralModel, mso: Iterable[str]) -> ResidualGenerator | None:
    """The easiest valid generator of an MSO: triangular first, then lowest index, then name."""
    valid = [g for g in residual_generators(model, mso) if g.valid]
    if not valid:
        return None
    return min(valid, key=lambda g: (_RANK[g.klass], g.structural_index or 0, g.residual))


@dataclass(frozen=True)
class Selection:
    """The outcome of test selection.

    Attributes
    ----------
    selected : list of ResidualGenerator
    candidates : list of ResidualGenerator
        Every valid generator found.
    target : Isolability
        Structural best case (integral causality) over all MSOs.
    achieved : Isolability
        What the selected bank achieves (fault signature matrix of ``selected``).
    undetectable_by_valid : tuple of str
        Structurally detectable faults that no valid generator detects (ILP infeasible).
    unreachable_pairs : tuple of (str, str)
        Structurally isolable pairs that no valid generator separates (ILP infeasible).
    unresolved_pairs : tuple of (str, str)
        Pairs not decided within the budget.
    stats : dict
    """

    selected: list[ResidualGenerator]
    candidates: list[ResidualGenerator]
    target: Isolability
    achieved: Isolability
    undetectable_by_valid: tuple[str, ...] = ()
    unreachable_pairs: tuple[tuple[str, str], ...] = ()
    unresolved_pairs: tuple[tuple[str, str], ...] = ()
    target_detectable: tuple[str, ...] = ()
    stats: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        t, a = self.target, self.achieved
        return {
            "selected": len(self.selected),
            "candidates": len(self.candidates),
            "target_isolable_pairs": t.n_isolable_pairs,
            "achieved_isolable_pairs": a.n_isolable_pairs,
            "target_detectable": list(self.target_detectable),
            "achieved_detectable": [f for f, hit in zip(a.faults, self._detected(), strict=True) if hit],
            "undetectable_by_valid_generators": list(self.undetectable_by_valid),
            "unreachable_pairs": [list(p) for p in self.unreachable_pairs],
            "unresolved_pairs": [list(p) for p in self.unresolved_pairs],
            **self.stats,
        }

    def _detected(self) -> list[bool]:
        fsm = fault_signature_matrix_of(self.achieved.faults, self.selected)
        hit = np.asarray(fsm.any(axis=0))
        return [bool(hit[k]) for k in range(hit.shape[0])]


def fault_signature_matrix_of(faults: tuple[str, ...], generators: list[ResidualGenerator]) -> np.ndarray:
    """Boolean (generators x faults) sensitivity matrix."""
    col = {f: k for k, f in enumerate(faults)}
    m = np.zeros((len(generators), len(faults)), dtype=bool)
    for i, g in enumerate(generators):
        for f in g.faults:
            if f in col:
                m[i, col[f]] = True
    return m


def _requirements(fsm: np.ndarray, target: np.ndarray) -> list[np.ndarray]:
    """Cover sets: one per detectable fault and per separable ordered pair."""
    reqs = []
    n = fsm.shape[1]
    for f in range(n):
        cover = fsm[:, f]
        if cover.any():
            reqs.append(cover)
    for i in range(n):
        for j in range(n):
            if i != j and target[i, j]:
                cover = fsm[:, i] & ~fsm[:, j]
                if cover.any():
                    reqs.append(cover)
    return reqs


def set_cover(
    fsm: np.ndarray,
    target: np.ndarray,
    *,
    exact_limit: int = 4000,
    node_limit: int = 20_000,
    forced: Iterable[int] = (),
) -> list[int]:
    """Smallest set of rows of ``fsm`` keeping every detection and separation the rows allow.

    ``forced`` rows are always chosen; the others are added to them. The ILP is bounded by
    ``node_limit`` branch-and-bound nodes (deterministic, unlike a time limit): at the bound
    its best cover so far is used, else the greedy cover.
    """
    n = fsm.shape[0]
    forced = sorted(set(forced))
    reqs = _requirements(fsm, target)
    if not reqs:
        return forced
    a = np.array(reqs, dtype=float)
    if n <= exact_limit:
        lb = np.zeros(n)
        lb[forced] = 1.0
        res = milp(
            np.ones(n),
            constraints=LinearConstraint(a, lb=np.ones(len(reqs)), ub=np.inf),
            integrality=np.ones(n),
            bounds=Bounds(lb, 1),
            options={"node_limit": node_limit, "disp": False},
        )
        if res.x is not None:
            return sorted(int(k) for k in np.nonzero(np.round(res.x))[0])
    chosen: list[int] = list(forced)
    uncovered = np.ones(len(reqs), dtype=bool)
    for k in forced:
        uncovered &= a[:, k] == 0
    while uncovered.any():
        gain = a[uncovered].sum(axis=0)
        best = int(np.argmax(gain))
        chosen.append(best)
        uncovered &= a[:, best] == 0
    return sorted(chosen)


def select_residual_generators(
    model: StructuralModel,
    msos: Iterable[Iterable[str]] | None = None,
    *,
    causality: Causality = "int",
    budget_s: float | None = None,
    reject: Callable[[ResidualGenerator], bool] | None = None,
    progress: bool = False,
    exclude_equations: Iterable[str] = (),
    screen: Callable[[list[ResidualGenerator]], list[bool]] | None = None,
    max_rounds: int = 12,
    keep: Iterable[ResidualGenerator] = (),
) -> Selection:
    """Choose a small bank of valid residual generators (see the module docstring).

    Parameters
    ----------
    model : StructuralModel
    msos : iterable of equation sets, optional
        Candidate MSOs. Without them the fault-driven ILP search is used.
    causality : {"int", "mixed", "der"}
        Causality of the structural target isolability (integral by default: the one valid
        generators can reach).
    budget_s : float, optional
        Wall-clock budget of the fault-driven search in seconds: requirements still open when
        it is spent are reported in ``unresolved_pairs``, so the answer then depends on the
        machine's speed. None (the default): no clock; the search is bounded by
        ``max_rounds`` and by the branch-and-bound node bound of each ILP, and gives the same
        bank on every machine.
    reject : callable, optional
        Return True to discard a generator (e.g. a residual that is identically zero); its MSO
        is then cut from the search and the next smallest is tried.
    exclude_equations : iterable of str
        Equations no selected generator may use.
    screen : callable, optional
        Numerical screening of candidate generators (e.g. :func:`fdi.numeric.screen.screen_generators`
        on a fault-free flight): returns one keep/reject flag per generator. Every valid
        residual choice of each found MSO is screened; an MSO with no survivor is cut and the
        search is repeated (up to ``max_rounds`` rounds) for the requirements it covered.
    max_rounds : int
    keep : iterable of ResidualGenerator
        Generators that stay in the bank (an existing bank being extended): they are
        candidates from the start, so the search only looks for what they do not cover, and
        the set cover keeps them all. Invalid ones are an error.
    """
    t0 = time.perf_counter()
    target = isolability(model, causality=causality)
    faults = target.faults
    excluded = set(model.rows(exclude_equations))
    candidates: list[ResidualGenerator] = []
    seen: set[tuple[str, ...]] = set()
    undetectable: list[str] = []
    unreachable: list[tuple[str, str]] = []
    unresolved: list[tuple[str, str]] = []
    rejected: list[tuple[str, ...]] = []
    screened_out: list[tuple[str, str]] = []
    solves = 0

    def accept(g: ResidualGenerator | None) -> bool:
        if g is None or g.mso in seen:
            return False
        if reject is not None and reject(g):
            return False
        seen.add(g.mso)
        candidates.append(g)
        return True

    kept = list(keep)
    for g in kept:
        if not g.valid:
            raise AnalysisError(f"cannot keep generator {g.name} ({g.residual}): {g.reason}")
        if g.mso not in seen:
            seen.add(g.mso)
            candidates.append(g)
    n_kept = len(candidates)
    if msos is not None:
        for s in msos:
            s = list(s)
            if excluded & set(model.rows(s)):
                continue
            accept(best_generator(model, s))
        method = "enumerated"
    else:
        method = "fault-driven ILP" + (" + numerical screening" if screen is not None else "")
        search = SmallestMSOSearch(model, valid_only=True)
        frows = {f: model.fault_equations[f] for f in faults}
        requirements: list[tuple[int, int]] = [(i, -1) for i in range(len(faults))]
        requirements += [
            (i, j) for i in range(len(faults)) for j in range(len(faults)) if i != j and target.isolable[i, j]
        ]
        failed: dict[tuple[int, int], str] = {}
        bar = progress_bar(
            desc="fault-driven search", unit=" ILP", delay=2.0, disable=not progress, leave=False
        )
        for round_no in range(max_rounds):
            pending: list[tuple[str, ...]] = []
            pending_gens: dict[tuple[str, ...], list[ResidualGenerator]] = {}
            fsm = fault_signature_matrix_of(faults, candidates)
            covered_by_pending = np.zeros((0, len(faults)), dtype=bool)
            for i, j in requirements:
                if (i, j) in failed:
                    continue
                for mat in (fsm, covered_by_pending):
                    if mat.size and ((mat[:, i] & ~mat[:, j]).any() if j >= 0 else mat[:, i].any()):
                        break
                else:
                    if budget_s is not None and time.perf_counter() - t0 > budget_s:
                        unresolved.append((faults[i], faults[j] if j >= 0 else ""))
                        continue
                    solves += 1
                    bar.update(1)
                    kw: dict[str, Any] = {"any_of": frows[faults[i]], "forbid": sorted(excluded)}
                    if j >= 0:
                        kw["forbid"] = sorted(set(frows[faults[j]]) | excluded)
                    sol = search.solve(**kw)
                    if sol is None:
                        failed[(i, j)] = "structural" if round_no == 0 else "screened"
                        continue
                    names = model.names(sorted(sol.equations))
                    gens = [g for g in residual_generators(model, names) if g.valid]
                    key = tuple(sorted(names))
                    if not gens or key in seen:
                        search.add_cut(sol.equations)
                        continue
                    pending.append(key)
                    pending_gens[key] = gens
                    search.add_cut(sol.equations)  # found once; later rounds look for others
                    row = fault_signature_matrix_of(faults, gens[:1])
                    covered_by_pending = (
                        np.vstack([covered_by_pending, row]) if covered_by_pending.size else row
                    )
            if not pending:
                break
            flat = [g for k in pending for g in pending_gens[k]]
            verdicts = screen(flat) if screen is not None else [True] * len(flat)
            ok = {id(g) for g, v in zip(flat, verdicts, strict=True) if v}
            rejected_here = 0
            for key in pending:
                good = [g for g in pending_gens[key] if id(g) in ok]
                if not good:
                    rejected_here += 1
                    rejected.append(key)
                    continue
                g = min(good, key=lambda g: (_RANK[g.klass], g.structural_index or 0, g.residual))
                if reject is None or not reject(g):
                    seen.add(g.mso)
                    candidates.append(g)
            if rejected_here == 0:
                break
        bar.close()
        fsm = fault_signature_matrix_of(faults, candidates)
        for i, j in requirements:
            if (i, j) in failed:
                continue
            hit = (fsm[:, i] & ~fsm[:, j]).any() if j >= 0 else fsm[:, i].any() if fsm.size else False
            if not hit and (faults[i], faults[j] if j >= 0 else "") not in unresolved:
                unresolved.append((faults[i], faults[j] if j >= 0 else ""))
        undetectable = [faults[i] for (i, j), why in failed.items() if j < 0]
        unreachable = [(faults[i], faults[j]) for (i, j), why in failed.items() if j >= 0]
        screened_out = [
            (faults[i], faults[j] if j >= 0 else "") for (i, j), why in failed.items() if why == "screened"
        ]
    fsm = fault_signature_matrix_of(faults, candidates)
    chosen = set_cover(fsm, target.isolable, forced=range(n_kept)) if candidates else []
    selected = [candidates[k] for k in chosen]
    achieved = fault_signature_matrix(model, [g.mso for g in selected]).isolability()
    stats = {
        "method": method,
        "ilp_solves": solves,
        "seconds": round(time.perf_counter() - t0, 3),
        "kept": n_kept,
        "msos_rejected_by_screening": len(rejected),
        "requirements_lost_to_screening": [list(p) for p in screened_out],
        "classes": {
            c: sum(g.klass == c for g in selected)
            for c in ("triangular", "algebraic-loop", "dae-not-semi-explicit")
        },
    }
    return Selection(
        selected,
        candidates,
        target,
        achieved,
        tuple(undetectable),
        tuple(unreachable),
        tuple(unresolved),
        detectability(model, causality=causality).detectable,
        stats,
    )
