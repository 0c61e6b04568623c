"""A scenario file, parsed once into a frozen, validated :class:`Scenario`.

Pipeline step 1 of the testbed (scenario -> truth flight -> sensor log -> residual bank ->
detection and isolation -> scores -> report)::

    name, description, seed, aircraft, model     top level
    flight, sensors, faults                      -> TruthConfig (testbed.config.truth)
    fdi                                          -> FdiConfig: parameter error, bank,
                                                    threshold policy, integrator, binding

All values are SI (m, s, rad, m/s, Hz). :func:`load_scenario` raises
:class:`~testbed.errors.ScenarioError` ``file:line: key.path: message`` with a did-you-mean
hint; :func:`testbed.config.schema.scenario_schema` is the JSON Schema of the same
dataclasses. The rules live in the dataclasses (field bounds in :class:`~testbed.fields.Spec`
annotations, cross-field rules in ``__post_init__``), so a scenario built in Python is
checked exactly like one read from a file.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, get_args

from fdi.errors import did_you_mean
from fdi.yamlio import YamlDoc, parse_yaml
from testbed.errors import ScenarioError
from testbed.fields import CONFIG, FieldError, Spec, check_fields, fail
from testbed.truth import FaultSpec, TruthConfig
from testbed.truth.channels import LOG_CHANNELS
from testbed.truth.parameters import DEFAULT_AIRCRAFT

from .loader import build, read_document, shorthand
from .truth import FaultEntry, Flight, SensorName, SensorOverride, sensor_specs, truth_config

BankKind = Literal["selected", "all", "list"]
BANK_KINDS: tuple[str, ...] = get_args(BankKind)
QuantileMethod = Literal["empirical", "gaussian"]
QUANTILE_METHODS: tuple[str, ...] = get_args(QuantileMethod)
FilterKind = Literal["persistence", "cusum"]
FILTER_KINDS: tuple[str, ...] = get_args(FilterKind)
#: Integrators the residual bank accepts (``fdi.numeric.ResidualBank(integrator=...)``).
Integrator = Literal["rk4", "euler", "trapezoidal", "backward-euler"]
INTEGRATORS: tuple[str, ...] = get_args(Integrator)
#: A portable file name: scenario and campaign names become result folder names.
NAME_PATTERN = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}")
DEFAULT_MODEL = "fixed_wing_uav"


def require_name(obj: Any) -> None:
    """Raise a :class:`~testbed.fields.FieldError` unless ``obj.name`` is a portable name."""
    problem = check_name(obj.name)
    if problem:
        raise fail(obj, "name", problem)


def check_name(name: str) -> str | None:
    """Why ``name`` cannot be a scenario or campaign name (None if it can)."""
    if not isinstance(name, str) or not NAME_PATTERN.fullmatch(name):
        shown = (
            repr(name)
            if not isinstance(name, str) or len(name) <= 60
            else f"{name[:40]!r}... ({len(name)} characters)"
        )
        return (
            f"expected a portable name (letters, digits, '_', '.', '-'; at most 100 characters, not "
            f"starting with '.' or '-': it names the result folder), got {shown}"
        )
    return None


# --------------------------------------------------------------------------- detection policy


@dataclass(frozen=True)
class Persistence:
    """k-of-n persistence: alarm while at least ``k`` of the last ``n`` samples exceed the threshold."""

    __pydantic_config__ = CONFIG
    k: Annotated[int, Spec(ge=1, le=100_000, doc="samples out of the band ...")] = 25
    n: Annotated[int, Spec(ge=1, le=100_000, doc="... among the last n")] = 50
    kind: Literal["persistence"] = "persistence"

    def __post_init__(self) -> None:
        check_fields(self)
        if self.k > self.n:
            raise fail(self, "k", f"k ({self.k}) must be <= n ({self.n})")


@dataclass(frozen=True)
class Cusum:
    """One-sided CUSUM of the threshold-normalised residual ``u = |z| / J``.

    ``g_k = max(0, g_{k-1} + (u_k - drift) * dt)``; the alarm is on while ``g_k > h``.
    ``drift`` is in units of the per-sample threshold (1 = the band edge); ``h`` is in
    threshold-seconds (how long, times how far, the residual must stay out of its band).
    """

    __pydantic_config__ = CONFIG
    drift: Annotated[float, Spec(gt=0, doc="in units of the per-sample threshold")] = 1.0
    h: Annotated[float, Spec(gt=0, unit="threshold s")] = 0.25
    kind: Literal["cusum"] = "cusum"

    def __post_init__(self) -> None:
        check_fields(self)


TemporalFilter = Persistence | Cusum


def _filter_kind(value: Any) -> Any:
    return {"kind": value} if isinstance(value, str) else value


def _filter_field() -> Any:
    from pydantic import Discriminator

    return Annotated[
        Persistence | Cusum,
        Discriminator("kind"),
        shorthand(_filter_kind, Persistence | Cusum | FilterKind),
    ]


#: A ``filter`` entry: a kind name, or a mapping with its ``kind``.
if TYPE_CHECKING:  # the static view of the run-time Annotated alias pydantic validates
    FilterField = TemporalFilter
else:
    FilterField = _filter_field()


@dataclass(frozen=True)
class Sequential:
    """Sequential detection on bias-compensated residuals (:mod:`testbed.run.detect.compensation`).

    A Kalman filter estimates the flight's sensor turn-on biases (the binding's datasheet
    priors) and each residual's offset; a two-sided CUSUM with drift ``drift`` runs on its
    normalised innovations, averaged over frames of ``1 / rate`` seconds; thresholds are set for
    ``false_alarms_per_hour`` of the whole bank from the calibration flights' block maxima over
    ``block`` seconds (:mod:`testbed.run.calibrate.extremes`). Innovations beyond ``gate`` do not update
    the filter; with ``adapt_noise`` each residual's noise follows its high-frequency level over
    ``noise_window`` seconds (turbulence). With ``whiten`` the normalised innovations are
    whitened by an AR model fitted on the fault-free calibration flights before the CUSUM.
    A residual whose innovations are not stationary (their AR coefficients sum above
    ``stationarity_limit``: the filter cannot hold its drift, and a step would show at
    ``1 - sum`` of its size once whitened) is not tested. With ``initial_fit`` the dynamic
    generators start each flight from initial states fitted to its first ``initial_fit``
    seconds (assumed fault-free) instead of the middle of their envelope.
    """

    __pydantic_config__ = CONFIG
    false_alarms_per_hour: Annotated[
        float, Spec(gt=0, le=3600, doc="false alarms of the bank per flight hour")
    ] = 0.1
    rate: Annotated[float, Spec(gt=0, le=50, unit="Hz", doc="frame rate of the filter and the tests")] = 5.0
    drift: Annotated[float, Spec(gt=0, le=20, doc="CUSUM drift, in innovation standard deviations")] = 2.0
    gate: Annotated[
        float, Spec(gt=0, doc="innovations beyond this many standard deviations do not update")
    ] = 3.0
    block: Annotated[float, Spec(gt=0, le=3600, unit="s", doc="block of the extreme-value fit")] = 30.0
    noise_window: Annotated[float, Spec(gt=0, le=600, unit="s")] = 10.0
    adapt_noise: bool = True
    whiten: Annotated[
        int, Spec(ge=0, le=20, doc="largest AR order of the innovations' noise model (BIC; 0: none)")
    ] = 4
    stationarity_limit: Annotated[
        float,
        Spec(gt=0, lt=1, doc="innovations whose AR coefficients sum above this drift: not tested"),
    ] = 0.995
    initial_fit: Annotated[
        float,
        Spec(
            ge=0,
            le=600,
            unit="s",
            doc="window at the start of each flight to which the dynamic generators' initial states are fitted "
            "(fdi.numeric.initial; 0: the model's defaults)",
        ),
    ] = 0.0

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Identify:
    """Identify the FDI unit's parameters on its first ``fit_flights`` calibration flights
    (:func:`fdi.identify.identify`: prior = the nominal values with the parameter error as
    uncertainty, each flight's sensor biases as nuisance); the other flights set the thresholds."""

    __pydantic_config__ = CONFIG
    fit_flights: Annotated[
        int, Spec(ge=1, le=100, doc="calibration flights the parameters are fitted on")
    ] = 4
    decimate: Annotated[int, Spec(ge=1, le=1000)] = 10
    iterations: Annotated[int, Spec(ge=1, le=100)] = 6
    informed: Annotated[
        float, Spec(gt=0, le=1, doc="posterior/prior std below which a parameter is informed")
    ] = 0.5
    max_shift: Annotated[float, Spec(gt=0, doc="prior std an estimate may move before it is held")] = 3.0

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Observer:
    """Observer-based residual generators (:mod:`fdi.numeric.observer`): every dynamic
    generator whose open loop drifts integrates ``x' = f - K r``, with K the strongest
    steady-state Kalman gain that keeps ``keep`` of every fault's open-loop step response
    ``at`` seconds after its onset. K is designed on the first fault-free flight the unit is
    calibrated on (after identification), linearised at ``points`` samples of it."""

    __pydantic_config__ = CONFIG
    keep: Annotated[
        float, Spec(gt=0, lt=1, doc="least share of a fault's open-loop response kept at `at` s")
    ] = 0.5
    at: Annotated[float, Spec(gt=0, le=600, doc="time after a fault's onset where `keep` holds [s]")] = 5.0
    points: Annotated[int, Spec(ge=1, le=50, doc="operating points of the design flight")] = 5

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class ThresholdPolicy:
    """How thresholds are calibrated and alarms filtered.

    Per residual ``i`` of a bank of ``m``: the residual is normalised,
    ``z_i = (r_i - mean_i) / std_i``, with mean and std over fault-free calibration flights
    (samples after ``settling``); its per-sample threshold is
    ``J_i = margin * Q(|z_i|, 1 - false_alarm_budget / m)``, the quantile of the pooled
    calibration samples (``quantile: empirical``) or of a normal distribution
    (``quantile: gaussian``). The false-alarm budget is thus split evenly across the
    residuals (Bonferroni). The per-sample exceedances then pass the temporal ``filter``.

    Each flight's residual is first tared: its median over the ``baseline`` seconds after
    ``settling`` is subtracted (the FDI unit zeroes its residuals at the start of every
    flight, which removes the per-flight offset of the sensors' turn-on biases). Residuals
    whose tared value drifts across the calibration flights by more than ``drift_limit``
    times their noise (open-loop integration of a biased model) are not used for detection.
    Detection starts at ``settling + baseline``.

    ``lowpass`` [s], when positive, passes every tared residual through a causal first-order
    low-pass filter of that time constant before calibration and detection (the same filter
    an on-board implementation would run); 0 leaves the residuals unfiltered.
    """

    __pydantic_config__ = CONFIG
    false_alarm_budget: Annotated[
        float, Spec(gt=0, lt=1, doc="per-sample false-alarm probability of the bank")
    ] = 0.01
    calibration_flights: Annotated[int, Spec(ge=1, le=200)] = 16
    quantile: QuantileMethod = "empirical"
    margin: Annotated[float, Spec(ge=1, le=10, doc="multiplier on the calibrated quantile")] = 1.5
    settling: Annotated[float, Spec(ge=0, le=3600, unit="s")] = 5.0
    baseline: Annotated[float, Spec(ge=0, le=3600, unit="s", doc="tare window after settling")] = 10.0
    drift_limit: Annotated[
        float, Spec(gt=0, doc="late-flight offset over noise beyond which a residual is excluded")
    ] = 25.0
    filter: FilterField = field(default_factory=Persistence)
    lowpass: Annotated[
        float, Spec(ge=0, le=60, unit="s", doc="first-order low-pass time constant; 0: off")
    ] = 0.0
    sequential: Sequential | None = None

    @property
    def live_from(self) -> float:
        """Start of detection [s]: after the settling transient and the tare window."""
        return self.settling + self.baseline

    def __post_init__(self) -> None:
        check_fields(self)
        if self.sequential is not None and self.lowpass > 0:
            raise fail(self, "lowpass", "the sequential test filters its own residuals: leave lowpass at 0")


# --------------------------------------------------------------------------- bank


@dataclass(frozen=True)
class InlineGenerator:
    """A residual generator given in the scenario by its equation set and residual equation."""

    __pydantic_config__ = CONFIG
    mso: tuple[str, ...]
    residual: str
    name: str | None = None

    def __post_init__(self) -> None:
        if not self.mso:
            raise fail(self, "mso", "expected a non-empty list of equation names")
        if len(set(self.mso)) != len(self.mso):
            raise fail(self, "mso", "lists an equation twice")
        if self.residual not in self.mso:
            raise fail(self, "residual", f"must be one of the mso's equations, got {self.residual!r}")
        if self.name is not None and not self.name:
            raise fail(self, "name", "expected a name")


def _bank_form(value: Any) -> Any:
    if isinstance(value, str):
        return {"kind": value}
    if isinstance(value, (list, tuple)):
        return {"kind": "list", "items": tuple(value)}
    return value


@dataclass(frozen=True)
class BankChoice:
    """Which residual generators form the bank.

    * ``selected``: the generators of the model's shipped bank file (test selection);
    * ``all``: every generator of that file and of the extra bank files next to it;
    * ``list``: ``items`` in order, each a generator name of the shipped bank file or an
      :class:`InlineGenerator`.
    """

    __pydantic_config__ = CONFIG
    kind: BankKind = "selected"
    items: tuple[str | InlineGenerator, ...] = ()

    def __post_init__(self) -> None:
        if self.kind == "list" and not self.items:
            raise fail(self, (), "a bank list needs at least one generator")
        if self.kind != "list" and self.items:
            raise fail(self, (), f"bank '{self.kind}' takes no generator list")
        seen: set[str] = set()
        for i, item in enumerate(self.items):
            if isinstance(item, str):
                if item in seen:
                    raise fail(self, ("items", i), f"generator '{item}' is listed twice")
                seen.add(item)

    @property
    def names(self) -> tuple[str, ...]:
        """The generators picked from the shipped bank file."""
        return tuple(i for i in self.items if isinstance(i, str))

    @property
    def inline(self) -> tuple[InlineGenerator, ...]:
        """The generators given by their equations."""
        return tuple(i for i in self.items if isinstance(i, InlineGenerator))


def _binding_pairs(value: Any) -> Any:
    if isinstance(value, dict):
        return tuple(sorted((str(k), v) for k, v in value.items()))
    return value


@dataclass(frozen=True)
class FdiConfig:
    """The FDI side of a scenario.

    Parameters
    ----------
    parameter_error
        Margin of the FDI model's parameters: each nominal value is scaled by a factor
        drawn from U[1 - e, 1 + e] (the paper's 10 %: 0.1), once per FDI unit (root seed).
    bank
        The residual bank: ``selected``, ``all`` or a list of names and inline generators.
    thresholds
        Calibration and temporal filter.
    integrator
        Integrator of the dynamic residual generators.
    identify
        Identify the unit's parameters on part of its calibration flights (None: the
        paper's setting, the perturbed nominal parameters as they are).
    observer
        Observer-based residual generators, their gains designed at calibration (None: every
        generator integrates open loop, as the paper's).
    binding
        Overrides of the model's binding file: known variable -> log channel (a mapping
        in the file).
    """

    __pydantic_config__ = CONFIG
    parameter_error: Annotated[
        float, Spec(ge=0, lt=1, doc="FDI parameter margin e: factors U[1 - e, 1 + e]")
    ] = 0.1
    bank: Annotated[
        BankChoice,
        shorthand(_bank_form, BankChoice | Literal["selected", "all"] | list[str | InlineGenerator]),
    ] = field(default_factory=BankChoice)
    thresholds: ThresholdPolicy = field(default_factory=ThresholdPolicy)
    integrator: Integrator = "rk4"
    binding: Annotated[tuple[tuple[str, str], ...], shorthand(_binding_pairs, dict[str, str])] = ()
    identify: Identify | None = None
    observer: Observer | None = None

    def __post_init__(self) -> None:
        check_fields(self)
        if self.identify is not None and self.identify.fit_flights >= self.thresholds.calibration_flights:
            raise fail(
                self,
                ("identify", "fit_flights"),
                f"identification fits {self.identify.fit_flights} of the {self.thresholds.calibration_flights} "
                "calibration flights and leaves none to set the thresholds on: raise "
                "thresholds.calibration_flights or lower identify.fit_flights",
            )
        for var, channel in self.binding:
            if channel not in LOG_CHANNELS:
                raise fail(
                    self,
                    ("binding", var),
                    f"model variable '{var}' is bound to log channel {channel!r}, which the flight log does "
                    f"not have{did_you_mean(str(channel), LOG_CHANNELS)}",
                )


# --------------------------------------------------------------------------- scenario


@dataclass(frozen=True)
class Scenario:
    """A complete, validated scenario (see the module docstring).

    ``model`` is the resolved path of the FDI model file; ``source`` the scenario file.
    """

    name: str
    description: str
    seed: int
    aircraft: str
    model: Path
    truth: TruthConfig
    fdi: FdiConfig = field(default_factory=FdiConfig)
    source: Path | None = None

    def __post_init__(self) -> None:
        require_name(self)
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise fail(self, "seed", f"expected a non-negative integer, got {self.seed!r}")
        live = self.fdi.thresholds.live_from
        if live >= self.truth.duration:
            raise fail(
                self,
                ("fdi", "thresholds"),
                f"settling + baseline ({live:g} s) covers the whole flight ({self.truth.duration:g} s)",
            )
        for i, f in enumerate(self.truth.faults):
            if f.start < live:
                raise fail(
                    self,
                    ("faults", i, "start"),
                    f"onset {f.start:g} s is inside the FDI settling and tare windows "
                    f"({live:g} s: fdi.thresholds.settling + baseline)",
                )

    @property
    def faults(self) -> tuple[FaultSpec, ...]:
        return self.truth.faults

    @property
    def onset(self) -> float | None:
        """Earliest fault onset [s], None when fault-free."""
        return min((f.start for f in self.truth.faults), default=None)

    def with_seed(self, seed: int) -> Scenario:
        """The same scenario with another root seed."""
        return replace(self, seed=seed)

    def fault_free(self) -> Scenario:
        """The same scenario without its faults (what calibration flies)."""
        return replace(self, truth=replace(self.truth, faults=()))

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready, canonical form of everything that determines a run."""
        return jsonable(
            {
                "name": self.name,
                "seed": self.seed,
                "aircraft": self.aircraft,
                "model": self.model.name,
                "truth": asdict(self.truth),
                "fdi": asdict(self.fdi),
            }
        )

    def calibration_key(self, *extra: str) -> str:
        """Hash of everything a calibration depends on in the scenario: all of it minus
        the faults, the name and the description (``extra`` adds model/bank/code hashes)."""
        d = self.fault_free().to_dict()
        d.pop("name")
        payload = json.dumps([d, *extra], sort_keys=True)
        return hashlib.sha256(payload.encode()).hexdigest()[:20]


def jsonable(x: Any) -> Any:
    """``x`` with tuples as lists, non-finite floats and other objects as text."""
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    if isinstance(x, (str, int, float, bool)) or x is None:
        return x
    return str(x)


@dataclass(frozen=True)
class ScenarioFile:
    """The shape of a scenario file (what :func:`load_scenario` validates; the JSON Schema)."""

    __pydantic_config__ = CONFIG
    flight: Flight = field(default_factory=Flight)  # type: ignore[valid-type]
    name: str | None = None
    description: str = ""
    seed: Annotated[int, Spec(ge=0, doc="root seed of every random draw of the run")] = 0
    aircraft: str = DEFAULT_AIRCRAFT
    model: str = DEFAULT_MODEL
    sensors: dict[SensorName, SensorOverride] = field(default_factory=dict)  # type: ignore[valid-type]
    faults: tuple[FaultEntry, ...] = ()
    fdi: FdiConfig = field(default_factory=FdiConfig)

    def __post_init__(self) -> None:
        check_fields(self)


def bank_file(model: Path) -> Path:
    """The shipped bank file of a model: ``<model>.bank.json`` next to the model file."""
    return model.with_name(f"{model.stem}.bank.json")


def known_aircraft() -> list[str]:
    """The aircraft the truth model can fly (folders of ``aircraft/`` with their XML)."""
    from testbed.data import aircraft_dir

    return sorted(p.name for p in aircraft_dir().iterdir() if (p / f"{p.name}.xml").is_file())


def resolve_model(value: str, base: Path) -> Path:
    """``fixed_wing_uav`` -> the packaged model (``fdi/models/fixed_wing_uav.yaml``); anything
    with a suffix or a slash -> a path relative to the scenario file's folder."""
    from fdi.resources import is_bare_name, models_dir

    if is_bare_name(value):
        return models_dir() / f"{value}.yaml"
    p = Path(value)
    return p if p.is_absolute() else (base / p)


def packaged_models() -> list[str]:
    """Names of the packaged FDI models."""
    from fdi.resources import packaged_models as names

    return names()


@dataclass(frozen=True)
class TruthScenario:
    """The truth side of a scenario file only (``testbed fly``): no model, no FDI."""

    name: str
    seed: int
    truth: TruthConfig


def _aircraft(doc: YamlDoc, f: ScenarioFile) -> str:
    known = known_aircraft()
    if f.aircraft not in known:
        raise doc.fail(
            ScenarioError, ("aircraft",), f"unknown aircraft '{f.aircraft}'{did_you_mean(f.aircraft, known)}"
        )
    return f.aircraft


def _name(doc: YamlDoc, f: ScenarioFile) -> str:
    """The scenario's name (its ``name:``, else the file's stem), checked before anything
    else is built from the document."""
    name = f.name if f.name is not None else Path(doc.source).stem
    problem = check_name(name)
    if problem:
        where = ("name",) if f.name is not None else ()
        raise doc.fail(ScenarioError, where, problem + ("" if f.name is not None else " (the file name)"))
    return name


def truth_scenario(doc: YamlDoc) -> TruthScenario:
    """The truth side of a parsed scenario document (the FDI section is validated too)."""
    f = build(ScenarioFile, doc)
    name = _name(doc, f)
    truth = truth_config(f.flight, sensor_specs(f.sensors, doc), f.faults, _aircraft(doc, f), doc)
    return TruthScenario(name=name, seed=f.seed, truth=truth)


def load_truth_scenario(path: str | Path) -> TruthScenario:
    """Read the truth side of a scenario file (see :func:`truth_scenario`); a bare name is a
    shipped scenario."""
    from testbed.data import scenario_path

    return truth_scenario(read_document(scenario_path(path), "scenario"))


def parse_scenario(doc: YamlDoc, *, base: Path | None = None) -> Scenario:
    """A validated :class:`Scenario` from a parsed YAML document.

    ``base`` is the folder relative model paths are resolved against (default: the
    document's folder).
    """
    E = ScenarioError
    f = build(ScenarioFile, doc)
    src = Path(doc.source)
    base = base if base is not None else src.parent
    name = _name(doc, f)
    aircraft = _aircraft(doc, f)
    if not f.model:
        raise doc.fail(E, ("model",), "expected a model name or file")
    model = resolve_model(f.model, base)
    if not model.is_file():
        from fdi.resources import is_bare_name

        hint = did_you_mean(f.model, packaged_models()) if is_bare_name(f.model) else ""
        raise doc.fail(E, ("model",), f"model file not found: {model}{hint}")
    model = model.resolve()
    bank = f.fdi.bank
    if (bank.kind != "list" or bank.names) and not bank_file(model).is_file():
        raise doc.fail(E, ("fdi", "bank"), f"the model's bank file is missing: {bank_file(model)}")
    truth = truth_config(f.flight, sensor_specs(f.sensors, doc), f.faults, aircraft, doc)
    try:
        return Scenario(
            name=name,
            description=" ".join(f.description.split()),
            seed=f.seed,
            aircraft=aircraft,
            model=model,
            truth=truth,
            fdi=f.fdi,
            source=src,
        )
    except FieldError as exc:
        raise doc.fail(E, exc.path, exc.reason) from None


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file.

    Raises
    ------
    ScenarioError
        ``file:line: key.path: message`` for the first problem (missing file, malformed
        YAML, unknown key, wrong type, out-of-range value, missing model or bank file).
        A bare name (``prop_blade``, no suffix or slash) is a shipped scenario.
    """
    from testbed.data import scenario_path

    return parse_scenario(read_document(scenario_path(path), "scenario"))


def scenario_from_text(text: str, *, source: str = "<scenario>", base: Path | None = None) -> Scenario:
    """Parse scenario YAML given as text (tests, notebooks)."""
    return parse_scenario(parse_yaml(text, source, error=ScenarioError), base=base or Path.cwd())
