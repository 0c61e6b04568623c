"""``testbed lint MODEL``: Propositions 1 and 2, with optional repair (``--fix OUT``).

Exit codes: 0 compliant (or repaired into a compliant model), 1 a proposition is violated,
2 bad input. Var_s edges that are singular inside the declared variable ranges
(:mod:`fdi.model.conditioning`) are reported as notes in the text output (and by
``testbed analyze --json``); they do not change the exit code or the ``--json`` format.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "lint",
        help="check Propositions 1 and 2 (semi-explicit, index-1 DAEs), optionally repair",
        description="Check a model against the paper's Propositions 1 and 2.",
    )
    p.add_argument("model", help="model file (.yaml native or .json neutral)")
    p.add_argument("--json", action="store_true", help="print a machine-readable report")
    p.add_argument(
        "--fix", metavar="OUT", help="write a compliant model to OUT (.yaml for native input, .json)"
    )
    p.add_argument(
        "--remove",
        action="store_true",
        help="repair by removing offending equations (eq. 8) instead of substituting",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fdi.errors import ModelError
    from fdi.lint import lint, repair
    from fdi.model import dump_neutral_model, load_model
    from fdi.model.conditioning import singular_edges
    from fdi.model.native import write_native_model

    model = load_model(args.model)
    report = lint(model)
    data = report.to_dict()
    singular = singular_edges(model)
    code = 0 if report.compliant else 1
    if args.fix and not report.compliant:
        result = repair(model, method="remove" if args.remove else "substitute")
        out = Path(args.fix)
        if out.suffix == ".json":
            dump_neutral_model(result.model, out)
        elif out.suffix in (".yaml", ".yml"):
            if model.symbolic is None:
                raise ModelError(f"{args.fix}: a neutral model can only be repaired into a .json file")
            write_native_model(
                result.model, out, description=f"{model.name} repaired for Propositions 1 and 2"
            )
        else:
            raise ModelError(f"{args.fix}: output must end in .yaml, .yml or .json")
        after = lint(result.model)
        data["fix"] = {
            "output": str(out),
            "method": "remove" if args.remove else "substitute",
            "changes": [{"kind": c.kind, "equation": c.equation, "detail": c.detail} for c in result.changes],
            "compliant_after": after.compliant,
            "cost": result.cost(),
        }
        code = 0 if after.compliant else 1
    if args.json:
        print(json.dumps(data, indent=1))
        return code
    print(report.summary())
    if singular:
        print(
            f"  note: {len(singular)} var_s edge(s) are singular inside the declared variable ranges "
            "(bank selection leaves them out; fdi.model.conditioning):"
        )
        for e in singular:
            print(f"    {e.equation} for {e.variable}: d/d{e.variable} = {e.derivative} can vanish")
    if "fix" in data:
        fix = data["fix"]
        for c in fix["changes"]:
            print(f"  fix: {c['equation']}: {c['detail']}")
        cost = fix["cost"]
        print(
            f"wrote {fix['output']} ({'compliant' if fix['compliant_after'] else 'still NOT compliant'}); cost: "
            f"detectable faults {cost['detectable_before']} -> {cost['detectable_after']}, "
            f"isolable pairs {cost['isolable_pairs_before']} -> {cost['isolable_pairs_after']}"
        )
        if cost["lost_detectability"]:
            print(f"  no longer detectable: {', '.join(cost['lost_detectability'])}")
    return code
