"""Scenario YAML -> :class:`~testbed.scenario.config.Scenario` (parsed once, validated).

Every problem is a :class:`~fdi.errors.ScenarioError` ``file:line: key.path: message``; unknown
keys get a did-you-mean suggestion. The ``flight``, ``sensors`` and ``faults`` sections are
parsed by :mod:`testbed.truth.config_yaml`; this module owns the top level and ``fdi``.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from fdi.errors import did_you_mean
from fdi.yamlio import KeyPath, YamlDoc, check_mapping, expect_number, load_yaml, parse_yaml
from testbed.errors import ScenarioError
from testbed.truth import parse_truth_config
from testbed.truth.channels import LOG_CHANNELS
from testbed.truth.parameters import AIRCRAFT_ROOT, DEFAULT_AIRCRAFT

from .config import (
    BANK_KINDS,
    FILTER_KINDS,
    INTEGRATORS,
    QUANTILE_METHODS,
    BankChoice,
    Cusum,
    FdiConfig,
    InlineGenerator,
    Persistence,
    Scenario,
    ThresholdPolicy,
)

#: Top-level keys of a scenario file.
SCENARIO_KEYS = ("name", "description", "seed", "aircraft", "model", "flight", "sensors", "faults", "fdi")
FDI_KEYS = ("parameter_error", "bank", "thresholds", "integrator", "binding")
THRESHOLD_KEYS = (
    "false_alarm_budget",
    "calibration_flights",
    "quantile",
    "margin",
    "settling",
    "baseline",
    "drift_limit",
    "filter",
    "lowpass",
)
FILTER_KEYS = {"persistence": ("kind", "k", "n"), "cusum": ("kind", "drift", "h")}
INLINE_KEYS = ("mso", "residual", "name")
#: Folder of the packaged FDI models (``model: fixed_wing_uav`` means ``fdi/models/fixed_wing_uav.yaml``).
MODELS_ROOT = Path(__file__).resolve().parents[2] / "fdi" / "models"
DEFAULT_MODEL = "fixed_wing_uav"

E = ScenarioError
T = TypeVar("T")


def bank_file(model: Path) -> Path:
    """The shipped bank file of a model: ``<model>.bank.json`` next to the model file."""
    return model.with_name(f"{model.stem}.bank.json")


def _located(doc: YamlDoc, path: KeyPath, build: Callable[[], T]) -> T:
    try:
        return build()
    except ScenarioError as exc:
        raise doc.fail(E, path, str(exc)) from None


def _int(doc: YamlDoc, value: Any, path: KeyPath, *, minimum: int, maximum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise doc.fail(E, path, f"expected an integer, got {value!r}")
    if not minimum <= value <= maximum:
        raise doc.fail(E, path, f"must be within [{minimum}, {maximum}], got {value}")
    return value


def _choice(doc: YamlDoc, value: Any, path: KeyPath, allowed: tuple[str, ...], what: str) -> str:
    if not isinstance(value, str) or value not in allowed:
        raise doc.fail(
            E,
            path,
            f"unknown {what} {value!r}{did_you_mean(str(value), allowed)}; allowed: {', '.join(allowed)}",
        )
    return value


# --------------------------------------------------------------------------- top level


def _aircraft(doc: YamlDoc, value: Any) -> str:
    if value is None:
        return DEFAULT_AIRCRAFT
    if not isinstance(value, str):
        raise doc.fail(E, ("aircraft",), f"expected an aircraft name, got {value!r}")
    known = sorted(p.name for p in AIRCRAFT_ROOT.iterdir() if (p / f"{p.name}.xml").is_file())
    if value not in known:
        raise doc.fail(E, ("aircraft",), f"unknown aircraft '{value}'{did_you_mean(value, known)}")
    return value


def resolve_model(value: str, base: Path) -> Path:
    """``fixed_wing_uav`` -> the packaged model; anything with a suffix or a slash -> a path
    relative to the scenario file's folder."""
    if "/" not in value and "." not in value:
        return MODELS_ROOT / f"{value}.yaml"
    p = Path(value)
    return p if p.is_absolute() else (base / p)


def _model(doc: YamlDoc, value: Any, base: Path) -> Path:
    if value is None:
        value = DEFAULT_MODEL
    if not isinstance(value, str) or not value:
        raise doc.fail(E, ("model",), f"expected a model name or file, got {value!r}")
    path = resolve_model(value, base)
    if not path.is_file():
        hint = ""
        if path.parent == MODELS_ROOT:
            known = sorted(p.stem for p in MODELS_ROOT.glob("*.yaml"))
            hint = did_you_mean(value, known)
        raise doc.fail(E, ("model",), f"model file not found: {path}{hint}")
    return path.resolve()


# --------------------------------------------------------------------------- fdi


def _filter(doc: YamlDoc, value: Any, path: KeyPath) -> Persistence | Cusum:
    if value is None:
        return Persistence()
    if isinstance(value, str):
        kind = _choice(doc, value, path, FILTER_KINDS, "temporal filter")
        return Persistence() if kind == "persistence" else Cusum()
    if not isinstance(value, dict):
        raise doc.fail(E, path, f"expected a filter kind or mapping, got {type(value).__name__}")
    kind = _choice(doc, value.get("kind"), (*path, "kind"), FILTER_KINDS, "temporal filter")
    m = check_mapping(doc, value, path, allowed=FILTER_KEYS[kind], required=("kind",), error=E)
    if kind == "persistence":
        kw: dict[str, Any] = {
            k: _int(doc, m[k], (*path, k), minimum=1, maximum=100_000) for k in ("k", "n") if k in m
        }
        if kw.get("k", Persistence.k) > kw.get("n", Persistence.n):
            raise doc.fail(E, (*path, "k"), f"k ({kw.get('k', Persistence.k)}) must be <= n")
        return _located(doc, path, lambda: Persistence(**kw))
    kw = {
        k: expect_number(doc, m[k], (*path, k), error=E, minimum=0.0, strict_min=True)
        for k in ("drift", "h")
        if k in m
    }
    return _located(doc, path, lambda: Cusum(**kw))


def threshold_policy(doc: YamlDoc, value: Any, path: KeyPath) -> ThresholdPolicy:
    """A validated :class:`ThresholdPolicy` from a ``thresholds`` mapping (defaults for the rest)."""
    m = check_mapping(doc, value, path, allowed=THRESHOLD_KEYS, error=E)
    kw: dict[str, Any] = {}
    if "false_alarm_budget" in m:
        x = expect_number(doc, m["false_alarm_budget"], (*path, "false_alarm_budget"), error=E, minimum=0.0)
        if not 0 < x < 1:
            raise doc.fail(E, (*path, "false_alarm_budget"), f"must be in (0, 1), got {x:g}")
        kw["false_alarm_budget"] = x
    if "calibration_flights" in m:
        kw["calibration_flights"] = _int(
            doc, m["calibration_flights"], (*path, "calibration_flights"), minimum=1, maximum=200
        )
    if "quantile" in m:
        kw["quantile"] = _choice(doc, m["quantile"], (*path, "quantile"), QUANTILE_METHODS, "quantile method")
    if "margin" in m:
        kw["margin"] = expect_number(doc, m["margin"], (*path, "margin"), error=E, minimum=1.0, maximum=10.0)
    for key in ("settling", "baseline"):
        if key in m:
            kw[key] = expect_number(doc, m[key], (*path, key), error=E, minimum=0.0, maximum=3600.0)
    if "drift_limit" in m:
        kw["drift_limit"] = expect_number(
            doc, m["drift_limit"], (*path, "drift_limit"), error=E, minimum=0.0, strict_min=True
        )
    if "lowpass" in m:
        kw["lowpass"] = expect_number(
            doc, m["lowpass"], (*path, "lowpass"), error=E, minimum=0.0, maximum=60.0
        )
    kw["filter"] = _filter(doc, m.get("filter"), (*path, "filter"))
    return _located(doc, path, lambda: ThresholdPolicy(**kw))


def _names(doc: YamlDoc, value: Any, path: KeyPath) -> tuple[str, ...]:
    if not isinstance(value, list) or not value or not all(isinstance(v, str) and v for v in value):
        raise doc.fail(E, path, f"expected a non-empty list of equation names, got {value!r}")
    if len(set(value)) != len(value):
        raise doc.fail(E, path, "lists an equation twice")
    return tuple(value)


def _bank(doc: YamlDoc, value: Any, path: KeyPath) -> BankChoice:
    if value is None:
        return BankChoice()
    if isinstance(value, str):
        kind = _choice(doc, value, path, tuple(k for k in BANK_KINDS if k != "list"), "bank")
        return BankChoice(kind=kind)  # type: ignore[arg-type]
    if not isinstance(value, list) or not value:
        raise doc.fail(E, path, "expected 'selected', 'all' or a non-empty list of generators")
    names: list[str] = []
    inline: list[InlineGenerator] = []
    for i, item in enumerate(value):
        p = (*path, i)
        if isinstance(item, str):
            if item in names:
                raise doc.fail(E, p, f"generator '{item}' is listed twice")
            names.append(item)
            continue
        g = check_mapping(doc, item, p, allowed=INLINE_KEYS, required=("mso", "residual"), error=E)
        mso = _names(doc, g["mso"], (*p, "mso"))
        res = g["residual"]
        if not isinstance(res, str) or res not in mso:
            raise doc.fail(E, (*p, "residual"), f"must be one of the mso's equations, got {res!r}")
        name = g.get("name")
        if name is not None and (not isinstance(name, str) or not name):
            raise doc.fail(E, (*p, "name"), f"expected a name, got {name!r}")
        inline.append(InlineGenerator(mso=mso, residual=res, name=name))
    return _located(doc, path, lambda: BankChoice(kind="list", names=tuple(names), inline=tuple(inline)))


def _binding(doc: YamlDoc, value: Any, path: KeyPath) -> tuple[tuple[str, str], ...]:
    if value is None:
        return ()
    if not isinstance(value, dict):
        raise doc.fail(
            E, path, f"expected a mapping model variable -> log channel, got {type(value).__name__}"
        )
    out = []
    for var, channel in value.items():
        p = (*path, str(var))
        if not isinstance(channel, str) or channel not in LOG_CHANNELS:
            raise doc.fail(
                E,
                p,
                f"model variable '{var}' is bound to log channel {channel!r}, which the flight log does not "
                f"have{did_you_mean(str(channel), LOG_CHANNELS)}",
            )
        out.append((str(var), channel))
    return tuple(sorted(out))


def parse_fdi(doc: YamlDoc, path: KeyPath = ("fdi",)) -> FdiConfig:
    """The ``fdi`` section."""
    m = check_mapping(doc, doc_get(doc, path), path, allowed=FDI_KEYS, error=E)
    kw: dict[str, Any] = {}
    if "parameter_error" in m:
        x = expect_number(doc, m["parameter_error"], (*path, "parameter_error"), error=E, minimum=0.0)
        if x >= 1:
            raise doc.fail(E, (*path, "parameter_error"), f"must be < 1 (a fraction), got {x:g}")
        kw["parameter_error"] = x
    if "integrator" in m:
        kw["integrator"] = _choice(doc, m["integrator"], (*path, "integrator"), INTEGRATORS, "integrator")
    kw["bank"] = _bank(doc, m.get("bank"), (*path, "bank"))
    kw["thresholds"] = threshold_policy(doc, m.get("thresholds"), (*path, "thresholds"))
    kw["binding"] = _binding(doc, m.get("binding"), (*path, "binding"))
    return _located(doc, path, lambda: FdiConfig(**kw))


def doc_get(doc: YamlDoc, path: KeyPath) -> Any:
    node: Any = doc.data
    for part in path:
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


# --------------------------------------------------------------------------- all


def parse_scenario(doc: YamlDoc, *, base: Path | None = None) -> Scenario:
    """A validated :class:`Scenario` from a parsed YAML document.

    ``base`` is the folder relative model paths are resolved against (default: the
    document's folder).
    """
    top = check_mapping(doc, doc.data, (), allowed=SCENARIO_KEYS, required=("flight",), error=E)
    src = Path(doc.source)
    base = base if base is not None else src.parent
    name = top.get("name", src.stem)
    if not isinstance(name, str) or not name or "/" in name or name.startswith("."):
        raise doc.fail(E, ("name",), f"expected a plain name (used as a folder name), got {name!r}")
    description = top.get("description", "")
    if not isinstance(description, str):
        raise doc.fail(E, ("description",), f"expected text, got {type(description).__name__}")
    seed = top.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise doc.fail(E, ("seed",), f"expected a non-negative integer, got {seed!r}")
    aircraft = _aircraft(doc, top.get("aircraft"))
    model = _model(doc, top.get("model"), base)
    truth = parse_truth_config(doc, aircraft=aircraft)
    fdi = parse_fdi(doc)
    if fdi.bank.kind != "list" or fdi.bank.names:
        bank = bank_file(model)
        if not bank.is_file():
            raise doc.fail(E, ("fdi", "bank"), f"the model's bank file is missing: {bank}")
    live = fdi.thresholds.live_from
    if live >= truth.duration:
        raise doc.fail(
            E,
            ("fdi", "thresholds"),
            f"settling + baseline ({live:g} s) covers the whole flight ({truth.duration:g} s)",
        )
    for i, f in enumerate(truth.faults):
        if f.start < live:
            raise doc.fail(
                E,
                ("faults", i, "start"),
                f"onset {f.start:g} s is inside the FDI settling and tare windows "
                f"({live:g} s: fdi.thresholds.settling + baseline)",
            )
    return _located(
        doc,
        (),
        lambda: Scenario(
            name=name,
            description=" ".join(description.split()),
            seed=seed,
            aircraft=aircraft,
            model=model,
            truth=truth,
            fdi=fdi,
            source=src,
        ),
    )


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file.

    Raises
    ------
    ScenarioError
        ``file:line: key.path: message`` for the first problem (missing file, malformed
        YAML, unknown key, wrong type, out-of-range value, missing model or bank file).
    """
    p = Path(path)
    if p.is_dir():
        raise ScenarioError(f"{p}: is a folder, expected a scenario YAML file")
    return parse_scenario(load_yaml(p, error=E))


def scenario_from_text(text: str, *, source: str = "<scenario>", base: Path | None = None) -> Scenario:
    """Parse scenario YAML given as text (tests, notebooks)."""
    return parse_scenario(parse_yaml(text, source, error=E), base=base or Path.cwd())
