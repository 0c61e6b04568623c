"""Benchmark: identifying one FDI unit on two 50 s flights, the hand-written Levenberg-Marquardt
of :func:`fdi.identify.identify` (``solver="lm"``) against :func:`scipy.optimize.least_squares`
(``solver="scipy"``) on the same problem, in the same run.

The unit is ``prop_blade``'s (the full UAV model's shipped bank, every parameter drawn within
10 %), identified as ``fdi.identify`` asks (``testbed.run.calibrate.identification``: the
drift rule's residuals, each flight's sensor biases as nuisance). Both solvers get the same
finite-difference Jacobian; ``lm`` reuses it while its steps improve, ``scipy`` recomputes it
at every iteration. Prints wall time, bank evaluations, the final cost and how far the two
estimates lie apart in posterior standard deviations, and the ratio.

Run: ``python tests/benchmarks/bench_identify.py [--seed N]``
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from testbed.config import Identify, load_scenario  # noqa: E402
from testbed.run.calibrate.identification import identify_unit, scenario_spec  # noqa: E402
from testbed.run.flights import fly_flight  # noqa: E402
from testbed.run.unit import scenario_unit, seed_streams  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=7, help="root seed of the scenario (default: 7)")
    args = ap.parse_args()
    base = load_scenario(ROOT / "scenarios" / "prop_blade.yaml").with_seed(args.seed)
    scenario = replace(base, truth=replace(base.truth, duration=50.0, faults=()))
    streams = seed_streams(scenario.seed, 2)
    unit = scenario_unit(scenario, seed=streams["parameters"])
    t0 = time.perf_counter()
    flights = [fly_flight(scenario, unit, s) for s in streams["calibration"]]
    fly_s = time.perf_counter() - t0
    spec = scenario_spec(unit, scenario, Identify())
    policy = scenario.fdi.thresholds
    results = {}
    for solver in ("lm", "scipy"):
        t1 = time.perf_counter()
        _, out = identify_unit(unit, flights, replace(spec, solver=solver), policy)
        results[solver] = (time.perf_counter() - t1, out)
    print(
        f"identification of prop_blade's unit (seed {args.seed}) on 2 x 50 s flights (flown in {fly_s:.1f} s)"
    )
    print(f"{'solver':<8} {'wall [s]':>9} {'bank runs':>10} {'cost':>12} {'informed':>9}")
    for solver, (wall, out) in results.items():
        print(f"{solver:<8} {wall:9.2f} {out.evaluations:10d} {out.cost_after:12.6g} {len(out.informed):9d}")
    (w_lm, lm), (w_sp, sp) = results["lm"], results["scipy"]
    common = [p for p in lm.informed if p in sp.informed]
    apart = max(
        (abs(lm.estimates[p].estimate - sp.estimates[p].estimate) / lm.estimates[p].std for p in common),
        default=0.0,
    )
    print(f"ratio scipy / lm: wall {w_sp / w_lm:.2f}, bank runs {sp.evaluations / lm.evaluations:.2f}")
    print(
        f"the estimates of {len(common)} parameters both inform lie within {apart:.2f} posterior std of each other"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
