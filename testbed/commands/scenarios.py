"""``testbed scenarios``: list the shipped scenarios and what each one tests."""

from __future__ import annotations

import argparse
import json
import textwrap
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "scenarios",
        help="list the shipped scenarios and what each tests",
        description="List scenarios/*.yaml with their faults and descriptions; --schema prints the "
        "JSON Schema (draft 2020-12) of the scenario, campaign or binding file format, generated from "
        "the dataclasses the files are validated against.",
    )
    p.add_argument(
        "--schema",
        nargs="?",
        const="scenario",
        default=None,
        choices=("scenario", "campaign", "binding"),
        help="print a file format's JSON Schema (default: scenario)",
    )
    p.add_argument("--dir", type=Path, default=None, help="scenario folder (default: the shipped scenarios)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from testbed.config import load_scenario
    from testbed.config.schema import schema

    if args.schema:
        print(json.dumps(schema(args.schema), indent=1))
        return 0
    from testbed.data import scenario_dir

    shipped = args.dir is None
    folder = scenario_dir() if shipped else args.dir
    files = sorted(folder.glob("*.yaml"))
    for f in files:
        s = load_scenario(f)
        faults = (
            "; ".join(
                f"{x.kind} on {x.target} at {x.start:g} s"
                + (f" ({x.magnitude:g})" if x.magnitude is not None else "")
                for x in s.faults
            )
            or "fault-free"
        )
        print(f.stem if shipped else f)
        print(f"  {s.name}: {s.truth.duration:g} s, seed {s.seed}; {faults}")
        for line in textwrap.wrap(s.description, 96):
            print(f"    {line}")
    return 0
