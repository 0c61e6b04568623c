"""A flight as an FDI unit sees it: one time base and known signals by name.

Whoever produced it (the truth model's flight log through a binding, or recorded log files
through a log map), a flight is the same thing to the scoring path:

* ``time`` [s] and ``signals``: each known variable of the model on that grid, in the model's
  unit, NaN where the value is unknown (a gap) or cannot be trusted (the validity monitor);
* ``validity``: what the data-validity monitor found on each sensor channel
  (:class:`~testbed.signals.validity.ChannelValidity`), and ``feeds``: the variables each
  channel feeds;
* ``missing``: the known variables no source provides (the residuals that read them are left
  out of the flight's bank), and ``unusable``: variables its producer judged unusable for the
  whole flight, with the reason (a recorded sensor that failed);
* ``onset``: the fault onset of the ground truth [s], when one is known.

Producers subclass it to keep what only they know (the truth model's log; the files, holds
and gaps of a recorded flight); the scoring path reads only what is declared here.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from .validity import ChannelValidity


@dataclass(kw_only=True)
class Flight:
    """A time base and known signals by name (module docstring)."""

    name: str
    time: np.ndarray
    signals: dict[str, np.ndarray]  #: known variable -> values (NaN: a gap or an invalid sample)
    onset: float | None = None  #: the fault onset of the ground truth [s] (None: none known)
    validity: dict[str, ChannelValidity] = field(default_factory=dict)  #: channel -> its marks
    feeds: dict[str, tuple[str, ...]] = field(default_factory=dict)  #: channel -> its variables
    missing: tuple[str, ...] = ()  #: known variables no source provides
    unusable: dict[str, str] = field(default_factory=dict)  #: variable -> why it is not used at all
    sources: dict[str, tuple[str, str]] = field(default_factory=dict)  #: variable -> (source, column)
    notes: tuple[str, ...] = ()
    seed: int | None = None  #: the seed that flew it (a simulated flight)

    @property
    def failure(self) -> str | None:
        """Why the flight cannot be scored (a simulation that diverged); None when it can."""
        return None

    @property
    def logged(self) -> tuple[str, ...]:
        """The known variables the flight provides."""
        return tuple(self.signals)

    @property
    def failed(self) -> tuple[str, ...]:
        """Channels the validity monitor reports as failed."""
        return tuple(c for c, v in self.validity.items() if v.failed)

    @property
    def duration(self) -> float:
        return float(self.time[-1] - self.time[0]) if len(self.time) > 1 else 0.0

    def inputs(self, names: Iterable[str]) -> dict[str, np.ndarray]:
        """The signals ``names`` (NaN throughout for a variable the flight does not provide)."""
        nan = np.full(len(self.time), np.nan)
        return {v: self.signals.get(v, nan) for v in names}

    def table(self, units: Mapping[str, str]) -> tuple[dict[str, np.ndarray], dict[str, tuple[str, str]]]:
        """The flight's own columns for a time-series table and their (unit, description)."""
        cols = {v: np.asarray(x) for v, x in self.signals.items()}
        return cols, {v: (units.get(v) or "?", f"known variable {v}") for v in self.signals}

    def unusable_reason(self, variables: Iterable[str]) -> str:
        """Why these variables are unusable, in one phrase."""
        return "; ".join(dict.fromkeys(self.unusable[v] for v in variables if v in self.unusable))

    def segment(self, until: float | None) -> Flight:
        """The flight up to ``until`` [s] (excluded), without its onset; the whole flight for None."""
        if until is None:
            return self
        k = int(np.searchsorted(self.time, until, side="left"))
        n = len(self.time)
        changes: dict[str, Any] = {"onset": None}
        for f in fields(self):
            changes.setdefault(f.name, _cut(getattr(self, f.name), k, n))
        changes["onset"] = None
        return replace(self, **changes)


def _cut(value: Any, k: int, n: int) -> Any:
    """``value`` up to sample ``k`` where it is a per-sample series of ``n`` samples (arrays,
    mappings of them, dataclasses of them), unchanged otherwise."""
    if isinstance(value, np.ndarray):
        return value[:k] if value.ndim >= 1 and len(value) == n else value
    if isinstance(value, Mapping):
        return {key: _cut(v, k, n) for key, v in value.items()}
    if hasattr(value, "__dataclass_fields__") and not isinstance(value, type):
        return replace(value, **{f.name: _cut(getattr(value, f.name), k, n) for f in fields(value) if f.init})
    return value


__all__ = ["Flight"]
