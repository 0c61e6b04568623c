"""Nominal aircraft parameters, read from the shared ``parameters.yaml``.

The file is the single source of numbers for both the FDI model and the JSBSim truth
aircraft. Groups are for reading only: every leaf name is global and unique, so the
parameters are exposed as one flat, read-only mapping ``name -> float`` (SI units).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from fdi.errors import did_you_mean
from fdi.yamlio import YamlDoc, load_yaml
from testbed.errors import SimulationError

DEFAULT_AIRCRAFT = "skywalker2013"


def parameters_path(aircraft: str = DEFAULT_AIRCRAFT) -> Path:
    """Path of ``aircraft/<aircraft>/parameters.yaml`` (the packaged aircraft data)."""
    from testbed.data import aircraft_dir

    return aircraft_dir() / aircraft / "parameters.yaml"


@dataclass(frozen=True)
class AircraftParameters(Mapping[str, float]):
    """Flat, read-only view of ``parameters.yaml``: leaf name -> value (SI units).

    ``groups`` maps each leaf to the group it was written in (for documentation only).
    Unknown names raise :class:`KeyError` with a did-you-mean hint.
    """

    data: Mapping[str, float]
    source: str
    groups: Mapping[str, str] = field(default_factory=dict)

    def __getitem__(self, key: str) -> float:
        try:
            return self.data[key]
        except KeyError:
            raise KeyError(f"{self.source}: no parameter '{key}'{did_you_mean(key, self.data)}") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self.data)

    def __len__(self) -> int:
        return len(self.data)


def _flatten(doc: YamlDoc) -> tuple[dict[str, float], dict[str, str]]:
    data = doc.data
    if not isinstance(data, dict):
        raise doc.fail(SimulationError, (), "expected a mapping of parameter groups")
    values: dict[str, float] = {}
    groups: dict[str, str] = {}
    for group, members in data.items():
        if not isinstance(members, dict):
            raise doc.fail(SimulationError, (group,), "a parameter group must be a mapping")
        for name, value in members.items():
            path = (group, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise doc.fail(SimulationError, path, f"expected a number, got {value!r}")
            if name in values:
                raise doc.fail(
                    SimulationError, path, f"duplicate leaf name (already defined in group '{groups[name]}')"
                )
            values[name] = float(value)
            groups[name] = group
    return values, groups


def load_parameters(path: str | Path | None = None) -> AircraftParameters:
    """Read a parameter file (default: the Skywalker-2013 one).

    Parsed once per process and file version (path, size, modification time): every truth
    flight and FDI setup reads it, and the line-tracking YAML parse costs ~60 ms.

    Raises
    ------
    SimulationError
        If the file is missing, malformed, holds a non-number, or repeats a leaf name.
    """
    p = Path(path) if path is not None else parameters_path()
    try:
        st = p.stat()
    except OSError:
        return _parse_parameters(p, -1, -1)  # the parse reports the missing file
    return _parse_parameters(p.resolve(), st.st_size, st.st_mtime_ns)


@lru_cache(maxsize=16)
def _parse_parameters(p: Path, size: int, mtime_ns: int) -> AircraftParameters:
    doc = load_yaml(p, error=SimulationError)
    values, groups = _flatten(doc)
    return AircraftParameters(data=values, source=str(p), groups=groups)
