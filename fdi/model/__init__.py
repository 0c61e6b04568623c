"""Model input: native YAML, neutral structural JSON, and the typed StructuralModel."""

from __future__ import annotations

from pathlib import Path

from ..errors import ModelError
from .native import load_native_model, load_parameter_file, native_model_from_text
from .neutral import dump_neutral_model, load_neutral_model, model_from_dict
from .structural import Equation, StructuralModel, model_from_rows


def load_model(path: str | Path) -> StructuralModel:
    """Load a native (``.yaml``/``.yml``) or neutral (``.json``) model file.

    A bare name (``fixed_wing_uav``, no suffix or slash) is a packaged model
    (:func:`fdi.resources.model_path`).

    Raises
    ------
    ModelError
        For a missing file, an unknown extension or any error in the file.
    """
    from fdi.resources import model_path

    p = model_path(path)
    if p.suffix in (".yaml", ".yml"):
        return load_native_model(p)
    if p.suffix == ".json":
        return load_neutral_model(p)
    if not p.exists():
        raise ModelError(f"{p}: file not found")
    raise ModelError(f"{p}: unknown model format '{p.suffix}' (expected .yaml, .yml or .json)")


__all__ = [
    "Equation",
    "StructuralModel",
    "dump_neutral_model",
    "load_model",
    "load_native_model",
    "load_neutral_model",
    "load_parameter_file",
    "model_from_dict",
    "model_from_rows",
    "native_model_from_text",
]
