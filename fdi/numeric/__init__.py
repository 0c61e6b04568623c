"""Numerical residual generators: from a classified matching to code that runs on sensor data.

Pipeline: ResidualGenerator --(ir.build_plan: symbolic solve per block)--> GeneratorPlan
--(program.build_program: shared state-free steps)--> BankProgram --> backend (C, compiled
once and cached; or the reference Python/numpy backend) --> BankResult; or
--(export.export_c)--> standalone C for a flight computer.
"""

from .bank import BankResult, ResidualBank
from .export import CExport, export_c
from .ir import GeneratorPlan, build_plan
from .params import perturb_parameters
from .solvers import FLAG_DLS, FLAG_NONFINITE, FLAG_PREVIOUS, FLAG_STEP

__all__ = [
    "FLAG_DLS",
    "FLAG_NONFINITE",
    "FLAG_PREVIOUS",
    "FLAG_STEP",
    "BankResult",
    "CExport",
    "GeneratorPlan",
    "ResidualBank",
    "build_plan",
    "export_c",
    "perturb_parameters",
]
