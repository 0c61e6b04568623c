"""``testbed run SCENARIO``: calibrate, fly, detect, isolate and score one scenario.

Inputs are checked first, cheapest first, before the numerical stack is even imported:
the arguments, the scenario file (YAML, schema, name, model and bank files present), the
results folder (it can be created and written), the model's binding file, the model file,
the binding against the model, and the bank file. Only then are the residual bank and the
JSBSim truth model built, so a bad input answers in about a second, not after the set-up.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from fdi.model import StructuralModel
    from testbed.config import Scenario


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "run",
        help="run a scenario: calibrated thresholds, detection, isolation, results and plots",
        description="Calibrate the residual thresholds on fault-free flights (cached), fly the "
        "scenario in the JSBSim truth model, evaluate the residual bank, detect and isolate the "
        "faults, and write results/<scenario>/<run-id>/ (summary.json, timeseries.parquet, "
        "residuals.png). Exit 0 when the run does what the scenario expects, 1 when not (missed "
        "detection, false alarm, wrong isolation, divergence), 2 for a bad scenario.",
    )
    p.add_argument(
        "scenario", type=Path, help="scenario YAML file, or the name of a shipped scenario (prop_blade)"
    )
    p.add_argument("--seed", type=int, default=None, help="root seed (default: the scenario's)")
    p.add_argument(
        "--out", type=Path, default=Path("results"), metavar="DIR", help="results root (default: results/)"
    )
    p.add_argument("--no-plot", action="store_true", help="do not draw residuals.png")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument(
        "--json",
        action="store_true",
        help="print summary.json (and the result folder) instead of the text summary",
    )
    p.set_defaults(func=run)


def check_results_root(root: Path, scenario: str) -> None:
    """Refuse a results root, or a cache folder, that cannot be created or written, creating
    nothing.

    The run writes ``root/<scenario>/<run-id>/`` and caches its calibration in the cache
    folder's ``calibrations/`` (:func:`testbed.run.cache.cache_dir`): each of them, or its
    nearest existing ancestor, must be a folder this process may write into.

    Raises
    ------
    ScenarioError
        Naming the path that is not a folder, or not writable.
    """
    from testbed.errors import ScenarioError
    from testbed.run.cache import cache_dir

    for flag, target in (("--out", root), ("--out", root / scenario), ("cache folder", cache_dir())):
        what = f"--out {root}" if flag == "--out" else f"cache folder (FDI_CACHE_DIR) {target}"
        probe = target
        while not probe.exists() and not probe.is_symlink() and probe != probe.parent:
            probe = probe.parent
        if not probe.is_dir():
            kind = "a broken link" if probe.is_symlink() and not probe.exists() else "not a folder"
            raise ScenarioError(f"{what}: {probe} is {kind}, so {target} cannot be created")
        if not os.access(probe, os.W_OK | os.X_OK):
            raise ScenarioError(f"{what}: {probe} is not writable")


def check_bank_file(path: Path) -> None:
    """The bank file is a JSON object with a ``generators`` list (its generators are rebuilt on
    the model, and checked, when the bank is built).

    Raises
    ------
    ScenarioError
        Naming the file, with the line and column of a JSON error.
    """
    import json

    from testbed.errors import ScenarioError

    try:
        data = json.loads(path.read_bytes().decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise ScenarioError(
            f"{path}: not a bank file (not UTF-8 text: {exc.reason} at byte {exc.start})"
        ) from None
    except json.JSONDecodeError as exc:
        raise ScenarioError(f"{path}:{exc.lineno}:{exc.colno}: malformed JSON: {exc.msg}") from None
    if not isinstance(data, dict) or not isinstance(data.get("generators"), list):
        raise ScenarioError(f"{path}: expected an object with a 'generators' list")


def check_fdi_inputs(scenario: Scenario) -> StructuralModel:
    """Read and check the FDI inputs of ``scenario``, cheapest first (no bank, no flight):
    its model's binding file, the shipped bank file when the bank uses it, the model file,
    and the binding against the model and the aircraft. Returns the model (for the run to
    reuse).

    Raises
    ------
    ScenarioError
        The first problem, naming its file.
    """
    from fdi.errors import ModelError
    from testbed.config import bank_file, binding_file, load_binding
    from testbed.config.binding import parse_binding
    from testbed.errors import ScenarioError

    binding = binding_file(scenario.model)
    declared = parse_binding(binding) if binding.is_file() else None  # missing: load_binding says so
    bank = scenario.fdi.bank
    if bank.kind != "list" or bank.names:
        check_bank_file(bank_file(scenario.model))
    from fdi.model import load_model

    try:
        model = load_model(scenario.model)
    except ModelError as exc:
        raise ScenarioError(f"{scenario.source}: model: {exc}") from None
    if declared is None:
        load_binding(model, scenario.model)  # raises: no binding file
    else:
        declared.check(model)
        if declared.aircraft != scenario.aircraft:
            raise ScenarioError(
                f"{declared.source}: binds model '{model.name}' to aircraft '{declared.aircraft}', "
                f"but the scenario flies '{scenario.aircraft}'"
            )
    return model


def run(args: argparse.Namespace) -> int:
    from testbed.config import load_scenario
    from testbed.errors import ScenarioError

    t0 = time.perf_counter()
    if args.seed is not None and args.seed < 0:
        raise ScenarioError(f"--seed must be >= 0, got {args.seed}")
    scenario = load_scenario(args.scenario)
    check_results_root(args.out, scenario.name)
    model = check_fdi_inputs(scenario)

    def progress(msg: str) -> None:
        if not args.quiet:
            print(f"[{time.perf_counter() - t0:6.1f} s] {msg}", file=sys.stderr, flush=True)

    progress(
        f"scenario {scenario.name}: {scenario.truth.duration:g} s, {len(scenario.faults)} fault(s); "
        f"inputs checked in {time.perf_counter() - t0:.2f} s"
    )
    from testbed.run import human_summary, run_scenario, summary, write_results

    result = run_scenario(scenario, seed=args.seed, progress=progress, model=model)
    folder = write_results(result, args.out, plot=not args.no_plot)
    s = summary(result)
    if args.json:
        import json

        print(json.dumps({"folder": str(folder), "summary": s}, indent=1))
        return 0 if s["verdict"]["pass"] else 1
    print(human_summary(s))
    print(f"results: {folder}")
    if (folder / "residuals.png").is_file():
        print(f"plot: {folder / 'residuals.png'}")
    print(f"wall time {time.perf_counter() - t0:.1f} s")
    return 0 if s["verdict"]["pass"] else 1
