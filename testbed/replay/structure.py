"""What can these logs show? Structural analysis with exactly the logged channels as sensors.

A known variable that no log provides is not a sensor: its sensor equation (every equation
that reads it) leaves the model, and detectability and isolability are computed on what is
left (:func:`fdi.detectability`, :func:`fdi.isolability`, integral causality: what a residual
evaluated on board can reach, and mixed causality: the best case). Faults whose equations all
left the model read signals the logs do not hold: they are *not logged*.

The bank shipped for replays (:func:`log_bank`) is the union of the candidates of the
fault-driven search (:func:`fdi.resgen.selection.select_residual_generators`: for every fault
and every isolable pair, the smallest MSO with a valid generator) for every channel set the
binding's log formats can produce: each combination of formats, and each with one range-checked channel
taken out (the validity monitor may drop it), so that a flight with fewer channels still has
the generators its channels allow.

References
----------
M. Krysander, J. Aslund and M. Nyberg, "An efficient algorithm for finding minimal
overconstrained subsystems for model-based diagnosis", IEEE Trans. SMC-A 38(1), 2008;
E. Frisk et al., "Diagnosability analysis considering causal interpretations for differential
constraints", IEEE Trans. SMC-A 42(5), 2012.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from fdi.diagnosability import detectability, isolability
from fdi.model import StructuralModel
from testbed.config.binding import ModelBinding

from .flight import log_map


def channel_model(model: StructuralModel, logged: Iterable[str]) -> StructuralModel:
    """``model`` without the equations that read a known variable not in ``logged``."""
    have = set(logged)
    keep = [e.name for e in model.equations if set(e.knowns) <= have]
    return model.submodel(keep, name=f"{model.name}[logged]")


def logged_by_formats(binding: ModelBinding, formats: Iterable[str]) -> frozenset[str]:
    """The known variables a set of log formats provides."""
    logs = log_map(binding)
    return frozenset(v for f in formats for v in logs.formats[f].signals)


def what_logs_show(model: StructuralModel, binding: ModelBinding, logged: Iterable[str]) -> dict[str, Any]:
    """Detectability and isolability of ``model`` with exactly ``logged`` as sensors, and, for
    each failure the binding's log map names, whether any residual of these channels can
    detect it."""
    have = frozenset(logged)
    sub = channel_model(model, have)
    det_int = detectability(sub, causality="int")
    det_mix = detectability(sub, causality="mixed")
    iso = isolability(sub, causality="int")
    all_faults = set(model.faults)
    in_sub = set(sub.faults)
    comps = binding.components
    failures = {}
    for failure, names in (log_map(binding).failures or {}).items():
        eqs = sorted({e for c in names for e in comps[c].equations})
        detect = [e for e in eqs if e in set(det_int.detectable)]
        failures[failure] = {
            "components": list(names),
            "equations": eqs,
            "detectable": bool(detect),
            "detectable_by": detect,
            "verdict": (
                "detectable"
                if detect
                else "not logged"
                if not set(eqs) & in_sub
                else "structurally undetectable with these channels"
            ),
        }
    return {
        "logged": sorted(have & set(model.knowns)),
        "not_logged": sorted(set(model.knowns) - have),
        "equations": sub.n_equations,
        "faults": len(all_faults),
        "detectable_int": sorted(det_int.detectable),
        "detectable_mixed": sorted(det_mix.detectable),
        "undetectable": sorted(in_sub - set(det_int.detectable)),
        "not_logged_faults": sorted(all_faults - in_sub),
        "isolable_pairs": int(iso.n_isolable_pairs),
        "ambiguity_groups": [sorted(g) for g in iso.ambiguity_groups() if len(g) > 1],
        "failures": failures,
    }


def channel_sets(binding: ModelBinding) -> list[frozenset[str]]:
    """Every channel set the log formats give (each combination of formats, and each without
    one of its range-checked channels)."""
    logs = log_map(binding)
    names = list(logs.formats)
    out: list[frozenset[str]] = []
    for k in range(1, len(names) + 1):
        for combo in itertools.combinations(names, k):
            have = logged_by_formats(binding, combo)
            out.append(have)
            for f in combo:
                for var, sig in logs.formats[f].signals.items():
                    if sig.range is not None and var in have:
                        out.append(have - {var})
    return list(dict.fromkeys(out))


def log_bank(
    model: StructuralModel, binding: ModelBinding, path: Path, *, budget: float = 120.0
) -> dict[str, Any]:
    """Write the replay bank of ``model`` to ``path`` (module docstring); returns a summary."""
    from fdi.model.conditioning import singular_edges, well_conditioned
    from fdi.resgen.bankspec import write_bank_spec
    from fdi.resgen.selection import select_residual_generators

    edges = singular_edges(model)
    search = well_conditioned(model, edges)
    union: dict[tuple[frozenset[str], str], Any] = {}
    per_set = []
    for have in channel_sets(binding):
        sub = channel_model(search, have)
        if not sub.faults:
            continue
        sel = select_residual_generators(sub, budget_s=budget)
        for g in sel.candidates:
            union.setdefault((frozenset(g.mso), g.residual), g)
        per_set.append({"channels": len(have), "candidates": len(sel.candidates)})
    gens = sorted(union.values(), key=lambda g: (len(g.mso), g.residual, sorted(g.mso)))
    # rebuild on the full (well-conditioned) model: same MSO, same residual equation
    from fdi.resgen import residual_generator

    full = [residual_generator(search, list(g.mso), g.residual) for g in gens]
    info = {
        "method": "union of the fault-driven search's candidates over the log formats' channel sets",
        "sets": per_set,
    }
    write_bank_spec(model, [g for g in full if g.valid], path, selection=info, excluded_edges=edges)
    return {"generators": sum(g.valid for g in full), "sets": len(per_set)}
