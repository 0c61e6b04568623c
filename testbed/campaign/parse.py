"""Campaign YAML -> :class:`~testbed.campaign.config.Campaign` (parsed once, validated).

Every problem is a :class:`~testbed.campaign.config.CampaignError` (a ``ScenarioError``)
``file:line: key.path: message``; unknown keys get a did-you-mean suggestion. Ranges are
checked against the base scenario at their extremes: an onset inside the FDI settling and
tare windows, a magnitude the fault kind does not accept, a wind beyond the envelope or an
unknown turbulence level is reported where it is written.

Format::

    name: prop_blade_mc
    description: ...
    base: ../prop_blade.yaml           # a scenario file, relative to this file
    thresholds: {lowpass: 1.0}         # optional: overrides of the base's fdi.thresholds
    root_seed: 20240617
    runs: {faulty: 150, fault_free: 50}
    calibration:
      fdi_units: 4                     # FDI units: each draws its parameter errors once
      flights: 16                      # fault-free calibration flights per unit (default: the
                                       # base's fdi.thresholds.calibration_flights)
    faults:                            # one family is drawn per faulty run (by weight)
      - kind: propeller_damage
        target: propeller              # optional when the kind has one target
        magnitude: [0.05, 0.1, 0.2]    # a value, a list to pick from, or {uniform: [lo, hi]}
        onset: {uniform: [20.0, 32.0]}
        profile: step                  # or {shape: ramp, duration: 3}
        weight: 1.0
        bins: [0.0, 0.15, 0.25, 0.5]   # optional magnitude bin edges
    dispersions:
      wind: {speed: {uniform: [0, 3]}, direction: {uniform: [0, 6.283185]}}  # towards, rad
      turbulence: [none, light]        # levels, or a Dryden intensity range:
                                       # {level: light, wind_speed_20ft: {uniform: [0, 4]}, severity: 3}
      parameter_error: 0.1             # FDI parameter margin e (per unit): factors U[1 - e, 1 + e]
      sensors: {bias_scale: {uniform: [0.5, 1.5]}, noise_scale: 1.0}
    statistics:
      confidence: 0.95
      multipliers: {from: 0.5, to: 5.0, count: 48}   # ROC sweep (geometric), or a list
    executor: {kind: process, workers: null}          # or {kind: dask, scheduler: tcp://host:8786}
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from fdi.errors import did_you_mean
from fdi.yamlio import KeyPath, YamlDoc, check_mapping, expect_number, load_yaml, parse_yaml
from testbed.errors import ScenarioError
from testbed.scenario import Scenario, load_scenario
from testbed.scenario.parse import THRESHOLD_KEYS, threshold_policy
from testbed.truth import FAULT_KINDS, Profile, Turbulence, Wind
from testbed.truth.config import TURBULENCE_LEVELS
from testbed.truth.faults import PROFILE_SHAPES, FaultSpec, fault_class

from .config import (
    EXECUTOR_KINDS,
    Campaign,
    CampaignError,
    Choice,
    Dispersion,
    Dispersions,
    ExecutorConfig,
    FaultFamily,
    Fixed,
    StatisticsConfig,
    TurbulenceDispersion,
    Uniform,
    WindDispersion,
)

E = CampaignError
CAMPAIGN_KEYS = (
    "name",
    "description",
    "base",
    "thresholds",
    "root_seed",
    "runs",
    "calibration",
    "faults",
    "dispersions",
    "statistics",
    "executor",
)
RUNS_KEYS = ("faulty", "fault_free")
CALIBRATION_KEYS = ("flights", "fdi_units")
FAMILY_KEYS = ("kind", "target", "magnitude", "onset", "profile", "weight", "bins")
PROFILE_KEYS = ("shape", "duration", "period", "duty")
DISPERSION_KEYS = ("wind", "turbulence", "parameter_error", "sensors")
WIND_KEYS = ("speed", "direction")
TURBULENCE_KEYS = ("level", "wind_speed_20ft", "severity")
SENSOR_SCALE_KEYS = ("bias_scale", "noise_scale")
STATISTICS_KEYS = ("confidence", "multipliers")
SWEEP_KEYS = ("from", "to", "count")
EXECUTOR_KEYS = ("kind", "workers", "scheduler")
RANGE_KEYS = ("uniform",)


def _get(doc: YamlDoc, path: KeyPath) -> Any:
    node: Any = doc.data
    for part in path:
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def _int(doc: YamlDoc, value: Any, path: KeyPath, *, minimum: int, maximum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise doc.fail(E, path, f"expected an integer, got {value!r}")
    if not minimum <= value <= maximum:
        raise doc.fail(E, path, f"must be within [{minimum}, {maximum}], got {value}")
    return value


def _check(doc: YamlDoc, path: KeyPath, build: Any) -> Any:
    """Run ``build``; a ScenarioError it raises is re-raised located at ``path``."""
    try:
        return build()
    except ScenarioError as exc:
        msg = str(exc)
        raise doc.fail(E, path, msg) from None


# --------------------------------------------------------------------------- dispersions


def dispersion(
    doc: YamlDoc,
    value: Any,
    path: KeyPath,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    labels: tuple[str, ...] | None = None,
) -> Dispersion:
    """A value, a list to pick from, or ``{uniform: [low, high]}``.

    ``labels`` makes it categorical (strings from ``labels``); otherwise numbers within
    ``[minimum, maximum]``.
    """

    def item(v: Any, p: KeyPath) -> float | str:
        if labels is not None:
            if not isinstance(v, str) or v not in labels:
                raise doc.fail(
                    E, p, f"unknown value {v!r}{did_you_mean(str(v), labels)}; allowed: {', '.join(labels)}"
                )
            return v
        return expect_number(doc, v, p, error=E, minimum=minimum, maximum=maximum)

    if isinstance(value, list):
        if not value:
            raise doc.fail(E, path, "an empty list: give at least one value")
        return Choice(tuple(item(v, (*path, i)) for i, v in enumerate(value)))
    if isinstance(value, dict):
        if labels is not None:
            raise doc.fail(E, path, "a categorical dispersion takes a value or a list, not a range")
        m = check_mapping(doc, value, path, allowed=RANGE_KEYS, required=("uniform",), error=E)
        r = m["uniform"]
        if not isinstance(r, list) or len(r) != 2:
            raise doc.fail(E, (*path, "uniform"), f"expected [low, high], got {r!r}")
        lo, hi = item(r[0], (*path, "uniform", 0)), item(r[1], (*path, "uniform", 1))
        assert isinstance(lo, float) and isinstance(hi, float)
        if lo > hi:
            raise doc.fail(E, (*path, "uniform"), f"low ({lo:g}) must be <= high ({hi:g})")
        return Uniform(lo, hi)
    if value is None:
        raise doc.fail(E, path, "expected a value, a list or {uniform: [low, high]}")
    return Fixed(item(value, path))


# --------------------------------------------------------------------------- parts


def _profile(doc: YamlDoc, value: Any, path: KeyPath) -> Profile:
    if value is None:
        return Profile()
    if isinstance(value, str):
        if value not in PROFILE_SHAPES:
            raise doc.fail(E, path, f"unknown profile '{value}'{did_you_mean(value, PROFILE_SHAPES)}")
        return _check(doc, path, lambda: Profile(shape=value))  # type: ignore[arg-type]
    m = check_mapping(doc, value, path, allowed=PROFILE_KEYS, required=("shape",), error=E)
    shape = m["shape"]
    if not isinstance(shape, str) or shape not in PROFILE_SHAPES:
        raise doc.fail(
            E, (*path, "shape"), f"unknown profile {shape!r}{did_you_mean(str(shape), PROFILE_SHAPES)}"
        )
    kw = {
        k: expect_number(doc, m[k], (*path, k), error=E, minimum=0.0, strict_min=True)
        for k in ("duration", "period", "duty")
        if k in m
    }
    return _check(doc, path, lambda: Profile(shape=shape, **kw))  # type: ignore[arg-type]


def _family(doc: YamlDoc, value: Any, path: KeyPath, *, live_from: float, duration: float) -> FaultFamily:
    m = check_mapping(doc, value, path, allowed=FAMILY_KEYS, required=("kind", "magnitude", "onset"), error=E)
    kind = m["kind"]
    if not isinstance(kind, str) or kind not in FAULT_KINDS:
        raise doc.fail(
            E,
            (*path, "kind"),
            f"unknown fault kind {kind!r}{did_you_mean(str(kind), FAULT_KINDS)}; allowed: {', '.join(FAULT_KINDS)}",
        )
    cls = fault_class(kind)
    target = m.get("target", cls.default_target)
    allowed = cls.allowed_targets()
    if target is None:
        raise doc.fail(E, path, f"fault '{kind}' needs a target; allowed: {', '.join(allowed)}")
    if not isinstance(target, str) or target not in allowed:
        raise doc.fail(
            E,
            (*path, "target"),
            f"unknown target {target!r} for '{kind}'{did_you_mean(str(target), allowed)}",
        )
    magnitude = dispersion(doc, m["magnitude"], (*path, "magnitude"))
    onset = dispersion(doc, m["onset"], (*path, "onset"), minimum=0.0)
    for t in onset.values():
        assert isinstance(t, float)
        if t < live_from:
            raise doc.fail(
                E,
                (*path, "onset"),
                f"onset {t:g} s is inside the base scenario's FDI settling and tare windows ({live_from:g} s)",
            )
        if t >= duration:
            raise doc.fail(E, (*path, "onset"), f"onset {t:g} s is not inside the flight ({duration:g} s)")
    profile = _profile(doc, m.get("profile"), (*path, "profile"))
    for x in magnitude.values():
        assert isinstance(x, float)
        _check(
            doc,
            (*path, "magnitude"),
            lambda x=x: FaultSpec(kind=kind, target=target, start=live_from, magnitude=x, profile=profile),
        )
    weight = 1.0
    if "weight" in m:
        weight = expect_number(doc, m["weight"], (*path, "weight"), error=E, minimum=0.0, strict_min=True)
    bins = None
    if "bins" in m:
        b = m["bins"]
        if not isinstance(b, list) or len(b) < 2:
            raise doc.fail(E, (*path, "bins"), "expected a list of at least two bin edges")
        bins = tuple(expect_number(doc, v, (*path, "bins", i), error=E) for i, v in enumerate(b))
        if list(bins) != sorted(set(bins)):
            raise doc.fail(E, (*path, "bins"), "bin edges must be strictly increasing")
    return _check(
        doc,
        path,
        lambda: FaultFamily(
            kind=kind,
            target=target,
            magnitude=magnitude,
            onset=onset,
            profile=profile,
            weight=weight,
            bins=bins,
        ),
    )


def _turbulence(doc: YamlDoc, value: Any, path: KeyPath) -> TurbulenceDispersion:
    if not isinstance(value, dict):
        level = dispersion(doc, value, path, labels=TURBULENCE_LEVELS)
        for lv in level.values():
            _check(doc, path, lambda lv=lv: Turbulence(level=lv))
        return TurbulenceDispersion(level=level)
    m = check_mapping(doc, value, path, allowed=TURBULENCE_KEYS, required=("wind_speed_20ft",), error=E)
    level = dispersion(doc, m.get("level", "light"), (*path, "level"), labels=TURBULENCE_LEVELS)
    wind = dispersion(doc, m["wind_speed_20ft"], (*path, "wind_speed_20ft"), minimum=0.0, maximum=30.0)
    severity = None
    if "severity" in m:
        severity = _int(doc, m["severity"], (*path, "severity"), minimum=0, maximum=7)
    for lv in level.values():
        for w in wind.values():
            _check(
                doc,
                path,
                lambda lv=lv, w=w: Turbulence(level=lv, wind_speed_20ft=float(w), severity=severity),
            )
    return TurbulenceDispersion(level=level, wind_speed_20ft=wind, severity=severity)


def _dispersions(doc: YamlDoc, value: Any, path: KeyPath) -> Dispersions:
    m = check_mapping(doc, value, path, allowed=DISPERSION_KEYS, error=E)
    kw: dict[str, Any] = {}
    if "wind" in m:
        w = check_mapping(doc, m["wind"], (*path, "wind"), allowed=WIND_KEYS, required=("speed",), error=E)
        speed = dispersion(doc, w["speed"], (*path, "wind", "speed"), minimum=0.0)
        for s in speed.values():
            _check(doc, (*path, "wind", "speed"), lambda s=s: Wind(north=float(s)))
        direction = (
            dispersion(
                doc, w["direction"], (*path, "wind", "direction"), minimum=-4 * math.pi, maximum=4 * math.pi
            )
            if "direction" in w
            else Fixed(0.0)
        )
        kw["wind"] = WindDispersion(speed=speed, direction=direction)
    if "turbulence" in m:
        kw["turbulence"] = _turbulence(doc, m["turbulence"], (*path, "turbulence"))
    if "parameter_error" in m:
        pe = dispersion(doc, m["parameter_error"], (*path, "parameter_error"), minimum=0.0, maximum=0.99)
        kw["parameter_error"] = pe
    if "sensors" in m:
        scales = check_mapping(doc, m["sensors"], (*path, "sensors"), allowed=SENSOR_SCALE_KEYS, error=E)
        for k in SENSOR_SCALE_KEYS:
            if k in scales:
                kw[k] = dispersion(doc, scales[k], (*path, "sensors", k), minimum=0.0, maximum=100.0)
    return Dispersions(**kw)


def _statistics(doc: YamlDoc, value: Any, path: KeyPath) -> StatisticsConfig:
    m = check_mapping(doc, value, path, allowed=STATISTICS_KEYS, error=E)
    kw: dict[str, Any] = {}
    if "confidence" in m:
        c = expect_number(doc, m["confidence"], (*path, "confidence"), error=E, minimum=0.5)
        if not c < 1:
            raise doc.fail(E, (*path, "confidence"), f"must be < 1, got {c:g}")
        kw["confidence"] = c
    if "multipliers" in m:
        v = m["multipliers"]
        p = (*path, "multipliers")
        if isinstance(v, list):
            if not v:
                raise doc.fail(E, p, "an empty list")
            kw["multipliers"] = tuple(
                expect_number(doc, x, (*p, i), error=E, minimum=0.0, strict_min=True) for i, x in enumerate(v)
            )
        else:
            s = check_mapping(doc, v, p, allowed=SWEEP_KEYS, required=SWEEP_KEYS, error=E)
            a = expect_number(doc, s["from"], (*p, "from"), error=E, minimum=0.0, strict_min=True)
            b = expect_number(doc, s["to"], (*p, "to"), error=E, minimum=a, strict_min=True)
            n = _int(doc, s["count"], (*p, "count"), minimum=2, maximum=10_000)
            kw["multipliers"] = tuple(round(a * (b / a) ** (k / (n - 1)), 9) for k in range(n))
    return _check(doc, path, lambda: StatisticsConfig(**kw))


def _executor(doc: YamlDoc, value: Any, path: KeyPath) -> ExecutorConfig:
    m = check_mapping(doc, value, path, allowed=EXECUTOR_KEYS, error=E)
    kind = m.get("kind", "process")
    if kind not in EXECUTOR_KINDS:
        raise doc.fail(
            E, (*path, "kind"), f"unknown executor {kind!r}{did_you_mean(str(kind), EXECUTOR_KINDS)}"
        )
    workers = m.get("workers")
    if workers is not None:
        workers = _int(doc, workers, (*path, "workers"), minimum=1, maximum=100_000)
    scheduler = m.get("scheduler")
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler):
        raise doc.fail(E, (*path, "scheduler"), f"expected tcp://HOST:PORT or 'local', got {scheduler!r}")
    return _check(doc, path, lambda: ExecutorConfig(kind=kind, workers=workers, scheduler=scheduler))


# --------------------------------------------------------------------------- all


def _threshold_overrides(doc: YamlDoc, value: Any, base: Scenario) -> Scenario:
    """The base scenario with the keys given under ``thresholds`` replaced (same checks as a
    scenario's ``fdi.thresholds``); the others keep the base's values."""
    given = check_mapping(doc, value, ("thresholds",), allowed=THRESHOLD_KEYS, error=E)
    try:
        parsed = threshold_policy(doc, given, ("thresholds",))
        policy = replace(base.fdi.thresholds, **{k: getattr(parsed, k) for k in given})
    except ScenarioError as exc:
        raise E(str(exc)) from None
    return replace(base, fdi=replace(base.fdi, thresholds=policy))


def parse_campaign(doc: YamlDoc, *, base_dir: Path | None = None) -> Campaign:
    """A validated :class:`Campaign` from a parsed YAML document (``base`` is resolved
    against ``base_dir``, default the document's folder)."""
    top = check_mapping(doc, doc.data, (), allowed=CAMPAIGN_KEYS, required=("base", "root_seed"), error=E)
    src = Path(doc.source)
    folder = base_dir if base_dir is not None else src.parent
    name = top.get("name", src.stem)
    if not isinstance(name, str) or not name or "/" in name or name.startswith("."):
        raise doc.fail(E, ("name",), f"expected a plain name (used as a folder name), got {name!r}")
    description = top.get("description", "")
    if not isinstance(description, str):
        raise doc.fail(E, ("description",), f"expected text, got {type(description).__name__}")
    b = top["base"]
    if not isinstance(b, str) or not b:
        raise doc.fail(E, ("base",), f"expected a scenario file, got {b!r}")
    base_path = Path(b) if Path(b).is_absolute() else folder / b
    if not base_path.is_file():
        near = [p.name for p in base_path.parent.glob("*.yaml")] if base_path.parent.is_dir() else []
        raise doc.fail(
            E, ("base",), f"scenario file not found: {base_path}{did_you_mean(base_path.name, near)}"
        )
    try:
        base = load_scenario(base_path)
    except ScenarioError as exc:
        raise doc.fail(E, ("base",), f"the base scenario is invalid: {exc}") from None
    if "thresholds" in top:
        base = _threshold_overrides(doc, top["thresholds"], base)
    root_seed = _int(doc, top["root_seed"], ("root_seed",), minimum=0, maximum=2**63 - 1)
    runs = check_mapping(doc, top.get("runs"), ("runs",), allowed=RUNS_KEYS, error=E)
    faulty = _int(doc, runs.get("faulty", 0), ("runs", "faulty"), minimum=0, maximum=99_999)
    fault_free = _int(doc, runs.get("fault_free", 0), ("runs", "fault_free"), minimum=0, maximum=99_999)
    if faulty + fault_free == 0:
        raise doc.fail(E, ("runs",), "a campaign needs at least one run (runs.faulty or runs.fault_free)")
    cal = check_mapping(doc, top.get("calibration"), ("calibration",), allowed=CALIBRATION_KEYS, error=E)
    flights = _int(
        doc,
        cal.get("flights", base.fdi.thresholds.calibration_flights),
        ("calibration", "flights"),
        minimum=1,
        maximum=1000,
    )
    units = _int(doc, cal.get("fdi_units", 1), ("calibration", "fdi_units"), minimum=1, maximum=1000)
    fam_list = top.get("faults", [])
    if not isinstance(fam_list, list):
        raise doc.fail(E, ("faults",), f"expected a list of fault families, got {type(fam_list).__name__}")
    if faulty and not fam_list:
        raise doc.fail(E, ("faults",), "faulty runs need at least one fault family")
    live = base.fdi.thresholds.live_from
    families = tuple(
        _family(doc, f, ("faults", i), live_from=live, duration=base.truth.duration)
        for i, f in enumerate(fam_list)
    )
    labels = [f.label for f in families]
    if len(set(labels)) != len(labels):
        raise doc.fail(E, ("faults",), f"a fault family (kind:target) is listed twice: {labels}")
    dispersions = _dispersions(doc, top.get("dispersions"), ("dispersions",))
    statistics = _statistics(doc, top.get("statistics"), ("statistics",))
    executor = _executor(doc, top.get("executor"), ("executor",))
    return _check(
        doc,
        (),
        lambda: Campaign(
            name=name,
            description=" ".join(description.split()),
            base=base,
            root_seed=root_seed,
            faulty_runs=faulty,
            fault_free_runs=fault_free,
            calibration_flights=flights,
            faults=families,
            fdi_units=units,
            dispersions=dispersions,
            statistics=statistics,
            executor=executor,
            source=src,
        ),
    )


def load_campaign(path: str | Path) -> Campaign:
    """Read and validate a campaign file.

    Raises
    ------
    CampaignError
        ``file:line: key.path: message`` for the first problem (missing file, malformed
        YAML, unknown key, a dispersion outside what the base scenario or the fault kind
        accepts).
    """
    p = Path(path)
    if p.is_dir():
        raise CampaignError(f"{p}: is a folder, expected a campaign YAML file")
    return parse_campaign(load_yaml(p, error=E))


def campaign_from_text(text: str, *, source: str = "<campaign>", base_dir: Path | None = None) -> Campaign:
    """Parse campaign YAML given as text (tests, notebooks)."""
    return parse_campaign(parse_yaml(text, source, error=E), base_dir=base_dir or Path.cwd())
