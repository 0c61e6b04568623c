"""Frozen, validated configuration of a truth flight.

Everything is SI (m, s, rad, m/s). Build a :class:`TruthConfig` directly in Python, or let
:mod:`testbed.config` build it from the ``flight``, ``sensors`` and ``faults`` sections of
a scenario file; this package knows no file format. Every field declares its bounds and
unit (:mod:`testbed.fields`) and every dataclass checks them and its cross-field rules when
built; invalid values raise :class:`~testbed.errors.ScenarioError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Annotated, Any, Literal, get_args

from fdi.errors import did_you_mean
from testbed.errors import ScenarioError
from testbed.fields import CONFIG, Spec, check_fields, fail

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


#: Highest altitude a flight may start at or be commanded to [m]: the top of the ISA troposphere.
#: The airframe, propeller and battery data are sea-level data, and a small electric UAV's
#: ceiling is a few kilometres (JSBSim's atmosphere itself breaks near 50 km).
CEILING = 11_000.0


@dataclass(frozen=True)
class InitialState:
    """Start of the warm-up: airborne, wings level, in cruise.

    ``lat``/``lon`` default to the parameter file's ``home`` (``lat0``/``lon0``).
    """

    __pydantic_config__ = CONFIG
    altitude: Annotated[float, Spec(gt=0, le=CEILING, unit="m", doc="geometric altitude above MSL")] = 100.0
    airspeed: Annotated[float, Spec(ge=8.0, le=35.0, unit="m/s", doc="true airspeed")] = 15.0
    heading: Annotated[float, Spec(unit="rad")] = 0.0
    lat: Annotated[
        float | None, Spec(ge=-math.pi / 2, le=math.pi / 2, unit="rad", doc="geodetic latitude")
    ] = None
    lon: Annotated[float | None, Spec(unit="rad", doc="longitude")] = None

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Wind:
    """Mean wind: velocity of the air mass in NED (towards), m/s."""

    __pydantic_config__ = CONFIG
    north: Annotated[float, Spec(unit="m/s")] = 0.0
    east: Annotated[float, Spec(unit="m/s")] = 0.0
    down: Annotated[float, Spec(unit="m/s")] = 0.0

    def __post_init__(self) -> None:
        check_fields(self)
        if math.hypot(self.north, self.east) > 12.0:
            raise ScenarioError("mean wind above 12 m/s is beyond this aircraft's envelope")


@dataclass(frozen=True)
class Turbulence:
    """Dryden (MIL-F-8785C) turbulence from JSBSim's ``milspec`` model.

    ``level`` picks the MIL-F-8785C presets of :data:`TURBULENCE_PRESETS`;
    ``wind_speed_20ft`` [m/s] and ``severity`` (probability-of-exceedance index, 0-7)
    override them. At low altitude the intensity follows ``wind_speed_20ft``.
    """

    __pydantic_config__ = CONFIG
    level: TurbulenceLevel = "none"
    wind_speed_20ft: Annotated[
        float | None, Spec(ge=0, le=30, unit="m/s", doc="Dryden wind speed at 20 ft")
    ] = None
    severity: Annotated[int | None, Spec(ge=0, le=7, doc="MIL-F-8785C probability-of-exceedance index")] = (
        None
    )

    def __post_init__(self) -> None:
        if self.level not in TURBULENCE_LEVELS:
            raise fail(
                self,
                "level",
                f"unknown turbulence level '{self.level}'{did_you_mean(str(self.level), TURBULENCE_LEVELS)}; "
                f"allowed: {', '.join(TURBULENCE_LEVELS)}",
            )
        check_fields(self)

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

    __pydantic_config__ = CONFIG
    time: Annotated[float, Spec(ge=0, unit="s", doc="log time the command applies from")]
    airspeed: Annotated[float | None, Spec(ge=10.0, le=30.0, unit="m/s")] = None
    altitude: Annotated[float | None, Spec(gt=0, le=CEILING, unit="m", doc="geometric, above MSL")] = None
    heading: Annotated[float | None, Spec(unit="rad", doc="course over ground")] = None

    def __post_init__(self) -> None:
        check_fields(self)
        if self.airspeed is None and self.altitude is None and self.heading is None:
            raise ScenarioError("a mission command needs airspeed, altitude or heading")


@dataclass(frozen=True)
class Waypoint:
    """A point to fly over, in metres north/east of the home point."""

    __pydantic_config__ = CONFIG
    north: Annotated[float, Spec(unit="m")]
    east: Annotated[float, Spec(unit="m")]
    altitude: Annotated[float | None, Spec(gt=0, le=CEILING, unit="m")] = None

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Mission:
    """Timed autopilot commands and/or waypoint following.

    While waypoints are followed (from ``waypoint_start`` on), the course command points
    at the active waypoint, which advances when the aircraft is within
    ``acceptance_radius``; with ``loop`` the list repeats. Timed heading commands are then
    ignored; timed airspeed and altitude commands still apply (a waypoint altitude too).
    """

    __pydantic_config__ = CONFIG
    commands: tuple[Command, ...] = ()
    waypoints: tuple[Waypoint, ...] = ()
    waypoint_start: Annotated[float, Spec(ge=0, unit="s")] = 0.0
    acceptance_radius: Annotated[float, Spec(gt=0, unit="m")] = 30.0
    loop: bool = True

    def __post_init__(self) -> None:
        check_fields(self)
        for i in range(1, len(self.commands)):
            a, b = self.commands[i - 1].time, self.commands[i].time
            if b < a:
                raise fail(
                    self, ("commands", i, "time"), f"commands must be in time order ({b:g} s after {a:g} s)"
                )


@dataclass(frozen=True)
class DivergenceLimits:
    """When a flight counts as diverged (the run stops there and says why)."""

    __pydantic_config__ = CONFIG
    ground_elevation: Annotated[
        float, Spec(unit="m", doc="terrain height; at or below it: ground impact")
    ] = 0.0
    alpha_max: Annotated[float, Spec(gt=0, unit="rad", doc="stall when |alpha| exceeds this ...")] = 0.4712
    stall_time: Annotated[float, Spec(gt=0, unit="s", doc="... for this long")] = 1.0
    airspeed_min: Annotated[float, Spec(gt=0, unit="m/s", doc="loss of airspeed below this ...")] = 6.0
    airspeed_time: Annotated[float, Spec(gt=0, unit="s", doc="... for this long")] = 1.0
    phi_max: Annotated[float, Spec(gt=0, unit="rad", doc="loss of control beyond this bank ...")] = 1.4
    theta_max: Annotated[float, Spec(gt=0, unit="rad", doc="... or this pitch")] = 1.2

    def __post_init__(self) -> None:
        check_fields(self)


#: The fields of :class:`TruthConfig` a scenario file gives under ``flight``.
FLIGHT_FIELDS = (
    "duration",
    "dt",
    "log_rate",
    "warmup",
    "raise_on_divergence",
    "initial",
    "wind",
    "turbulence",
    "mission",
    "limits",
)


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

    duration: Annotated[float, Spec(gt=0, le=7200, unit="s", doc="logged flight time after the warm-up")] = (
        60.0
    )
    dt: Annotated[float, Spec(ge=1e-4, le=0.02, unit="s", doc="JSBSim frame step")] = 1.0 / 200.0
    log_rate: Annotated[float, Spec(gt=0, unit="Hz", doc="log sample rate; must divide 1/dt")] = 100.0
    warmup: Annotated[float, Spec(ge=0, le=600, unit="s", doc="flown before the log starts")] = 20.0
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
        check_fields(self)
        ratio = 1.0 / (self.dt * self.log_rate)
        if round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-9:
            raise fail(self, "log_rate", f"the log rate must divide the frame rate 1/dt ({1 / self.dt:g} Hz)")
        names = [s.name for s in self.sensors]
        if sorted(names) != sorted(SENSOR_TYPES):
            raise fail(self, "sensors", "sensors must hold every sensor type exactly once")
        for i, s in enumerate(self.sensors):
            if s.rate > self.log_rate + 1e-9:
                raise fail(
                    self, ("sensors", i, "rate"), f"{s.rate:g} Hz exceeds the log rate ({self.log_rate:g} Hz)"
                )
        for i, f in enumerate(self.faults):
            if f.start > self.duration:
                raise fail(
                    self,
                    ("faults", i, "start"),
                    f"onset {f.start:g} s is after the end of the flight ({self.duration:g} s)",
                )
        for i, c in enumerate(self.mission.commands):
            if c.time > self.duration:
                raise fail(
                    self,
                    ("mission", "commands", i, "time"),
                    f"{c.time:g} s is after the end of the flight ({self.duration:g} s)",
                )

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

    def replace(self, **changes: Any) -> TruthConfig:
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
