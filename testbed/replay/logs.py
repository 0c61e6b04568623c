"""Recorded logs as per-column sample streams: CSV, Parquet, PX4 ULog and the ALFA CSV shapes.

A reader turns one file into a :class:`RawLog`: for every column a :class:`Stream` of the
samples the file really holds (time [s] relative to the file's first time stamp, value),
with the blank cells of asynchronous topics left out, never filled. Which file is read how is
the binding's log format (:class:`testbed.config.binding.LogFormat`): its ``reader`` and its
time column. Every problem is a :class:`~testbed.errors.ScenarioError` naming the file (and
the column or row): an empty file, a missing time column, time stamps that are not strictly
increasing.

* ``csv`` / ``parquet``: one row per time stamp, one column per signal; an empty cell is
  no sample (a long-format export of asynchronous topics);
* ``ulog``: PX4 ULog through ``pyulog`` (the optional extra ``fdi-testbed[ulog]``); a column
  is ``<topic>.<field>`` (``<topic>_<multi id>.<field>`` for a second instance), each topic
  on its own clock (``timestamp``, microseconds);
* ``alfa``: the processed CSV of the ALFA dataset (:mod:`testbed.replay.alfa`).

References
----------
PX4 ULog file format specification, https://docs.px4.io/main/en/dev_log/ulog_file_format.html.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fdi.errors import did_you_mean
from testbed.errors import ScenarioError


@dataclass(frozen=True)
class Stream:
    """The samples of one column: strictly increasing time [s] and values."""

    name: str
    time: np.ndarray
    values: np.ndarray
    topic: str = ""

    @property
    def period(self) -> float:
        """Median sampling period [s] (inf for fewer than two samples)."""
        return float(np.median(np.diff(self.time))) if len(self.time) > 1 else float("inf")


@dataclass(frozen=True)
class RawLog:
    """One log file read into streams.

    ``start_ns`` is the absolute time of the first time stamp (UTC nanoseconds for UTC
    logs; the time column's own origin, in ns, otherwise): several files of one flight are
    aligned on it. ``rows`` counts the file's time stamps; ``grid`` is the file's own time
    base (its rows, relative to ``start_ns``), used when no common rate is asked for.
    """

    path: Path
    format: str
    start_ns: int
    streams: dict[str, Stream]
    rows: int
    grid: np.ndarray
    utc: bool = False
    notes: tuple[str, ...] = field(default_factory=tuple)

    def stream(self, column: str, *, what: str = "") -> Stream:
        """The stream of ``column``.

        Raises
        ------
        ScenarioError
            When the log has no such column (naming ``what`` needs it).
        """
        if column not in self.streams:
            need = f" for {what}" if what else ""
            raise ScenarioError(
                f"{self.path}: no column '{column}'{need}{did_you_mean(column, self.streams)} "
                f"(read as log format '{self.format}')"
            )
        return self.streams[column]


def time_seconds(path: Path, raw: np.ndarray, unit: str, column: str) -> tuple[np.ndarray, int]:
    """(time [s] relative to the first stamp, first stamp in ns) of a time column.

    Raises
    ------
    ScenarioError
        Unparseable or missing stamps, or stamps that are not strictly increasing (with the
        first offending row).
    """
    import pandas as pd

    if len(raw) == 0:
        raise ScenarioError(f"{path}: the log is empty (no rows)")
    if unit == "utc":
        try:
            ns = pd.to_datetime(pd.Series(raw), utc=True).astype("datetime64[ns, UTC]")
            stamps = ns.astype("int64").to_numpy()
        except (ValueError, TypeError) as exc:
            raise ScenarioError(f"{path}: time column '{column}' is not UTC text: {exc}") from None
        if pd.isna(ns).any():
            row = int(np.flatnonzero(pd.isna(ns).to_numpy())[0])
            raise ScenarioError(f"{path}: time column '{column}' is empty at row {row + 1}")
        t = (stamps - stamps[0]).astype(float) / 1e9
        start = int(stamps[0])
    else:
        scale = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}[unit]
        try:
            x = np.asarray(raw, dtype=float)
        except (ValueError, TypeError):
            raise ScenarioError(f"{path}: time column '{column}' is not numeric ({unit})") from None
        if not np.isfinite(x).all():
            row = int(np.flatnonzero(~np.isfinite(x))[0])
            raise ScenarioError(f"{path}: time column '{column}' is empty or not finite at row {row + 1}")
        t = (x - x[0]) * scale
        start = round(float(x[0]) * scale * 1e9)
    bad = np.flatnonzero(np.diff(t) <= 0)
    if len(bad):
        k = int(bad[0]) + 1
        raise ScenarioError(
            f"{path}: time is not strictly increasing at row {k + 1} ({column} goes from "
            f"{raw[k - 1]} to {raw[k]})"
        )
    return t, start


def table_streams(
    path: Path, t: np.ndarray, columns: Mapping[str, np.ndarray], topics: Mapping[str, str] | None = None
) -> dict[str, Stream]:
    """One stream per numeric column: its non-empty cells (an empty cell is no sample)."""
    out = {}
    for name, col in columns.items():
        try:
            x = np.asarray(col, dtype=float)
        except (ValueError, TypeError):
            continue  # text columns (labels, names) are not signals
        keep = np.isfinite(x)
        out[name] = Stream(name, t[keep], x[keep], (topics or {}).get(name, name))
    return out


def _frame_streams(path: Path, df, fmt_name: str, time_column: str, unit: str) -> RawLog:
    if len(df) == 0:
        raise ScenarioError(f"{path}: the log is empty (no rows)")
    if time_column not in df.columns:
        raise ScenarioError(
            f"{path}: no time column '{time_column}'{did_you_mean(time_column, map(str, df.columns))} "
            f"(log format '{fmt_name}')"
        )
    t, start = time_seconds(path, df[time_column].to_numpy(), unit, time_column)
    cols = {str(c): df[c].to_numpy() for c in df.columns if c != time_column}
    return RawLog(path, fmt_name, start, table_streams(path, t, cols), len(t), t, unit == "utc")


def read_csv(path: Path, fmt_name: str, time_column: str, unit: str) -> RawLog:
    """A CSV log (see the module docstring)."""
    import pandas as pd

    try:
        df = pd.read_csv(path, low_memory=False)
    except pd.errors.EmptyDataError:
        raise ScenarioError(f"{path}: the log is empty") from None
    except (pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{path}: not a readable CSV file: {str(exc).splitlines()[0]}") from None
    return _frame_streams(path, df, fmt_name, time_column, unit)


def read_parquet(path: Path, fmt_name: str, time_column: str, unit: str) -> RawLog:
    """A Parquet log; a named index (``testbed run``'s ``timeseries.parquet``: ``t``) counts as a column."""
    import pandas as pd
    import pyarrow

    try:
        df = pd.read_parquet(path)
    except (pyarrow.ArrowException, OSError) as exc:
        raise ScenarioError(f"{path}: not a readable Parquet file: {exc}") from None
    if df.index.name is not None and df.index.name not in df.columns:
        df = df.reset_index()
    return _frame_streams(path, df, fmt_name, time_column, unit)


def read_ulog(path: Path, fmt_name: str, time_column: str, unit: str) -> RawLog:
    """A PX4 ULog: every topic on its own clock (``time_column`` is the field holding it,
    ``timestamp``)."""
    try:
        from pyulog import ULog
    except ImportError:
        raise ScenarioError(
            f"{path}: reading PX4 ULog files needs pyulog: pip install 'fdi-testbed[ulog]'"
        ) from None
    try:
        ulog = ULog(str(path))
    except Exception as exc:  # pyulog raises bare exceptions on malformed files
        raise ScenarioError(f"{path}: not a readable ULog file: {exc}") from None
    if not ulog.data_list:
        raise ScenarioError(f"{path}: the log is empty (no logged topic)")
    scale = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9, "utc": 1e-6}[unit]
    firsts = []
    for d in ulog.data_list:
        if time_column not in d.data:
            raise ScenarioError(f"{path}: topic '{d.name}' has no time field '{time_column}'")
        if len(d.data[time_column]):
            firsts.append(int(d.data[time_column][0]))
    if not firsts:
        raise ScenarioError(f"{path}: the log is empty (no samples)")
    t0 = min(firsts)
    streams: dict[str, Stream] = {}
    for d in ulog.data_list:
        topic = d.name if d.multi_id == 0 else f"{d.name}_{d.multi_id}"
        raw = np.asarray(d.data[time_column], dtype=np.int64)
        if len(raw) == 0:
            continue
        t = (raw - t0).astype(float) * scale
        bad = np.flatnonzero(np.diff(t) <= 0)
        if len(bad):
            raise ScenarioError(
                f"{path}: topic '{topic}': time is not strictly increasing at sample {int(bad[0]) + 2}"
            )
        for fld, values in d.data.items():
            if fld == time_column:
                continue
            name = f"{topic}.{fld}"
            x = np.asarray(values, dtype=float)
            keep = np.isfinite(x)
            streams[name] = Stream(name, t[keep], x[keep], topic)
    grid = np.unique(np.concatenate([s.time for s in streams.values()])) if streams else np.zeros(1)
    return RawLog(path, fmt_name, round(t0 * scale * 1e9), streams, len(grid), grid, False)


def read_log(path: Path, fmt_name: str, reader: str, time_column: str, unit: str) -> RawLog:
    """Read ``path`` with the reader of its log format.

    Raises
    ------
    ScenarioError
        A missing file, or any problem the reader finds.
    """
    p = Path(path)
    if not p.is_file():
        raise ScenarioError(f"{p}: no such log file")
    if p.stat().st_size == 0:
        raise ScenarioError(f"{p}: the log is empty (0 bytes)")
    if reader == "csv":
        return read_csv(p, fmt_name, time_column, unit)
    if reader == "parquet":
        return read_parquet(p, fmt_name, time_column, unit)
    if reader == "ulog":
        return read_ulog(p, fmt_name, time_column, unit)
    if reader == "alfa":
        from .alfa import read_alfa

        return read_alfa(p, fmt_name, time_column, unit)
    raise ScenarioError(f"{p}: unknown log reader '{reader}'")


def header(path: Path, reader: str) -> tuple[str, ...] | None:
    """The column names of a table log without reading it all (None where unknown: ULog)."""
    p = Path(path)
    try:
        if reader in ("csv", "alfa"):
            import pandas as pd

            return tuple(str(c) for c in pd.read_csv(p, nrows=0).columns)
        if reader == "parquet":
            import pyarrow.parquet as pq

            schema = pq.read_schema(p)
            names = list(schema.names)
            meta = (schema.pandas_metadata or {}).get("index_columns", [])
            return tuple(str(n) for n in names if n not in meta or isinstance(n, str)) + tuple(
                str(i) for i in meta if isinstance(i, str) and i not in names
            )
    except Exception:
        return None
    return None
