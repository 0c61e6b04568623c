"""fdi: structural analysis for fault diagnosis, from model files to residual banks.

The pipeline, one module per step::

    model files (fdi.model)  ->  StructuralModel
      -> matchings and Dulmage-Mendelsohn decomposition (fdi.structure)
      -> MSO / MTES sets (fdi.mso)
      -> detectability and isolability (fdi.diagnosability)
      -> residual generators: valid matchings, DAE class, index (fdi.resgen)
      -> numerical evaluators, residual banks, C export (fdi.numeric)

The main entry points are importable from the package itself (loaded on first use, so
``import fdi`` stays light)::

    Models         load_model, native_model_from_text, StructuralModel, repair
                   (fdi.lint.lint checks Propositions 1 and 2)
    Structure      maximum_matching, dulmage_mendelsohn, redundancy, is_pso
    MSO sets       mso_sets, mtes_sets, count_msos
    Diagnosability detectability, isolability, fault_signature_matrix, analyze
    Generators     residual_generator, residual_generators, ResidualGenerator,
                   ConditionedSearch, select_residual_generators, load_bank_spec
    Numerics       ResidualBank, BankResult, export_c, perturb_parameters
    Errors         TestbedError, ModelError, ExpressionError, AnalysisError, SolverError

Example
-------
>>> import fdi
>>> m = fdi.native_model_from_text('''
... variables: {unknown: [x], measured: [y1, y2], input: [u]}
... equations:
...   - {id: e1, eq: "x = 2*u", fault: true}
...   - {id: e2, eq: "y1 = x", fault: true}
...   - {id: e3, eq: "y2 = x", fault: true}
... ''')
>>> sorted(sorted(s) for s in fdi.mso_sets(m))  # one unknown, three equations: redundancy 2
[['e1', 'e2'], ['e1', 'e3'], ['e2', 'e3']]
>>> fdi.detectability(m).detectable
('e1', 'e2', 'e3')
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

#: Public name -> the module that defines it.
_API: dict[str, str] = {
    **dict.fromkeys(("load_model", "native_model_from_text", "StructuralModel"), "fdi.model"),
    "repair": "fdi.lint",  # (the function lint is fdi.lint.lint: fdi.lint is its module)
    **dict.fromkeys(("maximum_matching", "dulmage_mendelsohn", "redundancy", "is_pso"), "fdi.structure"),
    **dict.fromkeys(("mso_sets", "mtes_sets", "count_msos"), "fdi.mso"),
    **dict.fromkeys(("detectability", "isolability", "fault_signature_matrix"), "fdi.diagnosability"),
    "analyze": "fdi.analysis",
    **dict.fromkeys(
        ("residual_generator", "residual_generators", "ResidualGenerator", "ConditionedSearch"), "fdi.resgen"
    ),
    "select_residual_generators": "fdi.resgen.selection",
    "load_bank_spec": "fdi.resgen.bankspec",
    **dict.fromkeys(("ResidualBank", "BankResult", "export_c", "perturb_parameters"), "fdi.numeric"),
    **dict.fromkeys(
        ("TestbedError", "ModelError", "ExpressionError", "AnalysisError", "SolverError"), "fdi.errors"
    ),
}

__all__ = ["__version__", *sorted(_API)]


def __getattr__(name: str) -> Any:
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'fdi' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_API))
