"""Build a :class:`~testbed.truth.config.TruthConfig` from scenario YAML.

Only the truth-model sections are parsed here: ``flight``, ``sensors`` and ``faults``
(the rest of a scenario file belongs to the scenario loader). Every error is a
:class:`~fdi.errors.ScenarioError` of the form ``file:line: key.path: message``, and
unknown keys get a did-you-mean suggestion. All values are SI (m, s, rad, m/s, Hz).

``flight`` keys::

    duration: 300          # logged seconds (after the warm-up)
    dt: 0.005              # JSBSim frame step [s]
    log_rate: 100          # [Hz], must divide 1/dt
    warmup: 20             # [s] flown before the log starts
    raise_on_divergence: false
    initial: {altitude: 100, airspeed: 15, heading: 0.0, lat: 0.6628, lon: 0.4142}
    wind: {north: 0, east: 0, down: 0}          # air-mass velocity, m/s
    turbulence: moderate   # none | light | moderate | severe, or
                           # {level: moderate, wind_speed_20ft: 7.7, severity: 4}
    mission:
      commands: [{time: 30, altitude: 120}, {time: 60, heading: 1.5708, airspeed: 16}]
      waypoints: [{north: 300, east: 0, altitude: 110}, ...]
      waypoint_start: 0
      acceptance_radius: 30
      loop: true
    limits: {ground_elevation: 0, alpha_max: 0.4712, stall_time: 1, airspeed_min: 6,
             airspeed_time: 1, phi_max: 1.4, theta_max: 1.2}

``sensors`` maps a sensor name to overrides of its defaults::

    gps: {rate: 5, delay: 0.0, noise: 0.3, bias: {north: 2.0}, bias_tau: 1100}

``noise``, ``bias`` and ``bias_tau`` take one number for every error term of the sensor
or a mapping term -> number (the terms are the channels, except for the GPS: north,
east, down [m], v_north, v_east [m/s]).

``faults`` is a list of::

    - kind: propeller_damage     # see testbed.truth.faults
      target: propeller          # optional when the kind has one target
      start: 31.5                # [s], log clock
      magnitude: 0.3
      profile: step              # or ramp / intermittent, or {shape: ramp, duration: 5},
                                 # {shape: intermittent, period: 2, duty: 0.5}
      end: 40                    # optional
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any, TypeVar

from fdi.errors import did_you_mean
from fdi.yamlio import KeyPath, YamlDoc, check_mapping, expect_number
from testbed.errors import ScenarioError

from .config import (
    TURBULENCE_LEVELS,
    Command,
    DivergenceLimits,
    InitialState,
    Mission,
    TruthConfig,
    Turbulence,
    Waypoint,
    Wind,
)
from .faults import FAULT_KINDS, PROFILE_SHAPES, FaultSpec, Profile, fault_class
from .parameters import DEFAULT_AIRCRAFT
from .sensors import SENSOR_TYPES, SensorSpec, default_sensor_specs

FLIGHT_KEYS = (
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
SENSOR_KEYS = ("rate", "delay", "noise", "bias", "bias_tau")
FAULT_KEYS = ("kind", "target", "start", "magnitude", "profile", "end")
PROFILE_KEYS = ("shape", "duration", "period", "duty")

T = TypeVar("T")
E = ScenarioError


def _get(doc: YamlDoc, path: KeyPath) -> Any:
    node: Any = doc.data
    for part in path:
        if isinstance(part, int):
            if not isinstance(node, list) or part >= len(node):
                return None
        elif not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def _located(doc: YamlDoc, path: KeyPath, build: Callable[[], T]) -> T:
    """Run a dataclass constructor, re-raising its ScenarioError at ``path``."""
    try:
        return build()
    except ScenarioError as exc:
        raise doc.fail(E, path, str(exc)) from None


def _num(doc: YamlDoc, m: dict, path: KeyPath, key: str, **bounds: Any) -> float | None:
    if key not in m or m[key] is None:
        return None
    return expect_number(doc, m[key], (*path, key), error=E, **bounds)


def _bool(doc: YamlDoc, m: dict, path: KeyPath, key: str) -> bool | None:
    if key not in m:
        return None
    if not isinstance(m[key], bool):
        raise doc.fail(E, (*path, key), f"expected true or false, got {m[key]!r}")
    return m[key]


def _list(doc: YamlDoc, value: Any, path: KeyPath) -> list:
    if value is None:
        return []
    if not isinstance(value, list):
        raise doc.fail(E, path, f"expected a list, got {type(value).__name__}")
    return value


# --------------------------------------------------------------------------- flight


def _initial(doc: YamlDoc, path: KeyPath) -> InitialState:
    m = check_mapping(
        doc, _get(doc, path), path, allowed=("altitude", "airspeed", "heading", "lat", "lon"), error=E
    )
    kw = {k: _num(doc, m, path, k) for k in m}
    kw = {k: v for k, v in kw.items() if v is not None}
    if "altitude" in kw and kw["altitude"] <= 0:
        raise doc.fail(E, (*path, "altitude"), "must be > 0 (the flight starts airborne)")
    if "airspeed" in kw and not 8 <= kw["airspeed"] <= 35:
        raise doc.fail(E, (*path, "airspeed"), f"must be within [8, 35] m/s, got {kw['airspeed']:g}")
    return _located(doc, path, lambda: InitialState(**kw))


def _wind(doc: YamlDoc, path: KeyPath) -> Wind:
    m = check_mapping(doc, _get(doc, path), path, allowed=("north", "east", "down"), error=E)
    kw = {k: _num(doc, m, path, k) for k in m}
    return _located(doc, path, lambda: Wind(**{k: v for k, v in kw.items() if v is not None}))


def _turbulence(doc: YamlDoc, path: KeyPath) -> Turbulence:
    value = _get(doc, path)
    if value is None:
        return Turbulence()
    if isinstance(value, str):
        if value not in TURBULENCE_LEVELS:
            raise doc.fail(
                E,
                path,
                f"unknown turbulence level '{value}'{did_you_mean(value, TURBULENCE_LEVELS)}; "
                f"allowed: {', '.join(TURBULENCE_LEVELS)}",
            )
        return Turbulence(level=value)  # type: ignore[arg-type]
    m = check_mapping(doc, value, path, allowed=("level", "wind_speed_20ft", "severity"), error=E)
    level = m.get("level", "moderate")
    if level not in TURBULENCE_LEVELS:
        raise doc.fail(
            E,
            (*path, "level"),
            f"unknown turbulence level '{level}'{did_you_mean(str(level), TURBULENCE_LEVELS)}",
        )
    w20 = _num(doc, m, path, "wind_speed_20ft", minimum=0.0, maximum=30.0)
    sev = m.get("severity")
    if sev is not None and (isinstance(sev, bool) or sev not in range(8)):
        raise doc.fail(E, (*path, "severity"), f"must be an integer 0..7, got {sev!r}")
    return _located(doc, path, lambda: Turbulence(level=level, wind_speed_20ft=w20, severity=sev))


def _mission(doc: YamlDoc, path: KeyPath, duration: float) -> Mission:
    m = check_mapping(
        doc,
        _get(doc, path),
        path,
        allowed=("commands", "waypoints", "waypoint_start", "acceptance_radius", "loop"),
        error=E,
    )
    commands = []
    last = -1.0
    for i, item in enumerate(_list(doc, m.get("commands"), (*path, "commands"))):
        p = (*path, "commands", i)
        c = check_mapping(
            doc, item, p, allowed=("time", "airspeed", "altitude", "heading"), required=("time",), error=E
        )
        t = expect_number(doc, c["time"], (*p, "time"), error=E, minimum=0.0)
        if t > duration:
            raise doc.fail(E, (*p, "time"), f"{t:g} s is after the end of the flight ({duration:g} s)")
        if t < last:
            raise doc.fail(E, (*p, "time"), f"commands must be in time order ({t:g} s after {last:g} s)")
        last = t
        kw = {k: _num(doc, c, p, k) for k in ("airspeed", "altitude", "heading")}
        if kw["airspeed"] is not None and not 10 <= kw["airspeed"] <= 30:
            raise doc.fail(E, (*p, "airspeed"), f"must be within [10, 30] m/s, got {kw['airspeed']:g}")
        commands.append(_located(doc, p, lambda t=t, kw=kw: Command(time=t, **kw)))
    waypoints = []
    for i, item in enumerate(_list(doc, m.get("waypoints"), (*path, "waypoints"))):
        p = (*path, "waypoints", i)
        w = check_mapping(
            doc, item, p, allowed=("north", "east", "altitude"), required=("north", "east"), error=E
        )
        waypoints.append(
            Waypoint(
                north=expect_number(doc, w["north"], (*p, "north"), error=E),
                east=expect_number(doc, w["east"], (*p, "east"), error=E),
                altitude=_num(doc, w, p, "altitude", minimum=0.0, strict_min=True),
            )
        )
    kw: dict[str, Any] = {"commands": tuple(commands), "waypoints": tuple(waypoints)}
    ws = _num(doc, m, path, "waypoint_start", minimum=0.0)
    if ws is not None:
        kw["waypoint_start"] = ws
    ar = _num(doc, m, path, "acceptance_radius", minimum=0.0, strict_min=True)
    if ar is not None:
        kw["acceptance_radius"] = ar
    loop = _bool(doc, m, path, "loop")
    if loop is not None:
        kw["loop"] = loop
    return _located(doc, path, lambda: Mission(**kw))


def _limits(doc: YamlDoc, path: KeyPath) -> DivergenceLimits:
    fields = tuple(DivergenceLimits.__dataclass_fields__)
    m = check_mapping(doc, _get(doc, path), path, allowed=fields, error=E)
    kw = {}
    for k in m:
        kw[k] = (
            _num(doc, m, path, k)
            if k == "ground_elevation"
            else _num(doc, m, path, k, minimum=0.0, strict_min=True)
        )
    return DivergenceLimits(**{k: v for k, v in kw.items() if v is not None})


def parse_flight(doc: YamlDoc, path: KeyPath = ("flight",)) -> dict[str, Any]:
    """The ``flight`` section as :class:`TruthConfig` keyword arguments (validated)."""
    m = check_mapping(doc, _get(doc, path), path, allowed=FLIGHT_KEYS, error=E)
    kw: dict[str, Any] = {}
    dur = _num(doc, m, path, "duration")
    if dur is not None:
        if dur <= 0:
            raise doc.fail(E, (*path, "duration"), f"must be > 0, got {dur:g}")
        if dur > 7200:
            raise doc.fail(E, (*path, "duration"), f"must be <= 7200 s (battery endurance), got {dur:g}")
        kw["duration"] = dur
    duration = kw.get("duration", TruthConfig.__dataclass_fields__["duration"].default)
    dt = _num(doc, m, path, "dt", minimum=1e-4, maximum=0.02)
    if dt is not None:
        kw["dt"] = dt
    rate = _num(doc, m, path, "log_rate", minimum=0.0, strict_min=True)
    if rate is not None:
        kw["log_rate"] = rate
    ratio = 1.0 / (kw.get("dt", TruthConfig.dt) * kw.get("log_rate", TruthConfig.log_rate))
    if round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-9:
        raise doc.fail(
            E,
            (*path, "log_rate" if "log_rate" in m else "dt"),
            f"the log rate must divide the frame rate 1/dt ({1 / kw.get('dt', TruthConfig.dt):g} Hz)",
        )
    warm = _num(doc, m, path, "warmup", minimum=0.0, maximum=600.0)
    if warm is not None:
        kw["warmup"] = warm
    rod = _bool(doc, m, path, "raise_on_divergence")
    if rod is not None:
        kw["raise_on_divergence"] = rod
    kw["initial"] = _initial(doc, (*path, "initial"))
    kw["wind"] = _wind(doc, (*path, "wind"))
    kw["turbulence"] = _turbulence(doc, (*path, "turbulence"))
    kw["mission"] = _mission(doc, (*path, "mission"), duration)
    kw["limits"] = _limits(doc, (*path, "limits"))
    return kw


# --------------------------------------------------------------------------- sensors


def _per_term(
    doc: YamlDoc, value: Any, path: KeyPath, terms: tuple[str, ...], *, optional_none: bool = False
) -> dict:
    if isinstance(value, dict):
        m = check_mapping(doc, value, path, allowed=terms, error=E)
        return {t: expect_number(doc, v, (*path, t), error=E, minimum=0.0) for t, v in m.items()}
    x = expect_number(doc, value, path, error=E, minimum=0.0)
    return dict.fromkeys(terms, x)


def parse_sensors(
    doc: YamlDoc, path: KeyPath = ("sensors",), *, log_rate: float | None = None
) -> tuple[SensorSpec, ...]:
    """The full sensor suite: defaults with the ``sensors`` section's overrides applied."""
    m = check_mapping(doc, _get(doc, path), path, allowed=tuple(SENSOR_TYPES), error=E)
    specs = {s.name: s for s in default_sensor_specs()}
    for name, value in m.items():
        p = (*path, name)
        o = check_mapping(doc, value, p, allowed=SENSOR_KEYS, error=E)
        cls = SENSOR_TYPES[name]
        spec = specs[name]
        rate = _num(doc, o, p, "rate", minimum=0.0, strict_min=True)
        if rate is not None and log_rate is not None and rate > log_rate + 1e-9:
            raise doc.fail(E, (*p, "rate"), f"{rate:g} Hz exceeds the log rate ({log_rate:g} Hz)")
        delay = _num(doc, o, p, "delay", minimum=0.0, maximum=2.0)
        errors = dict(spec.errors)
        for field in ("noise", "bias", "bias_tau"):
            if field not in o:
                continue
            if field == "bias_tau" and o[field] is None:
                vals = dict.fromkeys(cls.terms, None)
            else:
                vals = _per_term(doc, o[field], (*p, field), cls.terms)
                if field == "bias_tau":
                    for t, v in vals.items():
                        if not v > 0:
                            raise doc.fail(
                                E,
                                (*p, field, t) if isinstance(o[field], dict) else (*p, field),
                                "must be > 0",
                            )
            for t, v in vals.items():
                errors[t] = replace(errors[t], **{field: v})
        new = replace(
            spec,
            rate=spec.rate if rate is None else rate,
            delay=spec.delay if delay is None else delay,
            errors=tuple((t, errors[t]) for t in cls.terms),
        )
        specs[name] = _located(doc, p, lambda new=new: SensorSpec(new.name, new.rate, new.errors, new.delay))
    return tuple(specs[s] for s in SENSOR_TYPES)


# --------------------------------------------------------------------------- faults


def _profile(doc: YamlDoc, value: Any, path: KeyPath) -> Profile:
    if value is None:
        return Profile()
    if isinstance(value, str):
        if value not in PROFILE_SHAPES:
            raise doc.fail(
                E,
                path,
                f"unknown profile '{value}'{did_you_mean(value, PROFILE_SHAPES)}; allowed: {', '.join(PROFILE_SHAPES)}",
            )
        if value != "step":
            need = "duration" if value == "ramp" else "period and duty"
            raise doc.fail(E, path, f"a {value} profile needs {need}: write {{shape: {value}, ...}}")
        return Profile()
    m = check_mapping(doc, value, path, allowed=PROFILE_KEYS, required=("shape",), error=E)
    shape = m["shape"]
    if shape not in PROFILE_SHAPES:
        raise doc.fail(
            E, (*path, "shape"), f"unknown profile '{shape}'{did_you_mean(str(shape), PROFILE_SHAPES)}"
        )
    kw = {k: _num(doc, m, path, k, minimum=0.0, strict_min=True) for k in ("duration", "period", "duty")}
    if kw["duty"] is not None and kw["duty"] > 1:
        raise doc.fail(E, (*path, "duty"), f"must be in (0, 1], got {kw['duty']:g}")
    return _located(doc, path, lambda: Profile(shape=shape, **kw))


def parse_faults(
    doc: YamlDoc, path: KeyPath = ("faults",), *, duration: float | None = None
) -> tuple[FaultSpec, ...]:
    """The ``faults`` list (onsets checked against ``duration`` when given)."""
    out = []
    for i, item in enumerate(_list(doc, _get(doc, path), path)):
        p = (*path, i)
        m = check_mapping(doc, item, p, allowed=FAULT_KEYS, required=("kind", "start"), error=E)
        kind = m["kind"]
        if not isinstance(kind, str) or kind not in FAULT_KINDS:
            raise doc.fail(
                E,
                (*p, "kind"),
                f"unknown fault kind '{kind}'{did_you_mean(str(kind), FAULT_KINDS)}; allowed: {', '.join(FAULT_KINDS)}",
            )
        cls = fault_class(kind)
        target = m.get("target", cls.default_target)
        if target is None:
            allowed = cls.allowed_targets()
            raise doc.fail(E, p, f"fault '{kind}' needs a target; allowed: {', '.join(allowed)}")
        allowed = cls.allowed_targets()
        if not isinstance(target, str) or target not in allowed:
            raise doc.fail(
                E,
                (*p, "target"),
                f"unknown target '{target}' for '{kind}'{did_you_mean(str(target), allowed)}",
            )
        start = expect_number(doc, m["start"], (*p, "start"), error=E, minimum=0.0)
        if duration is not None and start > duration:
            raise doc.fail(
                E, (*p, "start"), f"onset {start:g} s is after the end of the flight ({duration:g} s)"
            )
        magnitude = _num(doc, m, p, "magnitude")
        end = _num(doc, m, p, "end")
        if end is not None and end <= start:
            raise doc.fail(E, (*p, "end"), f"must be after start ({start:g} s), got {end:g}")
        profile = _profile(doc, m.get("profile"), (*p, "profile"))
        out.append(
            _located(
                doc,
                p,
                lambda kind=kind, target=target, start=start, magnitude=magnitude, profile=profile, end=end: (
                    FaultSpec(
                        kind=kind, target=target, start=start, magnitude=magnitude, profile=profile, end=end
                    )
                ),
            )
        )
    return tuple(out)


# --------------------------------------------------------------------------- all


def parse_truth_config(
    doc: YamlDoc,
    *,
    flight: KeyPath = ("flight",),
    sensors: KeyPath = ("sensors",),
    faults: KeyPath = ("faults",),
    aircraft: str = DEFAULT_AIRCRAFT,
) -> TruthConfig:
    """A validated :class:`TruthConfig` from the three sections of a parsed scenario.

    Raises
    ------
    ScenarioError
        ``file:line: key.path: message`` for the first problem found.
    """
    kw = parse_flight(doc, flight)
    duration = kw.get("duration", TruthConfig.duration)
    log_rate = kw.get("log_rate", TruthConfig.log_rate)
    kw["sensors"] = parse_sensors(doc, sensors, log_rate=log_rate)
    kw["faults"] = parse_faults(doc, faults, duration=duration)
    return _located(doc, flight, lambda: TruthConfig(aircraft=aircraft, **kw))
