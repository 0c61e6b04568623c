"""Propeller speed sensor (the paper's Table XI)."""

from types import MappingProxyType

from .base import DirectSensor, ErrorModel, register


@register
class RPMSensor(DirectSensor):
    """Propeller speed [rev/s] (optical or ESC telemetry)."""

    name = "rpm"
    channels = ("n_m",)
    sources = MappingProxyType({"n_m": "n_p"})
    default_rate = 50.0
    default_errors = MappingProxyType({"n_m": ErrorModel(noise=0.3, bias=0.1)})
    description = "rpm: 0.3 rev/s white noise, 0.1 rev/s turn-on bias"
