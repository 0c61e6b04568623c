"""A campaign file, parsed once into a frozen, validated :class:`Campaign`, and its draws.

A :class:`Campaign` names a base :class:`~testbed.config.Scenario` and how each run departs
from it: which fault family is injected (kind, target, magnitude, onset, profile), the mean
wind, the turbulence level, the FDI model's parameter error margin and the scale of every
sensor's turn-on bias and noise. Each dispersed quantity is a
:data:`~testbed.config.dispersion.Dispersion`: a fixed value, a list to pick from or a range.

FDI units: the FDI model's parameter errors are a property of a deployed FDI system, which
is calibrated on its own fault-free flights. A campaign therefore has ``fdi_units`` units;
unit ``u`` draws its parameter error margin and its parameter factors once, is calibrated on
``calibration_flights`` dispersed fault-free flights of its own, and scores the runs
``i = u (mod fdi_units)``. The statistics average over the units' parameter errors.

Seeds: one recorded root seed. ``SeedSequence(root).spawn(4)`` gives one sequence per group
(calibration flights, faulty runs, fault-free runs, FDI units); group ``g``'s ``spawn`` gives
run ``i`` its own :class:`numpy.random.SeedSequence` with spawn key ``(g, i)`` (calibration
flight ``j`` of unit ``u``: ``(0, u, j)``). A run's sequence draws its dispersions (a fixed
count of uniforms, in a fixed order, whatever the dispersions are) and spawns the flight seed
(sensor noise and turn-on biases, turbulence); a unit's sequence draws its margin and spawns
its FDI parameter seed. Run ``i`` therefore does not depend on how many runs the campaign has,
on the order runs are executed in, or on which worker executes them.

File format::

    name: prop_blade_mc
    base: ../prop_blade.yaml           # a scenario file, relative to this file
    thresholds: {lowpass: 1.0}         # optional: overrides of the base's fdi.thresholds
    observer: {keep: 0.5, at: 5.0}     # optional: the base's fdi.observer (observer-based residuals)
    root_seed: 20240617
    runs: {faulty: 150, fault_free: 50}
    calibration: {fdi_units: 4, flights: 16}   # flights: default the base's calibration_flights
    faults:                            # one family is drawn per faulty run (by weight)
      - {kind: propeller_damage, magnitude: [0.05, 0.1, 0.2], onset: {uniform: [20.0, 32.0]},
         profile: step, weight: 1.0, bins: [0.0, 0.15, 0.25, 0.5]}
    dispersions:
      wind: {speed: {uniform: [0, 3]}, direction: {uniform: [0, 6.283185]}}  # towards, rad
      turbulence: [none, light]        # or {level: light, wind_speed_20ft: {uniform: [0, 4]}, severity: 3}
      parameter_error: 0.1             # FDI parameter margin e (per unit): factors U[1 - e, 1 + e]
      sensors: {bias_scale: {uniform: [0.5, 1.5]}, noise_scale: 1.0}
    statistics: {confidence: 0.95, multipliers: {from: 0.5, to: 5.0, count: 48}}
    executor: {kind: process, workers: null}   # or {kind: dask, scheduler: tcp://host:8786}
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Annotated, Any, Literal, cast, get_args

import numpy as np

from fdi.errors import did_you_mean
from fdi.yamlio import YamlDoc, parse_yaml
from testbed.errors import CampaignError, ScenarioError
from testbed.fields import CONFIG, FieldError, Spec, check_fields, fail
from testbed.truth import ErrorModel, FaultSpec, Profile, SensorSpec, Turbulence, Wind
from testbed.truth.config import TURBULENCE_LEVELS, TurbulenceLevel
from testbed.truth.faults import fault_class

from .dispersion import (
    Choice,
    Dispersion,
    DispersionField,
    Fixed,
    Uniform,
    dispersion_bins,
    dispersion_from_dict,
    number,
)
from .loader import SchemaPatch, build, read_document, shorthand
from .scenario import Observer, Scenario, ThresholdPolicy, check_name, jsonable, load_scenario, require_name
from .truth import fault_form, fault_schema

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


# --------------------------------------------------------------------------- campaign parts


@dataclass(frozen=True)
class FaultFamily:
    """One kind of injected fault with its dispersed magnitude and onset.

    Parameters
    ----------
    kind, target
        As in a scenario's ``faults`` entry (:class:`~testbed.truth.FaultSpec`).
    magnitude
        In the kind's unit (propeller_damage: loss fraction of C_T and C_P); left out for a
        kind that may hold its value at the onset (``sensor_stuck``, ``surface_stuck``).
    onset
        Fault start [s] on the log clock; it must lie after the FDI settling and tare
        windows and inside the flight.
    weight
        Relative probability of this family among the campaign's families.
    bins
        Magnitude bin edges for the detection probability; default: one bin per listed
        value (a :class:`Choice`), four equal bins of a range, one bin of a fixed value.
    """

    __pydantic_config__ = CONFIG
    kind: str
    target: str
    onset: DispersionField
    magnitude: DispersionField | None = None
    profile: Profile = field(default_factory=Profile)
    weight: Annotated[float, Spec(gt=0, doc="relative probability among the families")] = 1.0
    bins: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        fault_class(self.kind)
        check_fields(self)
        if self.magnitude is None:
            try:
                FaultSpec(self.kind, self.target, start=0.0, magnitude=None, profile=self.profile)
            except FieldError as exc:
                raise fail(self, "magnitude", exc.reason) from None
        for name in ("magnitude", "onset") if self.magnitude is not None else ("onset",):
            for i, v in enumerate(getattr(self, name).values()):
                if isinstance(v, str):
                    raise fail(
                        self,
                        (name, i) if len(getattr(self, name).values()) > 1 else name,
                        f"expected a number, got {v!r}",
                    )
        onsets = [float(t) for t in self.onset.values()]
        if min(onsets) < 0:
            raise fail(self, "onset", f"must be >= 0, got {min(onsets):g}")
        for x in self.magnitude.values() if self.magnitude is not None else ():
            try:
                FaultSpec(self.kind, self.target, start=min(onsets), magnitude=float(x), profile=self.profile)
            except FieldError as exc:
                raise fail(
                    self, exc.path if exc.path and exc.path[0] != "magnitude" else "magnitude", exc.reason
                ) from None
        if self.bins is not None and (len(self.bins) < 2 or list(self.bins) != sorted(set(self.bins))):
            raise fail(self, "bins", "magnitude bin edges must be at least two strictly increasing numbers")

    @property
    def label(self) -> str:
        return f"{self.kind}:{self.target}"

    def spec(self, magnitude: float | None, onset: float) -> FaultSpec:
        return FaultSpec(
            kind=self.kind, target=self.target, start=onset, magnitude=magnitude, profile=self.profile
        )

    def magnitude_bins(self) -> tuple[tuple[float, float], ...]:
        """Closed-open magnitude bins ``[lo, hi)`` (the last one closed); none for a fault
        without a magnitude (a stuck sensor or surface held where it is)."""
        return dispersion_bins(self.magnitude, self.bins) if self.magnitude is not None else ()


def _numbers(obj: Any, name: str, lo: float, hi: float, what: str) -> tuple[float, ...]:
    """The values of ``obj``'s dispersion ``name``, each a number within ``[lo, hi]``."""
    vals = getattr(obj, name).values()
    for v in vals:
        if isinstance(v, str) or not lo <= v <= hi:
            raise fail(obj, name, f"expected {what} within [{lo:g}, {hi:g}], got {v!r}")
    return tuple(float(v) for v in vals)


#: Defaults of the dispersed quantities (frozen, so shared safely).
ZERO, ONE, LIGHT = Fixed(0.0), Fixed(1.0), Fixed("light")


@dataclass(frozen=True)
class WindDispersion:
    """Mean wind from speed [m/s] and direction (towards, rad clockwise from north)."""

    __pydantic_config__ = CONFIG
    speed: DispersionField = ZERO
    direction: DispersionField = ZERO

    def __post_init__(self) -> None:
        for s in _numbers(self, "speed", 0.0, math.inf, "speeds [m/s]"):
            try:
                Wind(north=s)
            except ScenarioError as exc:
                raise fail(self, "speed", str(exc)) from None
        _numbers(self, "direction", -4 * math.pi, 4 * math.pi, "angles [rad]")


def _level_form(value: Any) -> Any:
    return value if isinstance(value, dict) else {"level": value}


@dataclass(frozen=True)
class TurbulenceDispersion:
    """Dryden turbulence (:class:`~testbed.truth.Turbulence`): a level (or levels to pick
    from) and optionally its intensity, the wind speed at 20 ft [m/s] (and severity index)
    overriding the level's MIL-F-8785C preset."""

    __pydantic_config__ = CONFIG
    level: DispersionField = LIGHT
    wind_speed_20ft: DispersionField | None = None
    severity: Annotated[int | None, Spec(ge=0, le=7)] = None

    def __post_init__(self) -> None:
        check_fields(self)
        levels = self.level.values()
        for i, lv in enumerate(levels):
            if lv not in TURBULENCE_LEVELS:
                raise fail(
                    self,
                    ("level", i) if isinstance(self.level, Choice) else "level",
                    f"unknown value {lv!r}{did_you_mean(str(lv), TURBULENCE_LEVELS)}; allowed: {', '.join(TURBULENCE_LEVELS)}",
                )
        winds = self.wind_speed_20ft.values() if self.wind_speed_20ft is not None else (None,)
        for w in winds:
            if isinstance(w, str):
                raise fail(self, "wind_speed_20ft", f"expected a number, got {w!r}")
            try:
                for lv in levels:
                    Turbulence(
                        level=cast(TurbulenceLevel, lv),  # one of TURBULENCE_LEVELS: checked above
                        wind_speed_20ft=None if w is None else float(w),
                        severity=self.severity,
                    )
            except FieldError as exc:
                raise fail(self, exc.path, exc.reason) from None


@dataclass(frozen=True)
class SensorScales:
    """Scales of every sensor's turn-on bias std and noise std."""

    __pydantic_config__ = CONFIG
    bias_scale: DispersionField = ONE
    noise_scale: DispersionField = ONE

    def __post_init__(self) -> None:
        for name in ("bias_scale", "noise_scale"):
            _numbers(self, name, 0.0, 100.0, "scales")


@dataclass(frozen=True)
class Dispersions:
    """How the nuisance conditions vary from run to run (None: the base scenario's value).

    ``parameter_error`` is drawn per FDI unit, everything else per run.
    """

    __pydantic_config__ = CONFIG
    wind: WindDispersion | None = None
    turbulence: Annotated[
        TurbulenceDispersion | None, shorthand(_level_form, TurbulenceDispersion | DispersionField | None)
    ] = None
    parameter_error: DispersionField | None = None
    sensors: SensorScales = field(default_factory=SensorScales)

    def __post_init__(self) -> None:
        if self.parameter_error is not None:
            _numbers(self, "parameter_error", 0.0, 0.99, "margins")

    @property
    def bias_scale(self) -> Dispersion:
        return self.sensors.bias_scale

    @property
    def noise_scale(self) -> Dispersion:
        return self.sensors.noise_scale


def _sweep(value: Any) -> Any:
    """``{from: a, to: b, count: n}``: n multipliers spaced geometrically from a to b."""
    if not isinstance(value, dict):
        return value
    if set(value) != {"from", "to", "count"}:
        raise CampaignError("expected a list of multipliers or {from: A, to: B, count: N}")
    a, b, n = value["from"], value["to"], value["count"]
    if not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in (a, b)) or not 0 < a < b:
        raise CampaignError(f"a sweep needs 0 < from < to, got from {a!r}, to {b!r}")
    if isinstance(n, bool) or not isinstance(n, int) or not 2 <= n <= 10_000:
        raise CampaignError(f"a sweep needs an integer count within [2, 10000], got {n!r}")
    return tuple(round(a * (b / a) ** (k / (n - 1)), 9) for k in range(n))


SweepForm = dict[Literal["from", "to", "count"], float]


@dataclass(frozen=True)
class StatisticsConfig:
    """Post-processing only (changing it never invalidates stored rows)."""

    __pydantic_config__ = CONFIG
    confidence: Annotated[float, Spec(ge=0.5, lt=1, doc="level of every interval")] = 0.95
    multipliers: Annotated[
        tuple[float, ...],
        Spec(gt=0, doc="ROC sweep of the threshold multiplier"),
        shorthand(_sweep, list[float] | SweepForm),
    ] = tuple(round(0.5 * 1.05**k, 6) for k in range(48))

    def __post_init__(self) -> None:
        check_fields(self)
        if not self.multipliers:
            raise fail(self, "multipliers", "an empty list")


@dataclass(frozen=True)
class ExecutorConfig:
    """Where runs execute: a local process pool (default: every core) or a Dask cluster."""

    __pydantic_config__ = CONFIG
    kind: ExecutorKind = "process"
    workers: Annotated[int | None, Spec(ge=1, le=100_000, doc="worker processes; null: every core")] = None
    scheduler: str | None = None  #: ``tcp://HOST:PORT``, or ``local`` for a LocalCluster

    def __post_init__(self) -> None:
        check_fields(self)
        if self.kind == "process" and self.scheduler is not None:
            raise fail(self, "scheduler", "a scheduler address needs the dask executor")
        if self.scheduler is not None and not self.scheduler:
            raise fail(self, "scheduler", "expected tcp://HOST:PORT or 'local'")


# --------------------------------------------------------------------------- draws


@dataclass(frozen=True)
class UnitDraw:
    """The draw of one FDI unit of a campaign: its parameter error margin and the seed of its
    parameter factors."""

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


#: Longest campaign name: a run's scenario is ``<campaign>-calibration-00000`` (a portable
#: name of at most 100 characters).
MAX_NAME = 100 - len("-calibration-00000")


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
    """A validated Monte Carlo campaign (see the module docstring).

    ``faulty_runs`` and ``fault_free_runs`` are the scored runs; ``calibration_flights``
    fault-free flights, dispersed like the runs, calibrate each of the ``fdi_units`` FDI
    units once. Rules that involve the base scenario (onsets inside its flight and after
    its tare window) are checked here, so a campaign built in Python is checked like a file.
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
        require_name(self)
        longest = f"{self.name}-{run_id('calibration', 99_999)}"  # the longest run scenario name
        if check_name(longest):
            raise fail(
                self,
                "name",
                f"a campaign name has at most {MAX_NAME} characters (its runs are named "
                f"<campaign>-<run id>, such as <campaign>-calibration-00000), got {len(self.name)}",
            )
        ints = {
            "root_seed": (self.root_seed, 2**63 - 1, ("root_seed",)),
            "faulty_runs": (self.faulty_runs, 99_999, ("runs", "faulty")),
            "fault_free_runs": (self.fault_free_runs, 99_999, ("runs", "fault_free")),
        }
        for what, (n, hi, where) in ints.items():
            if isinstance(n, bool) or not isinstance(n, int) or not 0 <= n <= hi:
                raise fail(self, where, f"{what} must be an integer within [0, {hi}], got {n!r}")
        for what, n, where in (
            ("calibration_flights", self.calibration_flights, ("calibration", "flights")),
            ("fdi_units", self.fdi_units, ("calibration", "fdi_units")),
        ):
            if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 1000:
                raise fail(self, where, f"{what} must be an integer within [1, 1000], got {n!r}")
        if self.faulty_runs + self.fault_free_runs == 0:
            raise fail(self, ("runs",), "a campaign needs at least one run (runs.faulty or runs.fault_free)")
        if self.faulty_runs and not self.faults:
            raise fail(self, ("faults",), "faulty runs need at least one fault family")
        labels = [f.label for f in self.faults]
        if len(set(labels)) != len(labels):
            raise fail(self, ("faults",), f"a fault family (kind:target) is listed twice: {labels}")
        live, duration = self.base.fdi.thresholds.live_from, self.base.truth.duration
        for i, fam in enumerate(self.faults):
            for t in fam.onset.values():
                assert isinstance(t, float)
                if t < live:
                    raise fail(
                        self,
                        ("faults", i, "onset"),
                        f"onset {t:g} s is inside the base scenario's FDI settling and tare windows ({live:g} s)",
                    )
                if t >= duration:
                    raise fail(
                        self,
                        ("faults", i, "onset"),
                        f"onset {t:g} s is not inside the flight ({duration:g} s)",
                    )

    # ----------------------------------------------------------------- runs
    def run_keys(self) -> list[tuple[Group, int]]:
        """Every scored run, faulty first."""
        keys: list[tuple[Group, int]] = [("faulty", i) for i in range(self.faulty_runs)]
        keys += [("fault_free", i) for i in range(self.fault_free_runs)]
        return keys

    def unit(self, index: int) -> UnitDraw:
        """FDI unit ``index``: its parameter error margin and parameter seed."""
        seq = child_sequence(self.root_seed, "unit", index)
        u = float(np.random.default_rng(seq).random())
        d = self.dispersions.parameter_error
        margin = self.base.fdi.parameter_error if d is None else number(d, u)
        return UnitDraw(index=index, parameter_seed=_seed_int(seq.spawn(1)[0]), parameter_error=margin)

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

    def _draw(self, group: Group, index: int, unit: UnitDraw, seq: np.random.SeedSequence) -> RunDraw:
        u = dict(zip(DRAW_ORDER, np.random.default_rng(seq).random(len(DRAW_ORDER)).tolist()))
        (flight,) = seq.spawn(1)
        d = self.dispersions
        family = magnitude = onset = None
        if group == "faulty":
            w = np.cumsum([f.weight for f in self.faults])
            family = self.faults[min(int(np.searchsorted(w, u["family"] * w[-1], side="right")), len(w) - 1)]
            magnitude = number(family.magnitude, u["magnitude"]) if family.magnitude is not None else None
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
            assert draw.onset is not None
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
        return jsonable(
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


def family_from_dict(d: dict[str, Any]) -> FaultFamily:
    """Inverse of the ``faults`` entries of :meth:`Campaign.to_dict`."""
    return FaultFamily(
        kind=d["kind"],
        target=d["target"],
        magnitude=dispersion_from_dict(d["magnitude"]) if d.get("magnitude") is not None else None,
        onset=dispersion_from_dict(d["onset"]),
        profile=Profile(**d["profile"]),
        weight=float(d["weight"]),
        bins=tuple(d["bins"]) if d.get("bins") is not None else None,
    )


# --------------------------------------------------------------------------- the file


@dataclass(frozen=True)
class Runs:
    """``runs``: how many faulty and fault-free runs are scored."""

    __pydantic_config__ = CONFIG
    faulty: Annotated[int, Spec(ge=0, le=99_999)] = 0
    fault_free: Annotated[int, Spec(ge=0, le=99_999)] = 0

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class CalibrationSection:
    """``calibration``: FDI units and fault-free calibration flights per unit."""

    __pydantic_config__ = CONFIG
    fdi_units: Annotated[int, Spec(ge=1, le=1000, doc="each draws its parameter errors once")] = 1
    flights: Annotated[
        int | None, Spec(ge=1, le=1000, doc="per unit; default the base's calibration_flights")
    ] = None

    def __post_init__(self) -> None:
        check_fields(self)


ThresholdOverrides = dict[str, Any]


@dataclass(frozen=True)
class CampaignFile:
    """The shape of a campaign file (what :func:`load_campaign` validates; the JSON Schema)."""

    __pydantic_config__ = CONFIG
    base: str
    root_seed: Annotated[int, Spec(ge=0, le=2**63 - 1)]
    name: str | None = None
    description: str = ""
    thresholds: ThresholdPolicy | None = None
    observer: Observer | None = None
    runs: Runs = field(default_factory=Runs)
    calibration: CalibrationSection = field(default_factory=CalibrationSection)
    faults: tuple[Annotated[FaultFamily, shorthand(fault_form), SchemaPatch(fault_schema)], ...] = ()
    dispersions: Dispersions = field(default_factory=Dispersions)
    statistics: StatisticsConfig = field(default_factory=StatisticsConfig)
    executor: ExecutorConfig = field(default_factory=ExecutorConfig)

    def __post_init__(self) -> None:
        check_fields(self)


def _base(doc: YamlDoc, value: str, folder: Path) -> Scenario:
    E = CampaignError
    if not value:
        raise doc.fail(E, ("base",), "expected a scenario file")
    path = Path(value) if Path(value).is_absolute() else folder / value
    if not path.is_file():
        near = [p.name for p in path.parent.glob("*.yaml")] if path.parent.is_dir() else []
        raise doc.fail(E, ("base",), f"scenario file not found: {path}{did_you_mean(path.name, near)}")
    try:
        return load_scenario(path)
    except ScenarioError as exc:
        raise doc.fail(E, ("base",), f"the base scenario is invalid: {exc}") from None


def parse_campaign(doc: YamlDoc, *, base_dir: Path | None = None) -> Campaign:
    """A validated :class:`Campaign` from a parsed YAML document (``base`` is resolved
    against ``base_dir``, default the document's folder)."""
    E = CampaignError
    f = build(CampaignFile, doc, error=E)
    src = Path(doc.source)
    problem = check_name(f.name if f.name is not None else src.stem)
    if problem:  # before the base scenario is read
        raise doc.fail(E, ("name",) if f.name is not None else (), problem)
    base = _base(doc, f.base, base_dir if base_dir is not None else src.parent)
    if f.thresholds is not None:
        given = [
            k for k in (doc.data.get("thresholds") or {}) if k in {x.name for x in fields(ThresholdPolicy)}
        ]
        try:
            policy = replace(base.fdi.thresholds, **{k: getattr(f.thresholds, k) for k in given})
            base = replace(base, fdi=replace(base.fdi, thresholds=policy))
        except FieldError as exc:
            path = ("thresholds", *exc.path) if exc.path[0] != "faults" else ("thresholds",)
            raise doc.fail(E, path, f"{exc.reason} (in the base scenario, with these overrides)") from None
    if f.observer is not None:
        base = replace(base, fdi=replace(base.fdi, observer=f.observer))
    name = f.name if f.name is not None else src.stem
    try:
        return Campaign(
            name=name,
            description=" ".join(f.description.split()),
            base=base,
            root_seed=f.root_seed,
            faulty_runs=f.runs.faulty,
            fault_free_runs=f.runs.fault_free,
            calibration_flights=(
                f.calibration.flights
                if f.calibration.flights is not None
                else base.fdi.thresholds.calibration_flights
            ),
            faults=f.faults,
            fdi_units=f.calibration.fdi_units,
            dispersions=f.dispersions,
            statistics=f.statistics,
            executor=f.executor,
            source=src,
        )
    except FieldError as exc:
        where = exc.path if f.name is not None or exc.path != ("name",) else ()
        raise doc.fail(E, where, exc.reason) from None


def load_campaign(path: str | Path) -> Campaign:
    """Read and validate a campaign file.

    Raises
    ------
    CampaignError
        ``file:line: key.path: message`` for the first problem (missing file, malformed
        YAML, unknown key, a dispersion outside what the base scenario or the fault kind
        accepts). A bare name (``prop_blade_mc``) is a shipped campaign.
    """
    from testbed.data import campaign_path

    return parse_campaign(read_document(campaign_path(path), "campaign", CampaignError))


def campaign_from_text(text: str, *, source: str = "<campaign>", base_dir: Path | None = None) -> Campaign:
    """Parse campaign YAML given as text (tests, notebooks)."""
    return parse_campaign(parse_yaml(text, source, error=CampaignError), base_dir=base_dir or Path.cwd())


__all__ = [
    "EXECUTOR_KINDS",
    "Campaign",
    "CampaignFile",
    "Choice",
    "Dispersion",
    "Dispersions",
    "ExecutorConfig",
    "FaultFamily",
    "Fixed",
    "RunDraw",
    "StatisticsConfig",
    "TurbulenceDispersion",
    "Uniform",
    "UnitDraw",
    "WindDispersion",
    "campaign_from_text",
    "child_sequence",
    "dispersion_bins",
    "family_from_dict",
    "load_campaign",
    "parse_campaign",
    "run_id",
]
