"""``testbed bank MODEL --out FILE``: select and screen the residual bank, write a bank file.

Selection is structural (fault-driven ILP search for small MSOs with valid generators, then an
exact set cover) on the well-conditioned var_s (singular edges removed, see
fdi.model.conditioning; ``--declared-var-s`` keeps the model file's); screening flies a fault-free truth flight and rejects generators whose
residual drifts, is not finite, or whose loops keep failing (see fdi.numeric.screen).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from . import Output, add_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bank",
        help="select and screen a residual bank for a model, write a bank file",
        description="Select the residual bank structurally (fault-driven ILP search for small MSOs with "
        "valid generators, then an exact set cover) on the well-conditioned var_s, screen the generators on "
        "a fault-free truth flight of --flight (rejecting those whose residual drifts, is not finite, or whose "
        "loops keep failing), and write the bank file to --out. Exit 2 for a bad model.",
    )
    p.add_argument("model", help="native model file (its binding file, if any, maps it onto the truth log)")
    p.add_argument("--out", required=True, type=Path, help="bank file to write (.json)")
    p.add_argument(
        "--flight",
        type=Path,
        default=Path("cruise_turns"),
        help="fault-free screening flight (scenario file or name)",
    )
    p.add_argument("--duration", type=float, default=120.0, help="seconds of the screening flight to use")
    p.add_argument("--seed", type=int, default=11, help="seed of the screening flight")
    p.add_argument("--no-screen", action="store_true", help="structural selection only")
    p.add_argument(
        "--budget",
        type=float,
        help="wall-clock budget of the search in seconds; pairs still open then are reported "
        "(default: none, the same bank on every machine)",
    )
    p.add_argument(
        "--keep",
        type=Path,
        metavar="BANK",
        help="extend an existing bank file: its generators that are still valid (and pass screening) "
        "stay, the search only adds what they do not cover",
    )
    p.add_argument(
        "--declared-var-s",
        action="store_true",
        help="search matchings on the model file's var_s, singular edges included",
    )
    add_json(p, "the selection")
    p.set_defaults(func=run)


def _screening_flight(path: Path, seed: int, duration: float, model, model_file: Path):
    """A fault-free truth flight's time and the model's known signals on it, read through the
    model's binding file (log channel names directly when the model has none)."""
    import numpy as np

    from testbed.config import binding_file, load_binding, load_truth_scenario
    from testbed.errors import ScenarioError
    from testbed.truth import TruthModel

    config = load_truth_scenario(path).truth
    with TruthModel(config) as truth:
        truth.reset(seed=seed)
        log = truth.run(until=duration)
    if log.diverged:
        raise ScenarioError(f"{path}: the screening flight diverged: {log.divergence}")
    if binding_file(model_file).is_file():
        channels = load_binding(model, model_file).channels
        return np.asarray(log.time), {v: np.asarray(log[c]) for v, c in channels.items()}
    return np.asarray(log.time), {k: np.asarray(log[k]) for k in log.names()}


def _kept(path: Path, model, screen, out: Output) -> list:
    """The generators of an existing bank that are still valid on ``model`` and pass screening."""
    from fdi.resgen.bankspec import read_bank_file, rebuild_entry

    kept, dropped = [], []
    for e in read_bank_file(path)["generators"]:
        g, why = rebuild_entry(model, e)
        if g is None:
            dropped.append((e.get("name", e["residual"]), why))
        else:
            kept.append(g)
    if screen is not None and kept:
        verdicts = screen(kept)
        for g, ok in zip(list(kept), verdicts, strict=True):
            if not ok:
                dropped.append((g.name, "rejected by numerical screening"))
        kept = [g for g, ok in zip(kept, verdicts, strict=True) if ok]
    out.say(f"keep: {len(kept)} generator(s) of {path} stay; {len(dropped)} dropped")
    for name, why in dropped:
        out.say(f"  dropped {name}: {why}")
    return kept


def run(args: argparse.Namespace) -> int:
    from fdi.model import load_model
    from fdi.model.conditioning import singular_edges, well_conditioned
    from fdi.numeric.screen import screen_generators
    from fdi.resgen.bankspec import write_bank_spec
    from fdi.resgen.selection import select_residual_generators

    out = Output(args)
    model = load_model(args.model)
    edges = None if args.declared_var_s else singular_edges(model)
    if edges:
        out.say(f"var_s: {len(edges)} singular edge(s) left out of the search:")
        for e in edges:
            out.say(f"  {e.reason}")
    search_model = model if edges is None else well_conditioned(model, edges)
    screen = None
    if not args.no_screen:
        from fdi.resources import model_path

        t, sig = _screening_flight(args.flight, args.seed, args.duration, model, model_path(args.model))

        def screen(gens):
            return [r.ok for r in screen_generators(search_model, gens, t, sig)]

    keep = []
    if args.keep is not None:
        keep = _kept(args.keep, search_model, screen, out)
    t0 = time.perf_counter()
    sel = select_residual_generators(
        search_model, budget_s=args.budget, screen=screen, progress=True, keep=keep
    )
    info = sel.to_dict()
    info["screening_flight"] = (
        None
        if args.no_screen
        else {"scenario": str(args.flight), "seed": args.seed, "duration_s": args.duration}
    )
    write_bank_spec(model, sel.selected, args.out, selection=info, excluded_edges=edges)
    out.say(
        f"selected {len(sel.selected)} generators of {len(sel.candidates)} candidates in {time.perf_counter() - t0:.1f} s; "
        f"isolable pairs {sel.achieved.n_isolable_pairs} of {sel.target.n_isolable_pairs} (integral causality); "
        f"wrote {args.out}"
    )
    counts = {
        k: info[k] for k in ("classes", "undetectable_by_valid_generators", "msos_rejected_by_screening")
    }
    out.say(json.dumps(counts))
    out.result({"model": model.name, "out": str(args.out), "selected": len(sel.selected), **info})
    return 0
