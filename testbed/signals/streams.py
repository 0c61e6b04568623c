"""The signals layer's data: a column's samples (:class:`Stream`), a log file read into streams
(:class:`RawLog`) and the time column that orders them.

A stream holds the samples a file really holds (time [s] relative to the file's first time
stamp, value), with the blank cells of asynchronous topics left out, never filled.
"""

from __future__ import annotations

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
    text: dict[str, tuple[int, str]] = field(default_factory=dict)  #: text column -> (row, first text cell)

    def stream(self, column: str, *, what: str = "") -> Stream:
        """The stream of ``column``.

        Raises
        ------
        ScenarioError
            When the log has no such column (naming ``what`` needs it).
        """
        if column in self.text:
            row, cell = self.text[column]
            need = f" for {what}" if what else ""
            raise ScenarioError(
                f"{self.path}: column '{column}'{need} holds text, not numbers ({cell!r} at row {row})"
            )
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
