"""Residual generators that can really be computed: valid matchings, DAE class, linting."""

from .conditioned import ConditionedGenerator, ConditionedSearch
from .generator import GeneratorBlock, ResidualGenerator, residual_generator, residual_generators
from .index import SigmaResult, pryce_index

__all__ = [
    "ConditionedGenerator",
    "ConditionedSearch",
    "GeneratorBlock",
    "ResidualGenerator",
    "SigmaResult",
    "pryce_index",
    "residual_generator",
    "residual_generators",
]
