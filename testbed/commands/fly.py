"""``testbed fly SCENARIO``: fly the flight part of a scenario in the JSBSim truth model."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from testbed.errors import ScenarioError


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "fly",
        help="fly a scenario's flight in the JSBSim truth model and plot it",
        description="Fly the flight, sensors and faults sections of a scenario file closed loop in "
        "the JSBSim truth model; print tracking statistics, optionally plot (PNG) and save the log.",
    )
    p.add_argument("scenario", type=Path, help="scenario YAML file")
    p.add_argument(
        "--seed", type=int, default=None, help="random seed (default: the scenario's seed, else 0)"
    )
    p.add_argument("--plot", type=Path, default=None, metavar="FILE", help="write an overview plot (PNG)")
    p.add_argument(
        "--out", type=Path, default=None, metavar="DIR", help="write flight.parquet and summary.json into DIR"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from testbed.config import load_truth_scenario
    from testbed.truth import TruthModel
    from testbed.truth.tracking import tracking_stats

    if args.seed is not None and args.seed < 0:
        raise ScenarioError(f"--seed must be >= 0, got {args.seed}")
    plan = load_truth_scenario(args.scenario)
    seed = plan.seed if args.seed is None else args.seed
    config = plan.truth
    with TruthModel(config) as model:
        model.reset(seed=seed)
        log = model.run()
    stats = tracking_stats(log)
    name = plan.name
    print(f"scenario {name}")
    print(log.summary())
    print(stats)
    if args.plot is not None:
        import matplotlib

        matplotlib.use("Agg")
        args.plot.parent.mkdir(parents=True, exist_ok=True)
        log.plot(path=str(args.plot))
        print(f"plot: {args.plot}")
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        log.to_pandas().to_parquet(args.out / "flight.parquet")
        summary = {
            "scenario": str(args.scenario),
            "name": name,
            "seed": log.seed,
            "duration": float(log.time[-1]),
            "divergence": None
            if log.divergence is None
            else {"time": log.divergence.time, "reason": log.divergence.reason},
            "timings": {
                "total_s": log.timings.total,
                "flight_loop_s": log.timings.flight,
                "realtime_factor": log.timings.realtime_factor,
            },
            "tracking": stats.as_dict(),
            "sensor_biases": dict(log.sensor_biases),
        }
        (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        print(f"log: {args.out / 'flight.parquet'}")
    return 1 if log.diverged else 0
