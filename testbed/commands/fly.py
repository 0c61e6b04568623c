"""``testbed fly SCENARIO``: fly the flight part of a scenario in the JSBSim truth model."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from fdi.errors import did_you_mean
from fdi.yamlio import check_mapping, load_yaml
from testbed.errors import ScenarioError

#: Top-level keys of a scenario file (the ``fdi`` part is not used here).
SCENARIO_KEYS = ("name", "description", "seed", "aircraft", "model", "flight", "sensors", "faults", "fdi")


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


def _aircraft(doc, value) -> str:
    from testbed.truth.parameters import AIRCRAFT_ROOT, DEFAULT_AIRCRAFT

    if value is None:
        return DEFAULT_AIRCRAFT
    if not isinstance(value, str):
        raise doc.fail(ScenarioError, ("aircraft",), f"expected an aircraft name, got {value!r}")
    name = Path(value).name
    known = sorted(p.name for p in AIRCRAFT_ROOT.iterdir() if (p / f"{p.name}.xml").is_file())
    if name not in known:
        raise doc.fail(ScenarioError, ("aircraft",), f"unknown aircraft '{value}'{did_you_mean(name, known)}")
    return name


def run(args: argparse.Namespace) -> int:
    from testbed.truth import TruthModel, parse_truth_config
    from testbed.truth.tracking import tracking_stats

    doc = load_yaml(args.scenario, error=ScenarioError)
    top = check_mapping(doc, doc.data, (), allowed=SCENARIO_KEYS, required=("flight",), error=ScenarioError)
    seed = args.seed
    if seed is None:
        seed = top.get("seed", 0)
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise doc.fail(ScenarioError, ("seed",), f"expected a non-negative integer, got {seed!r}")
    elif seed < 0:
        raise ScenarioError(f"--seed must be >= 0, got {seed}")
    config = parse_truth_config(doc, aircraft=_aircraft(doc, top.get("aircraft")))
    with TruthModel(config) as model:
        model.reset(seed=seed)
        log = model.run()
    stats = tracking_stats(log)
    name = top.get("name", args.scenario.stem)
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
