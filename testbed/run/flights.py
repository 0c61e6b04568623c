"""Simulated flights as the FDI unit sees them: the truth model flown, its log bound and checked.

    scenario --fly (TruthModel, one seed)--> FlightLog
             --simulated (the unit's binding)--> SimulatedFlight: time + known signals by name

:func:`simulated` reads the unit's known signals from the log's channels (the binding) and
runs the data-validity monitor on every sensor channel that feeds the unit (a bank input bound
to a channel of the binding's ``sensors``), with the checks of the signals layer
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
The samples a check marks are NaN in the flight's signals; how the marks are scored is
:mod:`testbed.run.detect.validity`.

References
----------
R. Isermann, *Fault-Diagnosis Systems*, Springer, 2006, sec. 6 (limit and trend checking of
single signals).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from testbed.config import Scenario
from testbed.errors import ScenarioError
from testbed.signals.flight import Flight
from testbed.signals.streams import Stream
from testbed.signals.validity import ChannelValidity, check_channel, gap_mask
from testbed.truth import FlightLog, TruthModel

from .unit import FdiUnit


def fly(scenario: Scenario, seed: int) -> FlightLog:
    """Fly the scenario's truth configuration with one seed."""
    with TruthModel(scenario.truth) as model:
        model.reset(seed=seed)
        return model.run()


@dataclass(kw_only=True)
class SimulatedFlight(Flight):
    """A truth-model flight bound to an FDI unit: the flight plus the log it came from."""

    log: FlightLog

    @property
    def diverged(self) -> bool:
        return self.log.diverged

    @property
    def failure(self) -> str | None:
        return f"flight {self.log.divergence}" if self.log.diverged else None

    def table(self, units: Mapping[str, str]) -> tuple[dict[str, np.ndarray], dict[str, tuple[str, str]]]:
        """The log's sensors, inputs and fault ground truth, with their units (the log's own)."""
        cols: dict[str, np.ndarray] = {}
        for group in (self.log.sensors, self.log.inputs):
            for name, arr in group.items():
                cols[name] = np.asarray(arr)
        cols.update(self.log.fault_columns())
        return cols, dict(self.log.fields())


def monitored_channels(unit: FdiUnit) -> tuple[str, ...]:
    """The sensor channels feeding the unit: bound to a bank input and declared a sensor."""
    assert unit.binding is not None
    mapping = unit.binding.mapping
    bound = {mapping[v] for v in unit.bank.inputs if v in mapping}
    return tuple(c for c in unit.declared.sensors if c in bound)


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


def monitor(unit: FdiUnit, log: FlightLog) -> dict[str, ChannelValidity]:
    """Every check on every monitored channel of ``log`` (module docstring): channel -> marks."""
    from testbed.truth.sensors import SENSOR_TYPES, channel_owner

    v = unit.declared.validity
    grid = np.asarray(log.time, dtype=float)
    out: dict[str, ChannelValidity] = {}
    for channel in monitored_channels(unit):
        stream, period = sensor_stream(log, channel)
        lim = v.channels.get(channel)
        owner = channel_owner(channel)
        wrapped = owner is not None and channel in SENSOR_TYPES[owner].wrapped
        frozen = lim.frozen if lim is not None and lim.frozen is not None else v.frozen
        out[channel] = check_channel(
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
    return out


def simulated(
    log: FlightLog, unit: FdiUnit, *, name: str = "", onset: float | None = None
) -> SimulatedFlight:
    """The flight ``log`` as ``unit`` sees it: its known signals from the bound channels, NaN
    where the validity monitor marked a channel that feeds them (module docstring).

    Raises
    ------
    ScenarioError
        When the unit has no truth-log binding (a unit of recorded logs only).
    """
    if unit.binding is None:
        raise ScenarioError(
            f"model '{unit.model.name}' is bound to recorded logs only: it reads no truth flight"
        )
    mapping = unit.binding.mapping
    signals = unit.binding.signals_from(log)
    validity = monitor(unit, log) if len(log.time) else {}
    feeds = {c: tuple(v for v in unit.bank.inputs if mapping.get(v) == c) for c in validity}
    for channel, val in validity.items():
        if val.invalid.any():
            for var in feeds[channel]:
                signals[var] = np.where(val.invalid, np.nan, signals[var])
    return SimulatedFlight(
        name=name,
        time=np.asarray(log.time, dtype=float),
        signals=signals,
        onset=onset,
        validity=validity,
        feeds=feeds,
        sources={v: ("truth", c) for v, c in mapping.items()},
        log=log,
    )


def from_channels(name: str, time: np.ndarray, columns: Mapping[str, np.ndarray], unit: FdiUnit) -> Flight:
    """A flight from a table of truth-log channels (``testbed fly`` output, a CSV with the
    binding's channel names): the unit's bank inputs read through its binding, no validity
    monitor (the table holds the log rate, not the sensors' own samples)."""
    if unit.binding is None:
        raise ScenarioError(f"model '{unit.model.name}' is bound to recorded logs only: use its log map")
    mapping = unit.binding.mapping
    signals = {v: np.asarray(columns[mapping[v]], dtype=float) for v in unit.bank.inputs}
    return Flight(
        name=name,
        time=np.asarray(time, dtype=float),
        signals=signals,
        sources={v: (name, mapping[v]) for v in unit.bank.inputs},
    )


def fly_flight(scenario: Scenario, unit: FdiUnit, seed: int) -> SimulatedFlight:
    """Fly ``scenario`` with ``seed`` and bind the log to ``unit`` (:func:`simulated`)."""
    log = fly(scenario, seed)
    flight = simulated(log, unit, name=scenario.name, onset=scenario.onset)
    flight.seed = int(seed)
    return flight


__all__ = ["SimulatedFlight", "fly", "fly_flight", "from_channels", "monitor", "simulated"]
