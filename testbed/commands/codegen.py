"""``testbed codegen MODEL --out DIR``: a residual bank as standalone C for a flight computer.

Writes ``<name>.c`` and ``<name>.h`` (see :func:`fdi.numeric.export.export_c`): the same code
the C backend runs, needing only libm, with the input, parameter, residual and state tables.
The bank file defaults to the model's sibling ``<model>.bank.json`` (written by ``testbed bank``).

``testbed codegen --scenario SCENARIO --out DIR`` exports a scenario's FDI unit instead: its
bank with the unit's perturbed parameters and integrator, plus the calibrated detector
(``residual_detector.c``/``.h``, :mod:`testbed.run.export`); the calibration is the pipeline's
(cached in the cache folder, :func:`fdi.resources.cache_root`: ``FDI_CACHE_DIR`` moves it).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from . import Output, add_json

# fdi.numeric.pyback.INTEGRATORS, spelled out so that building the parser imports no sympy
# (tests/testbed/test_cli_imports.py checks that the two agree)
INTEGRATORS: tuple[str, ...] = ("rk4", "euler", "trapezoidal", "backward-euler")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "codegen",
        help="export a residual bank as standalone C (streaming step function, libm only)",
        description="Export a model's residual bank as a self-contained C source and header.",
    )
    p.add_argument("model", nargs="?", help="packaged model name or native model file (or --scenario)")
    p.add_argument(
        "--scenario",
        type=Path,
        default=None,
        help="export this scenario's FDI unit: its bank and its calibrated detector",
    )
    p.add_argument("--bank", type=Path, default=None, help="bank file (default: MODEL's .bank.json)")
    p.add_argument("--out", required=True, type=Path, help="directory to write the files into")
    p.add_argument(
        "--integrator", choices=INTEGRATORS, default="rk4", help="integrator of the dynamic variables"
    )
    p.add_argument("--name", default="residual_bank", help="base name of the files (a C identifier)")
    add_json(p, "what was written")
    p.set_defaults(func=run)


def default_bank(model: Path) -> Path:
    """``fdi/models/x.yaml`` -> ``fdi/models/x.bank.json``."""
    return model.with_name(model.name.rsplit(".", 1)[0] + ".bank.json")


def run(args: argparse.Namespace) -> int:
    from fdi.errors import ModelError
    from fdi.model import load_model
    from fdi.numeric import ResidualBank
    from fdi.numeric.export import export_c
    from fdi.resgen.bankspec import load_bank_spec

    if args.scenario is not None:
        return _scenario(args)
    if args.model is None:
        raise ModelError("codegen needs a MODEL file or --scenario SCENARIO")
    from fdi.resources import model_path

    path = model_path(args.model)  # a packaged name or a file
    model = load_model(path)
    bank_path = args.bank or default_bank(path)
    if args.bank is None and not bank_path.exists():
        raise ModelError(f"{path}: no bank file {bank_path}; pass --bank FILE (written by 'testbed bank')")
    names, gens = load_bank_spec(bank_path, model)
    bank = ResidualBank(model, gens, names=names, integrator=args.integrator, backend="python")
    files = export_c(bank, args.out, name=args.name)
    out = Output(args)
    out.say(f"codegen: {files.summary()}")
    out.result({"model": model.name, "bank": _written(files)})
    return 0


def _written(files: Any) -> dict[str, Any]:
    return {k: str(v) if isinstance(v, Path) else v for k, v in vars(files).items() if not k.startswith("_")}


def _scenario(args: argparse.Namespace) -> int:
    from fdi.numeric.export import export_c
    from testbed.config import load_scenario
    from testbed.errors import ScenarioError
    from testbed.run.export import export_detector
    from testbed.run.pipeline import calibration_for, unit_of
    from testbed.run.unit import scenario_unit, seed_streams

    if args.model is not None:
        raise ScenarioError("give either MODEL or --scenario, not both (the scenario names its model)")
    scenario = load_scenario(args.scenario)
    policy = scenario.fdi.thresholds
    streams = seed_streams(scenario.seed, policy.calibration_flights)
    fdi = scenario_unit(scenario, seed=streams["parameters"])
    # calibration progress is progress: stderr, like every command's
    cal = calibration_for(scenario, fdi, streams["calibration"], lambda m: print(f"  {m}", file=sys.stderr))
    fdi = unit_of(fdi, cal)  # the exported bank carries the identified parameters, when there are any
    bank = export_c(fdi.bank, args.out, name=args.name)
    det = export_detector(
        tuple(fdi.names), fdi.angle_residuals, cal, policy, scenario.truth.log_rate, args.out
    )
    out = Output(args)
    out.say(f"codegen: {bank.summary()}")
    out.say(
        f"codegen: {det.source} and {det.header}: calibrated detector of {len(det.residuals)} residuals "
        f"(buffer {det.buffer_samples} samples before detection starts at {policy.live_from:g} s)"
    )
    out.result(
        {
            "scenario": scenario.name,
            "bank": _written(bank),
            "detector": {
                "source": str(det.source),
                "header": str(det.header),
                "residuals": list(det.residuals),
            },
            "calibration": cal.key,
        }
    )
    return 0
