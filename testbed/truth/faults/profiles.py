"""Time profiles of a fault: its level in [0, 1] over time.

* ``step``          0 before ``start``, 1 from ``start`` on;
* ``ramp``          rises linearly from 0 at ``start`` to 1 at ``start + duration``;
* ``intermittent``  1 during the first ``duty`` fraction of every ``period`` from ``start``,
  0 otherwise.

Every profile drops back to 0 at ``end`` when an end time is given. The fault's current
magnitude is ``magnitude * level``; it is *active* wherever the level is non-zero.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Literal, get_args

import numpy as np

from fdi.errors import did_you_mean
from testbed.fields import CONFIG, Spec, check_fields, fail

ProfileShape = Literal["step", "ramp", "intermittent"]
PROFILE_SHAPES: tuple[str, ...] = get_args(ProfileShape)


@dataclass(frozen=True)
class Profile:
    """Shape of a fault over time (see the module docstring).

    Parameters
    ----------
    shape
        ``"step"``, ``"ramp"`` or ``"intermittent"``.
    duration
        Ramp rise time [s] (``ramp`` only).
    period, duty
        Cycle length [s] and on-fraction in (0, 1] (``intermittent`` only).
    """

    __pydantic_config__ = CONFIG
    shape: ProfileShape = "step"
    duration: Annotated[float | None, Spec(gt=0, unit="s", doc="ramp rise time")] = None
    period: Annotated[float | None, Spec(gt=0, unit="s", doc="intermittent cycle length")] = None
    duty: Annotated[float | None, Spec(gt=0, le=1, doc="intermittent on-fraction")] = None

    def __post_init__(self) -> None:
        if self.shape not in PROFILE_SHAPES:
            raise fail(
                self,
                "shape",
                f"unknown profile '{self.shape}'{did_you_mean(str(self.shape), PROFILE_SHAPES)}; "
                f"allowed: {', '.join(PROFILE_SHAPES)}",
            )
        check_fields(self)
        if self.shape == "ramp":
            if self.duration is None:
                raise fail(
                    self, (), "a ramp profile needs a duration > 0: write {shape: ramp, duration: ...}"
                )
        elif self.duration is not None:
            raise fail(self, "duration", f"only used by ramp profiles, not '{self.shape}'")
        if self.shape == "intermittent":
            if self.period is None:
                raise fail(self, (), "an intermittent profile needs a period > 0")
            if self.duty is None:
                raise fail(self, (), "an intermittent profile needs a duty in (0, 1]")
        elif self.period is not None or self.duty is not None:
            raise fail(
                self,
                "period" if self.period is not None else "duty",
                f"only used by intermittent profiles, not '{self.shape}'",
            )

    def active(self, t: np.ndarray, start: float, end: float | None = None) -> np.ndarray:
        """Boolean mask: the fault is present (for a ramp, from ``start`` on, level 0 included)."""
        t = np.asarray(t, dtype=float)
        since = t - start
        on = since >= 0
        if end is not None:
            on &= t < end
        if self.shape == "intermittent":
            assert self.period is not None and self.duty is not None
            phase = np.mod(np.maximum(since, 0.0), self.period)
            on &= phase < self.duty * self.period
        return on

    def level(self, t: np.ndarray, start: float, end: float | None = None) -> np.ndarray:
        """Level in [0, 1] at times ``t`` for a fault starting at ``start``."""
        t = np.asarray(t, dtype=float)
        on = self.active(t, start, end)
        if self.shape == "ramp":
            assert self.duration is not None
            return np.where(on, np.clip((t - start) / self.duration, 0.0, 1.0), 0.0)
        return on.astype(float)
