"""Static-pressure barometer (the paper's Table XI)."""

from types import MappingProxyType

from .base import DirectSensor, ErrorModel, register


@register
class Barometer(DirectSensor):
    """Static pressure [Pa]; the bias drifts slowly (Gauss-Markov, 600 s)."""

    name = "barometer"
    channels = ("P_bar",)
    sources = MappingProxyType({"P_bar": "P"})
    default_rate = 50.0
    default_errors = MappingProxyType({"P_bar": ErrorModel(noise=10.0, bias=30.0, bias_tau=600.0)})
    description = "barometer: 10 Pa white noise, 30 Pa slowly drifting bias"
