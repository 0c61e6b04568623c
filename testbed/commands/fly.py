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
    p.add_argument("scenario", type=Path, help="scenario YAML file, or the name of a shipped scenario")
    p.add_argument(
        "--seed", type=int, default=None, help="random seed (default: the scenario's seed, else 0)"
    )
    p.add_argument("--plot", type=Path, default=None, metavar="FILE", help="write an overview plot (PNG)")
    p.add_argument(
        "--out", type=Path, default=None, metavar="DIR", help="write flight.parquet and summary.json into DIR"
    )
    p.add_argument("--json", action="store_true", help="print the flight summary as JSON instead of the text")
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
    summary = {
        "scenario": str(args.scenario),
        "name": name,
        "seed": log.seed,
        "duration_s": float(log.time[-1]),
        "divergence": None
        if log.divergence is None
        else {"time_s": log.divergence.time, "reason": log.divergence.reason},
        "timings": {
            "total_s": log.timings.total,
            "flight_loop_s": log.timings.flight,
            "realtime_factor": log.timings.realtime_factor,
        },
        "tracking": stats.as_dict(),
        "sensor_biases": dict(log.sensor_biases),
    }

    def text(*parts: object) -> None:
        if not args.json:
            print(*parts)

    text(f"scenario {name}")
    text(log.summary())
    text(stats)
    if args.plot is not None:
        import matplotlib

        matplotlib.use("Agg")
        args.plot.parent.mkdir(parents=True, exist_ok=True)
        log.plot(path=str(args.plot))
        text(f"plot: {args.plot}")
    if args.out is not None:
        from testbed.tables import frame_table, write_parquet

        args.out.mkdir(parents=True, exist_ok=True)
        write_parquet(frame_table(log.to_pandas(), log.fields()), args.out / "flight.parquet")
        (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        text(f"log: {args.out / 'flight.parquet'}")
    if args.json:
        print(json.dumps(summary, indent=1))
    return 1 if log.diverged else 0
