"""``testbed replay LOG... --model MODEL``: a model's bank and detector on recorded flight logs."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "replay",
        help="run a model's residual bank and detector on recorded flight logs (CSV, Parquet, ULog, ALFA)",
        description="Read the log files of one flight (several files of one flight are aligned on their "
        "time stamps), resample them onto one grid without look-ahead, check every channel (dropout, frozen, "
        "out of range, rate jump), identify the model's parameters and calibrate the thresholds on the "
        "fault-free logs given with --calibrate (cached), then evaluate the bank, detect and isolate, and "
        "write <out>/<flight>/<run-id>/ (summary.json, timeseries.parquet, residuals.png) as `testbed run` "
        "does. The model's binding file maps log columns onto model variables (docs/replay.md). With "
        "--dataset alfa DIR, every flight of an ALFA-shaped folder is evaluated leave-one-flight-out. Exit 0 "
        "when the replay does what its labels expect (no alarm on a fault-free log; a labelled failure "
        "detected without false alarm), 1 when not, 2 for bad input.",
    )
    p.add_argument("logs", nargs="*", type=Path, metavar="LOG", help="log files of one flight")
    p.add_argument("--model", required=True, help="model name (packaged) or model file")
    p.add_argument("--binding", type=Path, default=None, help="binding file (default: beside the model)")
    p.add_argument("--bank", type=Path, default=None, help="bank file (default: beside the model)")
    p.add_argument(
        "--format",
        action="append",
        default=None,
        metavar="NAME",
        help="log format of each LOG (default: detected)",
    )
    p.add_argument(
        "--calibrate",
        nargs="+",
        type=Path,
        default=None,
        metavar="LOG",
        help="fault-free logs (or labelled logs: their part before the onset), one file per flight; "
        "a flight of several files: join them with '+' (a.csv+b.csv)",
    )
    p.add_argument(
        "--no-identify", action="store_true", help="keep the parameter file's values (no identification)"
    )
    p.add_argument(
        "--dataset", nargs=2, metavar=("KIND", "DIR"), help="evaluate a dataset folder (KIND: alfa)"
    )
    p.add_argument(
        "--calibrate-on",
        default="no-failure,pre-failure",
        metavar="WHAT",
        help="--dataset: fault-free time to calibrate on: no-failure, pre-failure or both (default)",
    )
    p.add_argument(
        "--out", type=Path, default=Path("results"), metavar="DIR", help="results root (default: results/)"
    )
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--no-plot", action="store_true", help="do not draw residuals.png")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument(
        "--write-bank",
        type=Path,
        default=None,
        metavar="FILE",
        help="write the replay bank for the binding's log formats to FILE and stop",
    )
    p.set_defaults(func=run)


def _flight_files(spec: Path) -> list[Path]:
    return [Path(s) for s in str(spec).split("+")]


def run(args: argparse.Namespace) -> int:
    from testbed.errors import ScenarioError
    from testbed.replay.calibrate import calibrate_replay
    from testbed.replay.flight import load_flight
    from testbed.replay.run import replay_flight
    from testbed.replay.structure import what_logs_show
    from testbed.run.results import human_summary, write_results

    t0 = time.perf_counter()

    def progress(msg: str) -> None:
        if not args.quiet:
            print(f"[{time.perf_counter() - t0:6.1f} s] {msg}", file=sys.stderr, flush=True)

    if args.write_bank is not None:
        return _write_bank(args)
    if args.dataset is not None:
        return _dataset(args, progress)
    if not args.logs:
        raise ScenarioError("give the log files of a flight (LOG...), or --dataset alfa DIR")
    if not args.calibrate:
        raise ScenarioError(
            "--calibrate LOG... is needed: fault-free logs of the same aircraft to identify the parameters "
            "and set the thresholds on (never the log being replayed)"
        )
    if args.format is not None and len(args.format) != len(args.logs):
        raise ScenarioError(f"--format: give one per LOG ({len(args.logs)}), got {len(args.format)}")
    replayed = {p.resolve() for p in args.logs}
    unit = _unit(args)
    knowns = tuple(unit.model.knowns)
    # read everything before writing anything: bad input leaves no trace
    flight = load_flight(list(args.logs), unit.declared, unit.units, knowns, formats=args.format)
    cal_flights = []
    for spec in args.calibrate:
        files = _flight_files(spec)
        if any(f.resolve() in replayed for f in files):
            raise ScenarioError(f"--calibrate: {spec} is the log being replayed; calibrate on other flights")
        cal_flights.append(load_flight(files, unit.declared, unit.units, knowns))
    from testbed.replay.calibrate import replay_policy
    from testbed.replay.run import check_length

    check_length(flight, replay_policy(unit))  # before any calibration: a bad input costs nothing
    progress(
        f"{flight.name}: {flight.duration:.1f} s, {len(flight.logged)} channels logged, "
        f"{len(flight.missing)} not logged, failed: {', '.join(flight.failed) or 'none'}"
    )
    runnable = [n for n, why in unit.evaluable(flight).items() if not why]
    cal = calibrate_replay(unit, cal_flights, identify=not args.no_identify, only=runnable, progress=progress)
    structure = what_logs_show(unit.model, unit.declared, flight.logged)
    result = replay_flight(unit, flight, cal, structure=structure, label=_label(flight.name))
    folder = write_results(result, args.out, plot=not args.no_plot)
    s = result.summary()
    if args.json:
        print(json.dumps(s, indent=1, default=str))
    else:
        print(human_summary(s))
        print(f"results: {folder}")
    return 0 if s["verdict"]["pass"] else 1


def _label(name: str) -> str | None:
    """The failure type a dataset's file name states (ALFA's naming), or None."""
    from testbed.errors import ScenarioError
    from testbed.replay.evaluate import failure_of

    try:
        kind = failure_of(name)
    except ScenarioError:
        return None
    return None if kind == "none" else kind


def _unit(args: argparse.Namespace):  # -> FdiUnit
    from testbed.errors import ScenarioError
    from testbed.run.unit import build_unit

    try:
        return build_unit(args.model, binding=args.binding, bank=args.bank)
    except ScenarioError as exc:
        msg = str(exc)
        for prefix, option in (
            ("model: ", "--model: "),
            ("bank: ", "--bank: "),
            ("model file", "--model: model file"),
        ):
            if msg.startswith(prefix):
                msg = option + msg[len(prefix) :]
        raise ScenarioError(msg) from None


def _write_bank(args: argparse.Namespace) -> int:
    from fdi.model import load_model
    from testbed.config.binding import load_binding
    from testbed.replay.structure import log_bank
    from testbed.run.unit import model_path

    try:
        path = model_path(args.model)
    except Exception as exc:
        from testbed.errors import ScenarioError

        raise ScenarioError(f"--model: {exc}") from None
    model = load_model(path)
    binding = load_binding(model, path, args.binding, truth=False)
    info = log_bank(model, binding, args.write_bank)
    print(f"wrote {args.write_bank}: {info['generators']} generators over {info['sets']} channel sets")
    return 0


def _dataset(args: argparse.Namespace, progress) -> int:
    from testbed.errors import ScenarioError
    from testbed.replay.evaluate import evaluate_dataset
    from testbed.run.results import write_results

    kind, folder = args.dataset
    if kind != "alfa":
        raise ScenarioError(f"--dataset: unknown dataset kind '{kind}' (known: alfa)")
    if args.logs or args.calibrate:
        raise ScenarioError("--dataset evaluates a whole folder: give no LOG and no --calibrate")
    on = tuple(s.strip() for s in args.calibrate_on.split(",") if s.strip())
    unit = _unit(args)
    out = Path(args.out)

    def keep(d, result) -> None:
        write_results(result, out / "flights", plot=not args.no_plot, run="replay")

    res = evaluate_dataset(unit, Path(folder), calibrate_on=on, progress=progress, keep=keep)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "alfa_evaluation.json"
    path.write_text(json.dumps(res, indent=1, default=str) + "\n", encoding="utf-8")
    if args.json:
        print(json.dumps(res, indent=1, default=str))
    else:
        s = res["summary"]
        print(f"{len(res['rows'])} flights, {res['split']}")
        print(
            f"  false alarms: {s['false_alarms']} in {s['fault_free_minutes']:.1f} fault-free minutes: "
            f"{s['false_alarms_per_hour']} per hour (95 % {s['false_alarms_per_hour_95']})"
        )
        for f, b in s["by_failure"].items():
            print(
                f"  {f}: {b['detected']}/{b['flights']} detected, median delay {b['median_delay_s']} s "
                f"({', '.join(b['structural'])})"
            )
        print(f"evaluation: {path}")
    return 0
