"""Motor voltage sensor (the paper's Table XI)."""

from types import MappingProxyType

from .base import DirectSensor, ErrorModel, register


@register
class VoltageSensor(DirectSensor):
    """Motor terminal voltage [V] (0.5 % / 1 % of a 12.6 V full scale)."""

    name = "voltage"
    channels = ("V_mot_m",)
    sources = MappingProxyType({"V_mot_m": "V_mot"})
    default_rate = 50.0
    default_errors = MappingProxyType({"V_mot_m": ErrorModel(noise=0.063, bias=0.126)})
    description = "voltage: 0.063 V white noise, 0.126 V turn-on bias"
