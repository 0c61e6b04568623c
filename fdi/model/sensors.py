"""Sensor candidates of a model: unknowns that could be measured, and what a sensor costs.

Declared in a model file (``sensor_candidates``, :mod:`fdi.model.native`) and placed by
:mod:`fdi.placement`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class SensorCandidate:
    """An unknown that could be measured, and what the sensor costs.

    Attributes
    ----------
    variable : str
        An unknown of the model.
    cost : float
        Price of the sensor (any unit: money, mass, effort); finite and >= 0.
    note : str
        What the sensor would be, for reports.
    """

    variable: str
    cost: float = 1.0
    note: str = ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"variable": self.variable, "cost": self.cost, **({"note": self.note} if self.note else {})}
