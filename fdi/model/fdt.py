"""Export to the Fault Diagnosis Toolbox (PyPI ``faultdiagnosistoolbox``), used as a test oracle.

FDT has no notion of var_s: every unknown in a relation is solvable there.
"""

from __future__ import annotations

from typing import Any

from .structural import Equation, StructuralModel


def to_fdt(model: StructuralModel) -> Any:
    """Build an FDT ``DiagnosisModel`` with the same structure.

    Differentiation equations become ``DiffConstraint(dx, x)``; every other relation lists its
    unknowns, knowns and faults. Equation order is preserved, so FDT row ``i`` is
    ``model.equations[i]``.
    """
    from ..extras import require

    fdt = require("faultdiagnosistoolbox", "fdt", "the export to the Fault Diagnosis Toolbox")

    rels: list[Any] = []
    for e in model.equations:
        if e.derivative_of:
            x, dx = e.derivative_of
            rels.append(fdt.DiffConstraint(dx, x))
        else:
            rels.append(list(e.unknowns) + list(e.knowns) + list(e.faults))
    spec = {
        "type": "VarStruc",
        "x": list(model.unknowns),
        "f": list(model.faults),
        "z": list(model.knowns),
        "rels": rels,
    }
    return fdt.DiagnosisModel(spec, name=model.name)


def fdt_rows_to_names(model: StructuralModel, rows: Any) -> frozenset[str]:
    """FDT returns equation sets as index arrays; map them back to names."""
    return frozenset(model.equation_names[int(i)] for i in rows)


def from_fdt(fm: Any) -> StructuralModel:
    """Our model from an FDT ``DiagnosisModel``'s incidence matrices, row order kept.

    Row ``i`` becomes equation ``e{i}``. A row with the entries 2 and 3 (FDT's ``x`` and its
    derivative ``dx`` in a differential constraint) becomes a differentiation equation.
    """
    import numpy as np

    eqs = []
    for i in range(fm.X.shape[0]):
        row = fm.X[i]
        faults = tuple(fm.f[k] for k in np.nonzero(fm.F[i])[0])
        knowns = tuple(fm.z[k] for k in np.nonzero(fm.Z[i])[0])
        if (row == 2).any():
            x = fm.x[int(np.nonzero(row == 2)[0][0])]
            dx = fm.x[int(np.nonzero(row == 3)[0][0])]
            eqs.append(Equation(f"e{i}", (x, dx), knowns, faults, derivative_of=(x, dx)))
        else:
            eqs.append(Equation(f"e{i}", tuple(fm.x[k] for k in np.nonzero(row)[0]), knowns, faults))
    return StructuralModel(tuple(eqs), name=fm.name)
