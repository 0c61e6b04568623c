"""The truth sections of a scenario file: ``flight``, ``sensors`` and ``faults``.

Their dataclasses are the truth model's own (:mod:`testbed.truth.config`); this module only
adds the file's shape around them:

* ``flight`` holds the :class:`~testbed.truth.TruthConfig` fields listed in
  :data:`~testbed.truth.config.FLIGHT_FIELDS` (the :class:`Flight` dataclass is generated
  from them, so the two never drift); ``turbulence`` may be a level name;
* ``sensors`` maps a sensor to overrides of its defaults; ``noise``, ``bias`` and
  ``bias_tau`` take one number for every error term or a mapping term -> number;
* ``faults`` is a list of :class:`~testbed.truth.FaultSpec`; ``target`` may be left out
  when the kind has one target, and ``profile`` may be a shape name.

Example::

    flight:
      duration: 300            # logged seconds (after the warm-up)
      initial: {altitude: 100, airspeed: 15, heading: 0.0}
      wind: {north: 0, east: 0, down: 0}
      turbulence: moderate     # or {level: moderate, wind_speed_20ft: 7.7, severity: 4}
      mission:
        commands: [{time: 30, altitude: 120}, {time: 60, heading: 1.5708, airspeed: 16}]
    sensors:
      gps: {rate: 5, noise: {north: 0.3, east: 0.3}, bias_tau: 1100}
    faults:
      - {kind: propeller_damage, start: 31.5, magnitude: 0.3, profile: step}
"""

from __future__ import annotations

import dataclasses
import typing
from dataclasses import dataclass, field, fields, make_dataclass, replace
from typing import Annotated, Any, Literal

from fdi.errors import did_you_mean
from fdi.yamlio import KeyPath, YamlDoc
from testbed.errors import ScenarioError
from testbed.fields import CONFIG, FieldError, Spec, check_fields
from testbed.truth import FaultSpec, SensorSpec, TruthConfig, Turbulence
from testbed.truth.config import FLIGHT_FIELDS, TURBULENCE_LEVELS
from testbed.truth.faults import FAULT_KINDS, PROFILE_SHAPES, fault_class
from testbed.truth.sensors import SENSOR_TYPES, default_sensor_specs

from .loader import SchemaPatch, shorthand

# --------------------------------------------------------------------------- flight


def _turbulence_level(value: Any) -> Any:
    return {"level": value} if isinstance(value, str) else value


def _flight_fields() -> list[tuple[str, Any, Any]]:
    hints = typing.get_type_hints(TruthConfig, include_extras=True)
    by_name = {f.name: f for f in fields(TruthConfig)}
    out = []
    for name in FLIGHT_FIELDS:
        hint = hints[name]
        if name == "turbulence":
            hint = Annotated[
                Turbulence, shorthand(_turbulence_level, Turbulence | Literal[TURBULENCE_LEVELS])
            ]
        f = by_name[name]
        default = (
            field(default_factory=f.default_factory)
            if f.default_factory is not dataclasses.MISSING
            else field(default=f.default)
        )
        out.append((name, hint, default))
    return out


#: The ``flight`` section: the :class:`TruthConfig` fields of :data:`FLIGHT_FIELDS`.
Flight = make_dataclass(
    "Flight",
    _flight_fields(),
    frozen=True,
    namespace={
        "__pydantic_config__": CONFIG,
        "__post_init__": lambda self: check_fields(self),
        "__doc__": "The ``flight`` section of a scenario file (the flight fields of TruthConfig).",
        "__module__": __name__,
    },
)

# --------------------------------------------------------------------------- sensors

Number = Annotated[float, Spec(ge=0)]
PerTerm = float | dict[str, float]


@dataclass(frozen=True)
class SensorOverride:
    """Overrides of one sensor's defaults (``sensors.<name>``)."""

    __pydantic_config__ = CONFIG
    rate: Annotated[float | None, Spec(gt=0, unit="Hz", doc="sample rate, at most the log rate")] = None
    delay: Annotated[float | None, Spec(ge=0, le=2, unit="s")] = None
    noise: Annotated[
        float | dict[str, Number] | None, Spec(ge=0, doc="white-noise 1-sigma, one number or per error term")
    ] = None
    bias: Annotated[
        float | dict[str, Number] | None, Spec(ge=0, doc="turn-on bias 1-sigma, one number or per error term")
    ] = None
    bias_tau: Annotated[
        float | dict[str, Annotated[float, Spec(gt=0)]] | None,
        Spec(gt=0, unit="s", doc="bias correlation time, one number or per error term"),
    ] = None

    def __post_init__(self) -> None:
        check_fields(self)


SensorName = Literal[tuple(SENSOR_TYPES)]  # type: ignore[valid-type]


def sensor_specs(
    overrides: dict[str, SensorOverride], doc: YamlDoc, path: KeyPath = ("sensors",)
) -> tuple[SensorSpec, ...]:
    """The full sensor suite: the defaults with ``overrides`` applied.

    Raises
    ------
    ScenarioError
        An error term the sensor does not have, located at ``path``.
    """
    specs = {s.name: s for s in default_sensor_specs()}
    for name, o in overrides.items():
        cls = SENSOR_TYPES[name]
        spec = specs[name]
        errors = dict(spec.errors)
        for key in ("noise", "bias", "bias_tau"):
            value = getattr(o, key)
            if value is None:
                continue
            if isinstance(value, dict):
                for term in value:
                    if term not in cls.terms:
                        raise doc.fail(
                            ScenarioError,
                            (*path, name, key, term),
                            f"unknown key '{term}'{did_you_mean(term, cls.terms)}; allowed: {', '.join(cls.terms)}",
                        )
                per = value
            else:
                per = dict.fromkeys(cls.terms, value)
            for term, v in per.items():
                errors[term] = replace(errors[term], **{key: float(v)})
        try:
            specs[name] = SensorSpec(
                name,
                spec.rate if o.rate is None else o.rate,
                tuple((t, errors[t]) for t in cls.terms),
                spec.delay if o.delay is None else o.delay,
            )
        except FieldError as exc:
            raise doc.fail(ScenarioError, (*path, name, *exc.path), exc.reason) from None
    return tuple(specs[s] for s in SENSOR_TYPES)


# --------------------------------------------------------------------------- faults


def fault_form(value: Any) -> Any:
    """A fault as written (a scenario's fault or a campaign's fault family): the kind's
    single target filled in when left out, a shape name as a profile."""
    if not isinstance(value, dict):
        return value
    out = dict(value)
    if isinstance(out.get("profile"), str):
        out["profile"] = {"shape": out["profile"]}
    kind = out.get("kind")
    if "target" not in out and isinstance(kind, str):
        cls = fault_class(kind)  # an unknown kind is the error to report, not the missing target
        if cls.default_target is None:
            raise FieldError(
                "FaultSpec", (), f"fault '{kind}' needs a target; allowed: {', '.join(cls.allowed_targets())}"
            )
        out["target"] = cls.default_target
    return out


def fault_schema(js: dict[str, Any]) -> None:
    """The JSON Schema of a fault as written (see :func:`fault_form`)."""
    js["required"] = [k for k in js.get("required", []) if k != "target"]
    props = js["properties"]
    props["target"]["description"] = "what the fault acts on; optional when the kind has one target"
    props["kind"] = {"enum": list(FAULT_KINDS), "title": "Kind", "type": "string"}
    props["profile"] = {"anyOf": [props["profile"], {"enum": list(PROFILE_SHAPES), "type": "string"}]}


#: A ``faults`` entry of a scenario file.
FaultEntry = Annotated[FaultSpec, shorthand(fault_form), SchemaPatch(fault_schema)]


# --------------------------------------------------------------------------- all


def truth_config(
    flight: Any,
    sensors: tuple[SensorSpec, ...],
    faults: tuple[FaultSpec, ...],
    aircraft: str,
    doc: YamlDoc,
) -> TruthConfig:
    """The :class:`TruthConfig` of a scenario's validated sections, its cross-field rules
    (onsets and commands inside the flight, sensor rates within the log rate) located in
    the file.

    Raises
    ------
    ScenarioError
        ``file:line: key.path: message``.
    """
    kw = {name: getattr(flight, name) for name in FLIGHT_FIELDS}
    try:
        return TruthConfig(**kw, aircraft=aircraft, sensors=sensors, faults=faults)
    except FieldError as exc:
        p = exc.path
        if p and p[0] == "sensors" and len(p) > 1 and isinstance(p[1], int):
            where: KeyPath = ("sensors", sensors[p[1]].name, *p[2:])
        elif p and p[0] == "faults":
            where = p
        else:
            where = ("flight", *p)
        raise doc.fail(ScenarioError, where, exc.reason) from None


__all__ = [
    "FaultEntry",
    "Flight",
    "SensorName",
    "SensorOverride",
    "fault_form",
    "sensor_specs",
    "truth_config",
]
