"""Residual bank specifications on disk: which (MSO, residual) pairs form a bank.

A bank file is JSON::

    {"model": "fixed_wing_uav", "model_hash": "...", "selection": {...stats...},
     "var_s": "well-conditioned", "excluded_edges": [{"equation": "c104", "variable": "z"}, ...],
     "generators": [{"name": "r_s22_19", "mso": ["c91", ...], "residual": "s22"}, ...]}

``var_s`` says on which var_s the matchings were searched: ``"declared"`` (the model file's) or
``"well-conditioned"`` (:func:`fdi.model.conditioning.well_conditioned`: the singular edges
listed in ``excluded_edges`` removed). Loading searches the matchings on the same var_s.

Loading rebuilds and re-classifies every generator against the current model, so a stale
file (an equation renamed, a var_s changed) is an error naming the generator, never a silent
mismatch. ``model_hash`` is informational; :func:`structure_hash` computes it.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ..errors import ModelError
from ..model.conditioning import SingularEdge, singular_edges, well_conditioned
from ..model.structural import StructuralModel
from .generator import ResidualGenerator, residual_generator


def structure_hash(model: StructuralModel) -> str:
    """A short hash of the model's structure, var_s and equation texts."""
    payload = model.to_dict()
    if model.symbolic is not None:
        payload["texts"] = {k: v.text for k, v in sorted(model.symbolic.equations.items())}
        payload["parameters"] = dict(sorted(model.symbolic.parameters.items()))
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:16]


def unique_names(generators: Iterable[ResidualGenerator]) -> list[str]:
    """Residual ids ``r_<residual>_<size>``, suffixed ``_b``, ``_c`` ... when they collide."""
    out: list[str] = []
    seen: dict[str, int] = {}
    for g in generators:
        base = g.name
        k = seen.get(base, 0)
        seen[base] = k + 1
        out.append(base if k == 0 else f"{base}_{chr(ord('a') + k)}")
    return out


def write_bank_spec(
    model: StructuralModel,
    generators: Iterable[ResidualGenerator],
    path: str | Path,
    *,
    selection: dict[str, Any] | None = None,
    excluded_edges: Iterable[SingularEdge] | None = None,
) -> None:
    """Write a bank file for ``generators``.

    ``excluded_edges``: the singular var_s edges the matchings were searched without (None:
    the declared var_s).
    """
    gens = list(generators)
    excluded = None if excluded_edges is None else list(excluded_edges)
    data = {
        "model": model.name,
        "model_hash": structure_hash(model),
        "selection": selection or {},
        "var_s": "declared" if excluded is None else "well-conditioned",
        "excluded_edges": [{"equation": e.equation, "variable": e.variable} for e in excluded or ()],
        "generators": [
            {
                "name": n,
                "mso": list(g.mso),
                "residual": g.residual,
                "class": g.klass,
                "faults": list(g.faults),
            }
            for n, g in zip(unique_names(gens), gens, strict=True)
        ],
    }
    Path(path).write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


def read_bank_file(path: str | Path) -> dict[str, Any]:
    """The JSON of a bank file, its structure checked (every generator has ``mso`` and ``residual``).

    Raises
    ------
    ModelError
        Missing file, malformed JSON, or a malformed generator entry (with its index).
    """
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ModelError(f"{p}: bank file not found") from None
    except json.JSONDecodeError as exc:
        raise ModelError(f"{p}:{exc.lineno}:{exc.colno}: malformed JSON: {exc.msg}") from None
    if not isinstance(data, dict) or not isinstance(data.get("generators"), list):
        raise ModelError(f"{p}: expected an object with a 'generators' list")
    for k, entry in enumerate(data["generators"]):
        if (
            not isinstance(entry, dict)
            or not isinstance(entry.get("mso"), list)
            or not isinstance(entry.get("residual"), str)
        ):
            raise ModelError(f"{p}: generators[{k}]: needs 'mso' (a list of equations) and 'residual'")
    return data


def rebuild_entry(model: StructuralModel, entry: dict[str, Any]) -> tuple[ResidualGenerator | None, str]:
    """(generator, "") for a bank-file entry that is valid on ``model``, else (None, why)."""
    missing = [e for e in entry["mso"] if e not in model.eq_index]
    if missing:
        return None, f"equations {missing} are not in model '{model.name}'"
    g = residual_generator(model, entry["mso"], entry["residual"])
    if not g.valid:
        return None, f"no valid matching on the current model: {g.reason}"
    return g, ""


def bank_path(value: str | Path) -> Path:
    """``fixed_wing_uav`` -> the packaged model's shipped bank file; anything else is a path.

    Raises
    ------
    ModelError
        For a bare name that names no packaged model (with a did-you-mean hint).
    """
    from ..resources import packaged_file

    return packaged_file(value, ".bank.json", "bank")


def load_bank_spec(path: str | Path, model: StructuralModel) -> tuple[list[str], list[ResidualGenerator]]:
    """Read a bank file (a path, or a packaged model's name for its shipped bank) and rebuild
    its generators on ``model``.

    Returns
    -------
    (names, generators)
        Generators are searched on the var_s the file names (``var_s``), so a well-conditioned
        bank never picks up a singular matching.

    Raises
    ------
    ModelError
        For a malformed file, unknown equations, or a generator without a valid matching.
    """
    p = bank_path(path)
    data = read_bank_file(p)
    var_s = data.get("var_s", "declared")
    if var_s not in ("declared", "well-conditioned"):
        raise ModelError(f"{p}: var_s must be 'declared' or 'well-conditioned', not {var_s!r}")
    if var_s == "well-conditioned":
        model = well_conditioned(model, singular_edges(model))
    names, gens = [], []
    for k, entry in enumerate(data["generators"]):
        g, why = rebuild_entry(model, entry)
        if g is None:
            raise ModelError(f"{p}: generators[{k}]: {why}")
        gens.append(g)
        names.append(str(entry.get("name") or g.name))
    if len(set(names)) != len(names):
        raise ModelError(f"{p}: duplicate generator names")
    return names, gens
