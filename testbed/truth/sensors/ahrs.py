"""Attitude and heading reference system output (the paper's Table XI)."""

import math
from types import MappingProxyType

from .base import DirectSensor, ErrorModel, register


@register
class AHRS(DirectSensor):
    """Euler angles [rad]; heading wrapped to (-pi, pi]."""

    name = "ahrs"
    channels = ("phi_m", "theta_m", "psi_m")
    sources = MappingProxyType({"phi_m": "phi", "theta_m": "theta", "psi_m": "psi"})
    wrapped = ("psi_m",)
    default_rate = 50.0
    default_errors = MappingProxyType(
        {c: ErrorModel(noise=math.radians(0.3), bias=math.radians(0.5)) for c in channels}
    )
    description = "AHRS: 0.3 deg white noise, 0.5 deg turn-on bias"
