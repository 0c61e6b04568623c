"""Motor current sensor (the paper's Table XI)."""

from types import MappingProxyType

from .base import DirectSensor, ErrorModel, register


@register
class CurrentSensor(DirectSensor):
    """Motor current [A] (0.5 % / 1 % of a 40 A full scale)."""

    name = "current"
    channels = ("I_mot_m",)
    sources = MappingProxyType({"I_mot_m": "I_mot"})
    default_rate = 50.0
    default_errors = MappingProxyType({"I_mot_m": ErrorModel(noise=0.2, bias=0.4)})
    description = "current: 0.2 A white noise, 0.4 A turn-on bias"
