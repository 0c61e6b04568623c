"""``testbed report CAMPAIGN_DIR``: rebuild a campaign's statistics and report from its rows."""

from __future__ import annotations

import argparse
from pathlib import Path

from . import Output, add_json


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "report",
        help="rebuild a campaign's summary.json, report.md and plots from its stored rows",
        description="Recompute the statistics of a campaign folder (results/<campaign>/) from its "
        "stored rows (runs/*.json, or rows.parquet), without flying anything, and redraw report.md, "
        "roc.png, delay_ecdf.png, detection_vs_magnitude.png and confusion.png.",
    )
    p.add_argument("folder", type=Path, help="campaign folder")
    p.add_argument("--no-plots", action="store_true", help="summary.json only")
    add_json(p, "the campaign's summary.json")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from testbed.campaign import format_summary, rebuild

    out = Output(args)
    summary = rebuild(args.folder, report=not args.no_plots)
    out.say(format_summary(summary))
    if not args.no_plots:
        out.say(f"report: {args.folder / 'report.md'}")
    out.result(summary)
    return 0
