"""GPS receiver: position, ground speed and course (the paper's Table XI)."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from .base import ErrorModel, Sensor, register

#: WGS84 semi-major axis [m] and first eccentricity squared.
WGS84_A = 6378137.0
WGS84_E2 = 6.69437999014e-3


@register
class GPS(Sensor):
    """Geodetic position, altitude, ground speed and course.

    Errors are defined in metres and metres per second along north, east, down (the
    position bias is a slow Gauss-Markov process, tau = 1100 s) and turned into the output
    channels: ``lat_gps``/``lon_gps`` [rad] through the WGS84 radii of curvature,
    ``z_gps`` [m], and ``Vg_gps``/``chi_gps`` from the noisy velocity components.
    """

    name = "gps"
    channels = ("lat_gps", "lon_gps", "z_gps", "Vg_gps", "chi_gps")
    terms = ("north", "east", "down", "v_north", "v_east")
    wrapped = ("chi_gps",)
    default_rate = 5.0
    default_errors = MappingProxyType(
        {
            "north": ErrorModel(noise=0.2, bias=1.0, bias_tau=1100.0),
            "east": ErrorModel(noise=0.2, bias=1.0, bias_tau=1100.0),
            "down": ErrorModel(noise=0.4, bias=2.0, bias_tau=1100.0),
            "v_north": ErrorModel(noise=0.05, bias=0.01),
            "v_east": ErrorModel(noise=0.05, bias=0.01),
        }
    )
    description = "GPS: 0.2 m / 0.4 m white, 1 m / 2 m Gauss-Markov bias, 0.05 m/s velocity noise"

    def ideal(self, truth: Mapping[str, np.ndarray], idx: np.ndarray) -> dict[str, np.ndarray]:
        zeros = np.zeros(len(idx))
        return {
            "north": zeros,
            "east": zeros.copy(),
            "down": zeros.copy(),
            "v_north": truth["v_n"][idx],
            "v_east": truth["v_e"][idx],
        }

    def to_channels(
        self, terms: dict[str, np.ndarray], truth: Mapping[str, np.ndarray], idx: np.ndarray
    ) -> dict[str, np.ndarray]:
        lat, lon, z = truth["lat"][idx], truth["lon"][idx], truth["z"][idx]
        sin2 = np.sin(lat) ** 2
        r_n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * sin2)
        r_m = r_n * (1.0 - WGS84_E2) / (1.0 - WGS84_E2 * sin2)
        vn, ve = terms["v_north"], terms["v_east"]
        return {
            "lat_gps": lat + terms["north"] / (r_m + z),
            "lon_gps": lon + terms["east"] / ((r_n + z) * np.cos(lat)),
            "z_gps": z - terms["down"],
            "Vg_gps": np.hypot(vn, ve),
            "chi_gps": np.arctan2(ve, vn),
        }
