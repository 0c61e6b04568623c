"""Sensor placement against the Fault Diagnosis Toolbox's SensorPlacementDetectability and
SensorPlacementIsolability (Krysander and Frisk 2008), where every variable is solvable.

FDT returns its sets as lists of variable names and may repeat a superset (its isolability
step unions the hitting sets found after each detectability set); the comparison is on the
minimal sets. FDT answers "nothing to add" with an empty list, which is our ``{frozenset()}``.
"""

from __future__ import annotations

import contextlib
import io
import itertools
import warnings

import pytest

from fdi.diagnosability import detectability
from fdi.model.fdt import from_fdt, to_fdt
from fdi.model.structural import StructuralModel, model_from_rows
from fdi.placement import PlacementOracle, add_sensors, sensor_candidates, sensor_placement
from fdi.structure import dulmage_mendelsohn
from fdi.testing.synthetic import random_model

pytestmark = pytest.mark.oracle

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import faultdiagnosistoolbox as fdt


def fdt_sets(m: StructuralModel, goal: str, candidates: list[str] | None = None) -> set[frozenset[str]]:
    fm = to_fdt(m)
    fm.PossibleSensorLocations(candidates)
    fm.SensorLocationsWithFaults()  # new sensors are fault-free, as ours
    with contextlib.redirect_stdout(io.StringIO()):  # FDT prints its symmetry warning
        names, _ = (
            fm.SensorPlacementDetectability() if goal == "detectability" else fm.SensorPlacementIsolability()
        )
    found = {frozenset(str(x) for x in s) for s in names}
    return {s for s in found if not any(t < s for t in found)} or {frozenset()}


def ours(m: StructuralModel, goal: str, oracle: PlacementOracle | None = None) -> set[frozenset[str]]:
    p = sensor_placement(m, goal=goal, limit=None, check_realizable=False, oracle=oracle)
    assert p.complete
    return set(p.sensor_sets)


def no_under_determined_part(m: StructuralModel) -> bool:
    return not dulmage_mendelsohn(m).under.equations  # FDT refuses such models


def bundled_variants() -> list[StructuralModel]:
    """FDT's bundled models, and each with one or two equations holding known signals removed."""
    out = []
    for name in ("three_tank", "electric_motor", "induction_motor"):
        m = from_fdt(getattr(fdt.models, name))
        out.append(m)
        with_signals = [e.name for e in m.equations if e.knowns and not e.derivative_of]
        for k in (1, 2):
            for drop in itertools.combinations(with_signals, k):
                sub = m.submodel(
                    [x for x in m.equation_names if x not in drop], name=f"{name}-{'-'.join(drop)}"
                )
                if sub.faults and no_under_determined_part(sub):
                    out.append(sub)
    return out


BUNDLED = bundled_variants()


@pytest.mark.parametrize("m", BUNDLED, ids=[m.name for m in BUNDLED])
def test_bundled_models_and_variants_match_fdt(m) -> None:
    oracle = PlacementOracle(m, sensor_candidates(m))
    for goal in ("detectability", "isolability"):
        assert ours(m, goal, oracle) == fdt_sets(m, goal), goal


def test_bundled_variants_need_sensors() -> None:
    needing = [m.name for m in BUNDLED if fdt_sets(m, "detectability") != {frozenset()}]
    assert len(BUNDLED) >= 30 and len(needing) >= 10


def random_models(n: int = 36) -> list[StructuralModel]:
    out = []
    for seed, (ne, nv) in itertools.product(range(100), [(8, 7), (10, 8), (12, 12)]):
        m = random_model(ne, nv, density=0.25, n_faults=min(ne, 6), seed=seed)
        if no_under_determined_part(m) and detectability(m).undetectable:
            out.append(m)
        if len(out) == n:
            return out
    raise AssertionError("too few random models")  # pragma: no cover


def test_random_models_match_fdt() -> None:
    models = random_models()
    nontrivial = 0
    for m in models:
        oracle = PlacementOracle(m, sensor_candidates(m))
        for goal in ("detectability", "isolability"):
            expected = fdt_sets(m, goal)
            assert ours(m, goal, oracle) == expected, (m.name, goal)
            nontrivial += expected != {frozenset()}
    assert len(models) >= 30 and nontrivial >= 60


def test_fdt_drops_a_fault_when_candidates_exclude_its_downstream_block() -> None:
    """Regression: FDT keeps only the faults of the maximal blocks of the just-determined part
    before restricting to the candidate locations. Here e1/x1 -> e2/x2 (e2 uses x1), faults f1
    and f2, and only x1 may be measured. f2's detectability set {x2} is empty on the
    candidates and f1's block is not maximal, so FDT answers "nothing to add", leaving f1
    undetectable although a sensor on x1 detects it (the MSO {e1, y_x1})."""
    m = model_from_rows([["x1"], ["x1", "x2"]], faults={0: "f1", 1: "f2"})
    assert fdt_sets(m, "detectability", ["x1"]) == {frozenset()}
    p = sensor_placement(m, ["x1"])
    assert set(p.sensor_sets) == {frozenset(["x1"])} and [r.label for r in p.unreachable] == ["f2"]
    assert detectability(m).undetectable == ("f1", "f2")
    assert detectability(add_sensors(m, ["x1"])).undetectable == ("f2",)
