"""Sensor placement: which unknowns to measure so that faults become detectable and isolable.

A new sensor on an unknown ``x`` is the equation ``y_x = x`` with a new known signal ``y_x``;
it is fault-free and solvable for ``x`` (``var_s = {x}``: the measured signal is known, so
``x`` is the only unknown to solve for). Every diagnosis *requirement* is monotone in the set
``S`` of added sensors (more equations only add redundancy):

* ``detect f``: fault ``f`` is detectable in ``M + S``;
* ``isolate f from g``: ``f`` is detectable in ``M + S`` without the equations of ``g``
  (Krysander and Frisk 2008, Theorem 2; the paper's Fig. 1 reading of isolability).

A requirement is therefore described by its *family*, the inclusion-minimal sensor sets that
meet it, and a sensor set meets a goal iff it contains a member of every family. Three bases
decide "detectable":

``mixed``
    A fault equation lies in the over-determined part M+ (Krysander and Frisk 2008; the
    Fault Diagnosis Toolbox's ``SensorPlacementDetectability``/``Isolability``).
``int``
    The same under integral causality (Frisk et al. 2012, :mod:`fdi.diagnosability`).
``realizable``
    A *valid residual generator* exists: an MSO holding a fault equation (and none of the
    decoupled fault's), with a residual equation such that the rest is matched on var_s edges
    only and every differentiation equation to its integrated variable
    (:class:`~fdi.mso.smallest.SmallestMSOSearch` with ``valid_only=True``).

Families on the structural bases come from the dualize-and-advance enumeration of the minimal
true sets of a monotone predicate (Gunopulos et al. 2003) over the DM-based tests; single
sensors are tried first, which is all Krysander and Frisk's Theorem 3 needs for a model with
no under-determined part. Realizable families come from the integer program of valid MSOs
with priced sensor rows, each optimum cut off with a no-good cut on its sensors. A goal's
sensor sets are the optima of a small covering ILP, enumerated in nondecreasing cost with
no-good cuts; for the realizable basis the covering starts from the (weaker) integral
families and replaces a family by its realizable one only when a proposed set fails it.

References
----------
M. Krysander and E. Frisk, "Sensor placement for fault diagnosis", IEEE Trans. SMC-A 38(6),
2008.
E. Frisk, A. Bregon, J. Aslund, M. Krysander, B. Pulido and G. Biswas, "Diagnosability
analysis considering causal interpretations for differential constraints", IEEE Trans. SMC-A
42(5), 2012.
D. Gunopulos, R. Khardon, H. Mannila, S. Saluja, H. Toivonen and R. S. Sharma, "Discovering
all most specific sentences", ACM Trans. Database Systems 28(2), 2003.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp
from tqdm import tqdm

from .diagnosability import isolability, overdetermined_rows
from .errors import AnalysisError, did_you_mean
from .model.structural import Equation, StructuralModel
from .mso.smallest import SmallestMSOSearch

Basis = Literal["mixed", "int", "realizable"]
BASES: tuple[str, ...] = ("mixed", "int", "realizable")
Goal = Literal["detectability", "isolability"]
Objective = Literal["all", "cheapest"]
SENSOR_GROUP = "new sensors"


@dataclass(frozen=True)
class SensorCandidate:
    """An unknown that could be measured, and what the sensor costs.

    Attributes
    ----------
    variable : str
        An unknown of the model.
    cost : float
        Price of the sensor (any unit: money, mass, effort); finite and >= 0.
    note : str
        What the sensor would be, for reports.
    """

    variable: str
    cost: float = 1.0
    note: str = ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"variable": self.variable, "cost": self.cost, **({"note": self.note} if self.note else {})}


@dataclass(frozen=True, order=True)
class Requirement:
    """Detect ``fault``; with ``decoupled`` set, isolate ``fault`` from that fault."""

    fault: str
    decoupled: str = ""

    @property
    def label(self) -> str:
        """``"f"`` or ``"f|g"`` (f isolated from g)."""
        return f"{self.fault}|{self.decoupled}" if self.decoupled else self.fault

    def to_dict(self) -> dict[str, str]:
        """JSON-ready form."""
        return {"fault": self.fault, **({"isolated_from": self.decoupled} if self.decoupled else {})}


# ---------------------------------------------------------------------------------- inputs
def sensor_candidates(
    model: StructuralModel,
    candidates: Mapping[str, float] | Iterable[str | SensorCandidate] | None = None,
) -> tuple[SensorCandidate, ...]:
    """Validated candidate locations; ``None`` means every unknown at cost 1 (FDT's default).

    Raises
    ------
    AnalysisError
        For a variable that is not an unknown of the model, a duplicate, or a negative or
        non-finite cost.
    """
    if candidates is None:
        return tuple(SensorCandidate(x) for x in model.unknowns)
    if isinstance(candidates, Mapping):
        items: list[SensorCandidate] = [SensorCandidate(str(k), v) for k, v in candidates.items()]
    else:
        items = [c if isinstance(c, SensorCandidate) else SensorCandidate(str(c)) for c in candidates]
    known = set(model.unknowns)
    seen: set[str] = set()
    for c in items:
        if c.variable not in known:
            what = "a known signal" if c.variable in model.knowns else "not a variable of the model"
            raise AnalysisError(
                f"sensor candidate '{c.variable}' is {what}; candidates must be unknowns of model "
                f"'{model.name}'{did_you_mean(c.variable, model.unknowns)}"
            )
        if c.variable in seen:
            raise AnalysisError(f"sensor candidate '{c.variable}' is listed twice")
        seen.add(c.variable)
        if isinstance(c.cost, bool) or not isinstance(c.cost, (int, float)) or not math.isfinite(c.cost):
            raise AnalysisError(
                f"sensor candidate '{c.variable}': cost must be a finite number, got {c.cost!r}"
            )
        if c.cost < 0:
            raise AnalysisError(f"sensor candidate '{c.variable}': cost must be >= 0, got {c.cost:g}")
    return tuple(items)


def sensor_equation_name(model: StructuralModel, variable: str) -> tuple[str, str]:
    """``(equation, signal)`` names of a new sensor on ``variable``, unused in ``model``."""
    taken = set(model.equation_names) | set(model.knowns) | set(model.unknowns)
    k = 0
    while True:
        suffix = f"_{k}" if k else ""
        eq, sig = f"new_{variable}{suffix}", f"y_new_{variable}{suffix}"
        if eq not in taken and sig not in taken:
            return eq, sig
        k += 1


def add_sensors(model: StructuralModel, variables: Iterable[str]) -> StructuralModel:
    """The model with a fault-free sensor equation ``y_x = x`` (var_s ``{x}``) per variable.

    The equations are appended in the given order, named by :func:`sensor_equation_name`.

    Examples
    --------
    >>> from fdi.model.structural import model_from_rows
    >>> m = add_sensors(model_from_rows([["x", "z"]]), ["z"])
    >>> m.equations[-1]
    Equation(name='new_z', unknowns=('z',), knowns=('y_new_z',), faults=(), solvable=('z',), derivative_of=None, group='new sensors')
    """
    eqs = list(model.equations)
    current = model
    for x in variables:
        if x not in model.var_index:
            raise AnalysisError(f"cannot measure '{x}': not an unknown{did_you_mean(x, model.unknowns)}")
        name, signal = sensor_equation_name(current, x)
        eqs.append(Equation(name, (x,), (signal,), (), (x,), None, SENSOR_GROUP))
        current = StructuralModel(tuple(eqs), name=model.name, symbolic=model.symbolic)
    return current


def requirements(
    model: StructuralModel,
    goal: Goal = "detectability",
    *,
    faults: Iterable[str] | None = None,
    pairs: Iterable[tuple[str, str]] | None = None,
) -> tuple[Requirement, ...]:
    """The requirements of a goal: detect every fault of ``faults`` (default: all) and, for
    ``"isolability"``, isolate every ordered pair of ``pairs`` (default: all pairs of
    ``faults``)."""
    if goal not in ("detectability", "isolability"):
        raise AnalysisError(f"unknown goal '{goal}'; use detectability or isolability")
    fs = list(model.faults if faults is None else faults)
    for f in fs:
        if f not in model.fault_equations:
            raise AnalysisError(f"unknown fault '{f}'{did_you_mean(str(f), model.faults)}")
    out = [Requirement(f) for f in dict.fromkeys(fs)]
    if goal == "isolability":
        ps = [(a, b) for a in fs for b in fs if a != b] if pairs is None else list(pairs)
        for a, b in ps:
            for f in (a, b):
                if f not in model.fault_equations:
                    raise AnalysisError(f"unknown fault '{f}'{did_you_mean(str(f), model.faults)}")
            if a == b:
                raise AnalysisError(f"a fault cannot be isolated from itself ('{a}')")
        out += [Requirement(a, b) for a, b in dict.fromkeys(ps)]
    return tuple(out)


# ---------------------------------------------------------------------------------- oracle
class PlacementOracle:
    """Decides requirements on the model with every candidate sensor appended (rows cached).

    Parameters
    ----------
    model : StructuralModel
    candidates : sequence of SensorCandidate
    time_limit : float
        Seconds per ILP solve of the realizable basis (a generous bound, not a budget).
    """

    def __init__(
        self, model: StructuralModel, candidates: Sequence[SensorCandidate], *, time_limit: float = 120.0
    ) -> None:
        self.model = model
        self.candidates = tuple(candidates)
        self.cost = {c.variable: float(c.cost) for c in self.candidates}
        self.full = add_sensors(model, [c.variable for c in self.candidates])
        n = model.n_equations
        self.sensor_row = {c.variable: n + k for k, c in enumerate(self.candidates)}
        self.base_rows = frozenset(range(n))
        self.time_limit = time_limit
        self._memo: dict[tuple[Requirement, frozenset[str], str], bool] = {}
        self._search: SmallestMSOSearch | None = None
        #: valid MSOs found so far: (rows, sensors used); each serves many requirements
        self.valid_msos: list[tuple[frozenset[int], frozenset[str]]] = []
        self._failed: dict[Requirement, list[frozenset[str]]] = {}
        self.ilp_solves = 0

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
            self._memo[key] = (
                self._realizable(req, s) if basis == "realizable" else self._structural(req, s, basis)
            )
        return self._memo[key]

    def _structural(self, req: Requirement, sensors: frozenset[str], basis: str) -> bool:
        plus = overdetermined_rows(self.full, self.rows(req, sensors), basis)  # type: ignore[arg-type]
        return any(r in plus for r in self.fault_rows(req.fault))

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
        if not self._structural(req, sensors, "int"):
            return False  # a valid generator is integrally causal
        if self._search is None:
            self._search = SmallestMSOSearch(self.full, valid_only=True, time_limit=self.time_limit)
        forbid = set(self.full.fault_equations.get(req.decoupled, ())) if req.decoupled else set()
        forbid |= {r for x, r in self.sensor_row.items() if x not in sensors}
        sol = self._solve(self._search, req, any_of=sorted(self.fault_rows(req.fault)), forbid=sorted(forbid))
        if sol is None:
            self._failed.setdefault(req, []).append(sensors)
            return False
        self._record(sol.equations)
        return True

    def _solve(self, search: SmallestMSOSearch, req: Requirement, **kw: Any) -> Any:
        """One ILP solve; reaching the time limit is an error, never a silent "infeasible"."""
        self.ilp_solves += 1
        t0 = time.perf_counter()
        sol = search.solve(**kw)
        if sol is None and time.perf_counter() - t0 >= 0.99 * self.time_limit:
            raise AnalysisError(
                f"the valid-generator ILP for {req.label} reached its {self.time_limit:g} s limit; "
                "raise PlacementOracle(time_limit=...) or give fewer candidates"
            )
        return sol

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
        if not self._structural(req, frozenset(self.sensor_row), "int"):
            return ()
        if self.holds(req, (), "realizable"):
            return (frozenset(),)
        positive = [c for c in self.cost.values() if c > 0]
        tie = 1e-3 * (min(positive) if positive else 1.0)
        weight = (self.full.n_equations + 1) / tie
        row_costs = {r: weight * (self.cost[x] + tie) + 1.0 for x, r in self.sensor_row.items()}
        search = SmallestMSOSearch(
            self.full, valid_only=True, time_limit=self.time_limit, row_costs=row_costs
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
        return _minimal(found)


# ---------------------------------------------------------------------------------- families
def _minimal(sets: Iterable[frozenset[str]]) -> tuple[frozenset[str], ...]:
    """The inclusion-minimal members, smallest first, then alphabetical."""
    uniq = sorted(set(sets), key=lambda s: (len(s), sorted(s)))
    out: list[frozenset[str]] = []
    for s in uniq:
        if not any(t <= s for t in out):
            out.append(s)
    return tuple(out)


def minimal_hitting_sets(family: Sequence[frozenset[str]]) -> list[frozenset[str]]:
    """All minimal sets meeting every member of ``family`` (Berge's incremental method).

    Examples
    --------
    >>> sorted(sorted(h) for h in minimal_hitting_sets([frozenset("ab"), frozenset("bc")]))
    [['a', 'c'], ['b']]
    """
    hs: list[frozenset[str]] = [frozenset()]
    for f in family:
        grown = [h for h in hs if h & f] + [h | {x} for h in hs if not h & f for x in sorted(f)]
        hs = list(_minimal(grown))
    return hs


def minimal_true_sets(
    universe: Iterable[str],
    holds: Callable[[frozenset[str]], bool],
    *,
    singles: Iterable[str] | None = None,
) -> tuple[frozenset[str], ...]:
    """All inclusion-minimal sets ``S`` of ``universe`` with ``holds(S)``, for monotone ``holds``.

    Dualize and advance (Gunopulos et al. 2003): any minimal true set not yet found lies in
    the complement of a minimal hitting set of the found ones; a true complement is shrunk to
    a new minimal set, and when every complement is false the list is complete. The
    singletons of ``singles`` (default: all) are tested first; leaving one out costs time,
    never an answer.

    Examples
    --------
    >>> need = [frozenset("a"), frozenset("bc")]
    >>> [sorted(s) for s in minimal_true_sets("abcd", lambda s: any(t <= s for t in need))]
    [['a'], ['b', 'c']]
    """
    u = frozenset(universe)
    if holds(frozenset()):
        return (frozenset(),)
    if not holds(u):
        return ()
    found = [
        frozenset([x]) for x in sorted(u if singles is None else set(singles) & u) if holds(frozenset([x]))
    ]
    while True:
        for h in minimal_hitting_sets(found):
            rest = u - h
            if holds(rest):
                s = set(rest)
                for x in sorted(rest):
                    if holds(frozenset(s - {x})):
                        s.discard(x)
                found.append(frozenset(s))
                break
        else:
            return _minimal(found)


def requirement_family(oracle: PlacementOracle, req: Requirement, basis: Basis) -> tuple[frozenset[str], ...]:
    """The minimal sensor sets meeting ``req`` on ``basis`` (empty tuple: unreachable)."""
    if basis == "realizable":
        return oracle.realizable_family(req)
    universe = [c.variable for c in oracle.candidates]
    plus = overdetermined_rows(oracle.full, oracle.rows(req, ()), basis)
    inside = {v for r in plus for v in oracle.full.equations[r].unknowns}
    outside = [x for x in universe if x not in inside]
    if basis == "mixed":
        # A sensor on an unknown of M+ lies in the span of M+ in the transversal matroid
        # whose circuits are the MSO sets: it never frees a coloop, alone or with others.
        universe = outside
    return minimal_true_sets(universe, lambda s: oracle.holds(req, s, basis), singles=outside)


# ---------------------------------------------------------------------------------- covering
def _cover_ilp(
    families: Sequence[Sequence[frozenset[str]]],
    cost: Mapping[str, float],
    excluded: Sequence[frozenset[str]],
) -> frozenset[str] | None:
    """Cheapest set containing a member of every family and no excluded set (None if none)."""
    fams = [f for f in families if frozenset() not in f]
    if any(not f for f in fams):
        return None
    if not fams:
        return frozenset() if not any(not e for e in excluded) else None
    elems = sorted({x for f in fams for t in f for x in t})
    zi = {x: k for k, x in enumerate(elems)}
    multi = sorted({t for f in fams for t in f if len(t) > 1}, key=sorted)
    wi = {t: len(elems) + k for k, t in enumerate(multi)}
    n = len(elems) + len(multi)
    rows, lo, hi = [], [], []
    for f in fams:
        v = np.zeros(n)
        for t in f:
            v[zi[next(iter(t))] if len(t) == 1 else wi[t]] = 1.0
        rows.append(v)
        lo.append(1.0)
        hi.append(np.inf)
    for t in multi:
        for x in t:
            v = np.zeros(n)
            v[wi[t]], v[zi[x]] = 1.0, -1.0
            rows.append(v)
            lo.append(-np.inf)
            hi.append(0.0)
    for s in excluded:
        if not s <= set(elems):
            continue  # it holds an element no family needs: never chosen again anyway
        v = np.zeros(n)
        v[[zi[x] for x in s]] = 1.0
        rows.append(v)
        lo.append(-np.inf)
        hi.append(len(s) - 1.0)
    top = max([cost[x] for x in elems] + [1.0])
    c = np.zeros(n)
    c[: len(elems)] = [cost[x] + 1e-6 * top for x in elems]  # a tie cost keeps optima minimal
    res = milp(
        c,
        constraints=LinearConstraint(np.array(rows), lo, hi),
        integrality=np.ones(n),
        bounds=Bounds(0, 1),
        options={"disp": False, "mip_rel_gap": 1e-9},
    )
    if res.status != 0 or res.x is None:
        return None
    chosen = {elems[k] for k in range(len(elems)) if res.x[k] > 0.5}
    for x in sorted(chosen, key=lambda x: -cost[x]):  # guard against solver tolerance
        if all(any(t <= chosen - {x} for t in f) for f in fams):
            chosen.discard(x)
    return frozenset(chosen)


def _product_covers(
    families: Sequence[Sequence[frozenset[str]]], cost: Mapping[str, float], cap: int
) -> list[frozenset[str]] | None:
    """Every minimal cover, cheapest first, by a product over the families; None beyond ``cap``."""
    fams = [f for f in families if frozenset() not in f]
    if any(not f for f in fams):
        return []
    covers = [frozenset[str]()]
    for f in sorted(fams, key=len):
        grown: list[frozenset[str]] = []
        for c in covers:
            grown.extend([c] if any(t <= c for t in f) else [c | t for t in f])
        covers = list(_minimal(grown))
        if len(covers) > cap:
            return None
    return sorted(covers, key=lambda c: (_cost(c, cost), len(c), sorted(c)))


class _Covers:
    """The next cheapest minimal cover of the families that is not accepted yet.

    Small instances are enumerated once per family list (a product, exact and fast); large
    ones go to the covering ILP with no-good cuts on the accepted covers.
    """

    def __init__(self, cost: Mapping[str, float], cap: int = 2000) -> None:
        self.cost, self.cap = cost, cap
        self._key: int | None = None
        self._list: list[frozenset[str]] | None = None

    def next(
        self, families: Sequence[Sequence[frozenset[str]]], accepted: Sequence[frozenset[str]]
    ) -> frozenset[str] | None:
        if self._key != len(families):  # families are only ever added
            self._key, self._list = len(families), _product_covers(families, self.cost, self.cap)
        if self._list is None:
            return _cover_ilp(families, self.cost, accepted)
        done = set(accepted)
        return next((c for c in self._list if c not in done), None)


def cover_sets(
    families: Sequence[Sequence[frozenset[str]]],
    cost: Mapping[str, float],
    *,
    objective: Objective = "all",
    limit: int | None = 50,
) -> tuple[list[frozenset[str]], bool]:
    """Minimal sets containing a member of every family, in nondecreasing cost.

    Returns the sets and whether the list is complete (all minimal sets, or all cheapest).

    Examples
    --------
    >>> fams = [[frozenset("a"), frozenset("b")], [frozenset("b"), frozenset("c")]]
    >>> sets, complete = cover_sets(fams, {"a": 1, "b": 3, "c": 1})
    >>> [sorted(s) for s in sets], complete
    ([['a', 'c'], ['b']], True)
    """
    out: list[frozenset[str]] = []
    source = _Covers(cost)
    while limit is None or len(out) < limit:
        s = source.next(families, out)
        if s is None:
            return out, True
        if objective == "cheapest" and out and _cost(s, cost) > _cost(out[0], cost) * (1 + 1e-9) + 1e-12:
            return out, True
        out.append(s)
    return out, source.next(families, out) is None


def _cost(s: Iterable[str], cost: Mapping[str, float]) -> float:
    return float(sum(cost[x] for x in s))


# ---------------------------------------------------------------------------------- results
@dataclass(frozen=True)
class SensorGain:
    """What one sensor adds to the model on its own.

    Attributes
    ----------
    sensor : str
    cost : float
    detectable : dict of str to tuple of str
        Per causality (``mixed``, ``int``), faults it makes detectable.
    isolable_pairs : dict of str to int
        Per causality, ordered fault pairs it makes isolable.
    """

    sensor: str
    cost: float
    detectable: Mapping[str, tuple[str, ...]]
    isolable_pairs: Mapping[str, int]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "sensor": self.sensor,
            "cost": self.cost,
            "newly_detectable": {k: list(v) for k, v in self.detectable.items()},
            "isolable_pairs_gained": dict(self.isolable_pairs),
        }


@dataclass(frozen=True)
class SensorSet:
    """A minimal sensor set and what it gives, in mixed and in integral causality.

    Attributes
    ----------
    sensors : tuple of str
    cost : float
    detectable : dict of str to tuple of str
        Per causality, the detectable faults of the model with these sensors.
    isolable_pairs : dict of str to int
        Per causality, ordered pairs ``(f, g)`` with ``f`` isolable from ``g``.
    gain : dict of str to int
        Per causality, isolable ordered pairs gained over the model as it is.
    per_sensor : tuple of SensorGain
        Each sensor on its own.
    needed_for : dict of str to tuple of Requirement
        Per sensor, the requirements (among those whose families were computed) that the set
        without it misses: why the sensor is in the set.
    realizable : bool or None
        True if every requirement the set is meant to serve gets a valid residual generator
        (None: not checked).
    served : int or None
        How many of those requirements get one.
    unserved : tuple of Requirement
        The requirements it meets structurally but not with a valid residual generator.
    """

    sensors: tuple[str, ...]
    cost: float
    detectable: Mapping[str, tuple[str, ...]]
    isolable_pairs: Mapping[str, int]
    gain: Mapping[str, int]
    per_sensor: tuple[SensorGain, ...]
    realizable: bool | None = None
    served: int | None = None
    unserved: tuple[Requirement, ...] = ()
    needed_for: Mapping[str, tuple[Requirement, ...]] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "sensors": list(self.sensors),
            "cost": self.cost,
            "detectable": {k: list(v) for k, v in self.detectable.items()},
            "isolable_pairs": dict(self.isolable_pairs),
            "isolable_pairs_gained": dict(self.gain),
            "per_sensor": [
                {**g.to_dict(), "needed_for": [r.to_dict() for r in self.needed_for.get(g.sensor, ())]}
                for g in self.per_sensor
            ],
            "realizable": self.realizable,
            "served_by_valid_generators": self.served,
            "unserved_by_valid_generators": [r.to_dict() for r in self.unserved],
        }


@dataclass(frozen=True)
class SensorPlacement:
    """The minimal sensor sets of one goal on one basis.

    Attributes
    ----------
    model : str
    goal : {"detectability", "isolability"}
    basis : {"mixed", "int", "realizable"}
    candidates : tuple of SensorCandidate
    requirements : tuple of Requirement
        The requirements of the goal that the model as it is does not meet.
    unreachable : tuple of Requirement
        Those that no set of candidates meets (left out of the goal).
    families : dict of Requirement to tuple of tuple of str
        Minimal sensor sets per requirement (as far as they were computed: on the realizable
        basis a family is the integral one until a proposed set fails it).
    sets : tuple of SensorSet
        Minimal sets meeting every reachable requirement, cheapest first.
    complete : bool
        True if ``sets`` holds every minimal set (``objective="all"``) or every cheapest one.
    baseline : dict
        Detectable faults and isolable pairs of the model as it is, per causality.
    stats : dict
        Seconds, ILP solves, predicate evaluations.
    """

    model: str
    goal: str
    basis: str
    candidates: tuple[SensorCandidate, ...]
    requirements: tuple[Requirement, ...]
    unreachable: tuple[Requirement, ...]
    families: Mapping[Requirement, tuple[tuple[str, ...], ...]]
    sets: tuple[SensorSet, ...]
    complete: bool
    baseline: Mapping[str, Any] = field(default_factory=dict)
    stats: Mapping[str, Any] = field(default_factory=dict)

    @property
    def sensor_sets(self) -> list[frozenset[str]]:
        """The sets as frozensets, cheapest first."""
        return [frozenset(s.sensors) for s in self.sets]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (what ``testbed analyze --sensor-placement --json`` prints)."""
        return {
            "model": self.model,
            "goal": self.goal,
            "basis": self.basis,
            "candidates": len(self.candidates),
            "requirements": [r.to_dict() for r in self.requirements],
            "unreachable": [r.to_dict() for r in self.unreachable],
            "complete": self.complete,
            "baseline": dict(self.baseline),
            "sets": [s.to_dict() for s in self.sets],
            "stats": dict(self.stats),
        }

    def summary(self, *, max_sets: int = 20) -> str:
        """Readable lines: the requirements and every set with its cost and gain."""
        req = [r for r in self.requirements if r not in self.unreachable]
        n_det = sum(not r.decoupled for r in req)
        lines = [
            f"sensor placement for {self.goal} ({self.basis}): {len(self.candidates)} candidate locations, "
            f"{n_det} faults to make detectable, {len(req) - n_det} fault pairs to make isolable"
        ]
        if self.unreachable:
            lines.append(f"  out of reach with these candidates: {_labels(self.unreachable)}")
        if not req:
            lines.append("  nothing to add: the model already meets the goal")
            return "\n".join(lines)
        more = "" if self.complete else " (more exist)"
        lines.append(f"  {len(self.sets)} minimal sensor set(s){more}, cheapest first:")
        notes = {c.variable: c.note for c in self.candidates}
        n_faults = self.baseline.get("faults", "?")
        for s in self.sets[:max_sets]:
            gain = ", ".join(f"{k} +{v}" for k, v in s.gain.items())
            det = ", ".join(f"{k} {len(v)}/{n_faults}" for k, v in s.detectable.items())
            lines.append(
                f"    {{{', '.join(s.sensors)}}} cost {s.cost:g}: detectable {det}; isolable pairs {gain}"
            )
            if s.realizable is not None:
                lines.append(
                    f"      valid residual generators for {s.served} of {len(req)} requirements"
                    + ("" if s.realizable else f"; none for {_labels(s.unserved)}")
                )
            for g in s.per_sensor:
                gains = ", ".join(f"{k} +{v}" for k, v in g.isolable_pairs.items())
                found = sorted(set().union(*g.detectable.values())) if g.detectable else []
                what = f" ({notes[g.sensor]})" if notes.get(g.sensor) else ""
                need = s.needed_for.get(g.sensor, ())
                lines.append(
                    f"      {g.sensor}{what}, cost {g.cost:g}, alone: pairs {gains}"
                    + (f"; detects {', '.join(found)}" if found else "")
                    + (f"; needed for {_labels(need, 6)}" if need else "")
                )
        if len(self.sets) > max_sets:
            lines.append(f"    ... {len(self.sets) - max_sets} more (see --json)")
        return "\n".join(lines)


def _labels(reqs: Iterable[Requirement], cap: int = 12) -> str:
    reqs = list(reqs)
    txt = ", ".join(r.label for r in reqs[:cap])
    return txt + (f" and {len(reqs) - cap} more" if len(reqs) > cap else "")


# ---------------------------------------------------------------------------------- evaluation
class _Evaluator:
    """Detectability and isolability of the model plus sensors, cached per sensor set."""

    def __init__(self, oracle: PlacementOracle) -> None:
        self.oracle = oracle
        self._cache: dict[frozenset[str], dict[str, tuple[tuple[str, ...], int]]] = {}

    def of(self, sensors: frozenset[str]) -> dict[str, tuple[tuple[str, ...], int]]:
        if sensors not in self._cache:
            m = add_sensors(self.oracle.model, sorted(sensors))
            out = {}
            for c in ("mixed", "int"):
                plus = overdetermined_rows(m, causality=c)
                det = tuple(f for f in m.faults if any(r in plus for r in m.fault_equations[f]))
                out[c] = (det, isolability(m, causality=c).n_isolable_pairs)
            self._cache[sensors] = out
        return self._cache[sensors]

    def sensor_set(self, sensors: frozenset[str]) -> SensorSet:
        base, now = self.of(frozenset()), self.of(sensors)
        per = []
        for x in sorted(sensors):
            alone = self.of(frozenset([x]))
            per.append(
                SensorGain(
                    x,
                    self.oracle.cost[x],
                    {c: tuple(f for f in alone[c][0] if f not in base[c][0]) for c in alone},
                    {c: alone[c][1] - base[c][1] for c in alone},
                )
            )
        return SensorSet(
            tuple(sorted(sensors)),
            _cost(sensors, self.oracle.cost),
            {c: v[0] for c, v in now.items()},
            {c: v[1] for c, v in now.items()},
            {c: now[c][1] - base[c][1] for c in now},
            tuple(per),
        )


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
    ev = _Evaluator(oracle)
    bar = tqdm(cands, desc="sensor gains", delay=2.0, disable=not progress, leave=False)
    return tuple(ev.sensor_set(frozenset([c.variable])).per_sensor[0] for c in bar)


# ---------------------------------------------------------------------------------- placement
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
    bar = tqdm(reqs, desc=f"placement ({basis})", delay=2.0, disable=not progress, leave=False)
    pending = tuple(r for r in bar if not oracle.holds(r, (), basis))
    unreachable = tuple(r for r in pending if not oracle.holds(r, everything, basis))
    active = [r for r in pending if r not in unreachable]
    families: dict[Requirement, tuple[frozenset[str], ...]] = {}
    # mixed families are cheap (few singletons outside M+), a realizable one costs an ILP per member
    batch = {"mixed": len(active), "int": 8, "realizable": 3}[basis]
    sets, complete = _lazy_covers(oracle, active, basis, families, objective, limit, batch)
    ev = _Evaluator(oracle)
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
) -> tuple[list[frozenset[str]], bool]:
    """Minimal covers of every active requirement, with families computed only when needed.

    The covers of the families computed so far are a relaxation of the goal: the cheapest one
    is checked against every other requirement (one predicate each), and a few that fail get
    their families before the next round. An accepted cover is minimal, since each proper
    subset misses a computed family, and covers come in nondecreasing cost; most isolation
    requirements are implied by the others and never need a family.
    """
    out: list[frozenset[str]] = []
    source = _Covers(oracle.cost)
    while limit is None or len(out) < limit:
        s = source.next(list(families.values()), out)
        if s is None:
            return out, True
        if (
            objective == "cheapest"
            and out
            and _cost(s, oracle.cost) > _cost(out[0], oracle.cost) * (1 + 1e-9)
        ):
            return out, True
        failed = [r for r in active if r not in families and not oracle.holds(r, s, basis)]
        if not failed:
            out.append(s)
            continue
        failed.sort(key=lambda r: bool(r.decoupled))  # detection first: the strongest
        for r in failed[: max(1, batch)]:
            families[r] = requirement_family(oracle, r, basis)
    return out, source.next(list(families.values()), out) is None


@dataclass(frozen=True)
class PlacementComparison:
    """Where the realizable answer differs from a structural one (same goal and candidates).

    Attributes
    ----------
    structural, realizable : SensorPlacement
    without_valid_generator : tuple of tuple of str
        Structural sets that give some requirement no valid residual generator.
    realizable_only : tuple of tuple of str
        Realizable sets that are not minimal structural sets (they need more sensors).
    lost : tuple of Requirement
        Requirements reachable structurally, out of reach of valid generators.
    """

    structural: SensorPlacement
    realizable: SensorPlacement
    without_valid_generator: tuple[tuple[str, ...], ...]
    realizable_only: tuple[tuple[str, ...], ...]
    lost: tuple[Requirement, ...]

    @property
    def differs(self) -> bool:
        """True if the two answers are not the same family of sets."""
        return set(self.structural.sensor_sets) != set(self.realizable.sensor_sets) or bool(self.lost)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "differs": self.differs,
            "structural_basis": self.structural.basis,
            "structural_sets_without_valid_generator": [list(s) for s in self.without_valid_generator],
            "realizable_sets_not_structurally_minimal": [list(s) for s in self.realizable_only],
            "lost_requirements": [r.to_dict() for r in self.lost],
        }

    def summary(self) -> str:
        """One paragraph."""
        if not self.differs:
            return (
                f"realizable placement = {self.structural.basis} placement (every set gives valid generators)"
            )
        lines = [f"realizable placement differs from {self.structural.basis} placement:"]
        if set(self.structural.sensor_sets) == set(self.realizable.sensor_sets):
            lines.append("  the same sets, and each gives valid generators for what it serves")
        for s in self.without_valid_generator:
            lines.append(f"  {{{', '.join(s)}}} gives no valid residual generator for some requirement")
        for s in self.realizable_only:
            lines.append(f"  {{{', '.join(s)}}} is needed instead (realizable only)")
        if self.lost:
            lines.append(f"  out of reach of valid generators: {_labels(self.lost)}")
        return "\n".join(lines)


def compare_placements(structural: SensorPlacement, realizable: SensorPlacement) -> PlacementComparison:
    """Compare a structural placement with the realizable one of the same goal."""
    ss = set(structural.sensor_sets)
    bad = tuple(s.sensors for s in structural.sets if s.realizable is False)
    only = tuple(s.sensors for s in realizable.sets if frozenset(s.sensors) not in ss)
    lost = tuple(r for r in realizable.unreachable if r not in structural.unreachable)
    return PlacementComparison(structural, realizable, bad, only, lost)


__all__ = [
    "BASES",
    "PlacementComparison",
    "PlacementOracle",
    "Requirement",
    "SensorCandidate",
    "SensorGain",
    "SensorPlacement",
    "SensorSet",
    "add_sensors",
    "compare_placements",
    "cover_sets",
    "minimal_hitting_sets",
    "minimal_true_sets",
    "requirement_family",
    "requirements",
    "sensor_candidates",
    "sensor_equation_name",
    "sensor_gains",
    "sensor_placement",
]
