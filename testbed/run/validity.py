"""Data-validity monitoring of a simulated flight's sensor channels, scored as detections.

Every sensor channel that feeds the FDI unit (a bank input bound to a channel of the binding's
``sensors``) is checked on its own samples by the replay's monitor
(:func:`testbed.signals.validity.check_channel`; one implementation for recorded and simulated
logs). The flight log holds each sensor at the log rate (zero-order hold), so the channel's
own samples are taken back from it first (one per sensor period, :func:`sensor_stream`);
missing (NaN) samples are left out, so a dropout is a gap of the resampler:

* ``dropout``: no finite sample for longer than ``validity.gap`` sensor periods;
* ``frozen``: the same value for ``frozen`` seconds (the channel's, else the binding's
  default; at least ``frozen_samples`` sensor periods) while the sensor keeps sampling;
* ``out_of_range``: a value outside the channel's ``range``;
* ``rate_jump``: a step between consecutive sensor samples faster than ``max_rate``.

The limits are the binding's ``validity`` section (:class:`testbed.config.binding.Validity`).
Each check raises its own alarm, ``validity:<check>`` on the channel, at the rising edges of
the grid samples it marks. An alarm is scored like a residual alarm (a false alarm before the
onset, a detection from it on) and isolates to its sensor, hypothesis ``sensor:<channel>``
(:func:`validity_isolation`). The marked samples are NaN in the log the bank evaluates
(:func:`cleaned`), so a residual that reads an invalid channel is left out there instead of
raising structural alarms on other hypotheses.

References
----------
R. Isermann, *Fault-Diagnosis Systems*, Springer, 2006, sec. 6 (limit and trend checking of
single signals).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from testbed.signals.readers import Stream
from testbed.signals.validity import ChannelValidity, check_channel, gap_mask

from .detection import rising_edges

if TYPE_CHECKING:  # pragma: no cover
    from testbed.truth import FlightLog

    from .bank import FdiSetup
    from .isolation import Hypothesis, Isolation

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


def monitored_channels(fdi: FdiSetup) -> tuple[str, ...]:
    """The sensor channels feeding the FDI unit: bound to a bank input and declared a sensor."""
    mapping = fdi.binding.mapping
    bound = {mapping[v] for v in fdi.bank.inputs if v in mapping}
    return tuple(c for c in fdi.declared.sensors if c in bound)


def sensor_stream(log: FlightLog, channel: str) -> tuple[Stream, float]:
    """(the channel's own finite samples, the sensor's sampling period [s]).

    The log shows sensor sample ``k`` from the first log time ``t`` with
    ``floor(t * rate) = k`` on (:meth:`testbed.truth.sensors.Sensor.measure`).
    """
    from testbed.truth.sensors import channel_owner

    owner = channel_owner(channel)
    rate = next(s.rate for s in log.config.sensors if s.name == owner)
    t = np.asarray(log.time, dtype=float)
    x = np.asarray(log.sensors[channel], dtype=float)
    k = np.floor(t * rate + 1e-9).astype(np.int64)
    first = np.flatnonzero(np.diff(k, prepend=k[0] - 1) != 0)
    first = first[np.isfinite(x[first])]
    return Stream(channel, t[first], x[first]), 1.0 / rate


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


def monitor(fdi: FdiSetup, log: FlightLog, *, onset: float | None) -> FlightValidity:
    """Run every check on every monitored channel of ``log`` (module docstring)."""
    from testbed.truth.sensors import SENSOR_TYPES, channel_owner

    v = fdi.declared.validity
    grid = np.asarray(log.time, dtype=float)
    channels: dict[str, ChannelValidity] = {}
    alarms: list[ValidityAlarm] = []
    for channel in monitored_channels(fdi):
        stream, period = sensor_stream(log, channel)
        lim = v.channels.get(channel)
        owner = channel_owner(channel)
        wrapped = owner is not None and channel in SENSOR_TYPES[owner].wrapped
        frozen = lim.frozen if lim is not None and lim.frozen is not None else v.frozen
        val = check_channel(
            channel,
            channel,
            stream,
            grid,
            gap_mask(stream.time, grid, v.gap * period),
            value_range=lim.range if lim is not None else None,
            max_rate=lim.max_rate if lim is not None else None,
            frozen=max(frozen, v.frozen_samples * period),
            angle=wrapped or (lim is not None and lim.angle),
            start=float(grid[0]) if len(grid) else None,  # a simulated sensor samples from the start
        )
        channels[channel] = val
        alarms += [_alarms(c, channel, grid, val.checks[c], onset) for c in CHECKS if c in val.checks]
    alarms = [a for a in alarms if a.first_alarm is not None]
    alarms.sort(key=lambda a: (a.first_alarm, CHECKS.index(a.check), a.channel))
    return FlightValidity(channels, tuple(alarms))


def cleaned(log: FlightLog, validity: FlightValidity) -> FlightLog:
    """``log`` with the samples the monitor marked set to NaN (``log`` itself when none are)."""
    from testbed.truth.log import Signals

    bad = {c: v.invalid for c, v in validity.channels.items() if v.invalid.any()}
    if not bad:
        return log
    data = {name: np.where(bad[name], np.nan, x) if name in bad else x for name, x in log.sensors.items()}
    return replace(log, sensors=Signals("sensors", data))


def validity_isolation(alarms: Sequence[ValidityAlarm], hyps: Sequence[Hypothesis]) -> Isolation | None:
    """The isolation a validity alarm gives: the sensors whose channels alarmed (in order of
    first alarm, rule ``validity``); None without an alarm on a channel with a hypothesis."""
    from .isolation import Isolation, _eq_key

    by_name = {h.name: h for h in hyps}
    history: list[tuple[float, tuple[str, ...]]] = []
    current: tuple[str, ...] = ()
    for a in sorted(alarms, key=lambda a: a.first_alarm if a.first_alarm is not None else np.inf):
        if a.first_alarm is None or a.hypothesis not in by_name or a.hypothesis in current:
            continue
        current = (*current, a.hypothesis)
        history.append((a.first_alarm, current))
    if not current:
        return None
    return Isolation(
        candidates=current,
        equations=tuple(sorted({e for c in current for e in by_name[c].equations}, key=_eq_key)),
        components=tuple(sorted({by_name[c].component for c in current})),
        time=history[-1][0],
        rule="validity",
        history=tuple(history),
    )


__all__ = ["CHECKS", "FlightValidity", "ValidityAlarm", "cleaned", "monitor", "validity_isolation"]
