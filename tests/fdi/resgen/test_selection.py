"""Test selection: exact set cover over valid generators, fault-driven search, bank files."""

from __future__ import annotations

import itertools
from collections import Counter
from pathlib import Path

import numpy as np

from fdi.diagnosability import fault_signature_matrix, isolability
from fdi.model import load_model, native_model_from_text
from fdi.mso import SmallestMSOSearch, mso_sets
from fdi.resgen import residual_generators
from fdi.resgen.bankspec import load_bank_spec, structure_hash, write_bank_spec
from fdi.resgen.selection import select_residual_generators

ROOT = Path(__file__).resolve().parents[3]


def valid_msos(model):
    return [s for s in mso_sets(model) if any(g.valid for g in residual_generators(model, s))]


def test_selection_keeps_the_best_isolability_of_valid_generators(three_tank) -> None:
    msos = valid_msos(three_tank)
    best = fault_signature_matrix(three_tank, msos).isolability().isolable
    sel = select_residual_generators(three_tank, msos)
    assert np.array_equal(sel.achieved.isolable, best)
    assert all(g.valid for g in sel.selected)
    # minimal: no smaller subset of the valid MSOs reaches the same isolability and detectability
    det = fault_signature_matrix(three_tank, msos).detectable()
    for k in range(1, len(sel.selected)):
        for combo in itertools.combinations(msos, k):
            fsm = fault_signature_matrix(three_tank, combo)
            assert not (np.array_equal(fsm.isolability().isolable, best) and fsm.detectable() == det)


def test_fault_driven_search_reaches_the_same_isolability(three_tank, dc_motor) -> None:
    for m in (three_tank, dc_motor):
        msos = valid_msos(m)
        enumerated = select_residual_generators(m, msos)
        driven = select_residual_generators(m)
        assert np.array_equal(driven.achieved.isolable, enumerated.achieved.isolable)
        # what is missing against the structural target is proved unreachable, not skipped
        target = isolability(m, causality="int").isolable
        missing = {(a, b) for a in range(len(m.faults)) for b in range(len(m.faults)) if target[a, b]} - {
            (a, b)
            for a in range(len(m.faults))
            for b in range(len(m.faults))
            if driven.achieved.isolable[a, b]
        }
        unreachable = {(m.faults.index(a), m.faults.index(b)) for a, b in driven.unreachable_pairs}
        assert missing == unreachable and not driven.unresolved_pairs


def test_kept_generators_stay_and_the_search_only_adds_what_they_miss(three_tank) -> None:
    free = select_residual_generators(three_tank)
    # keep one generator the free selection did not choose: it must stay, the result must keep
    # the free selection's isolability, and nothing superfluous may be added
    others = [
        g
        for s in valid_msos(three_tank)
        for g in residual_generators(three_tank, s)
        if g.valid and g.mso not in {x.mso for x in free.selected}
    ]
    assert others, "the three-tank model has valid generators outside the minimal bank"
    kept = others[0]
    sel = select_residual_generators(three_tank, keep=[kept])
    assert sel.selected[0] is kept and sel.stats["kept"] == 1
    assert np.array_equal(sel.achieved.isolable, free.achieved.isolable)
    assert len(sel.selected) <= len(free.selected) + 1
    # every added generator is needed: dropping any one of them loses a detection or separation
    fsm = fault_signature_matrix(three_tank, [g.mso for g in sel.selected])
    for k in range(1, len(sel.selected)):
        rest = [g.mso for i, g in enumerate(sel.selected) if i != k]
        sub = fault_signature_matrix(three_tank, rest)
        assert not (
            np.array_equal(sub.isolability().isolable, fsm.isolability().isolable)
            and sub.detectable() == fsm.detectable()
        )


DEPENDENT = """
name: dependent
variables:
  unknown: [z, h]
  measured: [z_m, h_m]
dependent_sets: [[e1, e2]]
equations:
  - {id: e1, eq: "h = 2*z", fault: true}
  - {id: e2, eq: "z = h/2", fault: true}
  - {id: s1, eq: "z_m = z", fault: true}
  - {id: s2, eq: "h_m = h", fault: true}
"""


def test_declared_dependent_sets_are_excluded() -> None:
    m = native_model_from_text(DEPENDENT)
    degenerate = {frozenset({"e1", "e2", "s1"}), frozenset({"e1", "e2", "s2"})}
    assert degenerate <= set(mso_sets(m))  # structurally MSOs, with identically zero residuals
    found = {frozenset(m.names(s.equations)) for s in SmallestMSOSearch(m).enumerate()}
    assert found == {frozenset({"e1", "s1", "s2"}), frozenset({"e2", "s1", "s2"})}


def test_bank_file_round_trip(dc_motor, tmp_path) -> None:
    gens = [g for s in mso_sets(dc_motor) for g in residual_generators(dc_motor, s) if g.valid]
    path = tmp_path / "bank.json"
    write_bank_spec(dc_motor, gens, path)
    names, back = load_bank_spec(path, dc_motor)
    assert [g.mso for g in back] == [g.mso for g in gens] and len(set(names)) == len(names)


def test_shipped_uav_bank_is_valid_on_the_current_model() -> None:
    model = load_model(ROOT / "fdi" / "models" / "fixed_wing_uav.yaml")
    _, gens = load_bank_spec(ROOT / "fdi" / "models" / "fixed_wing_uav.bank.json", model)
    assert len(gens) >= 20
    assert all(g.valid and g.semi_explicit and (g.structural_index or 0) <= 1 for g in gens)  # Theorem 1
    # the closest valid set to the paper's Sec. V-C generator (see fixed_wing_uav.md)
    paper_core = {
        "c91",
        "c92",
        "c94",
        "c95",
        "c96",
        "c99",
        "c100",
        "c101",
        "c112",
        "c113",
        "s17",
        "s20",
        "s21",
    }
    prop = [g for g in gens if g.residual == "s22" and g.dynamic == ("n_p",) and paper_core <= set(g.mso)]
    assert prop, "the Sec. V-C propeller residual is in the bank"
    assert prop[0].klass == "triangular"


def test_shipped_uav_bank_is_what_the_readme_says() -> None:
    """The figures the README gives for the shipped bank, recomputed from its generators."""
    model = load_model(ROOT / "fdi" / "models" / "fixed_wing_uav.yaml")
    names, gens = load_bank_spec(ROOT / "fdi" / "models" / "fixed_wing_uav.bank.json", model)
    assert len(gens) == 43
    assert Counter(g.klass for g in gens) == {"triangular": 42, "algebraic-loop": 1}
    assert all(g.structural_index in (0, 1) for g in gens)  # Sigma-method index (0: an ODE)
    achieved = fault_signature_matrix(model, [g.mso for g in gens]).isolability()
    assert achieved.n_isolable_pairs == 2946
    assert isolability(model, causality="int").n_isolable_pairs == 3192
    prop = gens[names.index("r_s22_18")]
    assert set(prop.mso) == {
        *("c91", "c92", "c94", "c95", "c96", "c99", "c100", "c101", "c109", "c111", "c112", "c113"),
        *("s15", "s17", "s20", "s21", "s22", "d_n_p"),
    }
    assert (prop.residual, prop.dynamic, prop.klass, prop.semi_explicit) == (
        "s22",
        ("n_p",),
        "triangular",
        True,
    )
    assert prop.structural_index == 1
    from fdi.numeric import ResidualBank

    program = ResidualBank(model, gens, names=names, backend="python").program
    assert (program.shared_steps, program.total_free_steps) == (1722, 1926)  # shared between generators
    assert structure_hash(model)
