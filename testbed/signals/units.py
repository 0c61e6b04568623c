"""Units: the one table of the testbed, for logged columns and the truth model's JSBSim units.

A log map (binding ``logs``) states the unit of each column; the model declares the unit of
each variable; JSBSim reports imperial units (``ft``, ``slug``, ``lbf``, ``psf``, Rankine),
which the truth model converts with the constants below, read off the same table. :func:`conversion` gives ``(factor, offset)`` with ``model = factor * log +
offset`` when both name the same quantity (``deg`` to ``rad``, ``cm/s`` to ``m/s``, ``degC``
to ``K``), and None when they do not (``ft`` to ``m/s``): a log map that pairs them is refused
when the binding is loaded. Unit strings are compared after removing spaces; ``-``, ``1`` and
the empty string mean dimensionless.

References
----------
BIPM, *The International System of Units (SI)*, 9th ed., 2019 (the non-SI units accepted for
use with the SI: degree, litre, knot, ...); NIST SP 811 (conversion factors).
"""

from __future__ import annotations

import math

#: unit -> (quantity, factor to its SI unit, offset): SI = factor * value + offset.
UNITS: dict[str, tuple[str, float, float]] = {
    "": ("dimensionless", 1.0, 0.0),
    "%": ("dimensionless", 0.01, 0.0),
    "m": ("length", 1.0, 0.0),
    "cm": ("length", 0.01, 0.0),
    "mm": ("length", 0.001, 0.0),
    "km": ("length", 1000.0, 0.0),
    "ft": ("length", 0.3048, 0.0),
    "s": ("time", 1.0, 0.0),
    "ms": ("time", 1e-3, 0.0),
    "us": ("time", 1e-6, 0.0),
    "ns": ("time", 1e-9, 0.0),
    "m/s": ("speed", 1.0, 0.0),
    "cm/s": ("speed", 0.01, 0.0),
    "mm/s": ("speed", 0.001, 0.0),
    "km/h": ("speed", 1.0 / 3.6, 0.0),
    "kn": ("speed", 1852.0 / 3600.0, 0.0),
    "ft/s": ("speed", 0.3048, 0.0),
    "m/s^2": ("acceleration", 1.0, 0.0),
    "cm/s^2": ("acceleration", 0.01, 0.0),
    "m^2/s^2": ("specific energy", 1.0, 0.0),
    "m^2/s^3": ("specific power", 1.0, 0.0),
    "rad": ("angle", 1.0, 0.0),
    "deg": ("angle", math.pi / 180.0, 0.0),
    "cdeg": ("angle", math.pi / 18000.0, 0.0),
    "mrad": ("angle", 1e-3, 0.0),
    "rad/s": ("angular rate", 1.0, 0.0),
    "deg/s": ("angular rate", math.pi / 180.0, 0.0),
    "cdeg/s": ("angular rate", math.pi / 18000.0, 0.0),
    "rev/s": ("angular rate", 2.0 * math.pi, 0.0),
    "rpm": ("angular rate", 2.0 * math.pi / 60.0, 0.0),
    "rad/s^2": ("angular acceleration", 1.0, 0.0),
    "deg/s^2": ("angular acceleration", math.pi / 180.0, 0.0),
    "Pa": ("pressure", 1.0, 0.0),
    "hPa": ("pressure", 100.0, 0.0),
    "mbar": ("pressure", 100.0, 0.0),
    "kPa": ("pressure", 1000.0, 0.0),
    "K": ("temperature", 1.0, 0.0),
    "degC": ("temperature", 1.0, 273.15),
    "V": ("voltage", 1.0, 0.0),
    "mV": ("voltage", 1e-3, 0.0),
    "A": ("current", 1.0, 0.0),
    "mA": ("current", 1e-3, 0.0),
    "cA": ("current", 1e-2, 0.0),
    "W": ("power", 1.0, 0.0),
    "N": ("force", 1.0, 0.0),
    "kg/m^3": ("mass density", 1.0, 0.0),
    # JSBSim's imperial units (NIST SP 811, appendix B)
    "kg": ("mass", 1.0, 0.0),
    "slug": ("mass", 14.593902937206364, 0.0),
    "lbf": ("force", 4.4482216152605, 0.0),
    "psf": ("pressure", 4.4482216152605 / 0.3048**2, 0.0),
    "slug/ft^3": ("mass density", 14.593902937206364 / 0.3048**3, 0.0),
    "R": ("temperature", 5.0 / 9.0, 0.0),
    "ft*lbf/s": ("power", 4.4482216152605 * 0.3048, 0.0),
}
_ALIASES = {"-": "", "1": "", "knots": "kn", "kt": "kn", "degrees": "deg", "radians": "rad", "°": "deg"}


def normalise(unit: str) -> str:
    """The canonical spelling of a unit string (spaces removed, aliases resolved)."""
    u = unit.replace(" ", "")
    return _ALIASES.get(u, u)


def conversion(log_unit: str, model_unit: str) -> tuple[float, float] | None:
    """``(factor, offset)`` with ``model = factor * log + offset``, or None when the two do not
    name the same quantity (or a unit is unknown and the strings differ).

    Examples
    --------
    >>> conversion("cm/s", "m/s")
    (0.01, 0.0)
    >>> conversion("deg", "rad") == (math.pi / 180.0, 0.0)
    True
    >>> conversion("ft", "m/s") is None
    True
    """
    a, b = normalise(log_unit), normalise(model_unit)
    if a == b:
        return (1.0, 0.0)
    if a not in UNITS or b not in UNITS:
        return None
    qa, fa, oa = UNITS[a]
    qb, fb, ob = UNITS[b]
    if qa != qb:
        return None
    return (fa / fb, (oa - ob) / fb)


def rate_of(unit: str) -> str | None:
    """The unit whose time derivative is ``unit`` (``m/s`` -> ``m``, ``m/s^2`` -> ``m/s``), or
    None when ``unit`` is no rate.

    Examples
    --------
    >>> rate_of("rad/s"), rate_of("m/s^2"), rate_of("m")
    ('rad', 'm/s', None)
    """
    u = normalise(unit)
    if u.endswith("/s^2"):
        return u[:-4] + "/s"
    if u.endswith("/s^3"):
        return u[:-4] + "/s^2"
    if u.endswith("/s"):
        return u[:-2] or ""
    return None


def known(unit: str) -> bool:
    """Is ``unit`` in the table?"""
    return normalise(unit) in UNITS


def si_factor(unit: str) -> float:
    """The factor from ``unit`` to its SI unit (a table entry without an offset).

    Examples
    --------
    >>> si_factor("ft")
    0.3048
    """
    quantity, factor, offset = UNITS[normalise(unit)]
    if offset:
        raise ValueError(f"'{unit}' is an affine unit ({quantity}): use conversion()")
    return factor


# JSBSim's units in SI, for the truth model (from the table above)
FT = si_factor("ft")  #: m per ft
KG_PER_SLUG = si_factor("slug")
N_PER_LBF = si_factor("lbf")
PA_PER_PSF = si_factor("psf")
KGM3_PER_SLUGFT3 = si_factor("slug/ft^3")
W_PER_FTLBFPS = si_factor("ft*lbf/s")  #: W per ft lbf/s
K_PER_RANKINE = si_factor("R")
KTS = si_factor("kn")  #: m/s per knot
