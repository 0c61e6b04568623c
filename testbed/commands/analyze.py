"""``testbed analyze MODEL``: structural analysis report of a native or neutral model."""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING, Any, cast

if TYPE_CHECKING:
    from fdi.placement import Basis, Goal

#: sensor sets listed per goal and basis by --sensor-placement (cheapest first)
PLACEMENT_LIMIT = 20

#: default wall-time budget of --sensor-placement, in seconds (all goals and bases together)
PLACEMENT_BUDGET = 60.0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "analyze",
        help="structural analysis: DM, redundancy, MSO/MTES, detectability, isolability",
        description="Structural analysis of a native (.yaml) or neutral (.json) model file.",
    )
    p.add_argument("model", help="model file (.yaml native or .json neutral)")
    p.add_argument("--json", action="store_true", help="print a machine-readable JSON report")
    p.add_argument("--msos", action="store_true", help="list the MSO sets (when their count is exact)")
    p.add_argument(
        "--mso-method",
        choices=("decomposed", "closure", "krysander"),
        default="decomposed",
        help="MSO enumeration method for --msos (default: decomposed, the library's default: "
        "the compiled lattice search of fdi.mso)",
    )
    p.add_argument("--plot", metavar="FILE", help="write FILE-dm.png and FILE-isolability.png")
    p.add_argument(
        "--causality",
        choices=("mixed", "int", "der"),
        default=None,
        help="causality of detectability and isolability (default mixed); residual generators "
        "are integrally causal, so with --residual-generators only int is accepted",
    )
    p.add_argument("--no-mtes", action="store_true", help="skip the MTES family")
    p.add_argument(
        "--mso-nodes",
        type=int,
        default=None,
        metavar="N",
        help="search nodes for an exact MSO or MTES count (default 2,000,000); beyond, an estimate",
    )
    p.add_argument(
        "--estimate-nodes",
        type=int,
        default=None,
        metavar="N",
        help="search nodes for a count estimate (default 1,500,000)",
    )
    p.add_argument(
        "--precision",
        type=float,
        default=None,
        metavar="P",
        help="relative half-width of the 95%% interval of a count estimate (default 0.05)",
    )
    p.add_argument("--solvable", action="store_true", help="report how var_s was decided for every equation")
    p.add_argument("--seed", type=int, default=0, help="seed of the randomised count estimates")
    p.add_argument(
        "--residual-generators",
        choices=("all", "selected"),
        help="list residual generators: every (MSO, residual) pair when the MSOs can be enumerated "
        "(else the fault-driven candidates), or the test-selected bank",
    )
    p.add_argument(
        "--sensor-placement",
        action="store_true",
        help="minimal sets of new sensors for full detectability and maximal isolability, with cost and "
        "gain, structurally (--causality mixed or int) and with valid residual generators",
    )
    p.add_argument(
        "--candidates",
        metavar="FILE",
        help="sensor candidates for --sensor-placement: a YAML file with a 'sensor_candidates' section "
        "(default: the model file's section, else every unknown at cost 1)",
    )
    p.add_argument(
        "--placement-budget",
        type=float,
        default=None,
        metavar="SECONDS",
        help=f"wall-time budget of --sensor-placement, all goals and bases together (default "
        f"{PLACEMENT_BUDGET:g}); at the budget the sets found so far are printed and the exit code is 2",
    )
    p.set_defaults(func=run)


def _solvability(model) -> dict:
    sym = model.symbolic
    out = {}
    for e in model.equations:
        if e.derivative_of:
            continue
        entry: dict[str, Any] = {"solvable": list(e.solvable or ())}
        if sym is not None and e.name in sym.declared_solvable:
            entry["source"] = "declared"
        elif sym is not None and e.name in sym.solvability:
            entry["source"] = "derived"
            entry["reasons"] = {v: r.reason for v, r in sym.solvability[e.name].items()}
        else:
            entry["source"] = "neutral model"
        out[e.name] = entry
    return out


def _generators(model, report, which: str) -> dict:
    from collections import Counter

    from fdi.mso import mso_sets
    from fdi.resgen import ConditionedSearch
    from fdi.resgen.selection import select_residual_generators

    out: dict = {}
    search = ConditionedSearch(model)
    singular: dict[tuple, list[str]] = {}
    if which == "all" and report.mso.exact:
        gens = []
        for s in mso_sets(model):
            for r in sorted(s):
                built = search.build(sorted(s), r)
                gens.append(built.generator)
                singular[(built.generator.mso, r)] = [f"{e.equation}->{e.variable}" for e in built.singular]
        out["residual_generators_source"] = "every (MSO, residual equation) pair"
    else:
        # selection on the well-conditioned var_s, as testbed bank does
        sel = select_residual_generators(
            search.strict, [sorted(s) for s in mso_sets(model)] if report.mso.exact else None
        )
        gens = sel.candidates if which == "all" else sel.selected
        out["residual_generators_source"] = (
            "fault-driven search candidates (the MSO family is too large to enumerate)"
            if which == "all"
            else "test selection"
        )
        out["selection"] = sel.to_dict()
    out["residual_generators_causality"] = "int"
    out["residual_generators"] = [
        {**g.to_dict(), "singular_edges": singular.get((g.mso, g.residual), [])} for g in gens
    ]
    out["residual_generator_classes"] = dict(Counter(g.klass for g in gens))
    return out


def _check_causality(args: argparse.Namespace) -> None:
    """Residual generators are integrally causal (paper, Sec. III-A): reject another choice."""
    from fdi.errors import AnalysisError

    if args.residual_generators and args.causality not in (None, "int"):
        raise AnalysisError(
            f"--causality {args.causality} cannot be honoured by --residual-generators: the generators "
            "are built with integral causality only (docs/causality.md); use --causality int or leave it out"
        )


def run(args: argparse.Namespace) -> int:
    from fdi import mso
    from fdi.analysis import analyze
    from fdi.model import load_model

    if args.sensor_placement or args.candidates or args.placement_budget is not None:
        return _sensor_placement(args)
    _check_causality(args)
    if args.precision is not None and not 0 < args.precision < 1:
        from fdi.errors import AnalysisError

        raise AnalysisError(f"--precision must be between 0 and 1, got {args.precision}")
    model = load_model(args.model)
    report = analyze(
        model,
        causality=args.causality or "mixed",
        with_mtes=not args.no_mtes,
        with_msos=args.msos,
        mso_method=args.mso_method,
        exact_nodes=mso.EXACT_NODES if args.mso_nodes is None else args.mso_nodes,
        estimate_nodes=mso.ESTIMATE_NODES if args.estimate_nodes is None else args.estimate_nodes,
        precision=mso.PRECISION if args.precision is None else args.precision,
        progress=not args.json and sys.stderr.isatty(),
        seed=args.seed,
    )
    data = report.to_dict()
    if args.residual_generators:
        data.update(_generators(model, report, args.residual_generators))
    if args.solvable:
        data["solvability"] = _solvability(model)
    if args.plot:
        from fdi.plotting import save_structure_plots

        paths = save_structure_plots(model, report.isolability, args.plot, report.dm)
        data["plots"] = [str(p) for p in paths]
    if args.json:
        print(json.dumps(data, indent=1))
    else:
        print(report.summary())
        if args.solvable:
            for name, entry in data["solvability"].items():
                print(f"  {name}: var_s = {', '.join(entry['solvable'])} ({entry['source']})")
                for v, why in entry.get("reasons", {}).items():
                    print(f"      {v}: {why}")
        if args.msos and report.msos is not None:
            for s in sorted(sorted(x) for x in report.msos):
                print("  MSO", " ".join(s))
        if "residual_generators" in data:
            print(
                f"residual generators ({data['residual_generators_source']}, integral causality): "
                f"{len(data['residual_generators'])}; "
                + ", ".join(f"{k} {v}" for k, v in data["residual_generator_classes"].items())
            )
            for g in data["residual_generators"]:
                note = f" SINGULAR: {', '.join(g['singular_edges'])}" if g["singular_edges"] else ""
                print(
                    f"  {g['residual']:>6} [{len(g['mso'])} eqs] {g['class']} states={','.join(g['dynamic']) or '-'}"
                    + note
                )
        for p in data.get("plots", []):
            print(f"wrote {p}")
    return 0


def _sensor_placement(args: argparse.Namespace) -> int:
    """``--sensor-placement``: structural and realizable placement for both goals."""

    import time

    from fdi.errors import AnalysisError, BudgetError
    from fdi.model import load_model
    from fdi.model.native import load_sensor_candidates
    from fdi.placement import PlacementOracle, compare_placements, sensor_candidates, sensor_placement

    if not args.sensor_placement:
        what = "--candidates" if args.candidates else "--placement-budget"
        raise AnalysisError(f"{what} needs --sensor-placement")
    budget = PLACEMENT_BUDGET if args.placement_budget is None else args.placement_budget
    if not budget > 0:
        raise AnalysisError(f"--placement-budget must be a positive number of seconds, got {budget:g}")
    deadline = time.perf_counter() + budget
    causality = args.causality or "mixed"
    if causality == "der":
        raise AnalysisError("sensor placement works in mixed or int causality (--causality mixed|int)")
    basis = cast("Basis", causality)  # mixed or int: the --causality choices less der
    from fdi.resources import model_path

    model = load_model(args.model)
    source = "every unknown, cost 1"
    cands = None
    if args.candidates:
        cands, source = load_sensor_candidates(args.candidates, model), str(args.candidates)
    elif model_path(args.model).suffix in (".yaml", ".yml"):  # a packaged model by name too
        cands = load_sensor_candidates(model_path(args.model), model) or None
        source = f"{args.model}: sensor_candidates" if cands else source
    cands = sensor_candidates(model, cands)
    oracle = PlacementOracle(model, cands)
    progress = True  # on stderr, after 2 s: a bar on a terminal, a plain line every 10 s elsewhere
    data: dict = {
        "model": model.name,
        "candidates_source": source,
        "candidates": [c.to_dict() for c in cands],
    }
    text = [f"sensor placement on {model.name}: {len(cands)} candidate locations ({source})"]
    goals: tuple[Goal, ...] = ("detectability", "isolability")
    stopped: list[str] = []
    for goal in goals:
        done = []
        for b in (basis, "realizable"):
            p = sensor_placement(
                model,
                cands,
                goal=goal,
                basis=cast("Basis", b),
                oracle=oracle,
                limit=PLACEMENT_LIMIT,
                progress=progress,
                max_seconds=max(0.0, deadline - time.perf_counter()),
            )
            done.append(p)
            if p.stopped:
                stopped.append(f"{goal} ({b})")
        structural, realizable = done
        comparison = compare_placements(structural, realizable)
        data[goal] = {
            causality: structural.to_dict(),
            "realizable": realizable.to_dict(),
            "comparison": comparison.to_dict(),
        }
        text += ["", structural.summary(), realizable.summary(), comparison.summary()]
    data["complete"] = not stopped
    data["budget_seconds"] = budget
    print(json.dumps(data, indent=1) if args.json else "\n".join(text), flush=True)
    if stopped:
        raise BudgetError(
            f"sensor placement stopped at its budget of {budget:g} s (--placement-budget) in "
            f"{', '.join(stopped)}; the sets found so far are printed above"
        )
    return 0
