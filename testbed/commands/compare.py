"""``testbed compare CAMPAIGN_DIR CAMPAIGN_DIR [...]``: campaigns side by side, as Markdown."""

from __future__ import annotations

import argparse
import os
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "compare",
        help="compare campaigns side by side (P_D, delay, ROC AUC, false alarms, isolation)",
        description="Read each campaign folder's summary.json and print one Markdown table with a "
        "column per campaign: detection probability per fault family and magnitude bin, delays, ROC "
        "AUC, false alarms per flight hour and isolation, with their confidence intervals.",
    )
    p.add_argument("folders", nargs="+", type=Path, help="campaign folders (results/<campaign>/)")
    p.add_argument("--out", type=Path, default=None, metavar="FILE", help="also write the table to FILE")
    p.add_argument("--json", action="store_true", help="print the comparison as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import json

    from testbed.campaign.compare import compare_rows, compare_summaries, load_summary
    from testbed.stamp import stamp, stamp_line

    summaries = [load_summary(f) for f in args.folders]
    names = [str(s.get("campaign") or f.name) for s, f in zip(summaries, args.folders, strict=True)]
    if len(set(names)) != len(names):  # the same campaign in two folders: tell them apart
        names = [f"{n} ({f})" for n, f in zip(names, args.folders, strict=True)]
    seeds = [int(s["root_seed"]) for s in summaries if s.get("root_seed") is not None]
    table = compare_summaries(summaries, names) + "\n\n" + stamp_line(dict.fromkeys(seeds))
    if args.json:
        data = {"campaigns": names, "rows": compare_rows(summaries), "stamp": stamp(dict.fromkeys(seeds))}
        print(json.dumps(data, indent=1))
    else:
        print(table)
    if args.out is not None:
        tmp = args.out.with_name(f".{args.out.name}.tmp{os.getpid()}")
        tmp.write_text(table + "\n", encoding="utf-8")
        os.replace(tmp, args.out)
    return 0
