"""The placement driver: pending and unreachable requirements, lazy families, covers.

References
----------
M. Krysander and E. Frisk, "Sensor placement for fault diagnosis", IEEE Trans. SMC-A 38(6),
2008 (maximal detectability and isolability with the candidate locations).
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace

from ..errors import AnalysisError
from ..model.structural import StructuralModel
from ..progress import progress_bar
from .oracle import PlacementOracle, requirement_family
from .report import PlacementComparison, SensorGain, SensorPlacement, SetEvaluator
from .requirements import BASES, Basis, Goal, Requirement, SensorCandidate, requirements, sensor_candidates
from .sets import Covers, Objective, cost_of


def sensor_gains(
    model: StructuralModel,
    candidates: Mapping[str, float] | Iterable[str | SensorCandidate] | None = None,
    *,
    oracle: PlacementOracle | None = None,
    progress: bool = False,
) -> tuple[SensorGain, ...]:
    """What each candidate sensor adds on its own: newly detectable faults and isolable pairs.

    Examples
    --------
    >>> from fdi.model.structural import model_from_rows
    >>> m = model_from_rows([["x1"], ["x1", "x2"]], faults={0: "f1", 1: "f2"})
    >>> [(g.sensor, g.detectable["mixed"], g.isolable_pairs["mixed"]) for g in sensor_gains(m)]
    [('x1', ('f1',), 1), ('x2', ('f1', 'f2'), 0)]
    """
    cands = sensor_candidates(model, candidates)
    if oracle is None or oracle.model is not model or oracle.candidates != cands:
        oracle = PlacementOracle(model, cands)
    ev = SetEvaluator(oracle)
    bar = progress_bar(cands, desc="sensor gains", delay=2.0, disable=not progress, leave=False)
    return tuple(ev.sensor_set(frozenset([c.variable])).per_sensor[0] for c in bar)


def sensor_placement(
    model: StructuralModel,
    candidates: Mapping[str, float] | Iterable[str | SensorCandidate] | None = None,
    *,
    goal: Goal = "detectability",
    basis: Basis = "mixed",
    faults: Iterable[str] | None = None,
    pairs: Iterable[tuple[str, str]] | None = None,
    objective: Objective = "all",
    limit: int | None = 50,
    check_realizable: bool = True,
    oracle: PlacementOracle | None = None,
    progress: bool = False,
) -> SensorPlacement:
    """Minimal sets of new sensors that meet a detectability or isolability goal.

    Parameters
    ----------
    model : StructuralModel
    candidates : mapping of variable to cost, or iterable of names / SensorCandidate, optional
        Where sensors may go (default: every unknown, cost 1).
    goal : {"detectability", "isolability"}
        Detect ``faults``; for isolability also isolate every pair of ``pairs``.
    basis : {"mixed", "int", "realizable"}
        What detectable means (see the module docstring).
    faults : iterable of str, optional
        Faults that must be detected (default: all).
    pairs : iterable of (str, str), optional
        Ordered pairs ``(f, g)``: ``f`` must be isolable from ``g`` (default: every pair of
        ``faults``). Requirements that no candidate set meets are reported as unreachable,
        and the goal is the rest: maximal detectability or isolability.
    objective : {"all", "cheapest"}
        Every minimal set, or only those of least cost.
    limit : int or None
        At most this many sets (``complete`` says whether more exist).
    check_realizable : bool
        On a structural basis, check each set for valid residual generators (ILP).
    oracle : PlacementOracle, optional
        Reuse cached decisions between calls on the same model and candidates.
    progress : bool
        Show a progress bar over the requirements.

    Returns
    -------
    SensorPlacement

    Raises
    ------
    AnalysisError
        For a bad candidate, fault, pair, goal or basis.

    Examples
    --------
    >>> from fdi.model.structural import model_from_rows
    >>> m = model_from_rows([["x1"], ["x1", "x2"]], faults={0: "f1", 1: "f2"})
    >>> [s.sensors for s in sensor_placement(m).sets]
    [('x2',)]
    """
    if basis not in BASES:
        raise AnalysisError(f"unknown basis '{basis}'; use one of {', '.join(BASES)}")
    if objective not in ("all", "cheapest"):
        raise AnalysisError(f"unknown objective '{objective}'; use all or cheapest")
    t0 = time.perf_counter()
    cands = sensor_candidates(model, candidates)
    if oracle is None or oracle.model is not model or oracle.candidates != cands:
        oracle = PlacementOracle(model, cands)
    reqs = requirements(model, goal, faults=faults, pairs=pairs)
    solves0 = oracle.ilp_solves
    everything = frozenset(oracle.cost)
    bar = progress_bar(reqs, desc=f"placement ({basis})", delay=2.0, disable=not progress, leave=False)
    pending = tuple(r for r in bar if not oracle.holds(r, (), basis))
    unreachable = tuple(r for r in pending if not oracle.holds(r, everything, basis))
    active = [r for r in pending if r not in unreachable]
    families: dict[Requirement, tuple[frozenset[str], ...]] = {}
    # mixed families are cheap (few singletons outside M+), a realizable one costs an ILP per member
    batch = {"mixed": len(active), "int": 8, "realizable": 3}[basis]
    sets, complete = _lazy_covers(oracle, active, basis, families, objective, limit, batch, progress)
    ev = SetEvaluator(oracle)
    out = []
    for s in sets:
        rep = ev.sensor_set(s)
        needed = {
            x: tuple(
                r for r, f in families.items() if any(t <= s for t in f) and not any(t <= s - {x} for t in f)
            )
            for x in rep.sensors
        }
        rep = replace(rep, needed_for=needed)
        if basis == "realizable":
            rep = replace(rep, realizable=True, served=len(active))
        elif check_realizable:
            unserved = tuple(r for r in active if not oracle.holds(r, s, "realizable"))
            rep = replace(rep, realizable=not unserved, served=len(active) - len(unserved), unserved=unserved)
        out.append(rep)
    base = ev.of(frozenset())
    return SensorPlacement(
        model=model.name,
        goal=goal,
        basis=basis,
        candidates=cands,
        requirements=pending,
        unreachable=unreachable,
        families={r: tuple(tuple(sorted(t)) for t in f) for r, f in families.items()},
        sets=tuple(out),
        complete=complete,
        baseline={
            "faults": len(model.faults),
            **{c: {"detectable": list(v[0]), "isolable_pairs": v[1]} for c, v in base.items()},
        },
        stats={
            "seconds": round(time.perf_counter() - t0, 3),
            "ilp_solves": oracle.ilp_solves - solves0,
            "families_computed": len(families),
        },
    )


def _lazy_covers(
    oracle: PlacementOracle,
    active: Sequence[Requirement],
    basis: Basis,
    families: dict[Requirement, tuple[frozenset[str], ...]],
    objective: Objective,
    limit: int | None,
    batch: int = 8,
    progress: bool = False,
) -> tuple[list[frozenset[str]], bool]:
    """Minimal covers of every active requirement, with families computed only when needed.

    The covers of the families computed so far are a relaxation of the goal: the cheapest one
    is checked against every other requirement (one predicate each), and a few that fail get
    their families before the next round. An accepted cover is minimal, since each proper
    subset misses a computed family, and covers come in nondecreasing cost; most isolation
    requirements are implied by the others and never need a family.
    """
    out: list[frozenset[str]] = []
    source = Covers(oracle.cost)
    bar = progress_bar(
        desc=f"placement ({basis}): families", unit=" family", delay=2.0, disable=not progress, leave=False
    )
    try:
        while limit is None or len(out) < limit:
            s = source.next(list(families.values()), out)
            if s is None:
                return out, True
            if (
                objective == "cheapest"
                and out
                and cost_of(s, oracle.cost) > cost_of(out[0], oracle.cost) * (1 + 1e-9)
            ):
                return out, True
            failed = [r for r in active if r not in families and not oracle.holds(r, s, basis)]
            if not failed:
                out.append(s)
                bar.set_postfix(sets=len(out))
                continue
            failed.sort(key=lambda r: bool(r.decoupled))  # detection first: the strongest
            for r in failed[: max(1, batch)]:
                families[r] = requirement_family(oracle, r, basis)
                bar.update(1)
        return out, source.next(list(families.values()), out) is None
    finally:
        bar.close()


def compare_placements(structural: SensorPlacement, realizable: SensorPlacement) -> PlacementComparison:
    """Compare a structural placement with the realizable one of the same goal."""
    ss = set(structural.sensor_sets)
    bad = tuple(s.sensors for s in structural.sets if s.realizable is False)
    only = tuple(s.sensors for s in realizable.sets if frozenset(s.sensors) not in ss)
    lost = tuple(r for r in realizable.unreachable if r not in structural.unreachable)
    return PlacementComparison(structural, realizable, bad, only, lost)
