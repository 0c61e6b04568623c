"""Sensor placement: a textbook model with a hand-derived answer, the set algebra, and exhaustive
search over every sensor subset of small random models as the independent reference."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fdi.diagnosability import detectability, isolability
from fdi.errors import AnalysisError
from fdi.model import native_model_from_text
from fdi.model.structural import model_from_rows
from fdi.mso import mso_sets
from fdi.placement import (
    PlacementOracle,
    Requirement,
    add_sensors,
    compare_placements,
    cover_sets,
    minimal_hitting_sets,
    minimal_true_sets,
    requirement_family,
    requirements,
    sensor_candidates,
    sensor_placement,
)
from fdi.resgen import residual_generators
from fdi.testing.synthetic import random_dynamic_model

#: A bipolar electromagnet. The driver's wattmeter reads the coil loss P; the current I can
#: have either sign, so neither the Joule loss P = R I^2 nor the reluctance pull F = k I^2 can
#: be solved for I (sympy derives var_s from the declared range). Faults: the wattmeter (e1),
#: shorted turns changing R (e2), an air-gap change of k (e3).
ELECTROMAGNET = """
name: electromagnet
parameters:
  values: {R: 2.0, k: 0.8}
variables:
  unknown:
    - {name: I, unit: A, range: [-5, 5]}
    - {name: P, unit: W, range: [0, 60]}
    - {name: F, unit: N, range: [0, 25]}
  measured: [P_m]
  parameter: [R, k]
equations:
  - {id: e1, eq: "P_m = P", fault: true}
  - {id: e2, eq: "P = R*I**2", fault: true}
  - {id: e3, eq: "F = k*I**2", fault: true}
sensor_candidates:
  I: {cost: 2, note: current shunt}
  F: {cost: 1, note: load cell}
  P: 3
"""
COSTS = {"I": 2.0, "F": 1.0, "P": 3.0}


@pytest.fixture(scope="module")
def magnet():
    return native_model_from_text(ELECTROMAGNET)


def sets(p) -> set[frozenset[str]]:
    return set(p.sensor_sets)


def test_electromagnet_var_s_is_derived(magnet) -> None:
    assert {e.name: e.solvable for e in magnet.equations} == {"e1": ("P",), "e2": ("P",), "e3": ("F",)}


def test_electromagnet_detectability_structural_versus_realizable(magnet) -> None:
    """Hand derivation. Structure e1{P}, e2{P,I}, e3{I,F} is just-determined with the blocks
    e1/P -> e2/I -> e3/F. e3's fault needs a sensor downstream of its block: only F (Krysander
    and Frisk 2008), and {F} makes the whole model one MSO, so {F} is the only minimal set
    in mixed and in integral causality. That MSO {e1, e2, e3, y_F} needs I solved from e2 or e3:
    no valid residual generator, nothing detected. A valid generator for e3 must get I from a
    current sensor and F from a load cell ({e3, y_I, y_F}); with both, {e1, e2, y_I} is valid
    too (residual e2: P_m - R y_I^2). The realizable answer is {F, I}, at cost 3 instead of 1."""
    for basis in ("mixed", "int"):
        p = sensor_placement(magnet, COSTS, basis=basis, limit=None)
        assert sets(p) == {frozenset("F")} and p.complete
        (s,) = p.sets
        assert s.cost == 1.0 and s.detectable == {"mixed": ("e1", "e2", "e3"), "int": ("e1", "e2", "e3")}
        assert s.realizable is False and s.served == 0
        assert {r.label for r in s.unserved} == {"e1", "e2", "e3"}
    real = sensor_placement(magnet, COSTS, basis="realizable", limit=None)
    assert sets(real) == {frozenset("FI")} and real.sets[0].cost == 3.0 and real.sets[0].realizable
    cmp = compare_placements(sensor_placement(magnet, COSTS, limit=None), real)
    assert cmp.differs
    assert cmp.without_valid_generator == (("F",),) and cmp.realizable_only == (("F", "I"),)
    # with F measured, the only MSO is the whole model and none of its residuals is valid
    with_f = add_sensors(magnet, ["F"])
    (only,) = mso_sets(with_f)
    assert len(only) == 4 and not any(g.valid for g in residual_generators(with_f, sorted(only)))


def test_electromagnet_isolation_families(magnet) -> None:
    """e2 from e1: without e1 the model {e2{P,I}, e3{I,F}} is under-determined, so one sensor
    cannot do it: {P, I} gives the MSO {e2, y_P, y_I} and {P, F} the MSO {e2, e3, y_P, y_F};
    {I, F} leaves P in e2 alone. Only {P, I} has a valid generator ({P, F} needs I from e2 or e3).
    Maximal isolability needs all three sensors on every basis."""
    oracle = PlacementOracle(magnet, sensor_candidates(magnet, COSTS))
    req = Requirement("e2", "e1")
    for basis in ("mixed", "int"):
        assert set(requirement_family(oracle, req, basis)) == {frozenset("PI"), frozenset("PF")}
    assert set(requirement_family(oracle, req, "realizable")) == {frozenset("PI")}
    for basis in ("mixed", "int", "realizable"):
        p = sensor_placement(magnet, COSTS, goal="isolability", basis=basis, oracle=oracle, limit=None)
        assert sets(p) == {frozenset("FIP")} and not p.unreachable
        assert p.sets[0].isolable_pairs == {"mixed": 6, "int": 6}
        gains = {g.sensor: g.isolable_pairs["mixed"] for g in p.sets[0].per_sensor}
        assert gains == {"F": 0, "I": 2, "P": 2}


def test_a_sensor_equation_is_solvable_for_its_variable_only() -> None:
    m = add_sensors(model_from_rows([["x", "z"], ["z"]], faults={0: "f"}), ["x", "z"])
    new = m.equations[-2:]
    assert [(e.name, e.unknowns, e.knowns, e.solvable, e.faults) for e in new] == [
        ("new_x", ("x",), ("y_new_x",), ("x",), ()),
        ("new_z", ("z",), ("y_new_z",), ("z",), ()),
    ]
    assert detectability(m).detectable == ("f",)


def test_bad_candidates_and_requests() -> None:
    m = model_from_rows([["x1"], ["x1", "x2"]], faults={0: "f1", 1: "f2"})
    with pytest.raises(AnalysisError, match=r"'xx2' is not a variable.*did you mean 'x2'"):
        sensor_candidates(m, ["xx2"])
    with pytest.raises(AnalysisError, match="cost must be >= 0"):
        sensor_candidates(m, {"x1": -1.0})
    with pytest.raises(AnalysisError, match="finite"):
        sensor_candidates(m, {"x1": float("nan")})
    with pytest.raises(AnalysisError, match="listed twice"):
        sensor_candidates(m, ["x1", "x1"])
    with pytest.raises(AnalysisError, match="unknown fault 'f3'"):
        requirements(m, faults=["f3"])
    with pytest.raises(AnalysisError, match="from itself"):
        requirements(m, "isolability", pairs=[("f1", "f1")])
    with pytest.raises(AnalysisError, match="unknown basis"):
        sensor_placement(m, basis="der")  # type: ignore[arg-type]


def test_unreachable_requirements_are_reported_and_left_out() -> None:
    # f2 sits in the only equation of x2: measuring x1 cannot make it detectable
    m = model_from_rows([["x1"], ["x1", "x2"]], faults={0: "f1", 1: "f2"})
    p = sensor_placement(m, ["x1"])
    assert [r.label for r in p.unreachable] == ["f2"] and sets(p) == {frozenset(["x1"])}


def test_cheapest_objective_and_costs() -> None:
    # a chain of three just-determined blocks e1/x1 -> e2/x2 -> e3/x3, x3 priced high
    m = model_from_rows([["x1"], ["x1", "x2"], ["x2", "x3"]], faults={0: "f1", 1: "f2", 2: "f3"})
    all_sets = sensor_placement(m, {"x1": 1, "x2": 1, "x3": 5}, goal="isolability", limit=None)
    cheap = sensor_placement(m, {"x1": 1, "x2": 1, "x3": 5}, goal="isolability", objective="cheapest")
    costs = [s.cost for s in all_sets.sets]
    assert costs == sorted(costs) and len(all_sets.sets) >= 1
    assert {s.cost for s in cheap.sets} == {costs[0]}
    assert sets(cheap) == {frozenset(s.sensors) for s in all_sets.sets if s.cost == costs[0]}


# ---------------------------------------------------------------------------------- set algebra
@settings(max_examples=60, deadline=None)
@given(st.lists(st.sets(st.sampled_from("abcdef"), min_size=1, max_size=3), min_size=1, max_size=5))
def test_minimal_true_sets_of_an_up_set(generators) -> None:
    family = [frozenset(g) for g in generators]
    calls = []

    def holds(s: frozenset[str]) -> bool:
        calls.append(s)
        return any(t <= s for t in family)

    expected = {t for t in family if not any(u < t for u in family)}
    assert set(minimal_true_sets("abcdef", holds)) == expected
    hs = minimal_hitting_sets(family)
    subsets = [frozenset(c) for k in range(7) for c in itertools.combinations("abcdef", k)]
    hitting = [s for s in subsets if all(s & t for t in family)]
    assert set(hs) == {s for s in hitting if not any(u < s for u in hitting)}


def test_cover_sets_enumerates_minimal_covers_in_cost_order() -> None:
    fams = [[frozenset("a"), frozenset("bc")], [frozenset("c"), frozenset("d")]]
    got, complete = cover_sets(fams, {"a": 1, "b": 1, "c": 3, "d": 1}, limit=None)
    assert complete and [sorted(s) for s in got] == [["a", "d"], ["a", "c"], ["b", "c"]]
    got, complete = cover_sets(fams, {"a": 1, "b": 1, "c": 3, "d": 1}, limit=1)
    assert not complete and len(got) == 1


# ---------------------------------------------------------------------------------- exhaustive
def _status(m, basis: str) -> tuple[set[str], set[tuple[str, str]]]:
    """Detectable faults and isolable pairs, by direct analysis of the model with sensors."""
    faults = m.faults
    if basis != "realizable":
        iso = isolability(m, causality=basis).isolable
        pairs = {(a, b) for i, a in enumerate(faults) for j, b in enumerate(faults) if i != j and iso[i, j]}
        return set(detectability(m, causality=basis).detectable), pairs
    det: set[str] = set()
    pairs = set()
    for s in mso_sets(m):  # every MSO, every residual choice: no ILP
        if any(g.valid for g in residual_generators(m, sorted(s))):
            fs = {f for e in s for f in m.equation(e).faults}
            det |= fs
            pairs |= {(a, b) for a in fs for b in faults if b not in fs}
    return det, pairs


def _exhaustive(m, basis: str, goal: str) -> set[frozenset[str]]:
    cands = list(m.unknowns)
    status = {
        frozenset(s): _status(add_sensors(m, s), basis)
        for k in range(len(cands) + 1)
        for s in itertools.combinations(cands, k)
    }
    det_all, pairs_all = status[frozenset(cands)]
    ok = [s for s, (d, p) in status.items() if d >= det_all and (goal == "detectability" or p >= pairs_all)]
    return {s for s in ok if not any(t < s for t in ok)}


#: Seeds of small random dynamic models (40 % of var_s edges removed) with a non-trivial answer:
#: in each the realizable sets differ from the integral ones, in 15, 25, 35 and 51 the integral
#: sets also differ from the mixed ones.
SEEDS = (4, 12, 14, 15, 16, 25, 35, 51)


@pytest.mark.parametrize("seed", SEEDS)
def test_placement_equals_exhaustive_search(seed) -> None:
    rng = np.random.default_rng(seed)
    ne = int(rng.integers(4, 7))
    nv = int(rng.integers(2, 5))
    m = random_dynamic_model(
        ne, nv, int(rng.integers(0, 3)), density=0.3, n_faults=min(ne, 4), solvable_fraction=0.6, seed=seed
    )
    oracle = PlacementOracle(m, sensor_candidates(m))
    got = {}
    for basis in ("mixed", "int", "realizable"):
        for goal in ("detectability", "isolability"):
            p = sensor_placement(m, goal=goal, basis=basis, oracle=oracle, limit=None, check_realizable=False)
            got[basis, goal] = sets(p)
            assert got[basis, goal] == _exhaustive(m, basis, goal) and p.complete, (basis, goal)
    assert any(got["int", g] != got["realizable", g] for g in ("detectability", "isolability"))


@pytest.mark.parametrize("seed", (0, 2, 7, 11))
def test_realizable_is_mixed_when_every_edge_is_valid(seed) -> None:
    """Every equation solvable for each unknown, no dynamics: every residual choice of every MSO
    is a valid generator, so the oracle decides the realizable basis by DM tests; the answer is
    the exhaustive one and the integer program's (forced on a second oracle)."""
    from fdi.testing.synthetic import random_model

    m = random_model(7, 5, density=0.3, n_faults=4, seed=seed)
    fast = PlacementOracle(m, sensor_candidates(m))
    ilp = PlacementOracle(m, sensor_candidates(m))
    ilp.realizable_is_mixed = False
    assert fast.realizable_is_mixed
    for goal in ("detectability", "isolability"):
        a = sensor_placement(m, goal=goal, basis="realizable", oracle=fast, limit=None)
        b = sensor_placement(m, goal=goal, basis="realizable", oracle=ilp, limit=None)
        assert sets(a) == sets(b) == _exhaustive(m, "realizable", goal) and a.complete and b.complete
        assert a.stats["ilp_solves"] == 0 < b.stats["ilp_solves"] or not b.requirements


def test_realizable_is_not_mixed_with_dynamics_or_var_s(magnet) -> None:
    assert not PlacementOracle(magnet, sensor_candidates(magnet)).realizable_is_mixed
    m = random_dynamic_model(6, 4, 1, seed=3)
    assert not PlacementOracle(m, sensor_candidates(m)).realizable_is_mixed
