"""Dispersed quantities of a campaign: a fixed value, a list to pick from, or a range.

In a file a :data:`Dispersion` is written as a value (``0.1``, ``light``), a list to pick
from (``[0.1, 0.2]``), or a range (``{uniform: [0.0, 3.0]}``); :data:`DispersionField` is
the annotation that accepts those forms.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Annotated, Any

from typing_extensions import TypedDict

from testbed.errors import CampaignError
from testbed.fields import CONFIG

from .loader import shorthand


@dataclass(frozen=True)
class Fixed:
    """Always the same value."""

    __pydantic_config__ = CONFIG
    value: float | str

    def pick(self, u: float) -> float | str:
        return self.value

    def values(self) -> tuple[float | str, ...]:
        """The values that bound the dispersion (checked at parse time)."""
        return (self.value,)


@dataclass(frozen=True)
class Choice:
    """One of ``options``, each equally likely."""

    __pydantic_config__ = CONFIG
    options: tuple[float | str, ...]

    def __post_init__(self) -> None:
        if not self.options:
            raise CampaignError("an empty list: give at least one value")

    def pick(self, u: float) -> float | str:
        return self.options[min(int(u * len(self.options)), len(self.options) - 1)]

    def values(self) -> tuple[float | str, ...]:
        return self.options


@dataclass(frozen=True)
class Uniform:
    """Uniform on ``[low, high]``."""

    __pydantic_config__ = CONFIG
    low: float
    high: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.low) and math.isfinite(self.high)):
            raise CampaignError(f"a uniform range needs finite bounds, got [{self.low}, {self.high}]")
        if self.low > self.high:
            raise CampaignError(f"low ({self.low:g}) must be <= high ({self.high:g})")

    def pick(self, u: float) -> float:
        return self.low + u * (self.high - self.low)

    def values(self) -> tuple[float, ...]:
        return (self.low, self.high)


Dispersion = Fixed | Choice | Uniform


def _dispersion(value: Any) -> Any:
    """A file's dispersion (value, list or ``{uniform: [low, high]}``) as a dataclass."""
    if isinstance(value, (Fixed, Choice, Uniform)):
        return value
    if isinstance(value, (list, tuple)):
        if not all(isinstance(v, (int, float, str)) and not isinstance(v, bool) for v in value):
            raise CampaignError(f"expected a list of numbers or names, got {value!r}")
        return Choice(tuple(float(v) if isinstance(v, int) else v for v in value))
    if isinstance(value, dict):
        if set(value) != {"uniform"}:
            raise CampaignError(f"expected {{uniform: [low, high]}}, got {value!r}")
        r = value["uniform"]
        if (
            not isinstance(r, (list, tuple))
            or len(r) != 2
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in r)
        ):
            raise CampaignError(f"expected [low, high] numbers, got {r!r}")
        return Uniform(float(r[0]), float(r[1]))
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise CampaignError(f"expected a value, a list or {{uniform: [low, high]}}, got {value!r}")
    return Fixed(float(value) if isinstance(value, int) else value)


#: ``{uniform: [low, high]}`` in a file.
class UniformForm(TypedDict):
    uniform: tuple[float, float]


#: A dispersion field: a value, a list to pick from, or ``{uniform: [low, high]}``.
DispersionField = Annotated[Dispersion, shorthand(_dispersion, float | str | list[float | str] | UniformForm)]


def number(d: Dispersion, u: float) -> float:
    """A numeric dispersion's value for the uniform ``u``."""
    x = d.pick(u)
    assert isinstance(x, (int, float))
    return float(x)


def dispersion_bins(d: Dispersion, edges: Sequence[float] | None = None) -> tuple[tuple[float, float], ...]:
    """Bins of a numeric dispersion: between ``edges`` when given; else one bin ``(v, v)`` per
    listed value, four equal bins of a range, one bin of a fixed value.

    Examples
    --------
    >>> dispersion_bins(Uniform(0.0, 4.0))
    ((0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 4.0))
    >>> dispersion_bins(Choice((0.2, 0.1)))
    ((0.1, 0.1), (0.2, 0.2))
    """
    if edges is not None:
        e = [float(x) for x in edges]
    elif isinstance(d, Choice):
        vals = sorted({float(v) for v in d.options})
        return tuple((v, v) for v in vals)
    elif isinstance(d, Uniform):
        lo, hi = d.low, d.high
        if hi == lo:
            return ((lo, lo),)
        e = [lo + (hi - lo) * k / 4 for k in range(5)]
    else:
        v = float(d.value)
        return ((v, v),)
    return tuple(itertools.pairwise(e))


def dispersion_from_dict(d: dict[str, Any]) -> Dispersion:
    """Inverse of ``asdict`` on a :data:`Dispersion` (as stored in ``campaign.json``)."""
    if "options" in d:
        return Choice(tuple(d["options"]))
    if "low" in d:
        return Uniform(float(d["low"]), float(d["high"]))
    return Fixed(d["value"])
