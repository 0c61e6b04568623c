"""Isolation by fault estimation on fresh seeds of a single-run scenario (a measurement).

For each root seed, the scenario is calibrated (cached), flown and scored by the pipeline's
one scoring path; the table gives, per seed, the structural isolation (the rules of
testbed.run.isolate.isolation alone), the isolation by fault estimation, and the estimate against
the injected magnitude. The baseline in the same run is the structural isolation.

    python tests/benchmarks/bench_isolation_estimation.py [scenario] [first_seed] [count]
"""

from __future__ import annotations

import json
import platform
import subprocess
import sys
from pathlib import Path

from testbed.config import load_scenario
from testbed.run.isolate.isolation import isolation_verdict
from testbed.run.pipeline import run_scenario


def main() -> None:
    path = Path(sys.argv[1] if len(sys.argv) > 1 else "scenarios/prop_blade.yaml")
    first = int(sys.argv[2]) if len(sys.argv) > 2 else 101
    count = int(sys.argv[3]) if len(sys.argv) > 3 else 20
    sc = load_scenario(path)
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    print(
        f"# {path} seeds {first}..{first + count - 1}, commit {commit}, {platform.node()} ({platform.machine()})"
    )
    rows = []
    for seed in range(first, first + count):
        r = run_scenario(sc, seed=seed)
        if r.diverged or r.detection is None:
            print(seed, "diverged")
            continue
        inj = [h for f in r.injected() for h in f["hypotheses"]]
        est = r.estimation
        structural = est.structural if est is not None and est.structural is not None else r.isolation
        old = isolation_verdict(structural, inj, r.hypotheses, r.fdi.sensitivity)["correct"]
        new = isolation_verdict(r.isolation, inj, r.hypotheses, r.fdi.sensitivity)["correct"]
        best = est.to_json()["best"] if est is not None else None
        mag = r.scenario.faults[0].magnitude if r.scenario.faults else None
        row = {
            "seed": seed,
            "detected": r.detection.detected,
            "structural": list(structural.candidates),
            "structural_correct": bool(old) if r.detection.detected else None,
            "estimated": list(r.isolation.candidates),
            "rule": r.isolation.rule,
            "correct": bool(new) if r.detection.detected else None,
            "best": best["hypothesis"] if best else None,
            "estimate": best["value"] if best else None,
            "half_width": (best["interval"][1] - best["value"]) if best else None,
            "settled_s": best["settled_s"] if best else None,
            "injected": mag,
            "margin": est.to_json()["margin"] if est else None,
            "level": est.level if est else None,
        }
        rows.append(row)
        print(json.dumps(row), flush=True)
    det = [x for x in rows if x["detected"]]
    n = len(det)
    ok_old = sum(bool(x["structural_correct"]) for x in det)
    ok_new = sum(bool(x["correct"]) for x in det)
    errs = [
        abs(x["estimate"] - x["injected"])
        for x in det
        if x["best"] and x["estimate"] is not None and x["injected"] is not None and x["correct"]
    ]
    within = sum(e <= 0.05 for e in errs)
    print(f"detected {n}/{len(rows)}; isolation correct: structural {ok_old}/{n}, estimation {ok_new}/{n}")
    if errs:
        print(
            f"estimate within 0.05 of injected: {within}/{len(errs)}; median |error| {sorted(errs)[len(errs) // 2]:.3f}"
        )


if __name__ == "__main__":
    main()
