"""``testbed plot RESULT_DIR``: redraw the residual plot of a run's result folder."""

from __future__ import annotations

import argparse
from pathlib import Path

from . import Output, add_json


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "plot",
        help="redraw residuals.png of a result folder",
        description="Redraw residuals.png (the Fig. 3-style residual plot) from a result folder's "
        "summary.json and timeseries.parquet.",
    )
    p.add_argument("result", type=Path, help="a results/<scenario>/<run-id> folder (or its 'latest' link)")
    p.add_argument(
        "--out", type=Path, default=None, metavar="FILE", help="image path (default: in the folder)"
    )
    add_json(p, "the plot's path")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from testbed.run.plotting import plot_run

    out = Output(args)
    path = plot_run(args.result, args.out)
    out.say(f"plot: {path}")
    out.result({"result": str(args.result), "plot": str(path)})
    return 0
