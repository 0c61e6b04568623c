"""MSO and MTES sets.

* :func:`mso_sets` streams MSO sets. ``method="decomposed"`` (default) is the lattice search
  of Krysander et al. (2008) with all equivalence classes from one dominator pass, independent
  parts searched separately and dead branches cut (:mod:`fdi.mso.mtes`); its cost follows the
  number of MSOs and its memory is O(depth). ``method="closure"`` enumerates the circuits of
  the model's transversal matroid by elimination closure (about N^3 bitset tests for N MSOs).
  ``method="krysander"`` is the classic lattice search (memory O(depth)). ``method="smallest"``
  (chosen automatically when ``max_size`` or ``limit`` is given) solves an ILP per MSO and
  yields them smallest first, for models whose MSO family cannot be enumerated.
* :func:`mtes_sets` streams the minimal test equation supports.
* :func:`count_msos` and :func:`count_mtes` count exactly within a budget of search nodes,
  else estimate to a stated relative precision (:mod:`fdi.mso.estimate`), by one rule.

The decomposed search runs on the compiled core (:mod:`fdi.mso.native`) when a C compiler is
available, and on the Python reference search otherwise (same sets, same order, slower);
``core="python"`` forces the reference.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from itertools import chain
from typing import Any, Literal

from ..errors import AnalysisError
from ..model.structural import StructuralModel
from ..progress import progress_bar
from .closure import closure_msos
from .engine import PSOEngine
from .estimate import CountEstimate, MSOCountEstimate, estimate_circuit_count
from .krysander import krysander_msos
from .mtes import CircuitSearch, _bits
from .smallest import ILPSolution, SmallestMSOSearch

Method = Literal["auto", "decomposed", "closure", "krysander", "smallest"]
Core = Literal["auto", "native", "python"]

DEFAULT_METHOD: Method = "decomposed"
"""What ``method="auto"`` means when neither ``max_size`` nor ``limit`` is given."""

EXACT_NODES = 2_000_000
"""Default budget of the exact counts, in search nodes (about 1-2 million circuits)."""

ESTIMATE_NODES = 1_500_000
"""Default budget of the count estimates, in search nodes."""

PRECISION = 0.05
"""Default relative half-width of the 95% interval of a count estimate."""

REPORTED_HALF_WIDTH = 0.25
"""Widest relative half-width of a 95% interval that a report prints as an interval; a wider
estimate is reported as a proven lower bound and an order of magnitude (never an interval
that reaches down to 0)."""

LOWER_BOUND_NODES = 500_000
"""Search nodes of the enumeration that proves a lower bound when the pilot skips the exact
search (about 0.4 circuits per node on the UAV model)."""


def _progress(enabled: bool, desc: str) -> Any:
    return progress_bar(desc=desc, unit=" sets", delay=2.0, disable=not enabled, leave=False)


def _fault_rows(model: StructuralModel) -> frozenset[int]:
    return frozenset(i for i, e in enumerate(model.equations) if e.faults)


def _native(search: CircuitSearch, core: Core):
    """The compiled search over ``search``, or None for the Python reference."""
    if core == "python":
        return None
    from . import native

    if native.available():
        return native.NativeSearch(search)
    if core == "native":
        raise AnalysisError(native.status())
    return None


def core_status(core: Core = "auto") -> str:
    """Which search core ``core`` selects, as one line for reports."""
    if core == "python":
        return "Python reference search (requested)"
    from . import native

    return native.status()


def _circuit_labels(
    search: CircuitSearch, core: Core, labels: Sequence[Any] | None = None
) -> Iterator[frozenset[Any]]:
    """Every circuit of ``search`` in the search order, as a frozenset of its model rows, or of
    ``labels[row]`` when labels are given (one pass, no intermediate row sets)."""
    members = search.structure.members
    lumped = [tuple(labels[r] for r in rows) for rows in members] if labels is not None else members
    ns = _native(search, core)
    if ns is None:
        for p in search.circuits():
            yield frozenset(chain.from_iterable(lumped[k] for k in _bits(p)))
        return
    for batch in ns.row_sets():
        for t in batch:
            yield frozenset(chain.from_iterable(lumped[k] for k in t))


def mso_sets(
    model: StructuralModel,
    *,
    method: Method = "auto",
    faulty_only: bool = False,
    max_size: int | None = None,
    limit: int | None = None,
    progress: bool = False,
    core: Core = "auto",
) -> Iterator[frozenset[str]]:
    """Stream the MSO sets of ``model`` as frozensets of equation names.

    Parameters
    ----------
    model : StructuralModel
    method : {"auto", "decomposed", "closure", "krysander", "smallest"}
        See the module docstring. "auto" is "smallest" when ``max_size`` or ``limit`` is set,
        else "decomposed" (:data:`DEFAULT_METHOD`).
    faulty_only : bool
        Keep only MSOs with at least one fault-susceptible equation (paper, Sec. II-C).
    max_size : int, optional
        Only MSOs with at most this many equations (smallest first).
    limit : int, optional
        Stop after this many MSOs.
    progress : bool
        Show a progress bar when the enumeration takes more than two seconds.
    core : {"auto", "native", "python"}
        For the decomposed search: the compiled core when available (default), or the Python
        reference.

    Examples
    --------
    >>> from fdi.model.structural import model_from_rows
    >>> m = model_from_rows([["x"], ["x"], ["x"]])
    >>> sorted(sorted(s) for s in mso_sets(m))
    [['e1', 'e2'], ['e1', 'e3'], ['e2', 'e3']]
    """
    if method == "auto":
        method = "smallest" if (max_size is not None or limit is not None) else DEFAULT_METHOD
    if method not in ("decomposed", "closure", "krysander", "smallest"):
        raise AnalysisError(f"unknown MSO method '{method}'")
    names = model.equation_names
    engine = PSOEngine(model)
    faults = _fault_rows(model)
    bar = _progress(progress, "MSO sets")
    count = 0
    try:
        if method == "smallest":
            search = SmallestMSOSearch(model)
            for sol in search.enumerate(
                limit=limit, max_size=max_size, any_of=faults if faulty_only else None
            ):
                bar.update(1)
                yield frozenset(names[i] for i in sol.equations)
            return
        plus, _ = engine.plus(range(model.n_equations))
        if not plus:
            return
        gen: Iterator[frozenset[int]]
        if method == "decomposed":
            circuits = CircuitSearch(model.eq_vars, plus, frozenset(range(model.n_equations)))
            if max_size is None and not faulty_only:  # straight to names
                for s in _circuit_labels(circuits, core, names):
                    bar.update(1)
                    yield s
                    count += 1
                    if limit is not None and count >= limit:
                        return
                return
            gen = _circuit_labels(circuits, core)
        elif method == "closure":
            gen = closure_msos(engine, plus)
        else:
            gen = krysander_msos(engine, plus)
        for s in gen:
            if max_size is not None and len(s) > max_size:
                continue
            if faulty_only and not (s & faults):
                continue
            bar.update(1)
            yield frozenset(names[i] for i in s)
            count += 1
            if limit is not None and count >= limit:
                return
    finally:
        bar.close()


def _mtes_search(model: StructuralModel) -> CircuitSearch | None:
    plus, _ = PSOEngine(model).plus(range(model.n_equations))
    faults = _fault_rows(model)
    if not plus or not (plus & faults):
        return None
    return CircuitSearch(model.eq_vars, plus, faults)


def mtes_sets(
    model: StructuralModel, *, progress: bool = False, core: Core = "auto"
) -> Iterator[frozenset[str]]:
    """Stream the MTES sets (Krysander, Aslund & Frisk, DX-10 2010) as frozensets of names.

    The sets are those of the DX-10 algorithm (and of the Fault Diagnosis Toolbox's
    ``MTES()``), each once, found as the circuits of the model's matroid with the fault-free
    equations contracted by a search that splits independent parts and cuts branches whose
    forced equations are already dependent (:mod:`fdi.mso.mtes`). Memory is O(depth).

    Examples
    --------
    >>> from fdi.model.structural import model_from_rows
    >>> m = model_from_rows([["x"], ["x"], ["x"]], faults={0: "f1"})
    >>> [sorted(s) for s in mtes_sets(m)]
    [['e1', 'e2', 'e3']]
    """
    search = _mtes_search(model)
    if search is None:
        return
    bar = _progress(progress, "MTES sets")
    try:
        for s in _circuit_labels(search, core, model.equation_names):
            bar.update(1)
            yield s
    finally:
        bar.close()


@dataclass(frozen=True)
class CircuitCount:
    """An MSO or MTES count: exact, or a lower bound plus a labelled estimate.

    Attributes
    ----------
    kind : {"mso", "mtes"}
    exact : bool
    count : int or None
        The exact count, when the search finished within its node budget.
    lower_bound : int
        Sets actually enumerated (a rigorous lower bound).
    estimate : CountEstimate or None
        The randomised estimate, when the exact search did not finish.
    nodes : int
        Search nodes used, exact attempt and estimate together.
    core : str
        Which search core was used.
    seconds : float
    """

    kind: str
    exact: bool
    count: int | None
    lower_bound: int
    estimate: CountEstimate | None
    nodes: int
    core: str
    seconds: float

    @property
    def value(self) -> float:
        """The count, or the estimate (never below the lower bound)."""
        if self.exact:
            return float(self.count or 0)
        return max(self.estimate.estimate if self.estimate else 0.0, float(self.lower_bound))

    @property
    def interval(self) -> tuple[float, float]:
        """The 95% interval (a point for an exact count), never below the lower bound."""
        if self.exact or self.estimate is None:
            v = self.value
            return (v, v)
        lb = float(self.lower_bound)
        return (max(self.estimate.ci[0], lb), max(self.estimate.ci[1], lb))

    @property
    def printable_interval(self) -> bool:
        """True when the estimate's 95% interval is tight enough to report
        (:data:`REPORTED_HALF_WIDTH`); else a report gives the lower bound and the order of
        magnitude only."""
        e = self.estimate
        return e is not None and e.reliable and e.relative_half_width <= REPORTED_HALF_WIDTH + 1e-12

    @property
    def order_of_magnitude(self) -> int | None:
        """``floor(log10)`` of the estimate (None for an exact count or no reliable estimate)."""
        e = self.estimate
        if self.exact or e is None or not e.reliable:
            return None
        return math.floor(math.log10(self.value))

    def describe(self) -> str:
        """One line for reports."""
        label = "MSO" if self.kind == "mso" else "MTES"
        if self.exact:
            return f"{label} sets: {self.count} (exact, {self.seconds:.2f} s)"
        e = self.estimate
        if e is None or not e.reliable:
            return f"{label} sets: at least {self.lower_bound} (search stopped at its node budget)"
        if not self.printable_interval:
            return (
                f"{label} sets: at least {self.lower_bound:,} (proven: enumerated), of the order of "
                f"10^{self.order_of_magnitude} (ESTIMATE ~{self.value:.2g}; its 95% interval, "
                f"+-{e.relative_half_width:.0%}, is wider than the +-{REPORTED_HALF_WIDTH:.0%} a "
                f"count is reported with; {e.walks} lattice walks, seed {e.seed})"
            )
        lo, hi = self.interval
        note = "" if e.met else f"; precision {e.precision:.0%} not reached within the node budget"
        return (
            f"{label} sets: ~{self.value:.3g} (ESTIMATE, 95% CI {lo:.3g}..{hi:.3g}, "
            f"+-{e.relative_half_width:.1%}; {e.walks} lattice walks, seed {e.seed}{note})"
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form with keys prefixed by ``mso_count`` or ``mtes_count``."""
        k = f"{self.kind}_count"
        out: dict[str, Any] = {
            k: self.count if self.exact else None,
            f"{k}_exact": self.exact,
            f"{k}_lower_bound": self.lower_bound,
            f"{k}_nodes": self.nodes,
            f"{k}_seconds": round(self.seconds, 3),
        }
        if self.exact:
            return out
        e = self.estimate
        if e is not None and e.reliable and not self.printable_interval:
            out[f"{k}_estimate"] = None
            out[f"{k}_ci"] = None
            out[f"{k}_order_of_magnitude"] = self.order_of_magnitude
            out[f"{k}_rough_estimate"] = self.value
            out[f"{k}_relative_half_width"] = e.relative_half_width
            out[f"{k}_precision_met"] = False
            out[f"{k}_method"] = (
                f"LOWER BOUND (enumerated) and ORDER OF MAGNITUDE: {e.walks} importance-sampled "
                f"lattice walks, seed {e.seed}, gave a 95% interval of +-{e.relative_half_width:.0%}, "
                f"wider than the +-{REPORTED_HALF_WIDTH:.0%} a count estimate is reported with"
            )
        elif e is not None and e.reliable:
            lo, hi = self.interval
            out[f"{k}_estimate"] = self.value
            out[f"{k}_ci"] = [lo, hi]
            out[f"{k}_relative_half_width"] = e.relative_half_width
            out[f"{k}_precision_met"] = e.met
            out[f"{k}_method"] = (
                f"ESTIMATE: {e.walks} importance-sampled lattice walks in {e.strata} strata "
                f"(exact sub-lattices counted exactly), seed {e.seed}, 95% normal interval, "
                f"relative half-width {e.relative_half_width:.1%} (requested {e.precision:.0%})"
            )
        else:
            out[f"{k}_estimate"] = None
            out[f"{k}_ci"] = None
            out[f"{k}_method"] = "no reliable estimate within the node budget; lower bound only"
        return out


MSOCount = CircuitCount


class _Budget(Exception):
    pass


def _python_count(search: CircuitSearch, max_nodes: int) -> tuple[int, bool, int]:
    """``(circuits, finished, nodes)`` of the reference search within ``max_nodes`` nodes."""
    used = 0

    def tick() -> None:
        nonlocal used
        if used >= max_nodes:
            raise _Budget
        used += 1

    found = 0
    try:
        for _ in search.circuits(tick=tick):
            found += 1
    except _Budget:
        return found, False, used
    return found, True, used


def _count(
    search: CircuitSearch | None,
    kind: str,
    *,
    exact_nodes: int,
    estimate_nodes: int,
    precision: float,
    seed: int,
    core: Core,
) -> CircuitCount:
    """The counting rule of :func:`count_msos` and :func:`count_mtes`."""
    t0 = time.perf_counter()
    status = core_status(core)
    if search is None:
        return CircuitCount(kind, True, 0, 0, None, 0, status, time.perf_counter() - t0)
    ns = _native(search, core)
    # a pilot of 64 walks skips an exact search that cannot finish (it needs at least one
    # node per circuit); walk means are skewed low on heavy tails, so this errs towards trying
    pilot = estimate_circuit_count(search, seed=seed, precision=1.0, max_nodes=0, min_walks=64, core=core)
    nodes = pilot.nodes
    # the pilot skips an exact search that cannot finish; a shorter enumeration still proves
    # a lower bound (every circuit it meets is one, each once)
    attempt = exact_nodes if pilot.estimate <= 10 * exact_nodes else min(exact_nodes, LOWER_BOUND_NODES)
    if ns is not None:
        found, finished, used = ns.count(attempt)
    else:
        found, finished, used = _python_count(search, attempt)
    nodes += used
    if finished:
        return CircuitCount(kind, True, found, found, None, nodes, status, time.perf_counter() - t0)
    est = estimate_circuit_count(search, seed=seed, precision=precision, max_nodes=estimate_nodes, core=core)
    nodes += est.nodes
    # the exactly counted part of the estimate is a lower bound too (each circuit's weights
    # over all lattice paths sum to one, and it holds part of them)
    found = max(found, math.floor(est.exact_part + 1e-9))
    return CircuitCount(kind, False, None, found, est, nodes, status, time.perf_counter() - t0)


def count_msos(
    model: StructuralModel,
    *,
    exact_nodes: int = EXACT_NODES,
    estimate_nodes: int = ESTIMATE_NODES,
    precision: float = PRECISION,
    seed: int = 0,
    core: Core = "auto",
) -> CircuitCount:
    """Count the MSO sets: exactly if the decomposed search finishes within ``exact_nodes``
    search nodes, else a lower bound and an estimate to ``precision`` (relative half-width of
    its 95% interval) within ``estimate_nodes`` nodes.

    Budgets are node counts, not seconds, so the answer depends on the seed only, never on the
    machine. A pilot of 64 walks skips the exact search when even the lower end of its
    interval exceeds ``exact_nodes`` (the search needs at least one node per MSO). The
    estimator is :func:`fdi.mso.estimate.estimate_circuit_count`.

    Examples
    --------
    >>> from fdi.testing.synthetic import chain_model
    >>> count_msos(chain_model(40, 5)).count
    15
    """
    plus, _ = PSOEngine(model).plus(range(model.n_equations))
    search = CircuitSearch(model.eq_vars, plus, frozenset(range(model.n_equations))) if plus else None
    return _count(
        search,
        "mso",
        exact_nodes=exact_nodes,
        estimate_nodes=estimate_nodes,
        precision=precision,
        seed=seed,
        core=core,
    )


def count_mtes(
    model: StructuralModel,
    *,
    exact_nodes: int = EXACT_NODES,
    estimate_nodes: int = ESTIMATE_NODES,
    precision: float = PRECISION,
    seed: int = 0,
    core: Core = "auto",
) -> CircuitCount:
    """Count the MTES sets by the rule of :func:`count_msos` (the circuits of ``M / N``)."""
    return _count(
        _mtes_search(model),
        "mtes",
        exact_nodes=exact_nodes,
        estimate_nodes=estimate_nodes,
        precision=precision,
        seed=seed,
        core=core,
    )


__all__ = [
    "DEFAULT_METHOD",
    "LOWER_BOUND_NODES",
    "REPORTED_HALF_WIDTH",
    "CircuitCount",
    "CountEstimate",
    "ILPSolution",
    "MSOCount",
    "MSOCountEstimate",
    "PSOEngine",
    "SmallestMSOSearch",
    "core_status",
    "count_msos",
    "count_mtes",
    "mso_sets",
    "mtes_sets",
]
