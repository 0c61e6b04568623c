"""``testbed mso MODEL --out FILE.jsonl``: stream MSO sets to a file, smallest first, resumable.

Each MSO is appended as one JSON line as soon as it is found. Re-running the same command on
the same file resumes: the sets already written become cuts of the ILP search, so nothing is
found twice. A torn last line (the process was killed mid-write) is dropped on resume.
Ctrl-C stops cleanly between two sets.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from . import Output, add_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "mso",
        help="stream MSO sets to a JSON-lines file, smallest first, resumable",
        description="Enumerate the minimal structurally overdetermined (MSO) sets of a model in "
        "nondecreasing size by integer programming and append one JSON line per set (equations, "
        "residual equation, matching) to --out. Run it again with the same --out to resume: the sets "
        "already in the file are cut from the search. Stop at --limit sets or with Ctrl-C.",
    )
    p.add_argument("model", help="model file (.yaml or .json)")
    p.add_argument("--out", required=True, type=Path, help="JSON-lines file (appended; resumes)")
    p.add_argument("--max-size", type=int, help="only MSOs with at most this many equations")
    p.add_argument("--limit", type=int, help="stop after this many MSOs in the file")
    p.add_argument("--faulty-only", action="store_true", help="only MSOs with a fault-susceptible equation")
    p.add_argument(
        "--valid-only", action="store_true", help="only MSOs with a realizable, integrally causal generator"
    )
    add_json(p, "the count of MSOs in the file")
    p.set_defaults(func=run)


def _existing(path: Path, model) -> list[list[str]]:
    from fdi.errors import ModelError

    if not path.exists():
        return []
    good: list[list[str]] = []
    raw = path.read_bytes()
    keep = 0
    for line in raw.splitlines(keepends=True):
        if not line.endswith(b"\n"):
            break  # torn last line
        try:
            entry = json.loads(line)
            names = entry["mso"]
        except (json.JSONDecodeError, KeyError, TypeError):
            raise ModelError(f"{path}: line {len(good) + 1} is not an MSO record") from None
        unknown = [e for e in names if e not in model.eq_index]
        if unknown:
            raise ModelError(f"{path}: line {len(good) + 1} names equations not in the model: {unknown}")
        good.append(names)
        keep += len(line)
    if keep != len(raw):
        with path.open("r+b") as f:
            f.truncate(keep)
    return good


def run(args: argparse.Namespace) -> int:
    from fdi.model import load_model
    from fdi.mso import SmallestMSOSearch

    model = load_model(args.model)
    done = _existing(args.out, model)
    search = SmallestMSOSearch(model, valid_only=args.valid_only)
    for names in done:
        search.add_cut(model.rows(names))
    faults = [i for i, e in enumerate(model.equations) if e.faults] if args.faulty_only else None
    remaining = None if args.limit is None else max(0, args.limit - len(done))
    out = Output(args)
    if done:
        out.say(f"resuming: {len(done)} MSOs already in {args.out}")
    found = 0
    args.out.parent.mkdir(parents=True, exist_ok=True)
    from fdi.progress import progress_bar

    bar = progress_bar(desc="MSO sets", unit=" sets", initial=len(done), total=args.limit)
    try:
        with args.out.open("a", encoding="utf-8") as f:
            for sol in search.enumerate(limit=remaining, max_size=args.max_size, any_of=faults):
                names = sorted(model.names(sol.equations))
                f.write(
                    json.dumps(
                        {"mso": names, "size": len(names), "residual": model.equation_names[sol.residual]}
                    )
                    + "\n"
                )
                f.flush()
                os.fsync(f.fileno())
                found += 1
                bar.update(1)
    except KeyboardInterrupt:
        bar.close()
        out.say(f"interrupted after {len(done) + found} MSOs; run the same command again to resume")
        return 130
    bar.close()
    out.say(f"{len(done) + found} MSOs in {args.out} ({found} new)")
    out.result(
        {
            "model": model.name,
            "out": str(args.out),
            "msos": len(done) + found,
            "new": found,
            "resumed": len(done),
        }
    )
    return 0
