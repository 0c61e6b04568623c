"""One-call structural analysis report of a model (what ``testbed analyze`` prints)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, TypedDict

from .diagnosability import Causality, Detectability, Isolability, detectability, isolability
from .model.conditioning import singular_edges
from .model.structural import StructuralModel
from .mso import (
    DEFAULT_METHOD,
    ESTIMATE_NODES,
    EXACT_NODES,
    PRECISION,
    Method,
    MSOCount,
    count_msos,
    count_mtes,
    mso_sets,
    mtes_sets,
)
from .structure import DMDecomposition, dulmage_mendelsohn


@dataclass(frozen=True)
class AnalysisReport:
    """Structural analysis results of one model.

    Attributes
    ----------
    model : StructuralModel
    dm : DMDecomposition
    detectability : Detectability
    isolability : Isolability
    mso : MSOCount
    mtes : list of frozenset of str, or None if not computed or too many to list
    mtes_count : dict
        ``mtes_count`` (exact or None), ``mtes_count_exact``, ``mtes_count_lower_bound`` and,
        when the stream did not finish within its budget, a labelled estimate.
    msos : list of frozenset of str, or None if not requested
    timings : dict of str to float
    extra : dict
        Sections added by later pipeline steps (e.g. residual generators).
    """

    model: StructuralModel
    dm: DMDecomposition
    detectability: Detectability
    isolability: Isolability
    mso: MSOCount
    mtes: list[frozenset[str]] | None
    msos: list[frozenset[str]] | None
    timings: dict[str, float]
    extra: dict[str, Any] = field(default_factory=dict)
    mtes_count: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The machine-readable report of ``testbed analyze --json``."""
        m = self.model
        out: dict[str, Any] = {
            "model": m.name,
            "equations": m.n_equations,
            "unknowns": m.n_unknowns,
            "knowns": len(m.knowns),
            "faults": list(m.faults),
            "differential_equations": len(m.differential_equations),
            "redundancy": self.dm.redundancy,
            "dm": {
                "under_determined": {
                    "equations": len(self.dm.under.equations),
                    "unknowns": len(self.dm.under.variables),
                },
                "just_determined": {"equations": len(self.dm.just.equations), "blocks": len(self.dm.blocks)},
                "over_determined": {
                    "equations": len(self.dm.over.equations),
                    "unknowns": len(self.dm.over.variables),
                },
                "largest_block": max((b.size for b in self.dm.blocks), default=0),
            },
            "causality": self.detectability.causality,
            "detectable": list(self.detectability.detectable),
            "undetectable": list(self.detectability.undetectable),
            "isolability": self.isolability.to_dict(),
            "isolable_pairs": self.isolability.n_isolable_pairs,
            **self.mso.to_dict(),
            "timings_s": {k: round(v, 4) for k, v in self.timings.items()},
        }
        out["singular_edges"] = [e.to_dict() for e in singular_edges(m)]
        out.update({k: v for k, v in self.mtes_count.items() if k != "mtes_count_line"})
        out["search_core"] = self.mso.core
        if self.mtes is not None:
            out["mtes"] = [sorted(s) for s in self.mtes]
        if self.msos is not None:
            out["msos"] = sorted(sorted(s) for s in self.msos)
        out.update(self.extra)
        return out

    def summary(self) -> str:
        """A readable multi-line report."""
        m, dm = self.model, self.dm
        lines = [
            f"model {m.name}: {m.n_equations} equations ({len(m.differential_equations)} differentiation), "
            f"{m.n_unknowns} unknowns, {len(m.knowns)} known signals, {len(m.faults)} faults",
            f"redundancy {dm.redundancy}; DM: G- {len(dm.under)} eqs, G0 {len(dm.just)} eqs in {len(dm.blocks)} blocks "
            f"(largest {max((b.size for b in dm.blocks), default=0)}), G+ {len(dm.over)} eqs / {len(dm.over.variables)} unknowns",
        ]
        lines.append(self.mso.describe())
        mc = self.mtes_count
        if mc.get("mtes_count_exact"):
            lines.append(f"MTES sets: {mc['mtes_count']} (exact, {self.timings.get('mtes', 0.0):.2f} s)")
        elif mc:
            lines.append(mc.get("mtes_count_line", "MTES sets: not counted"))
        if not self.mso.core.startswith("compiled"):
            lines.append(f"note: {self.mso.core}")
        d = self.detectability
        lines.append(f"detectable faults ({d.causality} causality): {len(d.detectable)} of {len(m.faults)}")
        if d.undetectable:
            lines.append(f"  not detectable: {', '.join(d.undetectable)}")
        iso = self.isolability
        n = len(iso.faults)
        lines.append(
            f"isolability: {iso.n_isolable_pairs} of {n * (n - 1)} ordered fault pairs isolable; "
            f"{iso.n_fully_isolable_pairs} pairs isolable both ways"
        )
        sing = singular_edges(m)
        if sing:
            lines.append(
                f"var_s: {len(sing)} edge(s) singular inside the declared ranges (left out of bank selection): "
                + ", ".join(f"{e.equation}->{e.variable}" for e in sing)
            )
        groups = [g for g in iso.ambiguity_groups() if len(g) > 1]
        if groups:
            lines.append("  ambiguity groups: " + "; ".join("{" + ", ".join(g) + "}" for g in groups[:12]))
        return "\n".join(lines)


class _Budget(TypedDict):
    """The search budgets :func:`analyze` passes on to :func:`count_msos` and :func:`count_mtes`."""

    exact_nodes: int
    estimate_nodes: int
    precision: float
    seed: int


def analyze(
    model: StructuralModel,
    *,
    causality: Causality = "mixed",
    with_mtes: bool = True,
    with_msos: bool = False,
    mso_method: Method = DEFAULT_METHOD,
    exact_nodes: int = EXACT_NODES,
    estimate_nodes: int = ESTIMATE_NODES,
    precision: float = PRECISION,
    progress: bool = False,
    seed: int = 0,
    mtes_cap: int = 5000,
) -> AnalysisReport:
    """Run the structural analysis of ``model`` (DM, MSO count, MTES, detectability, isolability).

    Detectability and isolability never depend on enumerating MSO sets: they come from the
    (causal) over-determined parts of the model and of its fault-decoupled submodels. The MSO
    and MTES counts follow the one rule of :func:`fdi.mso.count_msos` (budgets in search
    nodes, so the report depends on the seed only); MSO sets are listed, with ``mso_method``,
    when their count is exact, and MTES sets when there are at most ``mtes_cap``.
    """
    timings: dict[str, float] = {}
    t = time.perf_counter()
    dm = dulmage_mendelsohn(model)
    timings["dm"] = time.perf_counter() - t
    t = time.perf_counter()
    det = detectability(model, causality=causality)
    iso = isolability(model, causality=causality)
    timings["diagnosability"] = time.perf_counter() - t
    budget: _Budget = {
        "exact_nodes": exact_nodes,
        "estimate_nodes": estimate_nodes,
        "precision": precision,
        "seed": seed,
    }
    count = count_msos(model, **budget)
    timings["mso_count"] = count.seconds
    msos = None
    if with_msos:
        t = time.perf_counter()
        msos = list(mso_sets(model, method=mso_method, progress=progress)) if count.exact else None
        timings["msos"] = time.perf_counter() - t
    mtes = None
    mtes_count: dict[str, Any] = {}
    if with_mtes:
        t = time.perf_counter()
        mc = count_mtes(model, **budget)
        mtes_count = mc.to_dict()
        mtes_count["mtes_count_line"] = mc.describe()
        if mc.exact and (mc.count or 0) <= mtes_cap:
            mtes = list(mtes_sets(model, progress=progress))
        timings["mtes"] = time.perf_counter() - t
    return AnalysisReport(model, dm, det, iso, count, mtes, msos, timings, mtes_count=mtes_count)
