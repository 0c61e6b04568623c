"""``testbed run SCENARIO``: calibrate, fly, detect, isolate and score one scenario."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "run",
        help="run a scenario: calibrated thresholds, detection, isolation, results and plots",
        description="Calibrate the residual thresholds on fault-free flights (cached), fly the "
        "scenario in the JSBSim truth model, evaluate the residual bank, detect and isolate the "
        "faults, and write results/<scenario>/<run-id>/ (summary.json, timeseries.parquet, "
        "residuals.png). Exit 0 when the run does what the scenario expects, 1 when not (missed "
        "detection, false alarm, wrong isolation, divergence), 2 for a bad scenario.",
    )
    p.add_argument(
        "scenario", type=Path, help="scenario YAML file, or the name of a shipped scenario (prop_blade)"
    )
    p.add_argument("--seed", type=int, default=None, help="root seed (default: the scenario's)")
    p.add_argument(
        "--out", type=Path, default=Path("results"), metavar="DIR", help="results root (default: results/)"
    )
    p.add_argument("--no-plot", action="store_true", help="do not draw residuals.png")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument(
        "--json",
        action="store_true",
        help="print summary.json (and the result folder) instead of the text summary",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from testbed.config import load_scenario
    from testbed.errors import ScenarioError
    from testbed.run import human_summary, run_scenario, summary, write_results

    t0 = time.perf_counter()
    if args.seed is not None and args.seed < 0:
        raise ScenarioError(f"--seed must be >= 0, got {args.seed}")
    scenario = load_scenario(args.scenario)

    def progress(msg: str) -> None:
        if not args.quiet:
            print(f"[{time.perf_counter() - t0:6.1f} s] {msg}", file=sys.stderr, flush=True)

    progress(f"scenario {scenario.name}: {scenario.truth.duration:g} s, {len(scenario.faults)} fault(s)")
    result = run_scenario(scenario, seed=args.seed, results=args.out, progress=progress)
    folder = write_results(result, args.out, plot=not args.no_plot)
    s = summary(result)
    if args.json:
        import json

        print(json.dumps({"folder": str(folder), "summary": s}, indent=1))
        return 0 if s["verdict"]["pass"] else 1
    print(human_summary(s))
    print(f"results: {folder}")
    if (folder / "residuals.png").is_file():
        print(f"plot: {folder / 'residuals.png'}")
    print(f"wall time {time.perf_counter() - t0:.1f} s")
    return 0 if s["verdict"]["pass"] else 1
