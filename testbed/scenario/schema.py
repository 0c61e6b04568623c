"""JSON Schema (draft 2020-12) of a scenario file, built from the parsers' own key tables.

``testbed scenarios --schema`` prints it. The parser (:mod:`testbed.scenario.parse`) is the
authority: it checks cross-field rules the schema cannot state (fault onset before the end,
k <= n, a sensor target that exists, files that exist). :func:`validate` is a small
validator for the subset of JSON Schema used here, so the schema is tested against the
shipped scenarios without a third-party dependency.
"""

from __future__ import annotations

from typing import Any

from testbed.truth.config import InitialState
from testbed.truth.config_yaml import FAULT_KEYS, FLIGHT_KEYS, PROFILE_KEYS, SENSOR_KEYS
from testbed.truth.faults import FAULT_KINDS, PROFILE_SHAPES
from testbed.truth.sensors import SENSOR_TYPES

from .config import BANK_KINDS, FILTER_KINDS, INTEGRATORS, QUANTILE_METHODS
from .parse import FDI_KEYS, INLINE_KEYS, SCENARIO_KEYS, THRESHOLD_KEYS

NUM: dict[str, Any] = {"type": "number"}
#: Optional start position keys of ``flight.initial`` (radians).
INITIAL_POSITION = tuple(
    f for f in InitialState.__dataclass_fields__ if f not in ("altitude", "airspeed", "heading")
)


def _obj(props: dict[str, Any], required: tuple[str, ...] = (), **extra: Any) -> dict[str, Any]:
    out: dict[str, Any] = {"type": "object", "properties": props, "additionalProperties": False}
    if required:
        out["required"] = list(required)
    out.update(extra)
    return out


def _num(lo: float | None = None, hi: float | None = None, *, excl: bool = False, **kw: Any) -> dict:
    out: dict[str, Any] = {"type": "number", **kw}
    if lo is not None:
        out["exclusiveMinimum" if excl else "minimum"] = lo
    if hi is not None:
        out["maximum"] = hi
    return out


def scenario_schema() -> dict[str, Any]:
    """The JSON Schema of a scenario file."""
    per_term = {"oneOf": [_num(0), {"type": "object", "additionalProperties": _num(0)}]}
    sensor = _obj(
        {
            "rate": _num(0, excl=True, description="sample rate [Hz], <= flight.log_rate"),
            "delay": _num(0, 2, description="[s]"),
            "noise": {**per_term, "description": "white-noise 1-sigma, one number or per error term"},
            "bias": {**per_term, "description": "turn-on bias 1-sigma"},
            "bias_tau": {"oneOf": [_num(0, excl=True), {"type": "object"}, {"type": "null"}]},
        }
    )
    assert set(sensor["properties"]) == set(SENSOR_KEYS)
    profile = {
        "oneOf": [
            {"enum": ["step"]},
            _obj(
                {
                    "shape": {"enum": list(PROFILE_SHAPES)},
                    "duration": _num(0, excl=True, description="ramp rise time [s]"),
                    "period": _num(0, excl=True, description="intermittent period [s]"),
                    "duty": _num(0, 1, excl=True, description="intermittent on-fraction"),
                },
                ("shape",),
            ),
        ]
    }
    assert set(profile["oneOf"][1]["properties"]) == set(PROFILE_KEYS)
    fault = _obj(
        {
            "kind": {"enum": list(FAULT_KINDS)},
            "target": {
                "type": "string",
                "description": "propeller, motor, battery, a surface, a sensor or channel",
            },
            "start": _num(0, description="onset [s] on the log clock, after fdi.thresholds.settling"),
            "magnitude": {"type": ["number", "null"], "description": "in the kind's unit"},
            "profile": profile,
            "end": _num(description="[s], after start"),
        },
        ("kind", "start"),
    )
    assert set(fault["properties"]) == set(FAULT_KEYS)
    command = _obj(
        {
            "time": _num(0),
            "airspeed": _num(10, 30),
            "altitude": _num(0, excl=True),
            "heading": NUM,
        },
        ("time",),
    )
    waypoint = _obj({"north": NUM, "east": NUM, "altitude": _num(0, excl=True)}, ("north", "east"))
    flight = _obj(
        {
            "duration": _num(0, 7200, excl=True, description="logged seconds after the warm-up"),
            "dt": _num(1e-4, 0.02, description="JSBSim frame step [s]"),
            "log_rate": _num(0, excl=True, description="[Hz], must divide 1/dt"),
            "warmup": _num(0, 600),
            "raise_on_divergence": {"type": "boolean"},
            "initial": _obj(
                {
                    "altitude": _num(0, excl=True),
                    "airspeed": _num(8, 35),
                    **dict.fromkeys(("heading", *INITIAL_POSITION), NUM),
                }
            ),
            "wind": _obj({"north": NUM, "east": NUM, "down": NUM}),
            "turbulence": {
                "oneOf": [
                    {"enum": ["none", "light", "moderate", "severe"]},
                    _obj(
                        {
                            "level": {"enum": ["none", "light", "moderate", "severe"]},
                            "wind_speed_20ft": _num(0, 30),
                            "severity": {"type": "integer", "minimum": 0, "maximum": 7},
                        }
                    ),
                ]
            },
            "mission": _obj(
                {
                    "commands": {"type": "array", "items": command},
                    "waypoints": {"type": "array", "items": waypoint},
                    "waypoint_start": _num(0),
                    "acceptance_radius": _num(0, excl=True),
                    "loop": {"type": "boolean"},
                }
            ),
            "limits": _obj(
                {
                    k: (NUM if k == "ground_elevation" else _num(0, excl=True))
                    for k in (
                        "ground_elevation",
                        "alpha_max",
                        "stall_time",
                        "airspeed_min",
                        "airspeed_time",
                        "phi_max",
                        "theta_max",
                    )
                }
            ),
        }
    )
    assert set(flight["properties"]) == set(FLIGHT_KEYS)
    persistence = _obj(
        {
            "kind": {"const": "persistence"},
            "k": {"type": "integer", "minimum": 1, "description": "samples out of band ..."},
            "n": {"type": "integer", "minimum": 1, "description": "... among the last n"},
        },
        ("kind",),
    )
    cusum = _obj(
        {
            "kind": {"const": "cusum"},
            "drift": _num(0, excl=True, description="in units of the per-sample threshold"),
            "h": _num(0, excl=True, description="alarm level [threshold x s]"),
        },
        ("kind",),
    )
    thresholds = _obj(
        {
            "false_alarm_budget": _num(
                0, 1, excl=True, description="per-sample exceedance probability of the bank"
            ),
            "calibration_flights": {"type": "integer", "minimum": 1, "maximum": 200},
            "quantile": {"enum": list(QUANTILE_METHODS)},
            "margin": _num(1, 10),
            "settling": _num(0, 3600, description="[s] skipped at the start (residual transients)"),
            "baseline": _num(
                0, 3600, description="[s] after settling over which each flight tares its residuals"
            ),
            "drift_limit": _num(
                0,
                excl=True,
                description="drift across calibration flights / noise above which a residual is not used",
            ),
            "filter": {"oneOf": [{"enum": list(FILTER_KINDS)}, persistence, cusum]},
            "lowpass": _num(
                0,
                60,
                description="[s] time constant of a causal first-order low-pass on every residual (0: off)",
            ),
        }
    )
    assert set(thresholds["properties"]) == set(THRESHOLD_KEYS)
    inline = _obj(
        {
            "mso": {"type": "array", "items": {"type": "string"}, "minItems": 2},
            "residual": {"type": "string"},
            "name": {"type": "string"},
        },
        ("mso", "residual"),
    )
    assert set(inline["properties"]) == set(INLINE_KEYS)
    fdi = _obj(
        {
            "parameter_error": _num(0, 1, description="FDI parameters off by up to this fraction"),
            "bank": {
                "oneOf": [
                    {"enum": [k for k in BANK_KINDS if k != "list"]},
                    {"type": "array", "minItems": 1, "items": {"oneOf": [{"type": "string"}, inline]}},
                ]
            },
            "thresholds": thresholds,
            "integrator": {"enum": list(INTEGRATORS)},
            "binding": {"type": "object", "additionalProperties": {"type": "string"}},
        }
    )
    assert set(fdi["properties"]) == set(FDI_KEYS)
    top = _obj(
        {
            "name": {"type": "string", "description": "folder name of the results"},
            "description": {"type": "string"},
            "seed": {"type": "integer", "minimum": 0, "description": "root seed"},
            "aircraft": {"type": "string"},
            "model": {"type": "string", "description": "packaged model name or a path relative to the file"},
            "flight": flight,
            "sensors": _obj({name: sensor for name in SENSOR_TYPES}),
            "faults": {"type": ["array", "null"], "items": fault},
            "fdi": fdi,
        },
        ("flight",),
    )
    assert set(top["properties"]) == set(SCENARIO_KEYS)
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "fdi-testbed scenario",
        **top,
    }


_TYPES = {
    "object": dict,
    "array": list,
    "string": str,
    "boolean": bool,
    "null": type(None),
}


def _is_type(value: Any, t: str) -> bool:
    if t == "number":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if t == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, _TYPES[t])


def validate(value: Any, schema: dict[str, Any], path: str = "") -> list[str]:
    """Errors of ``value`` against ``schema`` (the subset of JSON Schema used above)."""
    where = path or "<top level>"
    errors: list[str] = []
    if "oneOf" in schema:
        n_ok = sum(not validate(value, s, path) for s in schema["oneOf"])
        if n_ok != 1:
            errors.append(f"{where}: matches {n_ok} of the allowed forms, expected exactly one")
        return errors
    if "const" in schema and value != schema["const"]:
        return [f"{where}: must be {schema['const']!r}"]
    if "enum" in schema and value not in schema["enum"]:
        return [f"{where}: {value!r} is not one of {schema['enum']}"]
    types = schema.get("type")
    if types is not None:
        types = [types] if isinstance(types, str) else types
        if not any(_is_type(value, t) for t in types):
            return [f"{where}: expected {' or '.join(types)}, got {type(value).__name__}"]
    if _is_type(value, "number"):
        if "minimum" in schema and value < schema["minimum"]:
            errors.append(f"{where}: {value} < {schema['minimum']}")
        if "exclusiveMinimum" in schema and value <= schema["exclusiveMinimum"]:
            errors.append(f"{where}: {value} <= {schema['exclusiveMinimum']}")
        if "maximum" in schema and value > schema["maximum"]:
            errors.append(f"{where}: {value} > {schema['maximum']}")
    if isinstance(value, dict):
        props = schema.get("properties", {})
        for key in schema.get("required", ()):
            if key not in value:
                errors.append(f"{where}: missing required key '{key}'")
        for key, v in value.items():
            sub = f"{path}.{key}" if path else str(key)
            if key in props:
                errors.extend(validate(v, props[key], sub))
            elif schema.get("additionalProperties") is False:
                errors.append(f"{sub}: unknown key")
            elif isinstance(schema.get("additionalProperties"), dict):
                errors.extend(validate(v, schema["additionalProperties"], sub))
    if isinstance(value, list):
        if len(value) < schema.get("minItems", 0):
            errors.append(f"{where}: needs at least {schema['minItems']} items")
        if "items" in schema:
            for i, item in enumerate(value):
                errors.extend(validate(item, schema["items"], f"{path}[{i}]"))
    return errors
