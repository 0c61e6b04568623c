"""Pitot probe reporting absolute total pressure (the paper's Table XI)."""

from types import MappingProxyType

from .base import DirectSensor, ErrorModel, register


@register
class Pitot(DirectSensor):
    """Absolute total pressure [Pa], with the accuracy of a differential pitot sensor."""

    name = "pitot"
    channels = ("Pt_m",)
    sources = MappingProxyType({"Pt_m": "Pt"})
    default_rate = 100.0
    default_errors = MappingProxyType({"Pt_m": ErrorModel(noise=2.0, bias=2.0)})
    description = "pitot: 2 Pa white noise, 2 Pa zero offset"
