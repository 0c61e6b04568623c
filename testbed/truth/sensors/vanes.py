"""Angle-of-attack and sideslip vanes (the paper's Table XI)."""

import math
from types import MappingProxyType

from .base import DirectSensor, ErrorModel, register


@register
class Vanes(DirectSensor):
    """Aerodynamic angles [rad] at the CG (no vane dynamics, no upwash)."""

    name = "vanes"
    channels = ("alpha_m", "beta_m")
    sources = MappingProxyType({"alpha_m": "alpha", "beta_m": "beta"})
    default_rate = 50.0
    default_errors = MappingProxyType(
        {c: ErrorModel(noise=math.radians(0.3), bias=math.radians(0.5)) for c in channels}
    )
    description = "vanes: 0.3 deg white noise, 0.5 deg turn-on bias"
