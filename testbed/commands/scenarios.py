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
    p.add_argument("--json", action="store_true", help="print the scenarios (and shipped campaigns) as JSON")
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
    entries = []
    for f in files:
        s = load_scenario(f)
        entries.append(
            {
                "name": s.name,
                "file": str(f),
                "duration_s": s.truth.duration,
                "seed": s.seed,
                "model": s.model.stem,
                "faults": [
                    {"kind": x.kind, "target": x.target, "onset_s": x.start, "magnitude": x.magnitude}
                    for x in s.faults
                ],
                "description": s.description,
            }
        )
    campaigns = _campaigns() if shipped else []
    if args.json:
        print(json.dumps({"scenarios": entries, "campaigns": campaigns}, indent=1))
        return 0
    for f, e in zip(files, entries, strict=True):
        faults = (
            "; ".join(
                f"{x['kind']} on {x['target']} at {x['onset_s']:g} s"
                + (f" ({x['magnitude']:g})" if x["magnitude"] is not None else "")
                for x in e["faults"]
            )
            or "fault-free"
        )
        print(f.stem if shipped else f)
        print(f"  {e['name']}: {e['duration_s']:g} s, seed {e['seed']}; {faults}")
        for line in textwrap.wrap(e["description"], 96):
            print(f"    {line}")
    if campaigns:
        print("\ncampaigns (testbed campaign NAME):")
        for c in campaigns:
            print(f"{c['name']}")
            for line in textwrap.wrap(c["description"], 96):
                print(f"    {line}")
    return 0


def _campaigns() -> list[dict[str, str]]:
    """Name, file and description of each shipped campaign (read as YAML only)."""
    from fdi.yamlio import load_yaml
    from testbed.data import campaign_dir
    from testbed.errors import CampaignError

    out = []
    for f in sorted(campaign_dir().glob("*.yaml")):
        data = load_yaml(f, error=CampaignError).data or {}
        out.append(
            {
                "name": f.stem,
                "file": str(f),
                "description": " ".join(str(data.get("description", "")).split()),
            }
        )
    return out
