"""Parquet output with a unit on every column.

Every column of ``timeseries.parquet``, ``flight.parquet`` and ``rows.parquet`` carries
Arrow field metadata ``unit`` and ``description``. Units are SI symbols (``m/s``, ``rad``,
``rev/s``); :data:`DIMENSIONLESS` (``"1"``) marks a ratio or a count and :data:`NO_UNIT`
(``"-"``) a label, an identifier or a boolean. Time columns end in ``_s``.

>>> import pyarrow as pa
>>> t = with_units(pa.table({"time_s": [0.0, 0.1]}), {"time_s": ("s", "log clock")})
>>> t.schema.field("time_s").metadata[b"unit"]
b's'
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

DIMENSIONLESS = "1"
NO_UNIT = "-"
#: A column's (unit, description).
Field = tuple[str, str]


def with_units(table: Any, fields: Mapping[str, Field]) -> Any:
    """``table`` (a :class:`pyarrow.Table`) with ``unit`` and ``description`` on every column.

    Raises
    ------
    KeyError
        If a column has no entry in ``fields`` (an output column without a unit is a bug).
    """
    import pyarrow as pa

    missing = [name for name in table.column_names if name not in fields]
    if missing:
        raise KeyError(f"columns without a unit: {', '.join(missing)}")
    schema = pa.schema(
        [
            f.with_metadata({"unit": fields[f.name][0], "description": fields[f.name][1]})
            for f in table.schema
        ],
        metadata=table.schema.metadata,
    )
    return pa.Table.from_arrays(table.columns, schema=schema)


def write_parquet(table: Any, path: Path) -> None:
    """Write a table atomically (temporary file in the same folder, then rename)."""
    import pyarrow.parquet as pq

    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        pq.write_table(table, tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def units(path: str | Path) -> dict[str, str]:
    """Column -> unit of a Parquet file written by the testbed."""
    import pyarrow.parquet as pq

    schema = pq.read_schema(path)
    return {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in schema}


def frame_table(df: Any, fields: Mapping[str, Field]) -> Any:
    """A pandas DataFrame (its index kept as a column) as a table with units."""
    import pyarrow as pa

    return with_units(pa.Table.from_pandas(df, preserve_index=True), fields)
