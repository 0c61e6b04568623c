"""Frozen, validated configuration of a truth flight.

Everything is SI (m, s, rad, m/s). Build a :class:`TruthConfig` directly in Python or from
the ``flight``, ``sensors`` and ``faults`` sections of a scenario file with
:func:`testbed.truth.config_yaml.parse_truth_config`. Invalid values raise
:class:`~fdi.errors.ScenarioError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal, get_args

from fdi.errors import did_you_mean
from testbed.errors import ScenarioError

from .faults import FaultSpec
from .parameters import DEFAULT_AIRCRAFT
from .sensors import SENSOR_TYPES, SensorSpec, channel_owner, default_sensor_specs

TurbulenceLevel = Literal["none", "light", "moderate", "severe"]
TURBULENCE_LEVELS: tuple[str, ...] = get_args(TurbulenceLevel)

#: MIL-F-8785C low-altitude presets: wind speed at 20 ft [m/s] and probability-of-exceedance
#: index (JSBSim ``milspec/severity``: 3 light 1e-2, 4 moderate 1e-3, 6 severe 1e-5).
TURBULENCE_PRESETS: dict[str, tuple[float, int]] = {
    "none": (0.0, 0),
    "light": (15 * 1852 / 3600, 3),
    "moderate": (30 * 1852 / 3600, 4),
    "severe": (45 * 1852 / 3600, 6),
}


def _finite(name: str, x: float) -> None:
    if not math.isfinite(x):
        raise ScenarioError(f"{name} must be finite, got {x!r}")


@dataclass(frozen=True)
class InitialState:
    """Start of the warm-up: airborne, wings level, in cruise.

    ``lat``/``lon`` default to the parameter file's ``home`` (``lat0``/``lon0``).
    """

    altitude: float = 100.0  #: geometric altitude above MSL [m]
    airspeed: float = 15.0  #: true airspeed [m/s]
    heading: float = 0.0  #: [rad]
    lat: float | None = None  #: geodetic latitude [rad]
    lon: float | None = None  #: longitude [rad]

    def __post_init__(self) -> None:
        for name in ("altitude", "airspeed", "heading"):
            _finite(f"initial.{name}", getattr(self, name))
        if self.altitude <= 0:
            raise ScenarioError("initial.altitude must be > 0 (the flight starts airborne)")
        if not 8.0 <= self.airspeed <= 35.0:
            raise ScenarioError(f"initial.airspeed must be within [8, 35] m/s, got {self.airspeed:g}")
        if self.lat is not None and abs(self.lat) > math.pi / 2:
            raise ScenarioError("initial.lat must be within [-pi/2, pi/2] rad")


@dataclass(frozen=True)
class Wind:
    """Mean wind: velocity of the air mass in NED (towards), m/s."""

    north: float = 0.0
    east: float = 0.0
    down: float = 0.0

    def __post_init__(self) -> None:
        for name in ("north", "east", "down"):
            _finite(f"wind.{name}", getattr(self, name))
        if math.hypot(self.north, self.east) > 12.0:
            raise ScenarioError("mean wind above 12 m/s is beyond this aircraft's envelope")


@dataclass(frozen=True)
class Turbulence:
    """Dryden (MIL-F-8785C) turbulence from JSBSim's ``milspec`` model.

    ``level`` picks the MIL-F-8785C presets of :data:`TURBULENCE_PRESETS`;
    ``wind_speed_20ft`` [m/s] and ``severity`` (probability-of-exceedance index, 0-7)
    override them. At low altitude the intensity follows ``wind_speed_20ft``.
    """

    level: TurbulenceLevel = "none"
    wind_speed_20ft: float | None = None
    severity: int | None = None

    def __post_init__(self) -> None:
        if self.level not in TURBULENCE_LEVELS:
            raise ScenarioError(
                f"unknown turbulence level '{self.level}'{did_you_mean(self.level, TURBULENCE_LEVELS)}"
            )
        if self.wind_speed_20ft is not None and not 0 <= self.wind_speed_20ft <= 30:
            raise ScenarioError("turbulence.wind_speed_20ft must be within [0, 30] m/s")
        if self.severity is not None and self.severity not in range(8):
            raise ScenarioError("turbulence.severity must be an integer 0..7")

    @property
    def resolved(self) -> tuple[float, int]:
        """(wind speed at 20 ft [m/s], severity index) after applying the overrides."""
        w, s = TURBULENCE_PRESETS[self.level]
        return (
            w if self.wind_speed_20ft is None else self.wind_speed_20ft,
            s if self.severity is None else self.severity,
        )

    @property
    def enabled(self) -> bool:
        w, s = self.resolved
        return w > 0 and s > 0


@dataclass(frozen=True)
class Command:
    """Autopilot references from ``time`` on; ``None`` keeps the previous value."""

    time: float
    airspeed: float | None = None  #: [m/s]
    altitude: float | None = None  #: geometric, above MSL [m]
    heading: float | None = None  #: course over ground [rad]

    def __post_init__(self) -> None:
        if self.time < 0:
            raise ScenarioError(f"mission command time must be >= 0, got {self.time:g}")
        if self.airspeed is None and self.altitude is None and self.heading is None:
            raise ScenarioError("a mission command needs airspeed, altitude or heading")
        if self.airspeed is not None and not 10.0 <= self.airspeed <= 30.0:
            raise ScenarioError(f"commanded airspeed must be within [10, 30] m/s, got {self.airspeed:g}")
        if self.altitude is not None and self.altitude <= 0:
            raise ScenarioError("commanded altitude must be > 0")


@dataclass(frozen=True)
class Waypoint:
    """A point to fly over, in metres north/east of the home point."""

    north: float
    east: float
    altitude: float | None = None


@dataclass(frozen=True)
class Mission:
    """Timed autopilot commands and/or waypoint following.

    While waypoints are followed (from ``waypoint_start`` on), the course command points
    at the active waypoint, which advances when the aircraft is within
    ``acceptance_radius``; with ``loop`` the list repeats. Timed heading commands are then
    ignored; timed airspeed and altitude commands still apply (a waypoint altitude too).
    """

    commands: tuple[Command, ...] = ()
    waypoints: tuple[Waypoint, ...] = ()
    waypoint_start: float = 0.0
    acceptance_radius: float = 30.0
    loop: bool = True

    def __post_init__(self) -> None:
        times = [c.time for c in self.commands]
        if times != sorted(times):
            raise ScenarioError("mission commands must be in time order")
        if not self.acceptance_radius > 0:
            raise ScenarioError("mission.acceptance_radius must be > 0")


@dataclass(frozen=True)
class DivergenceLimits:
    """When a flight counts as diverged (the run stops there and says why)."""

    ground_elevation: float = 0.0  #: terrain height [m]; at or below it: ground impact
    alpha_max: float = 0.4712  #: stall when |alpha| exceeds this ...
    stall_time: float = 1.0  #: ... for this long [s]
    airspeed_min: float = 6.0  #: loss of airspeed below this ...
    airspeed_time: float = 1.0  #: ... for this long [s]
    phi_max: float = 1.4  #: loss of control beyond this bank [rad]
    theta_max: float = 1.2  #: ... or this pitch [rad]


@dataclass(frozen=True)
class TruthConfig:
    """Everything a truth flight needs, validated.

    Parameters
    ----------
    duration
        Logged flight time [s] (after the warm-up).
    dt
        JSBSim frame time step [s].
    log_rate
        Log sample rate [Hz]; the frame rate must be an integer multiple of it.
    warmup
        Seconds flown before the log starts, to spin the propeller up and settle the
        autopilot (JSBSim trim does not work for this class).
    sensors
        The full sensor suite (defaults of :mod:`testbed.truth.sensors` with overrides).
    faults
        Injected faults, times on the log clock.
    """

    duration: float = 60.0
    dt: float = 1.0 / 200.0
    log_rate: float = 100.0
    warmup: float = 20.0
    aircraft: str = DEFAULT_AIRCRAFT
    initial: InitialState = field(default_factory=InitialState)
    wind: Wind = field(default_factory=Wind)
    turbulence: Turbulence = field(default_factory=Turbulence)
    mission: Mission = field(default_factory=Mission)
    sensors: tuple[SensorSpec, ...] = field(default_factory=default_sensor_specs)
    faults: tuple[FaultSpec, ...] = ()
    limits: DivergenceLimits = field(default_factory=DivergenceLimits)
    raise_on_divergence: bool = False

    def __post_init__(self) -> None:
        if not self.duration > 0:
            raise ScenarioError(f"duration must be > 0, got {self.duration:g}")
        if not 1e-4 <= self.dt <= 0.02:
            raise ScenarioError(f"dt must be within [1e-4, 0.02] s, got {self.dt:g}")
        if not self.log_rate > 0:
            raise ScenarioError("log_rate must be > 0")
        ratio = 1.0 / (self.dt * self.log_rate)
        if round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-9:
            raise ScenarioError(
                f"log_rate ({self.log_rate:g} Hz) must divide the frame rate 1/dt ({1 / self.dt:g} Hz)"
            )
        if self.warmup < 0:
            raise ScenarioError("warmup must be >= 0")
        names = [s.name for s in self.sensors]
        if sorted(names) != sorted(SENSOR_TYPES):
            raise ScenarioError("sensors must hold every sensor type exactly once")
        for s in self.sensors:
            if s.rate > self.log_rate + 1e-9:
                raise ScenarioError(
                    f"sensor '{s.name}': rate {s.rate:g} Hz exceeds the log rate {self.log_rate:g} Hz"
                )
        for i, f in enumerate(self.faults):
            if f.start > self.duration:
                raise ScenarioError(
                    f"faults[{i}] ({f.kind}): start {f.start:g} s is after the end of the flight ({self.duration:g} s)"
                )
        for c in self.mission.commands:
            if c.time > self.duration:
                raise ScenarioError(f"mission command at {c.time:g} s is after the end of the flight")

    @property
    def frames_per_sample(self) -> int:
        return round(1.0 / (self.dt * self.log_rate))

    @property
    def n_samples(self) -> int:
        """Number of log samples of a complete flight (both ends included)."""
        return math.floor(self.duration * self.log_rate + 1e-9) + 1

    def sensor(self, name: str) -> SensorSpec:
        for s in self.sensors:
            if s.name == name:
                return s
        raise KeyError(name)

    def with_sensor(self, spec: SensorSpec) -> TruthConfig:
        """A copy with one sensor's spec replaced."""
        return replace(self, sensors=tuple(spec if s.name == spec.name else s for s in self.sensors))

    def replace(self, **changes: object) -> TruthConfig:
        """A validated copy with some fields changed (``dataclasses.replace``)."""
        return replace(self, **changes)


def fault_channels(spec: FaultSpec) -> tuple[str, tuple[str, ...]] | None:
    """(sensor name, channels) of a sensor fault's target; None for physical faults."""
    from .faults import SensorFault, fault_class

    if not issubclass(fault_class(spec.kind), SensorFault):
        return None
    if spec.target in SENSOR_TYPES:
        return spec.target, SENSOR_TYPES[spec.target].channels
    owner = channel_owner(spec.target)
    assert owner is not None  # validated by the fault class
    return owner, (spec.target,)
