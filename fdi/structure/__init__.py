"""Matchings, the Dulmage-Mendelsohn decomposition, and the model as a networkx graph."""

from .dm import Block, DMDecomposition, Part, dulmage_mendelsohn, is_pso, overdetermined_part, redundancy
from .graph import from_networkx, to_networkx
from .matching import Matching, maximum_matching, structural_rank

__all__ = [
    "Block",
    "DMDecomposition",
    "Matching",
    "Part",
    "dulmage_mendelsohn",
    "from_networkx",
    "is_pso",
    "maximum_matching",
    "overdetermined_part",
    "redundancy",
    "structural_rank",
    "to_networkx",
]
