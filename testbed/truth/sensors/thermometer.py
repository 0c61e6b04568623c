"""Outside-air thermometer (the paper's Table XI)."""

from types import MappingProxyType

from .base import DirectSensor, ErrorModel, register


@register
class Thermometer(DirectSensor):
    """Static temperature [K]."""

    name = "thermometer"
    channels = ("T_m",)
    sources = MappingProxyType({"T_m": "T"})
    default_rate = 10.0
    default_errors = MappingProxyType({"T_m": ErrorModel(noise=0.2, bias=0.5)})
    description = "thermometer: 0.2 K white noise, 0.5 K turn-on bias"
