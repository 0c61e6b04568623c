"""The result of a truth flight: :class:`FlightLog`.

Signals are indexed by name (``log["V_a"]``, ``log.sensors["a_m_x"]``), grouped into
truth, sensors, inputs and commands, all on one uniform time base ``log.time``. The log
also carries the fault ground truth, the configuration and seed it came from, timings,
the drawn sensor turn-on biases and, if the flight diverged, when and why.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from fdi.errors import did_you_mean

from .channels import unit_of
from .config import TruthConfig
from .faults import FaultSpec

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure


class Signals(Mapping[str, np.ndarray]):
    """Read-only mapping name -> 1-D array; unknown names raise KeyError with a suggestion."""

    def __init__(self, group: str, data: Mapping[str, np.ndarray]) -> None:
        self.group = group
        self._data = dict(data)
        for a in self._data.values():
            a.setflags(write=False)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._data[name]
        except KeyError:
            raise KeyError(f"no {self.group} signal '{name}'{did_you_mean(name, self._data)}") from None

    def __contains__(self, name: object) -> bool:  # no KeyError (and no did-you-mean) per lookup
        return name in self._data

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __repr__(self) -> str:
        return f"Signals({self.group}: {', '.join(self._data)})"


@dataclass(frozen=True)
class Divergence:
    """Why and when a flight stopped early."""

    time: float  #: log time of the first offending sample [s]
    reason: str
    index: int  #: its log index

    def __str__(self) -> str:
        return f"diverged at t = {self.time:.2f} s: {self.reason}"


@dataclass(frozen=True)
class Timings:
    """Wall-clock cost of a flight [s]."""

    setup: float  #: model load, initial conditions, event schedule
    warmup: float  #: warm-up frames
    flight: float  #: logged frames (closed loop, logging, fault injection)
    post: float  #: derived truth, sensors, fault traces
    sim_time: float  #: simulated seconds, warm-up included
    frames: int

    @property
    def total(self) -> float:
        return self.setup + self.warmup + self.flight + self.post

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second, everything included."""
        return self.sim_time / self.total if self.total > 0 else float("inf")


@dataclass(frozen=True)
class FaultTrace:
    """Ground truth of one injected fault over the log: active flag and current magnitude."""

    spec: FaultSpec
    active: np.ndarray
    value: np.ndarray


@dataclass(frozen=True, eq=False)
class FlightLog:
    """A uniformly sampled truth flight (see the module docstring)."""

    time: np.ndarray
    truth: Signals
    sensors: Signals
    inputs: Signals
    commands: Signals
    faults: tuple[FaultTrace, ...]
    config: TruthConfig
    seed: int
    timings: Timings
    divergence: Divergence | None = None
    sensor_biases: Mapping[str, float] = field(default_factory=dict)

    # ------------------------------------------------------------------ access
    @property
    def diverged(self) -> bool:
        return self.divergence is not None

    @property
    def groups(self) -> dict[str, Signals]:
        return {
            "truth": self.truth,
            "sensors": self.sensors,
            "inputs": self.inputs,
            "commands": self.commands,
        }

    def __getitem__(self, name: str) -> np.ndarray:
        for group in (self.truth, self.sensors, self.inputs, self.commands):
            if name in group:
                return group[name]
        names = [n for g in self.groups.values() for n in g]
        raise KeyError(f"no signal '{name}'{did_you_mean(name, names)}")

    def __contains__(self, name: object) -> bool:
        return any(name in g for g in self.groups.values())

    def __len__(self) -> int:
        return len(self.time)

    def names(self) -> list[str]:
        """Every signal name, group by group."""
        return [n for g in self.groups.values() for n in g]

    def fault_columns(self) -> dict[str, np.ndarray]:
        """``f<i>_active`` (bool) and ``f<i>_value`` (current magnitude) per injected fault."""
        out: dict[str, np.ndarray] = {}
        for i, f in enumerate(self.faults):
            out[f"f{i}_active"] = np.asarray(f.active, dtype=bool)
            out[f"f{i}_value"] = f.value
        return out

    def fields(self) -> dict[str, tuple[str, str]]:
        """Column -> (unit, description) of every column :meth:`to_pandas` can write."""
        from .channels import COMMAND_CHANNELS, INPUT_CHANNELS, SENSOR_CHANNELS, TRUTH_CHANNELS

        out = {"time_s": ("s", "log clock")}
        for table in (TRUTH_CHANNELS, SENSOR_CHANNELS, INPUT_CHANNELS, COMMAND_CHANNELS):
            out.update({name: (unit, text) for name, (unit, text) in table.items()})
        for i, f in enumerate(self.faults):
            what = f"fault f{i}: {f.spec.kind} on {f.spec.target}"
            out[f"f{i}_active"] = ("-", f"{what}, present")
            out[f"f{i}_value"] = (fault_unit(f.spec), f"{what}, current magnitude (0 when absent)")
        return out

    @property
    def any_fault_active(self) -> np.ndarray:
        """True where at least one fault is present."""
        out = np.zeros(len(self.time), dtype=bool)
        for f in self.faults:
            out |= f.active
        return out

    def window(self, start: float, stop: float) -> np.ndarray:
        """Boolean mask of ``start <= t < stop``."""
        return (self.time >= start) & (self.time < stop)

    # ------------------------------------------------------------------ export
    def to_pandas(
        self, groups: Sequence[str] = ("truth", "sensors", "inputs", "commands", "faults")
    ) -> pd.DataFrame:
        """One DataFrame indexed by ``time_s``; ``attrs['units']`` gives units (:meth:`fields`)."""
        import pandas as pd

        cols: dict[str, np.ndarray] = {}
        units: dict[str, str] = {}
        for g in groups:
            if g == "faults":
                cols.update(self.fault_columns())
                continue
            for name, arr in self.groups[g].items():
                cols[name] = arr
                units[name] = unit_of(name)
        df = pd.DataFrame(cols, index=pd.Index(self.time, name="time_s"))
        df.attrs["units"] = units
        df.attrs["seed"] = self.seed
        if self.divergence is not None:
            df.attrs["divergence"] = str(self.divergence)
        return df

    def plot(self, signals: Sequence[str] | None = None, *, path: str | None = None, **kwargs: Any) -> Figure:
        """Plot signals against time (default: the flight overview); save to ``path`` if given."""
        from .plotting import plot_overview, plot_signals

        fig = plot_overview(self, **kwargs) if signals is None else plot_signals(self, signals, **kwargs)
        if path is not None:
            fig.savefig(path, dpi=110)
        return fig

    def summary(self) -> str:
        """A few lines describing the flight."""
        t = self.timings
        lines = [
            f"truth flight: {self.time[-1]:.1f} s logged at {self.config.log_rate:g} Hz, seed {self.seed}, "
            f"{len(self.faults)} fault(s)",
            f"  wall time {t.total:.3f} s ({t.realtime_factor:.0f}x real time; flight loop {t.flight:.3f} s)",
        ]
        lines.append(f"  {self.divergence}" if self.divergence else "  no divergence")
        return "\n".join(lines)


#: Fault-kind unit words that mean a ratio (written as the dimensionless unit "1").
_RATIO_UNITS = frozenset({"-", "relative", "relative increase", "loss fraction"})


def fault_unit(spec: FaultSpec) -> str:
    """The unit of a fault's magnitude: the kind's unit, with a sensor channel's own unit for
    ``channel unit`` (``sensor_bias`` on ``n_m`` is in rev/s), ``1`` for a ratio."""
    from .faults import FAULT_KINDS

    unit = FAULT_KINDS[spec.kind].unit
    if unit in _RATIO_UNITS:
        return "1"
    if unit.startswith("channel unit"):
        try:
            channel = unit_of(spec.target)
        except KeyError:  # a whole sensor: its channels differ
            return unit
        rest = unit[len("channel unit") :].strip()
        return {"per s": f"{channel}/s", "(1 sigma)": channel}.get(rest, channel)
    return unit
