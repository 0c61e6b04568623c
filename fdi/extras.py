"""Optional dependencies: imported on use, with a clear message when missing.

Extras of the ``fdi-testbed`` distribution::

    cluster   dask[distributed]           testbed campaign --scheduler ...
    fdt       faultdiagnosistoolbox       fdi.model.fdt (export to / import from FDT)

>>> require("json", "none", "a test").__name__
'json'
"""

from __future__ import annotations

import importlib
from types import ModuleType

from .errors import TestbedError


class MissingExtraError(TestbedError, ImportError):
    """An optional dependency is not installed."""


def require(module: str, extra: str, purpose: str) -> ModuleType:
    """Import ``module`` or raise :class:`MissingExtraError` naming the extra that brings it.

    Raises
    ------
    MissingExtraError
        ``<purpose> needs <module>: pip install 'fdi-testbed[<extra>]'``.
    """
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name is not None and module.split(".")[0] != exc.name.split(".")[0]:
            raise  # the package is there, one of its own imports is broken
        raise MissingExtraError(
            f"{purpose} needs the optional package '{module}': pip install 'fdi-testbed[{extra}]'"
        ) from None
