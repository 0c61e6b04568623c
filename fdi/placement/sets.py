"""Set algebra of placement: minimal true sets of a monotone predicate, hitting sets, covers.

References
----------
D. Gunopulos, R. Khardon, H. Mannila, S. Saluja, H. Toivonen and R. S. Sharma, "Discovering
all most specific sentences", ACM Trans. Database Systems 28(2), 2003.
C. Berge, *Hypergraphs*, North-Holland, 1989 (the incremental minimal transversal method).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Literal

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp

Objective = Literal["all", "cheapest"]


def minimal(sets: Iterable[frozenset[str]]) -> tuple[frozenset[str], ...]:
    """The inclusion-minimal members, smallest first, then alphabetical."""
    uniq = sorted(set(sets), key=lambda s: (len(s), sorted(s)))
    bit: dict[str, int] = {}
    for s in uniq:
        for x in s:
            bit.setdefault(x, 1 << len(bit))
    out: list[frozenset[str]] = []
    kept: list[int] = []
    for s in uniq:
        b = 0
        for x in s:
            b |= bit[x]
        if not any(t & b == t for t in kept):  # t <= s, on bitmasks
            out.append(s)
            kept.append(b)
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
        hs = list(minimal(grown))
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
            return minimal(found)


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
        covers = list(minimal(grown))
        if len(covers) > cap:
            return None
    return sorted(covers, key=lambda c: (cost_of(c, cost), len(c), sorted(c)))


class Covers:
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
    source = Covers(cost)
    while limit is None or len(out) < limit:
        s = source.next(families, out)
        if s is None:
            return out, True
        if objective == "cheapest" and out and cost_of(s, cost) > cost_of(out[0], cost) * (1 + 1e-9) + 1e-12:
            return out, True
        out.append(s)
    return out, source.next(families, out) is None


def cost_of(s: Iterable[str], cost: Mapping[str, float]) -> float:
    return float(sum(cost[x] for x in s))
