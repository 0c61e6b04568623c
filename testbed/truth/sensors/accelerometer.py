"""Three-axis MEMS accelerometer at the CG: specific force in body axes (the paper's Table XI)."""

from types import MappingProxyType

from .base import DirectSensor, ErrorModel, register


@register
class Accelerometer(DirectSensor):
    """Specific force (aerodynamic + propulsive force over mass) [m/s^2]."""

    name = "accelerometer"
    channels = ("a_m_x", "a_m_y", "a_m_z")
    sources = MappingProxyType({"a_m_x": "a_x", "a_m_y": "a_y", "a_m_z": "a_z"})
    default_rate = 100.0
    default_errors = MappingProxyType({c: ErrorModel(noise=0.03, bias=0.2) for c in channels})
    description = "MEMS accelerometer: 0.03 m/s^2 white noise, 0.2 m/s^2 turn-on bias"
