"""The count estimator: unbiased walks, honest intervals, the same answer from both cores."""

from __future__ import annotations

import pytest

from fdi.model.structural import StructuralModel
from fdi.mso import CircuitCount, count_msos, count_mtes
from fdi.mso.engine import PSOEngine
from fdi.mso.estimate import CountEstimate, estimate_circuit_count, splitmix64
from fdi.mso.mtes import CircuitSearch
from fdi.testing.synthetic import chain_model, random_dynamic_model, sensor_model


def _search(m: StructuralModel, *, mtes: bool) -> CircuitSearch:
    plus, _ = PSOEngine(m).plus(range(m.n_equations))
    rows = (
        frozenset(i for i, e in enumerate(m.equations) if e.faults)
        if mtes
        else frozenset(range(m.n_equations))
    )
    return CircuitSearch(m.eq_vars, plus, rows)


def test_native_and_python_estimates_are_bit_identical() -> None:
    search = _search(random_dynamic_model(30, 22, 4, density=0.12, seed=0), mtes=False)
    for kw in ({}, {"depth": 1, "exact_below": 3}, {"beta": 0.0, "exact_below": 0}):
        a = estimate_circuit_count(search, seed=5, min_walks=60, core="native", **kw)
        b = estimate_circuit_count(search, seed=5, min_walks=60, core="python", **kw)
        assert (a.estimate, a.ci, a.walks, a.nodes) == (b.estimate, b.ci, b.walks, b.nodes)


def test_seed_makes_the_estimate_reproducible() -> None:
    search = _search(random_dynamic_model(30, 22, 4, density=0.12, seed=0), mtes=False)
    a = estimate_circuit_count(search, seed=5)
    b = estimate_circuit_count(search, seed=5)
    c = estimate_circuit_count(search, seed=6)
    assert a.estimate == b.estimate and a.ci == b.ci
    assert c.estimate != a.estimate


def test_splitmix64_reference_values() -> None:
    # first outputs of splitmix64 from state 0 (Steele, Lea & Flood 2014; also Java's SplittableRandom)
    state, x = splitmix64(0)
    assert x == 0xE220A8397B1DCDAF
    _, y = splitmix64(state)
    assert y == 0x6E789E6AA1B965F4


# Coverage on small models and on models with exact counts between 1e4 and 1e6 (the last
# three; the exact search counts them in well under a second): 20 seeds each, the 95% interval
# must hold the truth at least 17 times (a binomial(20, 0.95) falls below that with p = 1.6 %;
# the seeds are fixed, so the test is deterministic).
COVERAGE: list = [
    (lambda: random_dynamic_model(30, 22, 4, density=0.12, seed=0), False, 1552),
    (lambda: random_dynamic_model(30, 22, 4, density=0.12, seed=0), True, 1249),
    (lambda: random_dynamic_model(36, 26, 4, density=0.1, seed=1), False, 930),
    (lambda: random_dynamic_model(40, 30, 5, density=0.09, seed=2), True, 1207),
    (lambda: chain_model(60, 10, seed=1, extra_edges=8), False, 104),
    (lambda: sensor_model(density=0.04, seed=511), False, 39_385),
    (lambda: sensor_model(density=0.045, seed=511), False, 226_873),
    (lambda: sensor_model(density=0.0475, seed=511, n_faults=30), True, 7_198),
]


@pytest.mark.parametrize("case", range(len(COVERAGE)))
def test_interval_coverage(case) -> None:
    make, mtes, known = COVERAGE[case]
    m = make()
    counted = count_mtes(m) if mtes else count_msos(m)
    assert counted.exact and counted.count == known
    search = _search(m, mtes=mtes)
    inside = 0
    for seed in range(20):
        est = estimate_circuit_count(search, seed=seed, precision=0.1)
        assert est.reliable and est.relative_half_width < 0.2
        inside += est.ci[0] <= known <= est.ci[1]
    assert inside >= 17


def _count(estimate: float, ci: tuple[float, float], lower: int) -> CircuitCount:
    e = CountEstimate(estimate, ci, 29_516, 12, 0.0, 0.05, 1_500_000, 0, 1.0)
    return CircuitCount("mso", False, None, lower, e, 2_026_935, "compiled C core", 19.8)


def test_a_wide_interval_is_reported_as_a_lower_bound_and_an_order_of_magnitude() -> None:
    """The UAV's figures before the rule: ~2.37e15, 95 % CI 0..5.99e15 (+-126.5 %)."""
    c = _count(2.37e15, (0.0, 5.99e15), 374_412)
    assert not c.printable_interval and c.order_of_magnitude == 15
    line = c.describe()
    assert line.startswith("MSO sets: at least 374,412 (proven: enumerated), of the order of 10^15")
    assert "CI" not in line and "+-126%" in line
    d = c.to_dict()
    assert d["mso_count_ci"] is None and d["mso_count_estimate"] is None
    assert d["mso_count_lower_bound"] == 374_412 and d["mso_count_order_of_magnitude"] == 15
    assert d["mso_count_method"].startswith("LOWER BOUND (enumerated) and ORDER OF MAGNITUDE")


def test_an_interval_is_printed_only_within_25_percent() -> None:
    ok = _count(1.0e6, (0.76e6, 1.24e6), 1000)  # +-24 %
    assert ok.printable_interval and "95% CI 7.6e+05..1.24e+06, +-24.0%" in ok.describe()
    assert ok.to_dict()["mso_count_ci"] == [0.76e6, 1.24e6]
    wide = _count(1.0e6, (0.74e6, 1.26e6), 1000)  # +-26 %
    assert not wide.printable_interval and "CI" not in wide.describe()


#: (model, exact count): counts of 1e3 to 2e5 that the compiled core finishes in a second
BOUNDS: list = [
    (lambda: random_dynamic_model(30, 22, 4, density=0.12, seed=0), 1552),
    (lambda: chain_model(60, 10, seed=1, extra_edges=8), 104),
    (lambda: sensor_model(density=0.04, seed=511), 39_385),
    (lambda: sensor_model(density=0.045, seed=511), 226_873),
]


@pytest.mark.parametrize("case", range(len(BOUNDS)))
def test_the_lower_bound_is_proven_and_a_printed_interval_never_starts_at_0(case) -> None:
    make, known = BOUNDS[case]
    m = make()
    assert count_msos(m).count == known
    for exact_nodes, estimate_nodes in ((1, 3000), (50, 20_000), (2000, 200_000)):
        for seed in range(3):
            c = count_msos(m, exact_nodes=exact_nodes, estimate_nodes=estimate_nodes, seed=seed)
            if c.exact:
                assert c.count == known
                continue
            assert c.lower_bound <= known
            if c.printable_interval:
                lo, _ = c.interval
                assert lo >= 0.75 * c.value > 0 and "95% CI" in c.describe()
            else:
                assert "at least" in c.describe() and c.to_dict()["mso_count_ci"] is None


def test_the_pilot_skip_still_proves_a_lower_bound() -> None:
    """When the pilot says the exact search cannot finish, a shorter enumeration still runs:
    the bound is the number of sets it met, never 0."""
    m = sensor_model(density=0.045, seed=511)
    c = count_msos(m, exact_nodes=5000, estimate_nodes=20_000)
    assert not c.exact and 0 < c.lower_bound < 226_873
