"""Three-axis MEMS rate gyroscope (the paper's Table XI)."""

import math
from types import MappingProxyType

from .base import DirectSensor, ErrorModel, register


@register
class Gyroscope(DirectSensor):
    """Body rates [rad/s] (Earth rotation, 7e-5 rad/s, is below the noise and not modelled)."""

    name = "gyroscope"
    channels = ("p_m", "q_m", "r_m")
    sources = MappingProxyType({"p_m": "p", "q_m": "q", "r_m": "r"})
    default_rate = 100.0
    default_errors = MappingProxyType(
        {c: ErrorModel(noise=math.radians(0.1), bias=math.radians(0.5)) for c in channels}
    )
    description = "MEMS gyro: 0.1 deg/s white noise, 0.5 deg/s turn-on bias"
