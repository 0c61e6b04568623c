"""Sensor placement: which unknowns to measure so that faults become detectable and isolable.

A new sensor on an unknown ``x`` is the equation ``y_x = x`` with a new known signal ``y_x``;
it is fault-free and solvable for ``x`` (``var_s = {x}``: the measured signal is known, so
``x`` is the only unknown to solve for). Every diagnosis *requirement* is monotone in the set
``S`` of added sensors (more equations only add redundancy):

* ``detect f``: fault ``f`` is detectable in ``M + S``;
* ``isolate f from g``: ``f`` is detectable in ``M + S`` without the equations of ``g``
  (Krysander and Frisk 2008; the paper's Fig. 1 reading of isolability).

A requirement is therefore described by its *family*, the inclusion-minimal sensor sets that
meet it, and a sensor set meets a goal iff it contains a member of every family. Three bases
decide "detectable":

``mixed``
    A fault equation lies in the over-determined part M+ (Krysander and Frisk 2008; the
    Fault Diagnosis Toolbox's ``SensorPlacementDetectability``/``Isolability``).
``int``
    The same under integral causality (Frisk et al. 2012, :mod:`fdi.diagnosability`).
``realizable``
    A *valid residual generator* exists: an MSO holding a fault equation (and none of the
    decoupled fault's), with a residual equation such that the rest is matched on var_s edges
    only and every differentiation equation to its integrated variable
    (:class:`~fdi.mso.smallest.SmallestMSOSearch` with ``valid_only=True``).

Families on the structural bases come from the dualize-and-advance enumeration of the minimal
true sets of a monotone predicate (Gunopulos et al. 2003) over the DM-based tests; single
sensors are tried first, which is all a model with no under-determined part needs in mixed
causality (Krysander and Frisk 2008). Realizable families come from the integer program of
valid MSOs with priced sensor rows, each optimum cut off with a no-good cut on its sensors.
A goal's sensor sets are minimal covers of the families, in nondecreasing cost; families are
computed lazily, only for the requirements that a proposed cover misses
(:mod:`fdi.placement.search`).

Modules, in pipeline order: :mod:`~fdi.placement.requirements` (candidates, sensor
equations, requirements), :mod:`~fdi.placement.sets` (minimal true sets, hitting sets,
covers), :mod:`~fdi.placement.oracle` (deciding a requirement, families),
:mod:`~fdi.placement.search` (the driver) and :mod:`~fdi.placement.report` (result objects).

References
----------
M. Krysander and E. Frisk, "Sensor placement for fault diagnosis", IEEE Trans. SMC-A 38(6),
2008.
E. Frisk, A. Bregon, J. Aslund, M. Krysander, B. Pulido and G. Biswas, "Diagnosability
analysis considering causal interpretations for differential constraints", IEEE Trans. SMC-A
42(5), 2012.
D. Gunopulos, R. Khardon, H. Mannila, S. Saluja, H. Toivonen and R. S. Sharma, "Discovering
all most specific sentences", ACM Trans. Database Systems 28(2), 2003.
"""

from .oracle import PlacementOracle, requirement_family
from .report import PlacementComparison, SensorGain, SensorPlacement, SensorSet
from .requirements import (
    BASES,
    Basis,
    Goal,
    Requirement,
    SensorCandidate,
    add_sensors,
    requirements,
    sensor_candidates,
    sensor_equation_name,
)
from .search import compare_placements, sensor_gains, sensor_placement
from .sets import Objective, cover_sets, minimal_hitting_sets, minimal_true_sets

__all__ = [
    "BASES",
    "Basis",
    "Goal",
    "Objective",
    "PlacementComparison",
    "PlacementOracle",
    "Requirement",
    "SensorCandidate",
    "SensorGain",
    "SensorPlacement",
    "SensorSet",
    "add_sensors",
    "compare_placements",
    "cover_sets",
    "minimal_hitting_sets",
    "minimal_true_sets",
    "requirement_family",
    "requirements",
    "sensor_candidates",
    "sensor_equation_name",
    "sensor_gains",
    "sensor_placement",
]
