"""One recorded flight, ready for the bank: its log files read, mapped, resampled and checked.

    files --(log format of each: binding ``logs``)--> RawLog streams (per column)
          --(log map: unit, scale, derivative)--> per known variable, in the model's unit
          --(resample onto the first file's grid, no look-ahead)--> values, holds, gaps
          --(validity monitor)--> NaN where a channel cannot be trusted

Several files of one flight (the ALFA ``topics20hz`` and ``vfr_hud`` exports) are aligned on
their absolute time stamps; time is counted from the first row of the first file. A variable
two files provide is read from the first. A known variable no file provides is *not logged*:
the residuals that need it are left out of this flight's bank, and the structural analysis of
what the flight can show uses exactly the variables it logs.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fdi.errors import did_you_mean
from testbed.config.binding import LogFormat, LogMap, LogSignal, LogTime, ModelBinding
from testbed.errors import ScenarioError
from testbed.signals.flight import Flight
from testbed.signals.readers import header, read_log
from testbed.signals.resample import Resampled, resample, uniform_grid
from testbed.signals.streams import RawLog, Stream
from testbed.signals.units import conversion, rate_of
from testbed.signals.validity import ChannelValidity, check_channel

SUFFIX_READERS = {".csv": ("csv", "alfa"), ".parquet": ("parquet",), ".pq": ("parquet",), ".ulg": ("ulog",)}


@dataclass(kw_only=True)
class LoggedFlight(Flight):
    """A recorded flight on one grid (module docstring): the signals layer's
    :class:`~testbed.signals.flight.Flight` plus its files, each channel's holds and gaps and
    the label of its ground truth."""

    files: tuple[tuple[Path, str], ...] = ()  #: (file, log format)
    resampled: dict[str, Resampled] = field(default_factory=dict)  #: variable -> channel before validity
    fault_code: float | None = None  #: the ground truth's value at the onset

    def table(self, units: Mapping[str, str]) -> tuple[dict[str, np.ndarray], dict[str, tuple[str, str]]]:
        """The flight's own columns for ``timeseries.parquet`` and their (unit, description)."""
        from testbed.tables import NO_UNIT

        cols: dict[str, np.ndarray] = {v: np.asarray(x) for v, x in self.signals.items()}
        fields = {
            v: (units.get(v) or "?", f"logged {v}, resampled onto the replay grid") for v in self.signals
        }
        for v, ch in self.resampled.items():
            cols[f"hold_{v}"] = np.asarray(ch.hold).astype(bool)
            cols[f"gap_{v}"] = np.asarray(ch.gap).astype(bool)
            fields[f"hold_{v}"] = (NO_UNIT, f"{v} held from an older sample")
            fields[f"gap_{v}"] = (NO_UNIT, f"{v} missing (a gap in the log)")
        if self.onset is not None:
            cols["fault_active"] = self.time >= self.onset
            fields["fault_active"] = (NO_UNIT, "the log's ground truth: on from the fault onset")
        return cols, fields


def default_log_map(binding: ModelBinding) -> LogMap:
    """A log map for a binding without ``logs``: the truth aircraft's channel names as column
    names and time in ``time_s`` [s] (what ``testbed run`` and ``testbed fly`` write)."""
    sig = {v: LogSignal(column=s.channel, unit=s.unit) for v, s in binding.signals.items()}
    return LogMap(
        formats={
            "testbed_csv": LogFormat(time=LogTime("time_s", "s"), signals=sig, reader="csv"),
            "testbed_parquet": LogFormat(time=LogTime("time_s", "s"), signals=sig, reader="parquet"),
        }
    )


def log_map(binding: ModelBinding) -> LogMap:
    return binding.logs if binding.logs is not None else default_log_map(binding)


def match_format(path: Path, logs: LogMap, explicit: str | None = None) -> str:
    """The log format of ``path``: ``explicit``, or the one whose reader fits the file's
    suffix and whose time column (and most signal columns) the file has.

    Raises
    ------
    ScenarioError
        No such file, an unknown format name, no fitting format, or a tie.
    """
    p = Path(path)
    if not p.is_file():
        raise ScenarioError(f"{p}: no such log file")
    if explicit is not None:
        if explicit not in logs.formats:
            raise ScenarioError(
                f"--format: no log format '{explicit}'{did_you_mean(explicit, logs.formats)}; "
                f"the binding declares {', '.join(logs.formats)}"
            )
        return explicit
    readers = SUFFIX_READERS.get(p.suffix.lower())
    if readers is None:
        raise ScenarioError(
            f"{p}: unknown log file type '{p.suffix}' (expected {', '.join(SUFFIX_READERS)}; or name the "
            "log format with --format)"
        )
    if p.stat().st_size == 0:
        raise ScenarioError(f"{p}: the log is empty (0 bytes)")
    scored = []
    for name, fmt in logs.formats.items():
        if fmt.reader not in readers:
            continue
        cols = header(p, fmt.reader)
        if cols is None:
            scored.append((0, name))
            continue
        if not cols:
            raise ScenarioError(f"{p}: the log is empty (no header)")
        if fmt.time.column not in cols:
            continue
        if fmt.reader == "alfa":
            from testbed.signals.alfa import shape

            if shape(cols) is None:
                continue
        scored.append((sum(s.column in cols for s in fmt.signals.values()), name))
    if not scored:
        want = ", ".join(f"{n} (time column '{f.time.column}')" for n, f in logs.formats.items())
        raise ScenarioError(f"{p}: fits none of the binding's log formats: {want}")
    scored.sort(reverse=True)
    if len(scored) > 1 and scored[0][0] == scored[1][0]:
        raise ScenarioError(
            f"{p}: fits log formats {scored[0][1]} and {scored[1][1]} equally; name one with --format"
        )
    return scored[0][1]


def variable_stream(raw: RawLog, var: str, sig: LogSignal, model_unit: str, where: str) -> Stream:
    """The samples of ``var`` in the model's unit (the log map's conversion, scale, derivative)."""
    s = raw.stream(sig.column, what=f"known variable '{var}' ({where})")
    target = rate_of(model_unit) if sig.derivative else model_unit
    conv = conversion(sig.unit, target or "")
    if conv is None:  # the binding check refuses this; a hand-built map may not have been checked
        raise ScenarioError(f"{where}.unit: '{sig.unit}' cannot be converted to '{target}'")
    factor, off = conv
    x = sig.scale * (factor * s.values + off) + sig.offset
    t = s.time
    if sig.derivative:
        if len(t) < 2:
            return Stream(var, t[:0], x[:0], s.topic)
        dx = np.diff(x)
        if sig.angle:
            dx = np.angle(np.exp(1j * dx))
        return Stream(var, t[1:], dx / np.diff(t), s.topic)
    if sig.angle:
        x = np.angle(np.exp(1j * x))
    return Stream(var, t, x, s.topic)


def load_flight(
    paths: list[Path],
    binding: ModelBinding,
    model_units: dict[str, str],
    knowns: tuple[str, ...],
    *,
    formats: list[str | None] | None = None,
    name: str | None = None,
) -> LoggedFlight:
    """Read, map, resample and check the files of one flight (module docstring).

    Raises
    ------
    ScenarioError
        For any file: unreadable, empty, bad time stamps, no fitting format, a column the
        format binds is missing.
    """
    logs = log_map(binding)
    if not paths:
        raise ScenarioError("no log file given")
    formats = formats or [None] * len(paths)
    raws: list[RawLog] = []
    for p, explicit in zip(paths, formats, strict=True):
        fname = match_format(Path(p), logs, explicit)
        fmt = logs.formats[fname]
        raws.append(read_log(Path(p), fname, fmt.reader, fmt.time.column, fmt.time.unit))
    primary = raws[0]
    fmt0 = logs.formats[primary.format]
    if fmt0.rate is not None:
        grid = uniform_grid(0.0, float(primary.grid[-1]), fmt0.rate)
    elif fmt0.reader == "ulog":
        fastest = min(
            (primary.stream(s.column).period for s in fmt0.signals.values() if s.column in primary.streams),
            default=0.01,
        )
        grid = uniform_grid(0.0, float(primary.grid[-1]), 1.0 / fastest)
    else:
        grid = primary.grid
    signals: dict[str, np.ndarray] = {}
    channels: dict[str, Resampled] = {}
    sources: dict[str, tuple[str, str]] = {}
    validity: dict[str, ChannelValidity] = {}
    onset = code = None
    notes = [n for r in raws for n in r.notes]
    for raw in raws:
        fmt = logs.formats[raw.format]
        offset = (raw.start_ns - primary.start_ns) / 1e9
        for var, sig in fmt.signals.items():
            if var in signals or var not in knowns:
                continue
            where = f"logs.formats.{raw.format}.signals.{var}"
            stream = variable_stream(raw, var, sig, model_units.get(var, ""), where)
            ch = resample(stream, grid, gap=fmt.gap, offset=offset)
            frozen = logs.frozen if sig.frozen is None else sig.frozen
            val = check_channel(
                var,
                sig.column,
                stream,
                grid,
                ch.gap,
                offset=offset,
                value_range=sig.range,
                max_rate=sig.max_rate,
                frozen=0.0 if sig.derivative else frozen,
            )
            channels[var] = ch
            validity[var] = val
            signals[var] = np.where(val.invalid, np.nan, ch.values)
            sources[var] = (raw.path.name, sig.column)
        if fmt.fault is not None and onset is None and fmt.fault in raw.streams:
            f = raw.streams[fmt.fault]
            nz = np.flatnonzero(f.values != 0)
            if len(nz):
                onset = float(f.time[nz[0]] + offset)
                code = float(f.values[nz[0]])
    missing = tuple(v for v in knowns if v not in signals)
    # a failed sensor is unusable for the whole flight: the residuals that read it are left out
    # (a monitor that marks it from its first sample on would otherwise leave an integrated
    # state holding its last value); validity is reported per channel (sensor) of the binding
    by_channel = {binding.channel_of(v): val for v, val in validity.items()}
    unusable = {v: "failed: " + ", ".join(sorted(val.reasons)) for v, val in validity.items() if val.failed}
    return LoggedFlight(
        name=name or Path(paths[0]).stem,
        time=np.asarray(grid, dtype=float),
        signals=signals,
        onset=onset,
        validity=by_channel,
        feeds={binding.channel_of(v): (v,) for v in validity},
        missing=missing,
        unusable=unusable,
        sources=sources,
        notes=tuple(notes),
        files=tuple((r.path, r.format) for r in raws),
        resampled=channels,
        fault_code=code,
    )
