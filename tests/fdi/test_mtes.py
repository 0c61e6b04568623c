"""The decomposed MTES search (fdi.mso.mtes) against the DX-10 lattice search and FDT."""

from __future__ import annotations

import random
import warnings

import pytest
from hypothesis import HealthCheck, given, reject, settings
from hypothesis import strategies as st

from fdi.model.fdt import fdt_rows_to_names, to_fdt
from fdi.model.structural import StructuralModel
from fdi.mso import mtes_sets
from fdi.mso.engine import PSOEngine
from fdi.mso.krysander import krysander_mtes
from fdi.mso.mtes import CircuitSearch, _bits, _class_keys, _propagate, mtes_search
from fdi.structure import redundancy
from fdi.structure.core import max_matching
from fdi.testing.synthetic import random_dynamic_model, random_model


def _fault_rows(m: StructuralModel) -> frozenset[int]:
    return frozenset(i for i, e in enumerate(m.equations) if e.faults)


class _LatticeTooLarge(Exception):
    pass


def _reference_mtes(m: StructuralModel, max_nodes: int | None = None) -> list[frozenset[int]]:
    """The DX-10 lattice search, one class removal at a time (the FDT algorithm); with
    ``max_nodes``, :class:`_LatticeTooLarge` once it has visited that many PSO sets."""
    engine = PSOEngine(m)
    plus, _ = engine.plus(range(m.n_equations))
    visited = 0

    def tick() -> None:
        nonlocal visited
        visited += 1
        if max_nodes is not None and visited > max_nodes:
            raise _LatticeTooLarge

    return list(krysander_mtes(engine, plus, _fault_rows(m), tick=tick))


def _ours(m: StructuralModel) -> list[frozenset[int]]:
    engine = PSOEngine(m)
    plus, _ = engine.plus(range(m.n_equations))
    return list(mtes_search(m.eq_vars, plus, _fault_rows(m)))


@st.composite
def mid_models(draw) -> StructuralModel:
    ne = draw(st.integers(8, 20))
    nv = draw(st.integers(3, ne - 2))
    states = draw(st.integers(0, 3))
    density = draw(st.floats(0.1, 0.35))
    n_faults = draw(st.integers(1, ne))
    seed = draw(st.integers(0, 10**6))
    return random_dynamic_model(ne, nv, min(states, nv), density=density, n_faults=n_faults, seed=seed)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mid_models())
def test_mtes_equal_the_lattice_search(m) -> None:
    """150 models whose reference lattice has at most 20,000 PSO sets (a few drawn models have
    1e5, and the reference, not ours, then takes 20 s: those are drawn again; the mid-sized
    model below is checked against FDT instead). A node count, not a time: the same examples
    on every machine."""
    try:
        reference = _reference_mtes(m, max_nodes=20_000)
    except _LatticeTooLarge:
        reject()
    ours = _ours(m)
    assert len(ours) == len(set(ours)), "an MTES was produced twice"
    assert set(ours) == set(reference)


def test_mtes_of_a_mid_sized_model_equal_fdt() -> None:
    # 45 equations, redundancy 7, 26 faults: FDT's MTES() takes about 3 s, ours well under 1 s
    m = random_dynamic_model(26, 19, 3, density=0.13, seed=3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        theirs = {fdt_rows_to_names(m, s) for s in to_fdt(m).MTES()}
    ours = list(mtes_sets(m))
    assert len(theirs) == 1613
    assert len(ours) == len(set(ours))
    assert set(ours) == theirs


def test_every_mtes_is_pso_with_one_fault_class() -> None:
    m = random_dynamic_model(20, 14, 2, density=0.18, n_faults=12, seed=5)
    engine = PSOEngine(m)
    faults = _fault_rows(m)
    found = _ours(m)
    assert found
    for s in found:
        plus, phi = engine.plus(s)
        assert plus == s and phi >= 1
        classes, _, _ = engine.lump(s, s & faults)
        assert sum(1 for c in classes if c & faults) == 1


def test_mtes_with_all_rows_faulty_are_the_msos() -> None:
    # with nothing contracted the circuits of M/N are the circuits of M: the MSO sets
    from fdi.mso import mso_sets

    for seed in range(6):
        m = random_model(16, 11, density=0.2, seed=seed)
        engine = PSOEngine(m)
        plus, _ = engine.plus(range(m.n_equations))
        if not plus:
            continue
        search = CircuitSearch(m.eq_vars, plus, frozenset(range(m.n_equations)))
        ours = [search.rows_of(p) for p in search.circuits()]
        names = {frozenset(m.equation_names[i] for i in s) for s in ours}
        assert len(ours) == len(names)
        assert names == set(mso_sets(m, method="closure"))
        assert all(redundancy(m, s) == 1 for s in names)


@pytest.mark.parametrize("seed", range(40))
def test_dominator_classes_equal_removal_classes(seed) -> None:
    """Classes from one dominator pass equal [e] = M - (M - e)+ computed one row at a time."""
    m = random_model(16, 11, density=0.2, seed=seed)
    engine = PSOEngine(m)
    cur, phi = engine.plus(range(m.n_equations))
    rng = random.Random(seed)
    n = m.n_equations
    while cur and phi >= 1:
        rows = sorted(cur)
        r2c, c2r = max_matching(rows, m.eq_vars)
        rr = [r2c.get(r, -1) for r in range(n)]
        cc = [-1] * m.n_unknowns
        for c, r in c2r.items():
            cc[c] = r
        dom, _ = _propagate([r for r in rows if rr[r] < 0], m.eq_vars, rr, cc, n)
        ours = {frozenset(_bits(v)) for v in _class_keys(rows, dom).values()}
        ref = {cur - engine.plus(cur - {e})[0] for e in cur}
        assert ours == ref
        cur = cur - rng.choice(sorted(ref, key=min))
        cur, phi = engine.plus(cur)
