"""``testbed scenarios``: list the shipped scenarios and what each one tests."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "scenarios",
        help="list the shipped scenarios and what each tests",
        description="A table of the shipped scenarios and campaigns (name, kind, flight length, runs, "
        "what each tests); --json gives every field and the full descriptions; --schema prints the "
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
    p.add_argument(
        "--long", action="store_true", help="add each one's purpose (its description's first sentence)"
    )
    p.set_defaults(func=run)


def _gist(description: str, width: int) -> str:
    """The description's first sentence, cut to ``width`` characters."""
    text = " ".join(description.split())
    first = text.split(". ")[0].rstrip(".")
    return first if len(first) <= width else first[: width - 3].rstrip() + "..."


def _scenario_entry(path: Path) -> dict[str, Any]:
    from testbed.config import load_scenario

    s = load_scenario(path)
    faults = [
        {"kind": x.kind, "target": x.target, "onset_s": x.start, "magnitude": x.magnitude} for x in s.faults
    ]
    return {
        "name": s.name,
        "kind": "scenario",
        "file": str(path),
        "flight_s": s.truth.duration,
        "runs": 1,
        "seed": s.seed,
        "model": s.model.stem,
        "faults": faults,
        "tests": "; ".join(f"{x['kind']} on {x['target']}" for x in faults) or "fault-free",
        "description": " ".join(s.description.split()),
    }


def _campaign_entry(path: Path) -> dict[str, Any]:
    from testbed.config import load_campaign

    c = load_campaign(path)
    return {
        "name": c.name,
        "kind": "campaign",
        "file": str(path),
        "flight_s": c.base.truth.duration,
        "runs": c.faulty_runs + c.fault_free_runs,
        "faulty_runs": c.faulty_runs,
        "fault_free_runs": c.fault_free_runs,
        "seed": c.root_seed,
        "model": c.base.model.stem,
        "tests": _families(c),
        "description": " ".join(c.description.split()),
    }


def _families(c: Any) -> str:
    """A campaign's fault families in a few words: kinds (and the target of a single family)."""
    kinds = list(dict.fromkeys(f.kind for f in c.faults))
    if not kinds:
        return "fault-free"
    if len(c.faults) == 1:
        return f"{c.faults[0].kind} on {c.faults[0].target}"
    shown = ", ".join(kinds[:3]) + (f" (+{len(kinds) - 3} kinds)" if len(kinds) > 3 else "")
    return f"{len(c.faults)} faults: {shown}"


def run(args: argparse.Namespace) -> int:
    from testbed.config.schema import schema

    if args.schema:
        print(json.dumps(schema(args.schema), indent=1))
        return 0
    from testbed.data import campaign_dir, scenario_dir

    shipped = args.dir is None
    folder = scenario_dir() if shipped else args.dir
    if not shipped and not Path(folder).is_dir():
        from testbed.errors import ScenarioError

        raise ScenarioError(f"--dir: {folder}: no such folder")
    entries = [_scenario_entry(f) for f in sorted(folder.glob("*.yaml"))]
    campaigns = [_campaign_entry(f) for f in sorted(campaign_dir().glob("*.yaml"))] if shipped else []
    if args.json:
        print(json.dumps({"scenarios": entries, "campaigns": campaigns}, indent=1))
        return 0
    rows = [*entries, *campaigns]
    width = max((len(e["name"]) for e in rows), default=4)
    print(f"{'name':<{width}}  {'kind':<8}  {'flight':>6}  {'runs':>5}  what it tests")
    for e in rows:
        what = e["tests"]
        gist = _gist(e["description"], 60) if args.long else ""
        print(
            f"{e['name']:<{width}}  {e['kind']:<8}  {e['flight_s']:>5g}s  {e['runs']:>5}  {what}"
            + (f": {gist}" if gist else "")
        )
    print(
        "\nrun one: testbed run NAME; a campaign: testbed campaign NAME; --long for each one's purpose, --json for all"
    )
    return 0
