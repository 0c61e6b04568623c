"""Randomised count of the MSO (or MTES) sets with a stated relative precision.

The walk. Knuth's estimator on the Krysander search tree (D. E. Knuth, "Estimating the
efficiency of backtrack programs", Math. Comp. 29, 1975) is unbiased but nearly useless on
large models: the set ``R`` that makes every MSO a leaf exactly once also makes most random
walks end in dead ends. The walk here goes down the PSO lattice *without* that set, so every
walk ends in a circuit, and corrects the multiplicity exactly. Let ``P`` be a connected PSO
set (in the matroid sense, see :mod:`fdi.mso.mtes`) with equivalence classes
``c_1 .. c_k``, ``k >= 2``. Every circuit ``C`` strictly inside ``P`` is disjoint from
``a_P(C) >= 1`` classes and lies in ``P - c_j`` exactly for those ``j``, so for any weight
``w``

    F(P, w) = sum_{C circuit in P} w(C) = sum_j F(P - c_j, w / a_P(C)),

with ``F(P, w) = w(P)`` when ``P`` is a circuit (one class) and ``F`` additive over the
independent parts of a disconnected ``P``. Choosing ``j`` uniformly and multiplying the
weight by ``k / a_P(C)`` gives an unbiased estimate of ``F(M+, 1)``, the number of circuits
(importance sampling with an exactly computed weight).

Variance reduction. The walk values are heavy-tailed on large models, so three exact devices
take the place of randomness wherever they are cheap (W. G. Cochran, *Sampling Techniques*,
3rd ed., Wiley 1977, ch. 5: stratified sampling and optimum allocation):

1. *Strata.* The lattice is expanded exactly (every class, every part) for ``depth`` class
   removals below the root; each node reached is a stratum, with the weights ``1 / a`` of the
   levels above it. The count is the sum of the strata's totals, each estimated by its own
   walks, so the variance between strata is gone.
2. *Exact leaves.* A node whose nullity in ``M / N`` (its number of free fault rows) is at
   most ``exact_below`` is enumerated exactly (the decomposed search below it, each circuit
   weighted by its path), instead of being walked: the small sub-lattices at the bottom of
   every walk, where most of the branching is, contribute no variance.
3. *Neyman allocation, adaptive.* After a pilot of ``pilot`` walks per stratum, walks are
   added in rounds, each stratum receiving a share proportional to its estimated standard
   deviation (Cochran, Sec. 5.5), until the 95% interval's half-width is at most
   ``precision`` times the estimate or the node budget is spent.

The interval is the normal one on the stratified mean, ``est +- 1.96 sqrt(sum s_h^2 / n_h)``.
Budgets are counts of search nodes, never seconds, so a seed gives one answer on any machine.
The compiled core (:mod:`fdi.mso.native`) and the Python reference below make the same walks
with the same generator (splitmix64) and give bit-identical estimates.
"""

from __future__ import annotations

import ctypes
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .mtes import CircuitSearch, Node, _bits

Z95 = 1.959963984540054
"""The two-sided 95% normal quantile."""

_MASK = (1 << 64) - 1


@dataclass(frozen=True)
class CountEstimate:
    """A labelled estimate of a circuit count (MSO or MTES sets).

    Attributes
    ----------
    estimate : float
    ci : (float, float)
        95% normal interval of the stratified mean.
    walks : int
        Random walks made (over all strata).
    strata : int
    exact_part : float
        The part of the estimate that was counted exactly (circuits met while building the
        strata and strata small enough to enumerate).
    precision : float
        Requested relative half-width of the interval.
    nodes : int
        Search nodes used (the deterministic budget unit).
    seed : int
    seconds : float
    """

    estimate: float
    ci: tuple[float, float]
    walks: int
    strata: int
    exact_part: float
    precision: float
    nodes: int
    seed: int
    seconds: float

    @property
    def relative_half_width(self) -> float:
        """Half the interval width relative to the estimate."""
        return (self.ci[1] - self.ci[0]) / (2 * self.estimate) if self.estimate else float("inf")

    @property
    def met(self) -> bool:
        """True when the interval is as tight as requested."""
        return self.relative_half_width <= self.precision + 1e-12

    @property
    def reliable(self) -> bool:
        """Enough walks for the normal interval (30 at least) and a positive estimate; the
        interval says how precise it is."""
        return (self.walks >= 30 or self.strata == 0) and self.estimate > 0

    # names kept from the single-stream estimator
    @property
    def probes(self) -> int:
        return self.walks

    @property
    def hits(self) -> int:
        return self.walks


MSOCountEstimate = CountEstimate


# -- the generator shared by both cores --------------------------------------------------
def splitmix64(state: int) -> tuple[int, int]:
    """One step of splitmix64 (Steele, Lea & Flood, OOPSLA 2014): ``(new state, output)``."""
    state = (state + 0x9E3779B97F4A7C15) & _MASK
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
    return state, z ^ (z >> 31)


def stratum_seed(seed: int, stratum: int) -> int:
    """The generator state of one stratum."""
    _, a = splitmix64((seed * 0xD1B54A32D192ED03 + 0x632BE59BD9B4E019) & _MASK)
    _, b = splitmix64((a ^ (stratum * 0x9E3779B97F4A7C15)) & _MASK)
    return b


# -- the Python reference walker -------------------------------------------------------------
Path = list[tuple[float, tuple[int, ...]]]


class PythonWalker:
    """Strata and walks on the Python :class:`CircuitSearch` (the reference for the C core)."""

    def __init__(self, search: CircuitSearch) -> None:
        self.search = search
        self.fault = search.fault
        self.strata: list[tuple[Node, Path]] = []
        self.nodes = 0

    @staticmethod
    def _weight(path: Path, circuit: int) -> float:
        v = 1.0
        for factor, masks in path:
            v *= factor / sum(1 for m in masks if not m & circuit)
        return v

    def _nullity(self, node: Node) -> int:
        p, r2c, _, _ = node
        return sum(1 for r in _bits(p & self.fault) if r2c[r] < 0)

    def _exact(self, node: Node, path: Path) -> float:
        total = 0.0
        p, r2c, c2r, _ = node
        count = [0]

        def tick() -> None:
            count[0] += 1

        for c in self.search.circuits((p, r2c, c2r, 0), tick=tick):
            total += self._weight(path, c & self.fault)
        self.nodes += count[0]
        return total

    def build_strata(self, depth: int, exact_below: int, max_strata: int) -> tuple[int, float, int]:
        self.strata = []
        self.nodes = 0
        fixed = [0.0]

        def rec(node: Node, path: Path, depth: int) -> None:
            parts, classes = self._analyse(node)
            if parts is not None:
                for part in parts:
                    rec(part, path, depth)
                return
            if not classes:
                return
            k = len(classes)
            if k == 1:
                fixed[0] += self._weight(path, classes[0][0])
                return
            if exact_below > 0 and self._nullity(node) <= exact_below:
                fixed[0] += self._exact(node, path)
                return
            if depth == 0 or len(self.strata) + k > max_strata:
                self.strata.append((node, list(path)))
                return
            level = (1.0, tuple(fm for fm, _ in classes))
            for _, m in classes:
                rec(self.search.remove(node, m), [*path, level], depth - 1)

        rec(self.search.root(), [], depth)
        return len(self.strata), fixed[0], self.nodes

    def _analyse(self, node: Node) -> tuple[list[Node] | None, list[tuple[int, int]]]:
        self.nodes += 1
        p, r2c, c2r, _ = node
        a = self.search._analyse((p, r2c, c2r, 0))
        if a is None:
            return None, []
        parts, fclasses, _, _ = a
        if parts is not None:
            return [(pk, r2c, c2r, 0) for pk in parts], []
        return None, fclasses

    def walks(
        self, stratum: int, count: int, exact_below: int, beta: float, rng: ctypes.c_uint64
    ) -> tuple[np.ndarray, int]:
        start, prefix = self.strata[stratum]
        self.nodes = 0
        state = rng.value

        def walk(node: Node, path: Path) -> float:
            nonlocal state
            parts, classes = self._analyse(node)
            if parts is not None:
                return sum((walk(part, path) for part in parts), 0.0)
            if not classes:
                return 0.0
            k = len(classes)
            if k == 1:
                return self._weight(path, classes[0][0])
            if exact_below > 0 and self._nullity(node) <= exact_below:
                return self._exact(node, path)
            if beta == 0.0:
                state, x = splitmix64(state)
                j = (x * k) >> 64
                factor = float(k)
            else:
                q = [math.exp(-beta * m.bit_count()) for _, m in classes]
                tot = 0.0
                for qi in q:
                    tot += qi
                state, x = splitmix64(state)
                u = float(x >> 11) * 2.0**-53 * tot
                acc = 0.0
                j = k - 1
                for i, qi in enumerate(q):
                    acc += qi
                    if u < acc:
                        j = i
                        break
                factor = tot / q[j]
            child = self.search.remove(node, classes[j][1])
            return walk(child, [*path, (factor, tuple(fm for fm, _ in classes))])

        out = np.array([walk(start, prefix) for _ in range(count)], dtype=np.float64)
        rng.value = state
        return out, self.nodes


# -- the adaptive stratified estimator ---------------------------------------------------------
def _walker(search: CircuitSearch, core: str):
    if core != "python":
        from . import native

        if native.available():
            return native.NativeSearch(search)
        if core == "native":
            raise RuntimeError(native.status())
    return PythonWalker(search)


def estimate_circuit_count(
    search: CircuitSearch,
    *,
    seed: int = 0,
    precision: float = 0.05,
    max_nodes: int = 20_000_000,
    depth: int = 1,
    exact_below: int = 2,
    beta: float = 0.3,
    pilot: int = 8,
    min_walks: int = 400,
    max_strata: int = 4096,
    core: str = "auto",
) -> CountEstimate:
    """Estimate the number of circuits below ``search``'s root to a relative precision.

    Parameters
    ----------
    search : CircuitSearch
        With every row removable for MSO sets, with the fault rows for MTES sets.
    seed : int
    precision : float
        Target relative half-width of the 95% interval (0.05: +-5 %).
    max_nodes : int
        Budget in search nodes (strata, walks and exact leaves together); the estimate stops
        at the end of the round that spends it, with whatever precision it reached.
    depth, exact_below, pilot, min_walks, max_strata : int
        Strata depth, nullity of the sub-lattices counted exactly, pilot walks per stratum,
        minimum walks in all, and a cap on the number of strata (see the module docstring).
    beta : float
        Importance sampling of the walk: class ``c_j`` is removed with probability
        proportional to ``exp(-beta |c_j|)`` (``|c_j|`` in lumped rows), since removing a
        small class keeps more circuits; 0 is the uniform walk.
    core : {"auto", "native", "python"}
        The compiled core (default when it is available) or the Python reference.
    """
    t0 = time.perf_counter()
    w = _walker(search, core)
    n_strata, fixed, nodes = w.build_strata(depth, exact_below, max_strata)
    build_nodes = nodes
    if n_strata == 0:  # the whole lattice was counted exactly while building the strata
        return CountEstimate(
            fixed, (fixed, fixed), 0, 0, fixed, precision, nodes, seed, time.perf_counter() - t0
        )
    rngs = [ctypes.c_uint64(stratum_seed(seed, s)) for s in range(n_strata)]
    values: list[np.ndarray] = [np.zeros(0) for _ in range(n_strata)]

    def run(s: int, k: int) -> None:
        nonlocal nodes
        if k <= 0:
            return
        v, used = w.walks(s, int(k), exact_below, beta, rngs[s])
        nodes += used
        values[s] = np.concatenate([values[s], v])

    def summary() -> tuple[float, float, np.ndarray, np.ndarray]:
        counts = np.array([len(v) for v in values])
        means = np.array([v.mean() for v in values])
        var = np.array([v.var(ddof=1) for v in values])
        est = fixed + float(means.sum())
        se = math.sqrt(float((var / counts).sum()))
        return est, se, np.sqrt(var), counts

    # stage 1 (sizing): pilot, then rounds of Neyman-allocated walks, each as large as all
    # before it, until the projected precision is met or half the budget is spent
    per = max(2, pilot, math.ceil(min_walks / n_strata))
    for s in range(n_strata):
        run(s, per)
    while True:
        est, se, sd, counts = summary()
        if (est > 0 and Z95 * se <= precision * est) or nodes >= max_nodes // 2:
            break
        share = (sd if sd.sum() > 0 else np.ones(n_strata)) / max(float(sd.sum()), 1e-300)
        share = share / share.sum() * int(counts.sum())
        for s in range(n_strata):
            run(s, math.ceil(share[s]))
            if nodes >= max_nodes // 2:
                break
    # stage 2 (Stein's two-stage procedure): fresh walks, as many as stage 1 projects for the
    # requested precision (within the budget left), Neyman-allocated; the estimate and its
    # interval come from these walks alone, so stopping early on a lucky spread biases nothing
    est, se, sd, counts = summary()
    n1 = int(counts.sum())
    # 25 % more than projected: the projection uses stage 1's spread, which heavy tails bias low
    need = 1.25 * n1 * (Z95 * se / (precision * est)) ** 2 if est > 0 else float(n1)
    per_walk = max(1.0, (nodes - build_nodes) / n1)
    affordable = max(0.0, (max_nodes - nodes) / per_walk)
    n2 = int(max(min_walks, min(need, affordable)))
    weight = sd * np.sqrt(per_walk) if sd.sum() > 0 else np.ones(n_strata)
    alloc = np.maximum(2, np.ceil(weight / weight.sum() * n2)).astype(int)
    stage1 = values
    values = [np.zeros(0) for _ in range(n_strata)]
    for s in range(n_strata):
        run(s, int(alloc[s]))
    est, se, _, counts = summary()
    lo, hi = max(fixed, est - Z95 * se), est + Z95 * se
    del stage1
    return CountEstimate(
        estimate=est,
        ci=(lo, hi),
        walks=int(counts.sum()),
        strata=n_strata,
        exact_part=fixed,
        precision=precision,
        nodes=nodes,
        seed=seed,
        seconds=time.perf_counter() - t0,
    )


__all__: Sequence[str] = ("CountEstimate", "MSOCountEstimate", "estimate_circuit_count")
