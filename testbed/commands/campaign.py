"""``testbed campaign CAMPAIGN``: a Monte Carlo campaign on a process pool or a Dask cluster."""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "campaign",
        help="run a Monte Carlo campaign: dispersed runs, P_D, false alarms per hour, delays, ROC",
        description="Calibrate the thresholds once on dispersed fault-free flights, then fly every "
        "faulty and fault-free run of the campaign in parallel (a local process pool with every core "
        "by default, or a Dask cluster), storing one row per run as it finishes in "
        "results/<campaign>/runs/. Re-running the same command on the same folder resumes. Writes "
        "rows.parquet, summary.json, report.md and the plots, and prints the statistics. Exit 0 when "
        "every run was scored, 1 when some diverged, raised or crashed, 2 for a bad campaign file, "
        "130 when interrupted.",
    )
    p.add_argument(
        "campaign", type=Path, help="campaign YAML file, or the name of a shipped campaign (prop_blade_mc)"
    )
    p.add_argument(
        "--out", type=Path, default=None, metavar="DIR", help="campaign folder (default results/<name>/)"
    )
    p.add_argument(
        "--workers", type=int, default=None, metavar="N", help="worker processes (default: every core)"
    )
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run on a Dask cluster: tcp://HOST:PORT, or 'local' for a LocalCluster with --workers processes",
    )
    p.add_argument(
        "--runs", type=int, default=None, metavar="N", help="number of faulty runs (default: the file's)"
    )
    p.add_argument(
        "--fault-free",
        type=int,
        default=None,
        metavar="N",
        help="number of fault-free runs (default: the file's)",
    )
    p.add_argument(
        "--calibration-flights",
        type=int,
        default=None,
        metavar="N",
        help="calibration flights (default: the file's)",
    )
    p.add_argument("--fdi-units", type=int, default=None, metavar="N", help="FDI units (default: the file's)")
    p.add_argument("--no-report", action="store_true", help="do not draw the report (summary.json only)")
    p.add_argument(
        "--force",
        action="store_true",
        help="accept fewer runs than the folder's stored plan (its summary is rewritten over fewer rows)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar or progress lines")
    p.add_argument(
        "--json", action="store_true", help="print summary.json (and the folder) instead of the text"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from testbed.campaign import CampaignError, ExecutorConfig, format_summary, load_campaign, run_campaign

    t0 = time.perf_counter()
    campaign = load_campaign(args.campaign)
    changes = {}
    for arg, name in (
        ("runs", "faulty_runs"),
        ("fault_free", "fault_free_runs"),
        ("calibration_flights", "calibration_flights"),
        ("fdi_units", "fdi_units"),
    ):
        v = getattr(args, arg)
        if v is not None:
            if v < 0:
                raise CampaignError(f"--{arg.replace('_', '-')} must be >= 0, got {v}")
            changes[name] = v
    if changes:
        campaign = replace(campaign, **changes)
    executor = campaign.executor
    if args.scheduler is not None:
        executor = ExecutorConfig(kind="dask", workers=args.workers, scheduler=args.scheduler)
    elif args.workers is not None:
        executor = replace(executor, workers=args.workers)

    def log(msg: str) -> None:
        if not args.quiet:
            print(f"[{time.perf_counter() - t0:6.1f} s] {msg}", file=sys.stderr, flush=True)

    try:
        result = run_campaign(
            campaign,
            out=args.out,
            executor=executor,
            progress=not args.quiet,
            report=not args.no_report,
            log=log,
            force=args.force,
        )
    except KeyboardInterrupt:
        print("testbed campaign: interrupted; run the same command again to resume", file=sys.stderr)
        return 130
    s = result.summary["runs"]
    code = 0 if s["diverged"] + s["error"] + s["crashed"] == 0 else 1
    if args.json:
        import json

        print(json.dumps({"folder": str(result.folder), "summary": result.summary}, indent=1))
        return code
    print(format_summary(result.summary))
    print(f"campaign folder: {result.folder}")
    if not args.no_report:
        print(f"report: {result.folder / 'report.md'}")
    t = result.timings
    print(
        f"{result.executed} run(s) executed in {t.get('runs', 0.0):.1f} s on {result.engine}; calibration "
        f"{t.get('calibration', 0.0):.1f} s; wall time {time.perf_counter() - t0:.1f} s"
    )
    s = result.summary["runs"]
    return 0 if s["diverged"] + s["error"] + s["crashed"] == 0 else 1
