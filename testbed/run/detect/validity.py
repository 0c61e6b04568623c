"""Data-validity alarms, scored as detections.

The producer of a flight ran the data-validity checks on each sensor channel
(:func:`testbed.run.flights.monitor` for a simulated flight, the log loader for a recorded
one) and left NaN where they mark. Here each check raises its own alarm, ``validity:<check>``
on the channel, at the rising edges of the grid samples it marks. An alarm is scored like a
residual alarm (a false alarm before the onset, a detection from it on) and isolates to its
sensor, hypothesis ``sensor:<channel>`` (:func:`testbed.run.isolate.isolation.validity_isolation`).

References
----------
R. Isermann, *Fault-Diagnosis Systems*, Springer, 2006, sec. 6 (limit and trend checking of
single signals).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from testbed.signals.validity import ChannelValidity

from .bands import rising_edges

if TYPE_CHECKING:  # pragma: no cover
    from testbed.signals.flight import Flight

#: The checks, in the order they are reported.
CHECKS = ("dropout", "frozen", "out_of_range", "rate_jump")


@dataclass(frozen=True)
class ValidityAlarm:
    """The alarms of one check on one channel over a run (scored like a residual's)."""

    check: str
    channel: str
    alarm_times: tuple[float, ...]  #: rising edges of the check's marks [s]
    first_alarm: float | None
    first_alarm_after_onset: float | None
    false_alarms: int  #: alarms before the onset (all of them when fault-free)

    @property
    def kind(self) -> str:
        return f"validity:{self.check}"

    @property
    def hypothesis(self) -> str:
        return f"sensor:{self.channel}"

    def to_json(self) -> dict[str, object]:
        return {
            "kind": self.kind,
            "check": self.check,
            "sensor": self.channel,
            "hypothesis": self.hypothesis,
            "first_alarm_s": self.first_alarm,
            "first_alarm_after_onset_s": self.first_alarm_after_onset,
            "alarms_s": list(self.alarm_times[:50]),
            "false_alarms": self.false_alarms,
        }


@dataclass(frozen=True)
class FlightValidity:
    """What the monitor found on a flight: per channel, and its alarms."""

    channels: dict[str, ChannelValidity]  #: monitored channel -> its marks
    alarms: tuple[ValidityAlarm, ...]  #: every check that fired, by first alarm

    @property
    def flagged(self) -> tuple[str, ...]:
        """Channels with at least one alarm, in order of first alarm."""
        return tuple(dict.fromkeys(a.channel for a in self.alarms))


def _alarms(
    check: str, channel: str, time: np.ndarray, mark: np.ndarray, onset: float | None
) -> ValidityAlarm:
    times = tuple(round(float(t), 6) for t in time[rising_edges(mark)])
    after = [t for t in times if onset is not None and t >= onset - 1e-9]
    return ValidityAlarm(
        check=check,
        channel=channel,
        alarm_times=times,
        first_alarm=times[0] if times else None,
        first_alarm_after_onset=after[0] if after else None,
        false_alarms=sum(1 for t in times if onset is None or t < onset - 1e-9),
    )


def validity_alarms(flight: Flight, *, onset: float | None) -> FlightValidity:
    """The alarms of the marks the flight's validity monitor left on each channel (every
    check that fired, in order of first alarm)."""
    grid = np.asarray(flight.time, dtype=float)
    alarms: list[ValidityAlarm] = []
    for channel, val in flight.validity.items():
        alarms += [_alarms(c, channel, grid, val.checks[c], onset) for c in CHECKS if c in val.checks]
    alarms = [a for a in alarms if a.first_alarm is not None]
    alarms.sort(key=lambda a: (a.first_alarm, CHECKS.index(a.check), a.channel))
    return FlightValidity(dict(flight.validity), tuple(alarms))


__all__ = ["CHECKS", "FlightValidity", "ValidityAlarm", "validity_alarms"]
