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
* ``alfa``: the processed CSV of the ALFA dataset (:mod:`testbed.signals.alfa`).

References
----------
PX4 ULog file format specification, https://docs.px4.io/main/en/dev_log/ulog_file_format.html.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from fdi.errors import did_you_mean
from testbed.errors import ScenarioError

from .alfa import _first_text, read_alfa
from .streams import RawLog, Stream, time_seconds


def table_streams(
    path: Path, t: np.ndarray, columns: Mapping[str, np.ndarray], topics: Mapping[str, str] | None = None
) -> tuple[dict[str, Stream], dict[str, tuple[int, str]]]:
    """(one stream per numeric column: its non-empty cells (an empty cell is no sample), and
    the text columns with their first text cell and its row, 1 the first data row)."""
    out = {}
    text: dict[str, tuple[int, str]] = {}
    for name, col in columns.items():
        try:
            x = np.asarray(col, dtype=float)
        except (ValueError, TypeError):  # text columns (labels, names) are not signals
            text[name] = _first_text(col)
            continue
        keep = np.isfinite(x)
        out[name] = Stream(name, t[keep], x[keep], (topics or {}).get(name, name))
    return out, text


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
    streams, text = table_streams(path, t, cols)
    return RawLog(path, fmt_name, start, streams, len(t), t, unit == "utc", text=text)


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


class TableLog:
    """A flight log read from a table: ``time`` and channels by name (what the binding reads)."""

    def __init__(self, path: Path, time: np.ndarray, columns: dict[str, np.ndarray]) -> None:
        self.path = path
        self.time = time
        self._columns = columns

    def __getitem__(self, name: str) -> np.ndarray:
        return self._columns[name]

    def __contains__(self, name: object) -> bool:
        return name in self._columns

    @property
    def channels(self) -> list[str]:
        return list(self._columns)

    @property
    def columns(self) -> dict[str, np.ndarray]:
        """Column name -> its values."""
        return dict(self._columns)


#: Names of a log's time column [s], the outputs' own (``time_s``) first.
TIME_COLUMNS = ("time_s", "t", "time")


def read_table_log(path: Path) -> TableLog:
    """A CSV or Parquet flight log (time column ``time_s``, ``t`` or ``time``, in seconds,
    increasing).

    Raises
    ------
    ScenarioError
        Missing or unreadable file, no time column, a time that does not increase.
    """
    import pandas as pd

    if not path.is_file():
        raise ScenarioError(f"{path}: no such log file")
    try:
        df = pd.read_parquet(path) if path.suffix.lower() in (".parquet", ".pq") else pd.read_csv(path)
    except Exception as exc:  # pandas and pyarrow raise many kinds; all mean "not a table"
        raise ScenarioError(f"{path}: not a readable CSV or Parquet table ({type(exc).__name__})") from None
    if df.index.name in TIME_COLUMNS:
        df = df.reset_index()
    col = next((c for c in TIME_COLUMNS if c in df.columns), None)
    if col is None:
        raise ScenarioError(
            f"{path}: no time column 'time_s', 't' or 'time' [s]"
            f"{did_you_mean('time_s', [str(c) for c in df.columns])}"
        )
    t = np.asarray(df[col], dtype=float)
    if len(t) < 2 or not np.all(np.diff(t) > 0):
        raise ScenarioError(f"{path}: column '{col}' must be at least two increasing times [s]")
    cols = {
        str(c): np.asarray(df[c], dtype=float) for c in df.columns if c != col and df[c].dtype.kind in "fiub"
    }
    return TableLog(path, t, cols)
