"""The placement driver: pending and unreachable requirements, lazy families, covers.

References
----------
M. Krysander and E. Frisk, "Sensor placement for fault diagnosis", IEEE Trans. SMC-A 38(6),
2008 (maximal detectability and isolability with the candidate locations).
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import replace

from ..errors import AnalysisError, BudgetError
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
    max_steps: int | None = None,
    max_seconds: float | None = None,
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
        Show progress on stderr (a bar on a terminal, a plain line every 10 s elsewhere) when
        the search takes more than two seconds.
    max_steps : int, optional
        Budget of the search in steps (:attr:`PlacementOracle.steps`: a DM test or an ILP
        solve each), deterministic on any machine.
    max_seconds : float, optional
        Budget of the search in seconds of wall time (for interactive use; the answer then
        depends on the machine). At either budget the search stops and the result holds the
        sets accepted so far (each minimal, cheapest first), ``complete=False``, ``stopped``
        saying why, and ``stats["cost_lower_bound"]``: no set not listed costs less. The
        sets found are evaluated after the budget (a bounded amount of work).

    Returns
    -------
    SensorPlacement

    Raises
    ------
    AnalysisError
        For a bad candidate, fault, pair, goal, basis or budget.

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
    if max_steps is not None and max_steps < 0:
        raise AnalysisError(f"max_steps must be >= 0, got {max_steps}")
    if max_seconds is not None and not max_seconds >= 0:
        raise AnalysisError(f"max_seconds must be >= 0, got {max_seconds}")
    t0 = time.perf_counter()
    cands = sensor_candidates(model, candidates)
    if oracle is None or oracle.model is not model or oracle.candidates != cands:
        oracle = PlacementOracle(model, cands)
    solves0, steps0 = oracle.ilp_solves, oracle.steps  # steps of the search, not of the evaluation
    everything = frozenset(oracle.cost)
    families: dict[Requirement, tuple[frozenset[str], ...]] = {}
    pending: list[Requirement] = []
    unreachable: list[Requirement] = []
    sets: list[frozenset[str]] = []
    complete = False
    stopped = ""
    state: dict[str, float] = {}
    # on a model whose every edge is valid the realizable basis is the mixed one (PlacementOracle)
    eff: Basis = "mixed" if basis == "realizable" and oracle.realizable_is_mixed else basis
    oracle.set_budget(max_steps, max_seconds)
    try:
        for r in _requirements(oracle, goal, eff, faults, pairs, progress):
            if not oracle.holds(r, (), basis):
                pending.append(r)
        bar = progress_bar(
            pending, desc=f"placement ({basis}): reachable", delay=2.0, disable=not progress, leave=False
        )
        for r in bar:
            if not oracle.holds(r, everything, basis):
                unreachable.append(r)
        out_of_reach = set(unreachable)
        active = [r for r in pending if r not in out_of_reach]
        # mixed families are cheap (few singletons outside M+), a realizable one costs an ILP per
        # member; a model with thousands of pending pairs gets them 256 at a time, not all at once
        batch = {"mixed": min(len(active), 256), "int": 8, "realizable": 3}[eff]
        complete = _lazy_covers(
            oracle, active, basis, families, objective, limit, batch, progress, sets, state
        )
    except BudgetError as exc:
        stopped = f"{exc} after {time.perf_counter() - t0:.1f} s"
    finally:
        oracle.set_budget()
    search_steps = oracle.steps - steps0
    active = [r for r in pending if r not in set(unreachable)]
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
    stats: dict[str, float | int] = {
        "seconds": round(time.perf_counter() - t0, 3),
        "steps": search_steps,
        "ilp_solves": oracle.ilp_solves - solves0,
        "families_computed": len(families),
    }
    if stopped and "bound" in state:
        stats["cost_lower_bound"] = state["bound"]
    return SensorPlacement(
        model=model.name,
        goal=goal,
        basis=basis,
        candidates=cands,
        requirements=tuple(pending),
        unreachable=tuple(unreachable),
        families={r: tuple(tuple(sorted(t)) for t in f) for r, f in families.items()},
        sets=tuple(out),
        complete=complete and not stopped,
        baseline={
            "faults": len(model.faults),
            **{c: {"detectable": list(v[0]), "isolable_pairs": v[1]} for c, v in base.items()},
        },
        stats=stats,
        stopped=stopped,
    )


def _requirements(
    oracle: PlacementOracle,
    goal: Goal,
    basis: Basis,
    faults: Iterable[str] | None,
    pairs: Iterable[tuple[str, str]] | None,
    progress: bool,
) -> Iterator[Requirement]:
    """The requirements of the goal, in the order of :func:`requirements`, with a progress bar.

    On a structural basis with every pair of the faults (the default), the isolation
    requirements that the model already meets are skipped without being listed: one DM test
    per decoupled fault decides all of its pairs, so a model with thousands of faults never
    builds its millions of pairs."""
    model = oracle.model
    if basis == "realizable" or goal != "isolability" or pairs is not None:
        reqs = requirements(model, goal, faults=faults, pairs=pairs)
        yield from progress_bar(
            reqs, desc=f"placement ({basis}): requirements", delay=2.0, disable=not progress, leave=False
        )
        return
    det = requirements(model, "detectability", faults=faults)
    yield from det
    fs = [r.fault for r in det]
    bar = progress_bar(
        fs,
        desc=f"placement ({basis}): requirements",
        unit=" faults",
        delay=2.0,
        disable=not progress,
        leave=False,
    )
    by_fault: dict[str, list[Requirement]] = {f: [] for f in fs}
    for g in bar:
        found = oracle.detected(g, frozenset(), basis)
        for f in fs:
            if f != g and f not in found:
                by_fault[f].append(Requirement(f, g))
    order = {f: k for k, f in enumerate(fs)}
    for f in fs:
        yield from sorted(by_fault[f], key=lambda r: order[r.decoupled])


def _lazy_covers(
    oracle: PlacementOracle,
    active: Sequence[Requirement],
    basis: Basis,
    families: dict[Requirement, tuple[frozenset[str], ...]],
    objective: Objective,
    limit: int | None,
    batch: int,
    progress: bool,
    out: list[frozenset[str]],
    state: dict[str, float],
) -> bool:
    """Minimal covers of every active requirement, with families computed only when needed.

    The covers of the families computed so far are a relaxation of the goal: the cheapest one
    is checked against every other requirement (one predicate each), and a few that fail get
    their families before the next round. An accepted cover is minimal, since each proper
    subset misses a computed family, and covers come in nondecreasing cost; most isolation
    requirements are implied by the others and never need a family. Accepted covers go to
    ``out`` as they come, and ``state["bound"]`` holds the cost of the last proposal (no set
    not yet accepted costs less), so that a search stopped by its budget keeps both. Returns
    whether the list is complete.
    """
    source = Covers(oracle.cost)
    bar = progress_bar(
        desc=f"placement ({basis}): families", unit=" family", delay=2.0, disable=not progress, leave=False
    )
    try:
        while limit is None or len(out) < limit:
            s = source.next(list(families.values()), out)
            if s is None:
                return True
            state["bound"] = cost_of(s, oracle.cost)
            if (
                objective == "cheapest"
                and out
                and cost_of(s, oracle.cost) > cost_of(out[0], oracle.cost) * (1 + 1e-9)
            ):
                return True
            failed = [r for r in active if r not in families and not oracle.holds(r, s, basis)]
            if not failed:
                out.append(s)
                bar.set_postfix(sets=len(out))
                continue
            failed.sort(key=lambda r: bool(r.decoupled))  # detection first: the strongest
            for r in failed[: max(1, batch)]:
                families[r] = requirement_family(oracle, r, basis)
                bar.update(1)
        return source.next(list(families.values()), out) is None
    finally:
        bar.close()


def compare_placements(structural: SensorPlacement, realizable: SensorPlacement) -> PlacementComparison:
    """Compare a structural placement with the realizable one of the same goal."""
    ss = set(structural.sensor_sets)
    bad = tuple(s.sensors for s in structural.sets if s.realizable is False)
    only = tuple(s.sensors for s in realizable.sets if frozenset(s.sensors) not in ss)
    lost = tuple(r for r in realizable.unreachable if r not in structural.unreachable)
    return PlacementComparison(structural, realizable, bad, only, lost)
