"""``testbed identify SCENARIO LOG [LOG ...]``: identify a scenario's FDI unit on flight logs.

The unit is the one ``testbed run`` builds for the scenario (its model, binding, bank and
parameter draw); its parameters are identified on the fault-free logs given
(:func:`testbed.run.calibrate.identification.identify_unit`, after :func:`fdi.identify.identify`), with the
scenario's ``fdi.parameter_error`` as the prior and its ``fdi.identify`` settings. Logs are
tables indexed by time: ``flight.parquet`` from ``testbed fly --out`` (indexed by ``time_s``,
the outputs' name for time), or CSV/Parquet files with a time column ``time_s``, ``t`` or
``time`` [s] and one column per bound channel.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from fdi.errors import did_you_mean
from testbed.errors import ScenarioError
from testbed.signals.readers import TableLog, read_table_log


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "identify",
        help="identify a scenario's FDI unit on fault-free flight logs",
        description="Identify the parameters of the FDI unit that 'testbed run' builds for a scenario on "
        "fault-free flight logs (regularised nonlinear least squares on the residuals, the scenario's "
        "fdi.parameter_error as the prior); print each parameter's estimate, standard deviation and "
        "whether the data inform it, and the residual spread on held-out logs.",
    )
    p.add_argument("scenario", type=Path, help="scenario YAML file (model, binding, prior, fdi.identify)")
    p.add_argument("logs", nargs="+", type=Path, help="fault-free logs to fit (CSV or Parquet)")
    p.add_argument(
        "--held-out",
        nargs="+",
        type=Path,
        default=[],
        metavar="LOG",
        help="logs to report the spread on (default: none)",
    )
    p.add_argument("--out", type=Path, default=None, metavar="FILE", help="write the identification as JSON")
    p.add_argument("--json", action="store_true", help="print the identification as JSON instead of a table")
    p.set_defaults(func=run)


def _check_channels(log: TableLog, fdi: Any) -> None:
    mapping = fdi.binding.mapping if fdi.binding is not None else {}
    for var in fdi.bank.inputs:
        channel = mapping.get(var, var)
        if channel not in log:
            raise ScenarioError(
                f"{log.path}: no column '{channel}' (bound to the model's '{var}' by "
                f"{fdi.declared.source}){did_you_mean(channel, log.channels)}"
            )


def run(args: argparse.Namespace) -> int:
    from testbed.config import Identify, load_scenario
    from testbed.run.cache import write_json_atomic
    from testbed.run.calibrate.identification import identify_unit, scenario_spec
    from testbed.run.flights import from_channels
    from testbed.run.unit import scenario_unit, seed_streams

    scenario = load_scenario(args.scenario)
    if scenario.fdi.parameter_error <= 0:
        raise ScenarioError(
            f"{args.scenario}: fdi.parameter_error is 0: the unit has no prior uncertainty to identify"
        )
    fit = [read_table_log(p) for p in args.logs]
    held = [read_table_log(p) for p in args.held_out]
    streams = seed_streams(scenario.seed, scenario.fdi.thresholds.calibration_flights)
    fdi = scenario_unit(scenario, seed=streams["parameters"])
    for log in (*fit, *held):
        _check_channels(log, fdi)
    cfg = scenario.fdi.identify or Identify()
    flights = [from_channels(log.path.stem, log.time, log.columns, fdi) for log in fit]
    held_out = [from_channels(log.path.stem, log.time, log.columns, fdi) for log in held]
    spec = scenario_spec(fdi, scenario, cfg)
    _, out = identify_unit(fdi, flights, spec, scenario.fdi.thresholds, held_out=held_out)
    report = _finite({"scenario": str(args.scenario), "logs": [str(p) for p in args.logs], **out.to_dict()})
    if args.out is not None:
        write_json_atomic(args.out, report)
    if args.json:
        print(json.dumps(report, indent=1, allow_nan=False))
        return 0
    print(
        f"identification of {scenario.name}'s FDI unit on {len(fit)} log(s): cost {out.cost_before:.6g} -> {out.cost_after:.6g}"
    )
    print(f"{'parameter':<16} {'prior':>12} {'estimate':>12} {'std':>10}  informed")
    for name, e in out.estimates.items():
        print(
            f"{name:<16} {e.prior:>12.6g} {e.estimate:>12.6g} {e.std:>10.3g}  {'yes' if e.informed else 'no (prior kept)'}"
        )
    ratio = out.spread_ratio()
    if ratio:
        vals = np.array([v for v in ratio.values() if math.isfinite(v)])
        print(
            f"held-out residual RMS, after over before: median {np.median(vals):.3f}, "
            f"{int(np.sum(vals < 1))} of {len(vals)} residuals improved"
        )
    for note in out.notes:
        print(f"note: {note}")
    if args.out is not None:
        print(f"identification: {args.out}")
    return 0


def _finite(x: Any) -> Any:
    """JSON-ready: a non-finite number becomes null."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x
