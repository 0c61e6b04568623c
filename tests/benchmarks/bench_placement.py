"""Benchmark: sensor placement on the 164-equation UAV model, the Fault Diagnosis Toolbox in the same run.

1. Full detectability (c103 and c119 are undetectable) with every one of the 143 unknowns a
   candidate, on the mixed, integral and realizable bases; the target is <= 60 s each on a
   2-core machine. FDT's ``SensorPlacementDetectability`` (mixed only) is timed on the same
   structure and its answer compared.
2. Maximal isolability in mixed causality with every unknown a candidate: every minimal set,
   against FDT's ``SensorPlacementIsolability`` (same minimal sets, time ratio).
3. Isolability gained per sensor: each candidate of ``docs/fixed_wing_uav.sensors.yaml`` alone
   (mixed and integral), and the ten best single sensors among all unknowns.
4. The FDT oracle's random models (tests/fdi/test_placement_oracle.py): total time, ours and FDT.

Prints the git commit and the machine. Run: ``python tests/benchmarks/bench_placement.py``
"""

from __future__ import annotations

import contextlib
import io
import os
import platform
import subprocess
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fdi.model import load_model  # noqa: E402
from fdi.model.fdt import to_fdt  # noqa: E402
from fdi.model.native import load_sensor_candidates  # noqa: E402
from fdi.placement import PlacementOracle, sensor_candidates, sensor_gains, sensor_placement  # noqa: E402

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import faultdiagnosistoolbox  # noqa: F401

TARGET_S = 60.0


def fdt_minimal(m, goal: str) -> tuple[set[frozenset[str]], float]:
    fm = to_fdt(m.with_all_solvable())
    fm.PossibleSensorLocations()
    fm.SensorLocationsWithFaults()
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        names, _ = (
            fm.SensorPlacementDetectability() if goal == "detectability" else fm.SensorPlacementIsolability()
        )
    dt = time.perf_counter() - t0
    found = {frozenset(str(x) for x in s) for s in names}
    return {s for s in found if not any(t < s for t in found)} or {frozenset()}, dt


def main() -> None:
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=ROOT)
    print(
        f"commit {commit.stdout.strip() or '?'}; {platform.node()} {platform.processor() or platform.machine()}, "
        f"{os.cpu_count()} cores, Python {platform.python_version()}"
    )
    uav = load_model(ROOT / "fdi" / "models" / "fixed_wing_uav.yaml")
    cands = sensor_candidates(uav)
    oracle = PlacementOracle(uav, cands)
    ref, t_fdt = fdt_minimal(uav, "detectability")
    failed = []
    for basis in ("mixed", "int", "realizable"):
        t0 = time.perf_counter()
        p = sensor_placement(uav, cands, basis=basis, oracle=PlacementOracle(uav, cands), limit=None)
        dt = time.perf_counter() - t0
        sets = ", ".join("{" + ", ".join(s.sensors) + "}" for s in p.sets)
        same = set(p.sensor_sets) == ref
        print(
            f"UAV full detectability ({basis:10s}): {dt:6.2f} s, {p.stats['ilp_solves']:3d} ILP solves, "
            f"sets {sets} (complete {p.complete}); FDT {t_fdt:.3f} s, ratio {dt / t_fdt:.0f}x, same sets: {same}"
        )
        if dt > TARGET_S:
            failed.append(f"{basis} detectability placement took {dt:.1f} s > {TARGET_S:.0f} s")
        if not same:
            failed.append(f"{basis} detectability sets differ from FDT's")
    ref, t_fdt = fdt_minimal(uav, "isolability")
    t0 = time.perf_counter()
    p = sensor_placement(uav, cands, goal="isolability", oracle=oracle, limit=None, check_realizable=False)
    dt = time.perf_counter() - t0
    print(
        f"UAV maximal isolability (mixed): {dt:.1f} s for {len(p.sets)} minimal sets of {len(p.sets[0].sensors)} "
        f"sensors ({len(p.requirements)} requirements, {p.stats['families_computed']} families); FDT {t_fdt:.2f} s "
        f"({len(ref)} minimal sets), ratio {dt / t_fdt:.0f}x, same sets: {set(p.sensor_sets) == ref}"
    )
    if set(p.sensor_sets) != ref:
        failed.append("mixed isolability sets differ from FDT's")
    base = p.baseline
    print(
        f"baseline isolable ordered pairs: mixed {base['mixed']['isolable_pairs']}, int {base['int']['isolable_pairs']}"
    )
    shipped = load_sensor_candidates(ROOT / "docs" / "fixed_wing_uav.sensors.yaml", uav)
    print("isolability gained per sensor (docs/fixed_wing_uav.sensors.yaml), each alone:")
    t0 = time.perf_counter()
    gains = sensor_gains(uav, cands, oracle=oracle)
    t_gain = time.perf_counter() - t0
    by = {g.sensor: g for g in gains}
    for c in shipped:
        g = by[c.variable]
        det = sorted(set().union(*g.detectable.values()))
        print(
            f"  {c.variable:8s} cost {c.cost:4g}: mixed +{g.isolable_pairs['mixed']:3d}, int +{g.isolable_pairs['int']:3d}"
            + (f", detects {', '.join(det)}" if det else "")
        )
    best = sorted(gains, key=lambda g: (-g.isolable_pairs["int"], -g.isolable_pairs["mixed"], g.sensor))[:10]
    print(
        f"ten best single sensors of all {len(cands)} unknowns ({t_gain:.1f} s): "
        + ", ".join(
            f"{g.sensor} (+{g.isolable_pairs['int']} int, +{g.isolable_pairs['mixed']} mixed)" for g in best
        )
    )
    sys.path.insert(0, str(ROOT / "tests" / "fdi"))
    from test_placement_oracle import fdt_sets, ours, random_models

    models = random_models()
    t_ours = t_theirs = 0.0
    agree = 0
    for m in models:
        for goal in ("detectability", "isolability"):
            t0 = time.perf_counter()
            a = ours(m, goal)
            t_ours += time.perf_counter() - t0
            t0 = time.perf_counter()
            b = fdt_sets(m, goal)
            t_theirs += time.perf_counter() - t0
            agree += a == b
    print(
        f"{len(models)} random models, both goals: {agree}/{2 * len(models)} agree with FDT; ours {t_ours:.2f} s, "
        f"FDT {t_theirs:.2f} s (ratio {t_ours / t_theirs:.1f}x; ours also evaluates every set in two causalities)"
    )
    if agree != 2 * len(models):
        failed.append("random models disagree with FDT")
    if failed:
        raise SystemExit("; ".join(failed))


if __name__ == "__main__":
    main()
