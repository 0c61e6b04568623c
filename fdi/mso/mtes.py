"""MTES sets as the circuits of the model's matroid with the fault-free equations contracted.

Krysander, Aslund & Frisk (DX-10 2010) find the minimal test equation supports by a lattice
search over PSO sets that removes one *fault* equivalence class at a time, exactly like the MSO
algorithm of Krysander, Aslund & Nyberg (IEEE SMC-A 2008) but never removing a fault-free
equation. On a large model that tree has ~10^9 nodes (the fixed-wing UAV model), because a PSO
set whose faults split into independent parts is searched as the *product* of its parts, and
because most branches end in dead ends. This module searches the same family with three exact
reductions that make the cost follow the number of MTES.

The matroid view
----------------
The equations of ``M+`` form a transversal matroid (independent = matchable into the
unknowns); its circuits are the MSO sets. Let ``N`` be the fault-free equations of ``M+`` and
``M' = M / N`` the contraction, a matroid on the fault equations. For a set ``S`` of fault
equations the test equation support is ``T(S) = (N | S)+``; ``S`` is the fault part of an MTES
iff ``S`` is a circuit of ``M'`` (minimal, among circuits ``C`` of ``M``, nonempty sets
``C - N``). The DX-10 search is Krysander's lattice search on ``M'``: its PSO sets are the
``T(S)``, and its equivalence classes are the series classes of ``M'``, which are the fault
parts of the classes ``[e] = M - (M - e)+`` (a cocircuit of ``M'`` is a cocircuit of ``M``
avoiding ``N``).

Reductions
----------
1. *All classes at once, by dominators.* With a maximum matching of a PSO set ``M`` and its
   alternating digraph (row ``r`` -> the row matched to each other unknown of ``r``), the
   dual matroid is the strict gammoid linking the free rows (Ingleton & Piff 1973), so
   ``{e, e'}`` is a cocircuit iff one vertex separates both from the free rows (Menger). The
   classes are therefore the subtrees below the free rows' super-source in the dominator
   tree: one linear fixpoint pass replaces one augmenting path and reachability per
   equation. The same pass collects, for every row, the set of free rows that reach it
   (the fundamental circuits).
2. *Independent parts.* With a matching that matches a basis of ``N`` first, the
   fundamental circuits of ``M'`` are the reach sets of the free fault rows; the connected
   components of the graph they span are the components of ``M'`` (Cunningham; Oxley,
   *Matroid Theory*, Prop. 4.3.2 ff.). Circuits lie inside one component, so each part is
   searched on its own (``T`` of that part only), and a branch whose forced equations span
   two parts is empty.
3. *Forced sets.* A branch of the lattice search keeps the classes tried before it (the set
   ``R`` of the 2008 paper); every circuit it can still reach contains them. Once the forced
   set is dependent in ``M'``, the only circuit left is the forced set itself, so the
   remaining siblings are cut after one matching test.

Each MTES is produced exactly once: reductions 2 and 3 only remove branches that contain no
circuit, and the branching of the 2008 algorithm is kept (the circuits of a branch are those
that contain the forced set and lie in the branch's PSO set).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterator, Sequence

from ..structure.core import max_matching


def _bits(x: int) -> list[int]:
    out = []
    while x:
        low = x & -x
        out.append(low.bit_length() - 1)
        x ^= low
    return out


class _Structure:
    """The root PSO set lumped into its equivalence classes (super rows), with column masks.

    Lumping a class ``[e]`` into one row with the columns it shares with ``M - [e]`` keeps
    every PSO subset and its redundancy (Krysander et al. 2008, Sec. V).
    """

    def __init__(self, rcols: list[tuple[int, ...]], n_cols: int, fault: int, members: list[tuple[int, ...]]):
        self.rcols = rcols
        self.n = len(rcols)
        self.n_cols = n_cols
        self.fault = fault
        self.members = members
        crows = [0] * n_cols
        for r, cols in enumerate(rcols):
            for c in cols:
                crows[c] |= 1 << r
        self.crows = crows


def _augment_from_row(r0: int, rcols: Sequence[Sequence[int]], r2c: list[int], c2r: list[int]) -> bool:
    """Augment the matching (in place) by a shortest alternating path from the free row ``r0``."""
    parent: dict[int, int] = {}
    frontier = [r0]
    while frontier:
        nxt = []
        for r in frontier:
            for c in rcols[r]:
                if c in parent:
                    continue
                parent[c] = r
                r2 = c2r[c]
                if r2 < 0:
                    while True:
                        rr = parent[c]
                        prev = r2c[rr]
                        r2c[rr] = c
                        c2r[c] = rr
                        if rr == r0:
                            return True
                        c = prev
                nxt.append(r2)
        frontier = nxt
    return False


def _propagate(
    free: list[int], rcols: Sequence[Sequence[int]], r2c: list[int], c2r: list[int], n: int
) -> tuple[list[int], list[int]]:
    """Dominator sets and free-row reach sets in the alternating digraph of a PSO set.

    The alternating digraph has an edge ``r -> c2r[c]`` for every unknown ``c`` of row ``r``
    other than its matched one; a super-source points at the free rows. ``dom[r]`` is the
    bitset of rows that dominate ``r`` (every path from the source passes them), found as the
    maximal fixpoint of ``dom(s) = {s} | AND dom(p)`` by a FIFO worklist (the iterative
    data-flow formulation; Cooper, Harvey & Kennedy, "A simple, fast dominance algorithm",
    2001). ``reach[r]`` is the bitset of free rows with an alternating path to ``r``.
    """
    dom = [-1] * n  # -1: not reached yet (the top element)
    reach = [0] * n
    queued = [False] * n
    work = deque(free)
    for f in free:
        dom[f] = 1 << f
        reach[f] = 1 << f
        queued[f] = True
    while work:
        r = work.popleft()
        queued[r] = False
        q = reach[r]
        d = dom[r]
        own = r2c[r]
        for c in rcols[r]:
            if c == own:
                continue
            s = c2r[c]
            changed = False
            qs = reach[s]
            if q | qs != qs:
                reach[s] = q | qs
                changed = True
            ds = dom[s]
            nd = (d | (1 << s)) & ds
            if nd != ds:
                dom[s] = nd
                changed = True
            if changed and not queued[s]:
                queued[s] = True
                work.append(s)
    return dom, reach


def _class_keys(rows: list[int], dom: list[int]) -> dict[int, int]:
    """Equivalence classes as ``{key: rows bitset}``: rows with the same top dominator.

    Classes are the subtrees of the children of the super-source in the dominator tree; a
    child ``t`` is recognised by ``dom[t] == {t}``.
    """
    tops = 0
    for r in rows:
        if dom[r] == 1 << r:
            tops |= 1 << r
    cls: dict[int, int] = {}
    for r in rows:
        t = dom[r] & tops
        cls[t] = cls.get(t, 0) | (1 << r)
    return cls


class _Independence:
    """Incremental independence test in ``M' = (M|P) / (N & P)``: a matching of N & P plus rows.

    It starts from the node's matching restricted to the matched fault-free rows (a basis of
    ``N & P``) and adds fault rows by augmenting paths; a row that cannot be augmented is
    dependent on the rows before it (the greedy algorithm), so the number of such rows is the
    nullity in ``M'`` of the rows added.
    """

    def __init__(self, st: _Structure, p: int, nmask: int, r2c: list[int]):
        self.st = st
        self.r2c = [-1] * st.n
        self.c2r = [-1] * st.n_cols
        self.base_r2c = r2c
        for r in _bits(p & nmask):
            c = r2c[r]
            if c >= 0:
                self.r2c[r] = c
                self.c2r[c] = r
        self.failed = 0

    def add(self, rows: int) -> bool:
        """Add ``rows``; False if the rows added so far became dependent (all are still added)."""
        ok = True
        pending = []
        for r in _bits(rows):
            c = self.base_r2c[r]
            if c >= 0 and self.c2r[c] < 0:
                self.r2c[r] = c
                self.c2r[c] = r
            else:
                pending.append(r)
        for r in pending:
            if not _augment_from_row(r, self.st.rcols, self.r2c, self.c2r):
                self.failed |= 1 << r
                ok = False
        return ok

    def circuit_equal_to(self, added: int, free_n: int, fault: int) -> list[int]:
        """``[T]`` if the rows added form a circuit of ``M'`` (then ``T = (N & P | added)+``), else ``[]``.

        With nullity one there is a unique circuit, the fault part of the alternating reach of
        the free rows; the added set is that circuit iff the reach covers all of it.
        """
        if self.failed & (self.failed - 1):
            return []
        rcols, c2r = self.st.rcols, self.c2r
        seen = free_n | self.failed
        seen_c: set[int] = set()
        frontier = _bits(seen)
        while frontier:
            nxt = []
            for r in frontier:
                for c in rcols[r]:
                    if c in seen_c:
                        continue
                    seen_c.add(c)
                    s = c2r[c]
                    if s >= 0 and not (seen >> s) & 1:
                        seen |= 1 << s
                        nxt.append(s)
            frontier = nxt
        return [seen] if seen & fault == added else []


def _lumped_root(
    eq_vars: Sequence[Sequence[int]], pso: frozenset[int], fault_rows: frozenset[int]
) -> _Structure:
    """Lump the classes of the root PSO set; a class with a fault row is a fault super row."""
    rows = sorted(pso)
    r2c, _ = max_matching(rows, eq_vars)
    cols = sorted({c for r in rows for c in eq_vars[r]})
    cindex = {c: k for k, c in enumerate(cols)}
    n = len(rows)
    rcols = [tuple(cindex[c] for c in eq_vars[r]) for r in rows]
    lr2c = [cindex[r2c[r]] if r in r2c else -1 for r in rows]
    lc2r = [-1] * len(cols)
    for k, c in enumerate(lr2c):
        if c >= 0:
            lc2r[c] = k
    free = [k for k in range(n) if lr2c[k] < 0]
    dom, _ = _propagate(free, rcols, lr2c, lc2r, n)
    classes = sorted(_bits(m) for m in _class_keys(list(range(n)), dom).values())
    owner = [0] * n
    for g, ks in enumerate(classes):
        for k in ks:
            owner[k] = g
    # columns shared by two classes survive; a class's exclusive columns disappear with it
    col_classes: list[set[int]] = [set() for _ in cols]
    for k in range(n):
        for c in rcols[k]:
            col_classes[c].add(owner[k])
    kept = [c for c in range(len(cols)) if len(col_classes[c]) > 1]
    knew = {c: i for i, c in enumerate(kept)}
    lrcols: list[tuple[int, ...]] = []
    fault = 0
    members: list[tuple[int, ...]] = []
    for g, ks in enumerate(classes):
        cs = sorted({knew[c] for k in ks for c in rcols[k] if c in knew})
        lrcols.append(tuple(cs))
        orig = tuple(rows[k] for k in ks)
        members.append(orig)
        if any(r in fault_rows for r in orig):
            fault |= 1 << g
    return _Structure(lrcols, len(kept), fault, members)


Node = tuple[int, list[int], list[int], int]
"""A search node: (PSO set P as a bitset of super rows, row->column and column->row matching
arrays that match a basis of the fault-free rows of P first, forced fault rows)."""


class CircuitSearch:
    """The decomposed lattice search for the circuits of ``M / N`` (see the module docstring).

    With ``fault_rows`` = the fault-susceptible rows its leaves are the MTES; with every row a
    "fault" row (``N`` empty) they are the MSO sets. The search is exposed node by node:
    :meth:`expand` for the enumeration, :meth:`analyse` and :meth:`remove` for the lattice
    walks of the count estimator (:mod:`fdi.mso.estimate`).

    Parameters
    ----------
    eq_vars : sequence of sequence of int
        Columns of every row of the model.
    pso : frozenset of int
        A nonempty PSO set, normally the model's ``M+``.
    fault_rows : frozenset of int
        The removable rows; the others are contracted.
    """

    def __init__(self, eq_vars: Sequence[Sequence[int]], pso: frozenset[int], fault_rows: frozenset[int]):
        st = _lumped_root(eq_vars, pso, fault_rows)
        self.structure = st
        n = st.n
        self.fault = st.fault
        self.nmask = ((1 << n) - 1) & ~st.fault
        r2c = [-1] * n
        c2r = [-1] * st.n_cols
        for r in _bits(self.nmask):  # a basis of the fault-free rows first
            _augment_from_row(r, st.rcols, r2c, c2r)
        for r in _bits(st.fault):
            _augment_from_row(r, st.rcols, r2c, c2r)
        self._root: Node = ((1 << n) - 1, r2c, c2r, 0)

    def root(self) -> Node:
        """The root node (``M+`` itself, nothing forced)."""
        return self._root

    def rows_of(self, p: int) -> frozenset[int]:
        """Model rows of a bitset of super rows."""
        members = self.structure.members
        return frozenset(r for k in _bits(p) for r in members[k])

    def expand(self, node: Node) -> tuple[list[int], list[Node]]:
        """Circuits found at ``node`` (as bitsets of super rows of their PSO sets) and its children.

        Every circuit below ``node`` is found exactly once, either here or below exactly one
        child.
        """
        p, r2c, c2r, req = node
        a = self._analyse(node)
        if a is None:
            return [], []
        parts, fclasses, free_mask, free_n = a
        if parts is not None:
            return [], [(pk, r2c, c2r, req & pk) for pk in parts]
        if len(fclasses) == 1:
            return [p], []
        fault_all = self.fault
        if req:
            for fm, _ in fclasses:
                if fm & req:
                    req |= fm
        indep = _Independence(self.structure, p, self.nmask, r2c)
        if req and not indep.add(req):
            return indep.circuit_equal_to(req, free_n, fault_all), []
        usable = [(fm, m) for fm, m in fclasses if not fm & req]
        found: list[int] = []
        children: list[Node] = []
        forced = req
        for j, (_, m) in enumerate(usable):
            if j > 0:
                prev = usable[j - 1][0]
                forced |= prev
                if not indep.add(prev):
                    # every later sibling must contain a dependent set: only `forced` itself
                    found = indep.circuit_equal_to(forced, free_n, fault_all)
                    break
            children.append(self._remove(node, m, free_mask, forced))
        return found, children

    def analyse(self, node: Node) -> tuple[list[Node] | None, list[tuple[int, int]]]:
        """The node's independent parts, or else its fault classes, ignoring what is forced.

        Returns ``(parts, classes)``: ``parts`` is a list of nodes, one per connected part of
        ``M'`` (when there are two or more), else None and ``classes`` lists the series
        classes as ``(fault rows, all rows)`` bitsets; one class means the node is a circuit.
        Used by the count estimators, which walk the lattice without forced sets.
        """
        p, r2c, c2r, _ = node
        a = self._analyse((p, r2c, c2r, 0))
        assert a is not None
        parts, fclasses, _, _ = a
        if parts is not None:
            return [(pk, r2c, c2r, 0) for pk in parts], []
        return None, fclasses

    def remove(self, node: Node, cls: int) -> Node:
        """The child ``(P - cls)`` of a connected node, with nothing forced."""
        p, r2c, _, _ = node
        free_mask = 0
        for r in _bits(cls & p):
            if r2c[r] < 0:
                free_mask |= 1 << r
        return self._remove(node, cls, free_mask, 0)

    def _analyse(self, node: Node) -> tuple[list[int] | None, list[tuple[int, int]], int, int] | None:
        """(parts as row bitsets or None, fault classes, free rows, free fault-free rows), or None
        when the forced rows lie in different parts (no circuit below the node)."""
        p, r2c, c2r, req = node
        st = self.structure
        n, rcols, fault_all, nmask = st.n, st.rcols, self.fault, self.nmask
        rows = _bits(p)
        free = [r for r in rows if r2c[r] < 0]
        dom, reach = _propagate(free, rcols, r2c, c2r, n)
        fp = p & fault_all
        free_mask = 0
        for f in free:
            free_mask |= 1 << f
        free_n = free_mask & nmask
        ff = free_mask & fault_all
        # components of M': merge the free fault rows whose fundamental circuits meet
        groups: list[int] = []
        for q in dict.fromkeys(reach[b] & ff for b in _bits(fp)):
            merged = q
            rest = []
            for g in groups:
                if g & merged:
                    merged |= g
                else:
                    rest.append(g)
            rest.append(merged)
            groups = rest
        if req:
            groups = [g for g in groups if any(reach[b] & g for b in _bits(req))]
            if len(groups) != 1:
                return None
        if not groups:
            return None
        if len(groups) > 1 or ff & ~groups[0]:
            parts = []
            for g in sorted(groups, key=lambda g: g & -g):  # canonical order: by lowest free row
                sel = free_n | g
                pk = 0
                for r in rows:
                    if reach[r] & sel:
                        pk |= 1 << r
                parts.append(pk)
            return parts, [], free_mask, free_n
        cls = _class_keys(rows, dom)
        fclasses = sorted(
            ((m & fault_all, m) for m in cls.values() if m & fault_all), key=lambda x: x[0] & -x[0]
        )
        return None, fclasses, free_mask, free_n

    def _remove(self, node: Node, m: int, free_mask: int, forced: int) -> Node:
        p, r2c, c2r, _ = node
        child = p & ~m
        if m & free_mask:
            return (child, r2c, c2r, forced)
        # the class's rows were all matched: re-cover the one unknown it shares with the rest
        crows = self.structure.crows
        x = -1
        for r in _bits(m):
            c = r2c[r]
            if crows[c] & child:
                x = c
                break
        cr2c = r2c.copy()
        cc2r = c2r.copy()
        for r in _bits(m):
            c = cr2c[r]
            cr2c[r] = -1
            cc2r[c] = -1
        _augment_from_col(x, child, crows, cr2c, cc2r)
        return (child, cr2c, cc2r, forced)

    def circuits(self, start: Node | None = None, *, tick: Callable[[], None] | None = None) -> Iterator[int]:
        """Depth-first enumeration below ``start`` (default: the root); yields bitsets of super
        rows. Memory O(depth * branching)."""
        stack = [self._root if start is None else start]
        while stack:
            node = stack.pop()
            if tick is not None:
                tick()
            found, children = self.expand(node)
            yield from found
            stack.extend(reversed(children))


def mtes_search(
    eq_vars: Sequence[Sequence[int]],
    pso: frozenset[int],
    fault_rows: frozenset[int],
    *,
    tick: Callable[[], None] | None = None,
) -> Iterator[frozenset[int]]:
    """Yield every MTES inside the PSO set ``pso`` (row indices), each exactly once.

    Parameters
    ----------
    eq_vars : sequence of sequence of int
        Columns of every row of the model.
    pso : frozenset of int
        A PSO set, normally the model's ``M+``.
    fault_rows : frozenset of int
        The fault-susceptible rows.
    tick : callable, optional
        Called once per search node.

    References
    ----------
    M. Krysander, J. Aslund and E. Frisk, "A structural algorithm for finding testable
    sub-models and multiple fault isolability analysis", DX-10, 2010.
    """
    if not pso or not (pso & fault_rows):
        return
    search = CircuitSearch(eq_vars, pso, fault_rows)
    for p in search.circuits(tick=tick):
        yield search.rows_of(p)


def _augment_from_col(x: int, p: int, crows: Sequence[int], r2c: list[int], c2r: list[int]) -> None:
    """Cover the unmatched column ``x`` by an alternating path to a free row of ``p`` (in place)."""
    parent: dict[int, int] = {}  # row -> column it was reached from
    frontier = [x]
    seen_c = {x}
    while frontier:
        nxt = []
        for c in frontier:
            for r in _bits(crows[c] & p):
                if r in parent:
                    continue
                parent[r] = c
                c2 = r2c[r]
                if c2 < 0:
                    while True:
                        cc = parent[r]
                        prev = c2r[cc]
                        r2c[r] = cc
                        c2r[cc] = r
                        if prev < 0:
                            return
                        r = prev
                if c2 not in seen_c:
                    seen_c.add(c2)
                    nxt.append(c2)
        frontier = nxt
    raise AssertionError("a removed equivalence class left a column that cannot be re-covered")
