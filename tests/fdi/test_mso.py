"""MSO and MTES sets on textbook models with hand-derived answers, and method agreement."""

from __future__ import annotations

import itertools

import pytest

from fdi.model.structural import StructuralModel, model_from_rows
from fdi.mso import count_msos, mso_sets, mtes_sets
from fdi.structure import redundancy, structural_rank
from fdi.testing.synthetic import chain_model, random_dynamic_model

METHODS = ("decomposed", "closure", "krysander", "smallest")


def msos(model: StructuralModel, method: str = "closure", **kw) -> set[frozenset[str]]:
    if method == "smallest":
        kw.setdefault("limit", 10**6)
    out = list(mso_sets(model, method=method, **kw))
    assert len(out) == len(set(out)), "an MSO was produced twice"
    return set(out)


def brute_force_msos(model: StructuralModel) -> set[frozenset[str]]:
    """Minimal sets with one more equation than structural rank (independent reference)."""
    names = model.equation_names
    dependent = {}
    for k in range(1, len(names) + 1):
        for s in itertools.combinations(names, k):
            dependent[frozenset(s)] = structural_rank(model, s) < k
    return {s for s, dep in dependent.items() if dep and all(not dependent[s - {e}] for e in s if len(s) > 1)}


def test_dc_motor_msos_by_hand(dc_motor) -> None:
    # Hand derivation: unknowns of G+ are dI, dw, I, w, T.
    #  (1) current loop: e1 with I from e5, w from e6, dI from d_I (differentiate yi)  -> {e1, e5, e6, d_I}
    #  (2) mechanical: e3 with w from e6, T from e7, dw from d_w                       -> {e3, e6, e7, d_w}
    #  (3) w without the speed sensor: from e3 (T by e7, dw by d_w), then check e1     -> {e1, e3, e5, e7, d_I, d_w}
    expected = {
        frozenset({"e1", "e5", "e6", "d_I"}),
        frozenset({"e3", "e6", "e7", "d_w"}),
        frozenset({"e1", "e3", "e5", "e7", "d_I", "d_w"}),
    }
    for method in METHODS:
        assert msos(dc_motor, method) == expected


def test_pd_mass_msos_by_hand(pd_mass) -> None:
    # Five equations over v, F, dv, any three of which are matchable: every four-set is an MSO.
    names = set(pd_mass.equation_names)
    expected = {frozenset(names - {e}) for e in names}
    assert msos(pd_mass) == expected


def test_three_tank_against_brute_force(three_tank) -> None:
    ref = brute_force_msos(three_tank)
    assert len(ref) == 6
    # e.g. tank 2 balance: q1 from valve 1 (p1 = y1, p2 integrated), q2 = y2, q0 = y3 closes tank 1
    assert frozenset({"e1", "e4", "e5", "e7", "e8", "e9", "d_p1", "d_p2"}) in ref
    for method in METHODS:
        assert msos(three_tank, method) == ref


def test_every_mso_has_redundancy_one(three_tank) -> None:
    for s in msos(three_tank):
        assert redundancy(three_tank, s) == 1
        for e in s:
            assert redundancy(three_tank, s - {e}) == 0


@pytest.mark.parametrize("seed", range(12))
def test_methods_agree_on_random_models(seed) -> None:
    m = random_dynamic_model(9, 6, 2, density=0.3, seed=seed)
    ref = brute_force_msos(m)
    for method in METHODS:
        assert msos(m, method) == ref


def test_chain_model_count() -> None:
    # Chain segments between any two sensors: C(r+1, 2)
    for r in (3, 8, 12):
        m = chain_model(40, r)
        assert len(msos(m)) == (r + 1) * r // 2
        assert count_msos(m).count == (r + 1) * r // 2


def test_faulty_only_and_limits(dc_motor) -> None:
    m = model_from_rows([["x"], ["x"], ["x"], ["y"], ["y"]], faults={0: "f1"})
    assert msos(m, faulty_only=True) == {frozenset({"e1", "e2"}), frozenset({"e1", "e3"})}
    sizes = [len(s) for s in mso_sets(dc_motor, limit=2)]
    assert sizes == [4, 4]
    assert all(len(s) <= 4 for s in mso_sets(dc_motor, max_size=4))


def test_mtes_textbook(dc_motor) -> None:
    # MTES: the test equation supports of minimal fault sets. In the DC motor (faults e1, e5,
    # e6, e7) each MTES has redundancy one, so each is one of its three MSOs, and every MSO
    # holds a fault: the MTES are exactly the MSOs, worked out by hand (issue 28: the old
    # check, got <= msos | got, always held). The Fault Diagnosis Toolbox agrees
    # (tests/fdi/test_fdt_oracle.py, test_our_textbook_models_match_fdt).
    got = set(mtes_sets(dc_motor))
    by_hand = {
        frozenset({"d_I", "d_w", "e1", "e3", "e5", "e7"}),
        frozenset({"d_I", "e1", "e5", "e6"}),
        frozenset({"d_w", "e3", "e6", "e7"}),
    }
    assert {frozenset(s) for s in got} == by_hand == {frozenset(s) for s in msos(dc_motor)}
    assert all(redundancy(dc_motor, s) == 1 for s in got)


def test_count_estimate_is_labelled() -> None:
    m = random_dynamic_model(18, 12, 0, density=0.15, seed=0)
    exact = count_msos(m)
    assert exact.exact and exact.count == len(msos(m))
    # a budget of 3 nodes stops the exact search, so the labelled estimate is reported
    est = count_msos(m, exact_nodes=3, seed=3)
    assert not est.exact and est.estimate is not None
    d = est.to_dict()
    assert d["mso_count"] is None and d["mso_count_lower_bound"] == est.lower_bound
    assert est.lower_bound < exact.count
    assert est.estimate.reliable
    lo, hi = d["mso_count_ci"]
    assert "ESTIMATE" in d["mso_count_method"]
    assert lo <= exact.count <= hi


def test_count_budget_is_in_nodes_and_the_same_for_both_cores() -> None:
    m = random_dynamic_model(30, 22, 4, density=0.12, seed=0)
    for budget in (50, 400, 10**6):
        a = count_msos(m, exact_nodes=budget, seed=1, core="native")
        b = count_msos(m, exact_nodes=budget, seed=1, core="python")
        assert (a.exact, a.count, a.lower_bound, a.nodes) == (b.exact, b.count, b.lower_bound, b.nodes)
        assert a.to_dict()["mso_count_nodes"] == a.nodes
    assert count_msos(m).count == 1552
