"""Frozen, validated objects of a campaign file, and the per-run draws.

A :class:`Campaign` names a base :class:`~testbed.scenario.Scenario` and how each run departs
from it: which fault family is injected (kind, target, magnitude, onset, profile), the mean
wind, the turbulence level, the FDI model's parameter error margin and the scale of every
sensor's turn-on bias and noise. Each dispersed quantity is a :data:`Dispersion`: a fixed
value, a list to pick from (:class:`Choice`) or a range (:class:`Uniform`).

FDI units: the FDI model's parameter errors are a property of a deployed FDI system, which
is calibrated on its own fault-free flights. A campaign therefore has ``fdi_units`` units;
unit ``u`` draws its parameter error margin and its parameter factors once, is calibrated on
``calibration_flights`` dispersed fault-free flights of its own, and scores the runs
``i = u (mod fdi_units)``. The statistics average over the units' parameter errors.

Seeds (REFERENCE.md, "Seeds"): one recorded root seed. ``SeedSequence(root).spawn(4)`` gives
one sequence per group (calibration flights, faulty runs, fault-free runs, FDI units); group
``g``'s ``spawn`` gives run ``i`` its own :class:`numpy.random.SeedSequence` with spawn key
``(g, i)`` (calibration flight ``j`` of unit ``u``: ``(0, u, j)``). A run's sequence draws its
dispersions (a fixed count of uniforms, in a fixed order, whatever the dispersions are) and
spawns the flight seed (sensor noise and turn-on biases, turbulence); a unit's sequence
draws its margin and spawns its FDI parameter seed. Run ``i`` therefore does not depend on
how many runs the campaign has, on the order runs are executed in, or on which worker
executes them.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Literal, get_args

import numpy as np

from testbed.errors import CampaignError
from testbed.scenario import Scenario
from testbed.scenario.config import _jsonable
from testbed.truth import ErrorModel, FaultSpec, Profile, SensorSpec, Turbulence, Wind

Group = Literal["calibration", "faulty", "fault_free", "unit"]
GROUPS: tuple[str, ...] = get_args(Group)
ExecutorKind = Literal["process", "dask"]
EXECUTOR_KINDS: tuple[str, ...] = get_args(ExecutorKind)

#: Uniforms drawn per run, in this order (see the module docstring).
DRAW_ORDER = (
    "family",
    "magnitude",
    "onset",
    "wind_speed",
    "wind_direction",
    "turbulence",
    "bias_scale",
    "noise_scale",
    "turbulence_wind",
)


# --------------------------------------------------------------------------- dispersions


@dataclass(frozen=True)
class Fixed:
    """Always the same value."""

    value: float | str

    def pick(self, u: float) -> float | str:
        return self.value

    def values(self) -> tuple[float | str, ...]:
        """The values that bound the dispersion (checked at parse time)."""
        return (self.value,)


@dataclass(frozen=True)
class Choice:
    """One of ``options``, each equally likely."""

    options: tuple[float | str, ...]

    def __post_init__(self) -> None:
        if not self.options:
            raise CampaignError("a list dispersion needs at least one value")

    def pick(self, u: float) -> float | str:
        return self.options[min(int(u * len(self.options)), len(self.options) - 1)]

    def values(self) -> tuple[float | str, ...]:
        return self.options


@dataclass(frozen=True)
class Uniform:
    """Uniform on ``[low, high]``."""

    low: float
    high: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low <= self.high):
            raise CampaignError(f"a uniform range needs finite low <= high, got [{self.low}, {self.high}]")

    def pick(self, u: float) -> float:
        return self.low + u * (self.high - self.low)

    def values(self) -> tuple[float, ...]:
        return (self.low, self.high)


Dispersion = Fixed | Choice | Uniform


def number(d: Dispersion, u: float) -> float:
    """A numeric dispersion's value for the uniform ``u``."""
    x = d.pick(u)
    assert isinstance(x, (int, float))
    return float(x)


# --------------------------------------------------------------------------- campaign parts


@dataclass(frozen=True)
class FaultFamily:
    """One kind of injected fault with its dispersed magnitude and onset.

    Parameters
    ----------
    kind, target
        As in a scenario's ``faults`` entry (:class:`~testbed.truth.FaultSpec`).
    magnitude
        In the kind's unit (propeller_damage: loss fraction of C_T and C_P).
    onset
        Fault start [s] on the log clock; it must lie after the FDI settling and tare
        windows and inside the flight.
    weight
        Relative probability of this family among the campaign's families.
    bins
        Magnitude bin edges for the detection probability; default: one bin per listed
        value (a :class:`Choice`), four equal bins of a range, one bin of a fixed value.
    """

    kind: str
    target: str
    magnitude: Dispersion
    onset: Dispersion
    profile: Profile = field(default_factory=Profile)
    weight: float = 1.0
    bins: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.weight) and self.weight > 0):
            raise CampaignError(f"fault family weight must be > 0, got {self.weight!r}")
        if self.bins is not None and (len(self.bins) < 2 or list(self.bins) != sorted(set(self.bins))):
            raise CampaignError("magnitude bins must be at least two increasing edges")

    @property
    def label(self) -> str:
        return f"{self.kind}:{self.target}"

    def spec(self, magnitude: float, onset: float) -> FaultSpec:
        return FaultSpec(
            kind=self.kind, target=self.target, start=onset, magnitude=magnitude, profile=self.profile
        )

    def magnitude_bins(self) -> tuple[tuple[float, float], ...]:
        """Closed-open magnitude bins ``[lo, hi)`` (the last one closed)."""
        return dispersion_bins(self.magnitude, self.bins)


def dispersion_bins(d: Dispersion, edges: Sequence[float] | None = None) -> tuple[tuple[float, float], ...]:
    """Bins of a numeric dispersion: between ``edges`` when given; else one bin ``(v, v)`` per
    listed value, four equal bins of a range, one bin of a fixed value.

    Examples
    --------
    >>> dispersion_bins(Uniform(0.0, 4.0))
    ((0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 4.0))
    >>> dispersion_bins(Choice((0.2, 0.1)))
    ((0.1, 0.1), (0.2, 0.2))
    """
    if edges is not None:
        e = [float(x) for x in edges]
    elif isinstance(d, Choice):
        vals = sorted({float(v) for v in d.options})
        return tuple((v, v) for v in vals)
    elif isinstance(d, Uniform):
        lo, hi = d.low, d.high
        if hi == lo:
            return ((lo, lo),)
        e = [lo + (hi - lo) * k / 4 for k in range(5)]
    else:
        v = float(d.value)
        return ((v, v),)
    return tuple(itertools.pairwise(e))


@dataclass(frozen=True)
class WindDispersion:
    """Mean wind from speed [m/s] and direction (towards, rad clockwise from north)."""

    speed: Dispersion = field(default_factory=lambda: Fixed(0.0))
    direction: Dispersion = field(default_factory=lambda: Fixed(0.0))


@dataclass(frozen=True)
class TurbulenceDispersion:
    """Dryden turbulence (:class:`~testbed.truth.Turbulence`): a level (or levels to pick
    from) and optionally its intensity, the wind speed at 20 ft [m/s] (and severity index)
    overriding the level's MIL-F-8785C preset."""

    level: Dispersion = field(default_factory=lambda: Fixed("light"))
    wind_speed_20ft: Dispersion | None = None
    severity: int | None = None


@dataclass(frozen=True)
class Dispersions:
    """How the nuisance conditions vary from run to run (None: the base scenario's value).

    ``parameter_error`` is drawn per FDI unit, everything else per run.
    """

    wind: WindDispersion | None = None
    turbulence: TurbulenceDispersion | None = None
    parameter_error: Dispersion | None = None
    bias_scale: Dispersion = field(default_factory=lambda: Fixed(1.0))
    noise_scale: Dispersion = field(default_factory=lambda: Fixed(1.0))


@dataclass(frozen=True)
class StatisticsConfig:
    """Post-processing only (changing it never invalidates stored rows)."""

    confidence: float = 0.95
    multipliers: tuple[float, ...] = tuple(round(0.5 * 1.05**k, 6) for k in range(48))

    def __post_init__(self) -> None:
        if not 0.5 <= self.confidence < 1:
            raise CampaignError(f"confidence must be in [0.5, 1), got {self.confidence!r}")
        if not self.multipliers or any(not (math.isfinite(m) and m > 0) for m in self.multipliers):
            raise CampaignError("threshold multipliers must be positive numbers")


@dataclass(frozen=True)
class ExecutorConfig:
    """Where runs execute: a local process pool (default: every core) or a Dask cluster."""

    kind: ExecutorKind = "process"
    workers: int | None = None
    scheduler: str | None = None  #: ``tcp://HOST:PORT``, or ``local`` for a LocalCluster

    def __post_init__(self) -> None:
        if self.kind not in EXECUTOR_KINDS:
            raise CampaignError(f"unknown executor '{self.kind}'; allowed: {', '.join(EXECUTOR_KINDS)}")
        if self.workers is not None and (isinstance(self.workers, bool) or self.workers < 1):
            raise CampaignError(f"workers must be >= 1, got {self.workers!r}")
        if self.kind == "process" and self.scheduler is not None:
            raise CampaignError("a scheduler address needs the dask executor")


# --------------------------------------------------------------------------- draws


@dataclass(frozen=True)
class FdiUnit:
    """One FDI unit: its parameter error margin and the seed of its parameter factors."""

    index: int
    parameter_seed: int
    parameter_error: float


@dataclass(frozen=True)
class RunDraw:
    """What one run (or calibration flight) got from its seed."""

    group: Group
    index: int
    unit: int
    flight_seed: int
    parameter_seed: int
    family: FaultFamily | None
    magnitude: float | None
    onset: float | None
    wind: tuple[float, float] | None  #: (north, east) [m/s]; None: the base scenario's wind
    turbulence: str | None  #: level; None: the base scenario's turbulence
    turbulence_wind: float | None  #: wind speed at 20 ft [m/s] overriding the level's preset
    parameter_error: float
    bias_scale: float
    noise_scale: float

    @property
    def run_id(self) -> str:
        return run_id(self.group, self.index)


def run_id(group: str, index: int) -> str:
    """``faulty-00012``, ``fault_free-00003``, ``calibration-00000``."""
    return f"{group}-{index:05d}"


def child_sequence(root: int, group: Group, *index: int) -> np.random.SeedSequence:
    """The sequence of ``group``'s member ``index``, as spawned from the root.

    ``child_sequence(root, g, i)`` is ``SeedSequence(root).spawn(4)[g].spawn(i + 1)[i]``
    (one more ``spawn`` level per extra index).

    Examples
    --------
    >>> a = child_sequence(7, "faulty", 4)
    >>> b = np.random.SeedSequence(7).spawn(4)[1].spawn(5)[4]
    >>> bool((a.generate_state(4) == b.generate_state(4)).all())
    True
    """
    return np.random.SeedSequence(root, spawn_key=(GROUPS.index(group), *index))


def _seed_int(seq: np.random.SeedSequence) -> int:
    return int(seq.generate_state(1, dtype=np.uint32)[0])


# --------------------------------------------------------------------------- campaign


@dataclass(frozen=True)
class Campaign:
    """A validated Monte Carlo campaign (see :mod:`testbed.campaign`).

    ``faulty_runs`` and ``fault_free_runs`` are the scored runs; ``calibration_flights``
    fault-free flights, dispersed like the runs, calibrate each of the ``fdi_units`` FDI
    units once.
    """

    name: str
    description: str
    base: Scenario
    root_seed: int
    faulty_runs: int
    fault_free_runs: int
    calibration_flights: int
    faults: tuple[FaultFamily, ...]
    fdi_units: int = 1
    dispersions: Dispersions = field(default_factory=Dispersions)
    statistics: StatisticsConfig = field(default_factory=StatisticsConfig)
    executor: ExecutorConfig = field(default_factory=ExecutorConfig)
    source: Path | None = None

    def __post_init__(self) -> None:
        if isinstance(self.root_seed, bool) or not isinstance(self.root_seed, int) or self.root_seed < 0:
            raise CampaignError(f"root_seed must be a non-negative integer, got {self.root_seed!r}")
        for what in ("faulty_runs", "fault_free_runs"):
            n = getattr(self, what)
            if isinstance(n, bool) or not isinstance(n, int) or not 0 <= n <= 99_999:
                raise CampaignError(f"{what} must be an integer in [0, 99999], got {n!r}")
        if not isinstance(self.calibration_flights, int) or not 1 <= self.calibration_flights <= 1000:
            raise CampaignError(f"calibration_flights must be in [1, 1000], got {self.calibration_flights!r}")
        if (
            isinstance(self.fdi_units, bool)
            or not isinstance(self.fdi_units, int)
            or not 1 <= self.fdi_units <= 1000
        ):
            raise CampaignError(f"fdi_units must be in [1, 1000], got {self.fdi_units!r}")
        if self.faulty_runs and not self.faults:
            raise CampaignError("faulty runs need at least one fault family")
        if self.faulty_runs + self.fault_free_runs == 0:
            raise CampaignError("a campaign needs at least one run")

    # ----------------------------------------------------------------- runs
    def run_keys(self) -> list[tuple[Group, int]]:
        """Every scored run, faulty first."""
        keys: list[tuple[Group, int]] = [("faulty", i) for i in range(self.faulty_runs)]
        keys += [("fault_free", i) for i in range(self.fault_free_runs)]
        return keys

    def unit(self, index: int) -> FdiUnit:
        """FDI unit ``index``: its parameter error margin and parameter seed."""
        seq = child_sequence(self.root_seed, "unit", index)
        u = float(np.random.default_rng(seq).random())
        d = self.dispersions.parameter_error
        margin = self.base.fdi.parameter_error if d is None else number(d, u)
        return FdiUnit(index=index, parameter_seed=_seed_int(seq.spawn(1)[0]), parameter_error=margin)

    def draw(self, group: Group, index: int) -> RunDraw:
        """The dispersions and seeds of a faulty or fault-free run (deterministic in
        ``root_seed``, group and index); its FDI unit is ``index % fdi_units``."""
        if group not in ("faulty", "fault_free"):
            raise CampaignError(f"runs are 'faulty' or 'fault_free', not {group!r}")
        return self._draw(
            group, index, self.unit(index % self.fdi_units), child_sequence(self.root_seed, group, index)
        )

    def calibration_draw(self, unit: int, flight: int) -> RunDraw:
        """Calibration flight ``flight`` of FDI unit ``unit`` (fault-free)."""
        seq = child_sequence(self.root_seed, "calibration", unit, flight)
        return self._draw("calibration", flight, self.unit(unit), seq)

    def _draw(self, group: Group, index: int, unit: FdiUnit, seq: np.random.SeedSequence) -> RunDraw:
        u = dict(zip(DRAW_ORDER, np.random.default_rng(seq).random(len(DRAW_ORDER)).tolist()))
        (flight,) = seq.spawn(1)
        d = self.dispersions
        family = magnitude = onset = None
        if group == "faulty":
            w = np.cumsum([f.weight for f in self.faults])
            family = self.faults[min(int(np.searchsorted(w, u["family"] * w[-1], side="right")), len(w) - 1)]
            magnitude = number(family.magnitude, u["magnitude"])
            onset = number(family.onset, u["onset"])
        wind = None
        if d.wind is not None:
            speed = number(d.wind.speed, u["wind_speed"])
            direction = number(d.wind.direction, u["wind_direction"])
            wind = (speed * math.cos(direction), speed * math.sin(direction))
        turbulence = turbulence_wind = None
        if d.turbulence is not None:
            turbulence = str(d.turbulence.level.pick(u["turbulence"]))
            if d.turbulence.wind_speed_20ft is not None:
                turbulence_wind = number(d.turbulence.wind_speed_20ft, u["turbulence_wind"])
        return RunDraw(
            group=group,
            index=index,
            unit=unit.index,
            flight_seed=_seed_int(flight),
            parameter_seed=unit.parameter_seed,
            family=family,
            magnitude=magnitude,
            onset=onset,
            wind=wind,
            turbulence=turbulence,
            turbulence_wind=turbulence_wind,
            parameter_error=unit.parameter_error,
            bias_scale=number(d.bias_scale, u["bias_scale"]),
            noise_scale=number(d.noise_scale, u["noise_scale"]),
        )

    def scenario(self, draw: RunDraw) -> Scenario:
        """The base scenario with a run's draws applied (faults replaced by the drawn one)."""
        b = self.base
        truth = b.truth
        changes: dict[str, Any] = {}
        if draw.wind is not None:
            changes["wind"] = Wind(north=draw.wind[0], east=draw.wind[1], down=truth.wind.down)
        if draw.turbulence is not None:
            assert self.dispersions.turbulence is not None
            changes["turbulence"] = Turbulence(
                level=draw.turbulence,  # type: ignore[arg-type]
                wind_speed_20ft=draw.turbulence_wind,
                severity=self.dispersions.turbulence.severity,
            )
        if draw.bias_scale != 1.0 or draw.noise_scale != 1.0:
            changes["sensors"] = tuple(
                scaled_sensor(s, bias=draw.bias_scale, noise=draw.noise_scale) for s in truth.sensors
            )
        faults: tuple[FaultSpec, ...] = ()
        if draw.family is not None:
            assert draw.magnitude is not None and draw.onset is not None
            faults = (draw.family.spec(draw.magnitude, draw.onset),)
        changes["faults"] = faults
        return replace(
            b,
            name=f"{self.name}-{draw.run_id}",
            seed=draw.flight_seed,
            truth=replace(truth, **changes),
            fdi=replace(b.fdi, parameter_error=draw.parameter_error),
        )

    # ----------------------------------------------------------------- identity
    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form of everything in the campaign."""
        return _jsonable(
            {
                "name": self.name,
                "description": self.description,
                "source": str(self.source) if self.source else None,
                "base": self.base.to_dict(),
                "root_seed": self.root_seed,
                "runs": {"faulty": self.faulty_runs, "fault_free": self.fault_free_runs},
                "calibration_flights": self.calibration_flights,
                "fdi_units": self.fdi_units,
                "faults": [asdict(f) | {"label": f.label} for f in self.faults],
                "dispersions": asdict(self.dispersions),
                "statistics": asdict(self.statistics),
            }
        )

    def fingerprint(self, *extra: str) -> str:
        """Hash of what a run's row depends on: not the run counts, the statistics settings,
        the executor, the name or the description (``extra`` adds code versions)."""
        d = self.to_dict()
        for k in ("name", "description", "source", "runs", "statistics"):
            d.pop(k)
        d["base"].pop("name")
        payload = json.dumps([d, *extra], sort_keys=True)
        return hashlib.sha256(payload.encode()).hexdigest()[:20]


def scaled_sensor(spec: SensorSpec, *, bias: float, noise: float) -> SensorSpec:
    """A sensor with every term's turn-on bias std and noise std scaled."""
    errors = tuple(
        (t, ErrorModel(noise=m.noise * noise, bias=m.bias * bias, bias_tau=m.bias_tau))
        for t, m in spec.errors
    )
    return replace(spec, errors=errors)


def dispersion_from_dict(d: dict[str, Any]) -> Dispersion:
    """Inverse of ``asdict`` on a :data:`Dispersion` (as stored in ``campaign.json``)."""
    if "options" in d:
        return Choice(tuple(d["options"]))
    if "low" in d:
        return Uniform(float(d["low"]), float(d["high"]))
    return Fixed(d["value"])


def family_from_dict(d: dict[str, Any]) -> FaultFamily:
    """Inverse of the ``faults`` entries of :meth:`Campaign.to_dict`."""
    return FaultFamily(
        kind=d["kind"],
        target=d["target"],
        magnitude=dispersion_from_dict(d["magnitude"]),
        onset=dispersion_from_dict(d["onset"]),
        profile=Profile(**d["profile"]),
        weight=float(d["weight"]),
        bins=tuple(d["bins"]) if d.get("bins") is not None else None,
    )
