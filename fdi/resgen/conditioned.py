"""Residual generators on the well-conditioned var_s first (see :mod:`fdi.model.conditioning`).

A valid generator may exist only through a singular var_s edge (one whose partial derivative
can vanish in the envelope). These helpers search on the well-conditioned var_s first, fall
back to the declared var_s, and say which singular edges the result still uses.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from ..model.conditioning import SingularEdge, singular_edges, uses_singular_edge, well_conditioned
from ..model.structural import StructuralModel
from .generator import ResidualGenerator, residual_generator


@dataclass(frozen=True)
class ConditionedGenerator:
    """A generator and the singular var_s edges its matching needs (empty: well conditioned)."""

    generator: ResidualGenerator
    singular: tuple[SingularEdge, ...]

    @property
    def well_conditioned(self) -> bool:
        return not self.singular


class ConditionedSearch:
    """Build generators of one model, preferring well-conditioned matchings.

    Examples
    --------
    >>> from fdi.model import load_model
    >>> from fdi.resources import models_dir
    >>> m = load_model(models_dir() / "examples" / "dc_motor.yaml")
    >>> search = ConditionedSearch(m)
    >>> search.edges, search.build(["e1", "e2", "e3", "e4", "e5", "e6", "d_I", "d_w"], "e6").well_conditioned
    ((), True)
    """

    def __init__(self, model: StructuralModel, edges: Iterable[SingularEdge] | None = None) -> None:
        self.model = model
        self.edges = tuple(singular_edges(model) if edges is None else edges)
        self.strict = well_conditioned(model, self.edges)

    def build(self, mso: Iterable[str], residual: str) -> ConditionedGenerator:
        """The generator of ``mso`` with ``residual`` unmatched: well-conditioned if possible."""
        mso = list(mso)
        g = residual_generator(self.strict, mso, residual)
        if g.valid or not self.edges:
            return ConditionedGenerator(g, ())
        declared = residual_generator(self.model, mso, residual)
        if not declared.valid:
            return ConditionedGenerator(g, ())
        used = uses_singular_edge(dict(declared.matching or {}), self.edges)
        return ConditionedGenerator(declared, tuple(used))


__all__ = ["ConditionedGenerator", "ConditionedSearch"]
