"""The budget of sensor placement: a step budget stops the search deterministically, keeps the
sets accepted so far (the same sets, in the same order, as the unbounded search) and a cost
bound below which no other set exists; the seconds budget is checked on its refusal path only."""

from __future__ import annotations

import pytest

from fdi.errors import AnalysisError, BudgetError
from fdi.placement import PlacementOracle, sensor_candidates, sensor_placement
from fdi.testing.synthetic import chain_model, random_dynamic_model


@pytest.fixture(scope="module")
def model():
    # nine minimal sets for maximal isolability in integral causality, found one by one
    # within 140 search steps (families come eight at a time)
    return random_dynamic_model(9, 8, 2, density=0.22, n_faults=6, seed=1)


def _run(m, **kw):
    return sensor_placement(m, goal="isolability", basis="int", limit=None, check_realizable=False, **kw)


def test_a_step_budget_keeps_the_sets_found_so_far(model) -> None:
    full = _run(model)
    n = full.stats["steps"]
    assert full.complete and not full.stopped and len(full.sets) == 9 and n == 140
    costs = [s.cost for s in full.sets]
    found = []
    for budget in range(0, n, 2):
        p = _run(model, max_steps=budget)
        assert p.stopped and not p.complete and p.stats["steps"] == budget
        k = len(p.sets)
        assert [s.sensors for s in p.sets] == [s.sensors for s in full.sets[:k]]
        bound = p.stats.get("cost_lower_bound")
        if bound is not None:  # the covers stage had started: no unlisted set is cheaper
            assert (costs[k - 1] if k else 0.0) <= bound <= (costs[k] if k < len(costs) else bound)
        found.append(k)
    assert found == sorted(found) and found[0] == 0 and set(found) == set(range(9))
    again = _run(model, max_steps=n)
    assert not again.stopped and again.complete and again.sensor_sets == full.sensor_sets
    assert _run(model, max_steps=n - 1).stopped


def test_the_bound_is_a_lower_bound_on_every_unlisted_set(model) -> None:
    full = _run(model)
    for budget in (60, 90, 120):
        p = _run(model, max_steps=budget)
        rest = [s for s in full.sets if s.sensors not in {t.sensors for t in p.sets}]
        assert all(s.cost >= p.stats["cost_lower_bound"] for s in rest)


def test_the_oracle_counts_and_refuses_past_its_budget() -> None:
    m = chain_model(20, 3)
    o = PlacementOracle(m, sensor_candidates(m))
    o.set_budget(max_steps=2)
    o.detected("", frozenset(), "mixed")
    o.detected("", frozenset(), "mixed")  # cached: no step
    o.detected("c1", frozenset(), "mixed")
    with pytest.raises(BudgetError, match="budget of 2 steps"):
        o.detected("c2", frozenset(), "mixed")
    assert o.steps == 2
    o.set_budget()
    o.detected("c2", frozenset(), "mixed")


def test_a_seconds_budget_refuses_at_once_when_spent(model) -> None:
    p = _run(model, max_seconds=0.0)
    assert p.stopped.startswith("the search reached its budget of 0 s") and not p.sets and not p.complete
    assert "STOPPED" in p.summary() and p.to_dict()["stopped"] == p.stopped


def test_bad_budgets(model) -> None:
    with pytest.raises(AnalysisError, match="max_steps"):
        _run(model, max_steps=-1)
    with pytest.raises(AnalysisError, match="max_seconds"):
        _run(model, max_seconds=float("nan"))
