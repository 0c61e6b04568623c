"""The binding file of a model: how an FDI model meets a truth aircraft, declared once.

A model ``<name>.yaml`` ships with ``<name>.binding.yaml`` beside it. It declares, by name:

* ``signals``: the flight-log channel (and its unit) that feeds each known variable;
* ``sensors``: each measured channel's sensor equation and the reference fault size used
  to emulate a bias of that sensor (hypothesis ``sensor:<channel>``);
* ``components``: each physical component's equations, the truth faults that act on it
  and how its fault is emulated (scaled FDI parameters, or a jammed input);
* ``groups``: the component of every other fault-susceptible equation, by model group;
* ``angle_residuals``, ``exact_parameter_groups`` and the ``highlight`` residual;
* ``validity`` (optional): the data-validity limits of the sensor channels on simulated
  flights (range, rate, frozen window; :class:`Validity`);
* ``logs`` (optional): how recorded flight logs feed the model (:class:`LogMap`): per log
  format, its reader, time column and, for each known variable, the column, its unit, a scale
  and the validity limits of the channel; the threshold policy of replays and the prior
  standard deviations of the parameters identified on fault-free logs. A binding with
  ``logs`` and no ``aircraft`` belongs to a model of a real aircraft, replayed only
  (``testbed replay``).

:func:`load_binding` parses it once into a frozen :class:`ModelBinding` and checks it
against the model and the aircraft: every known variable bound, every channel in the
flight log with the same unit, every equation in the model, every fault kind and target
injectable, every emulated parameter a model parameter. After that the testbed code knows
no model by name; everything model-specific is read from here.
"""

from __future__ import annotations

import fnmatch
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

from fdi.errors import did_you_mean
from testbed.errors import ScenarioError
from testbed.fields import CONFIG, Spec, check_fields, fail

from .loader import build, read_document
from .scenario import ThresholdPolicy

if TYPE_CHECKING:  # pragma: no cover
    from collections.abc import Callable

    from fdi.model import StructuralModel
    from testbed.truth.faults import FaultSpec


@dataclass(frozen=True)
class Signal:
    """The log channel feeding a known variable, and its unit (checked against the log's)."""

    __pydantic_config__ = CONFIG
    channel: str
    unit: str = ""


@dataclass(frozen=True)
class SensorEntry:
    """A measured channel's sensor equation, the reference size of an emulated bias, and the
    sensor's datasheet turn-on bias (its 1-sigma and, for a slowly wandering bias, its
    correlation time): the prior of the FDI unit's online bias estimate."""

    __pydantic_config__ = CONFIG
    equation: str
    fault_size: Annotated[float, Spec(gt=0, unit="channel unit", doc="emulated sensor bias")]
    bias_std: Annotated[
        float | None, Spec(gt=0, unit="channel unit", doc="datasheet turn-on bias, 1-sigma")
    ] = None
    bias_tau: Annotated[float | None, Spec(gt=0, unit="s", doc="bias correlation time (Gauss-Markov)")] = None
    #: the fault parameters isolation estimates for this sensor (testbed.run.isolate.estimation):
    #: ``bias`` (an offset on the reading), ``gain`` (a relative gain error)
    estimate: tuple[Literal["bias", "gain"], ...] = ("bias",)

    def __post_init__(self) -> None:
        check_fields(self)


def check_range(value_range: tuple[float, float] | None, key: str = "range") -> None:
    """A validity or estimate range must be ``[low, high]`` with ``low < high``."""
    if value_range is not None and not value_range[0] < value_range[1]:
        raise ScenarioError(f"{key} must be [low, high] with low < high, not {list(value_range)}")


@dataclass(frozen=True)
class ChannelLimits:
    """The data-validity limits of one sensor channel, in the channel's unit
    (:mod:`testbed.run.detect.validity`): values outside ``range`` are physically implausible, a step
    between consecutive sensor samples faster than ``max_rate`` per second is a jump, and a
    value unchanged for ``frozen`` seconds while the sensor keeps sampling is frozen.
    ``angle``: the channel is an angle wrapped to (-pi, pi] (its steps are wrapped too)."""

    __pydantic_config__ = CONFIG
    range: tuple[float, float] | None = None
    max_rate: Annotated[float | None, Spec(gt=0, unit="channel unit / s")] = None
    frozen: Annotated[float | None, Spec(gt=0, unit="s", doc="frozen-value window")] = None
    angle: bool = False

    def __post_init__(self) -> None:
        check_fields(self)
        check_range(self.range)


@dataclass(frozen=True)
class Validity:
    """Data-validity monitoring of the sensor channels of a simulated flight.

    ``frozen`` is the default frozen-value window [s] (at least ``frozen_samples`` sensor
    samples); ``gap``: no finite sample for longer than ``gap`` sensor periods is a dropout;
    ``channels``: each sensor channel's own limits.
    """

    __pydantic_config__ = CONFIG
    frozen: Annotated[float, Spec(gt=0, unit="s", doc="default frozen-value window")] = 1.0
    frozen_samples: Annotated[int, Spec(ge=2, doc="least sensor samples in a frozen window")] = 5
    gap: Annotated[float, Spec(gt=1, le=1000, doc="in sensor sampling periods")] = 3.0
    channels: dict[str, ChannelLimits] = field(default_factory=dict)

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Emulation:
    """How a component's fault is emulated on a fault-free flight.

    ``parameters`` maps FDI parameter names (glob patterns, e.g. ``C_T_*``) to the factor
    applied to their value: the model mismatch of a reference fault. ``jam`` names the input
    variable whose surface sticks at the start of detection. ``one_way`` says the fault has
    a single physical sign (the emulated direction is the only possible one).
    """

    __pydantic_config__ = CONFIG
    parameters: dict[str, Annotated[float, Spec(gt=0)]] = field(default_factory=dict)
    jam: str | None = None
    one_way: bool = False

    def __post_init__(self) -> None:
        check_fields(self)
        if bool(self.parameters) == (self.jam is not None):
            raise ScenarioError("emulate needs exactly one of 'parameters' or 'jam'")


@dataclass(frozen=True)
class Estimate:
    """The fault parameter isolation estimates for a component (testbed.run.isolate.estimation).

    Either ``parameters``, FDI parameters (glob patterns) scaled by ``1 - x`` (``effect:
    loss``, e.g. the share of C_T and C_P a damaged blade loses) or ``1 + x`` (``effect:
    increase``, e.g. the relative rise of a winding resistance); or ``input``, a surface
    input stuck at the constant ``x`` [its unit]. ``x`` is in the unit of the truth fault's
    magnitude; ``range`` bounds it; ``size`` is its typical size (the first secant step).
    ``reference``: the magnitude of a fault of the component's first truth fault kind (and
    its first target) flown in the truth model when the margin level is calibrated, so the
    level covers what the FDI model does not reproduce of a real fault; without it the
    component is only emulated in the FDI bank.
    """

    __pydantic_config__ = CONFIG
    label: str
    size: Annotated[float, Spec(gt=0, doc="typical size of the fault parameter")]
    parameters: tuple[str, ...] = ()
    effect: Literal["loss", "increase"] = "increase"
    input: str | None = None
    range: tuple[float, float] | None = None
    reference: Annotated[
        float | None,
        Spec(doc="magnitude of the reference fault flown in the truth model to calibrate the margin level"),
    ] = None

    def __post_init__(self) -> None:
        check_fields(self)
        if bool(self.parameters) == (self.input is not None):
            raise ScenarioError("estimate needs exactly one of 'parameters' or 'input'")
        check_range(self.range, "estimate.range")


@dataclass(frozen=True)
class Component:
    """A physical component: the equations its fault violates and the truth faults on it."""

    __pydantic_config__ = CONFIG
    equations: tuple[str, ...]
    faults: dict[str, tuple[str, ...]] = field(default_factory=dict)
    emulate: Emulation | None = None
    estimate: Estimate | None = None

    def __post_init__(self) -> None:
        if not self.equations:
            raise ScenarioError("a component needs at least one equation")


@dataclass(frozen=True)
class Highlight:
    """The residual plotted first: residual equation ``residual`` over the ``requires``
    equations, the one whose set is closest to ``closest_to``."""

    __pydantic_config__ = CONFIG
    label: str
    residual: str
    requires: tuple[str, ...] = ()
    closest_to: tuple[str, ...] = ()


# --------------------------------------------------------------------------- recorded logs

LogReader = Literal["csv", "parquet", "ulog", "alfa"]
TimeUnit = Literal["s", "ms", "us", "ns", "utc"]


@dataclass(frozen=True)
class LogTime:
    """The time column of a log: seconds (or ms, us, ns) or UTC text (``2018-07-18 19:56:50.9``).

    For a PX4 ULog the column is the topic's ``timestamp`` field (microseconds).
    """

    __pydantic_config__ = CONFIG
    column: str
    unit: TimeUnit = "s"


@dataclass(frozen=True)
class LogSignal:
    """One known variable read from a log column.

    The value the model sees is ``scale * convert(column) + offset``, where ``convert`` maps
    the column's ``unit`` onto the model variable's unit (``deg`` -> ``rad``, ``cm/s`` ->
    ``m/s``; a unit the table does not know must equal the model's). With ``derivative`` the
    variable is the rate of the column: the causal difference of its consecutive samples
    (``angle``: differences wrapped to (-pi, pi]). ``range``, ``max_rate`` and ``frozen`` are
    the channel's validity limits, in the model's unit: values outside ``range``, jumps
    faster than ``max_rate`` per second, a value unchanged for ``frozen`` seconds while new
    samples arrive.
    """

    __pydantic_config__ = CONFIG
    column: str
    unit: str = ""
    scale: Annotated[float, Spec(doc="factor after the unit conversion")] = 1.0
    offset: Annotated[float, Spec(unit="model unit")] = 0.0
    derivative: bool = False
    angle: bool = False
    range: tuple[float, float] | None = None
    max_rate: Annotated[float | None, Spec(gt=0, unit="model unit / s")] = None
    frozen: Annotated[float | None, Spec(ge=0, unit="s", doc="0: never frozen")] = None

    def __post_init__(self) -> None:
        check_fields(self)
        if self.scale == 0:
            raise ScenarioError("scale must not be 0")
        check_range(self.range)


@dataclass(frozen=True)
class LogFormat:
    """One kind of log file: its reader, time column, known variables and ground truth.

    ``fault`` names the column of the fault ground truth, if the log has one (zero before
    the onset, non-zero from it). ``rate`` [Hz] is the common rate the asynchronous columns
    are resampled to (default: the log's own time stamps when every column shares them, else
    the median rate of its fastest column). A sample older than ``gap`` times its column's
    median sampling period is a gap: the value is unknown there, not held.
    """

    __pydantic_config__ = CONFIG
    time: LogTime
    signals: dict[str, LogSignal]
    reader: LogReader = "csv"
    fault: str | None = None
    rate: Annotated[float | None, Spec(gt=0, le=10_000, unit="Hz")] = None
    gap: Annotated[float, Spec(gt=1, le=1000, doc="in median sampling periods")] = 3.0
    description: str = ""

    def __post_init__(self) -> None:
        check_fields(self)
        if not self.signals:
            raise ScenarioError("a log format needs at least one signal")


@dataclass(frozen=True)
class LogIdentify:
    """What a replay's calibration identifies on fault-free logs (:func:`fdi.identify.identify`).

    ``prior_std`` maps parameters to the standard deviation of their prior (the model's
    parameter file holds the prior means); ``residuals`` restricts the fit to the generators
    whose residual equation it lists, and for the residual equations in ``smallest`` to the
    generators with the fewest equations; ``skip`` leaves out the first seconds of every segment.
    """

    __pydantic_config__ = CONFIG
    prior_std: dict[str, Annotated[float, Spec(ge=0)]] = field(default_factory=dict)
    residuals: tuple[str, ...] | None = None
    skip: Annotated[float, Spec(ge=0, unit="s")] = 0.0
    max_shift: Annotated[float, Spec(gt=0, doc="in prior standard deviations")] = 3.0
    smallest: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        check_fields(self)
        for p, s in self.prior_std.items():
            if not s >= 0:  # a standard deviation: 0 holds the parameter, never negative
                raise fail(self, ("prior_std", p), f"must be >= 0 (a standard deviation), got {s!r}")


@dataclass(frozen=True)
class LogMap:
    """How recorded logs feed the model: the log formats, the replay threshold policy, the
    identification of the parameters on fault-free logs, ``model_error``: the relative error
    left in the identified parameters (the model-error floor of isolation by fault estimation,
    as a scenario's ``fdi.parameter_error``), and ``failures``: the failure types a dataset
    labels (``engine``, ``aileron``) -> the binding's components they are a fault of (for
    scoring and for the structural question which of them the logs can reveal)."""

    __pydantic_config__ = CONFIG
    formats: dict[str, LogFormat]
    thresholds: ThresholdPolicy = field(default_factory=ThresholdPolicy)
    identify: LogIdentify = field(default_factory=LogIdentify)
    frozen: Annotated[float, Spec(gt=0, unit="s", doc="default frozen-value limit")] = 5.0
    model_error: Annotated[
        float, Spec(ge=0, le=1, doc="relative error of the identified parameters (estimation's floor)")
    ] = 0.1
    failures: dict[str, tuple[str, ...]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.formats:
            raise ScenarioError("logs.formats needs at least one log format")

    def check(self, model: StructuralModel, fail: Callable[[str, str], ScenarioError]) -> None:
        """Check every format against ``model`` (variables known, units convertible)."""
        from testbed.signals.units import conversion, rate_of

        knowns = tuple(model.knowns)
        sym = model.symbolic
        for name, fmt in self.formats.items():
            if fmt.fault is not None and fmt.fault in {s.column for s in fmt.signals.values()}:
                raise fail(f"logs.formats.{name}.fault", f"column '{fmt.fault}' is also a model signal")
            for var, sig in fmt.signals.items():
                where = f"logs.formats.{name}.signals.{var}"
                if var not in knowns:
                    raise fail(
                        where,
                        f"'{var}' is not a known variable of model '{model.name}'{did_you_mean(var, knowns)}",
                    )
                declared = sym.variables[var].unit if sym is not None and var in sym.variables else ""
                target = declared
                if sig.derivative:
                    base = rate_of(declared)
                    if base is None:
                        raise fail(
                            f"{where}.derivative",
                            f"'{var}' is in '{declared or '-'}', not a rate: it cannot be a column's derivative",
                        )
                    target = base
                if conversion(sig.unit, target) is None:
                    raise fail(
                        f"{where}.unit",
                        f"'{sig.unit or '-'}' cannot be converted to '{target or '-'}'"
                        + (f" (the unit whose rate is '{declared}')" if sig.derivative else "")
                        + f", the unit model '{model.name}' declares for '{var}'",
                    )
        params = tuple(sym.parameters) if sym is not None else ()
        for p in self.identify.prior_std:
            if p not in params:
                raise fail(
                    "logs.identify.prior_std",
                    f"'{p}' is not a parameter of model '{model.name}'{did_you_mean(p, params)}",
                )
        eqs = model.eq_index
        for e in (*(self.identify.residuals or ()), *self.identify.smallest):
            if e not in eqs:
                raise fail(
                    "logs.identify.residuals",
                    f"'{e}' is not an equation of '{model.name}'{did_you_mean(e, eqs)}",
                )


@dataclass(frozen=True)
class ModelBinding:
    """A model's binding file, parsed and checked (see the module docstring)."""

    __pydantic_config__ = CONFIG
    model: str
    aircraft: str | None = None  #: the truth aircraft; None for a model of a real aircraft (logs only)
    signals: dict[str, Signal] = field(default_factory=dict)
    sensors: dict[str, SensorEntry] = field(default_factory=dict)
    components: dict[str, Component] = field(default_factory=dict)
    groups: dict[str, str] = field(default_factory=dict)
    angle_residuals: tuple[str, ...] = ()
    exact_parameter_groups: tuple[str, ...] = ()
    highlight: Highlight | None = None
    validity: Validity = field(default_factory=Validity)
    logs: LogMap | None = None
    source: str = field(default="", init=False, compare=False)  #: the file it was read from

    # ----------------------------------------------------------------- lookups
    @property
    def channels(self) -> dict[str, str]:
        """Known variable -> log channel."""
        return {v: s.channel for v, s in self.signals.items()}

    def highlighted(self, names: Sequence[str], generators: Sequence[Any]) -> str | None:
        """The highlighted residual among ``names`` (with their generators): the one with the
        highlight's residual equation over its required equations whose MSO is closest to its
        reference set; None without a highlight or a match."""
        h = self.highlight
        if h is None:
            return None
        ref = set(h.closest_to)
        best, score = None, -1
        for n, g in zip(names, generators, strict=True):
            if g.residual == h.residual and set(h.requires) <= set(g.mso):
                s = len(ref & set(g.mso)) - len(set(g.mso) - ref)
                if s > score:
                    best, score = n, s
        return best

    def variables_of(self, channel: str) -> tuple[str, ...]:
        """The known variables fed by a channel: a truth-log channel's bound variables; without
        an aircraft, a sensor is named by the model variable it measures."""
        if self.aircraft is None:
            return (channel,) if channel in self.sensors else ()
        return tuple(v for v, s in self.signals.items() if s.channel == channel)

    def channel_of(self, variable: str) -> str:
        """The channel (sensor) that feeds a known variable (the variable itself without an
        aircraft, or where no channel is bound)."""
        sig = self.signals.get(variable)
        return sig.channel if sig is not None else variable

    def fault_equations(self, spec: FaultSpec) -> tuple[str, ...]:
        """The model equations an injected truth fault violates.

        Raises
        ------
        ScenarioError
            When the binding declares nothing for the fault's kind and target.
        """
        channels = sensor_channels(spec)
        if channels is not None:
            missing = [c for c in channels if c not in self.sensors]
            if missing:
                raise ScenarioError(
                    f"fault '{spec.kind}' on '{spec.target}': channels {missing} have no sensor equation in "
                    f"the binding of model '{self.model}' ({self.source})"
                )
            return tuple(self.sensors[c].equation for c in channels)
        for comp in self.components.values():
            if spec.target in comp.faults.get(spec.kind, ()):
                return comp.equations
        raise ScenarioError(
            f"fault '{spec.kind}' on '{spec.target}' acts on no component of the binding of model "
            f"'{self.model}' ({self.source})"
        )

    def fault_component(self, spec: FaultSpec) -> str:
        """The component a truth fault acts on: a component of the binding, or ``sensor:<target>``."""
        if sensor_channels(spec) is not None:
            return f"sensor:{spec.target}"
        for name, comp in self.components.items():
            if spec.target in comp.faults.get(spec.kind, ()):
                return name
        raise ScenarioError(f"fault '{spec.kind}' on '{spec.target}' acts on no component of '{self.model}'")

    # ----------------------------------------------------------------- checks
    def check(self, model: StructuralModel) -> None:
        """Check the binding against ``model``, the truth aircraft's flight log and, with
        ``logs``, the log formats.

        Raises
        ------
        ScenarioError
            Naming the binding file, the entry and (where one is close) the intended name.
        """
        from testbed.truth.channels import LOG_CHANNELS, SENSOR_CHANNELS, unit_of
        from testbed.truth.faults import FAULT_KINDS

        src = self.source or f"binding of '{self.model}'"

        def fail(where: str, message: str) -> ScenarioError:
            return ScenarioError(f"{src}: {where}: {message}")

        if self.model != model.name:
            raise fail("model", f"binds model '{self.model}', but the model file is '{model.name}'")
        if self.aircraft is None and self.logs is None:
            raise fail(
                "aircraft", "a binding needs a truth aircraft, or logs (a model replayed on recorded logs)"
            )
        if self.aircraft is None and self.signals:
            raise fail(
                "signals", "bind truth-log channels only with an aircraft; recorded logs go under logs"
            )
        if self.logs is not None:
            self.logs.check(model, fail)
            for failure, comps in self.logs.failures.items():
                for c in comps:
                    if c not in self.components:
                        raise fail(
                            f"logs.failures.{failure}",
                            f"'{c}' is not a component of the binding{did_you_mean(c, self.components)}",
                        )
        knowns = tuple(model.knowns)
        truth = self.aircraft is not None
        for var in knowns if truth else ():
            if var not in self.signals:
                raise fail(
                    "signals", f"known variable '{var}' of model '{model.name}' is bound to no channel"
                )
        sym = model.symbolic
        for var, sig in self.signals.items():
            if var not in knowns:
                raise fail(
                    f"signals.{var}",
                    f"'{var}' is not a known variable of model '{model.name}'{did_you_mean(var, knowns)}",
                )
            if sig.channel not in LOG_CHANNELS:
                raise fail(
                    f"signals.{var}.channel",
                    f"the flight log has no channel '{sig.channel}'{did_you_mean(sig.channel, LOG_CHANNELS)}",
                )
            log_unit = unit_of(sig.channel)
            if not same_unit(sig.unit, log_unit):
                raise fail(
                    f"signals.{var}.unit", f"'{sig.unit}', but channel '{sig.channel}' is in '{log_unit}'"
                )
            declared = sym.variables[var].unit if sym is not None and var in sym.variables else ""
            if declared and not same_unit(declared, sig.unit):
                raise fail(
                    f"signals.{var}.unit", f"'{sig.unit}', but the model declares '{var}' in '{declared}'"
                )
        eqs = model.eq_index
        faults = set(model.faults)
        bound = {s.channel for s in self.signals.values()}
        for channel, entry in self.sensors.items():
            if not truth:
                if channel not in knowns:
                    raise fail(
                        f"sensors.{channel}",
                        f"not a known variable of '{model.name}' (without an aircraft, sensors are named by "
                        f"their model variable){did_you_mean(channel, knowns)}",
                    )
                bound.add(channel)
            elif channel not in SENSOR_CHANNELS:
                raise fail(
                    f"sensors.{channel}", f"not a sensor channel{did_you_mean(channel, SENSOR_CHANNELS)}"
                )
            if channel not in bound:
                raise fail(f"sensors.{channel}", "no known variable of the model is fed by this channel")
            if entry.equation not in faults:
                raise fail(
                    f"sensors.{channel}.equation",
                    f"'{entry.equation}' is not a fault-susceptible equation of '{model.name}'"
                    f"{did_you_mean(entry.equation, faults)}",
                )
        for channel in self.validity.channels:
            if channel not in self.sensors:
                raise fail(
                    f"validity.channels.{channel}",
                    f"not a sensor channel of the binding{did_you_mean(channel, self.sensors)}",
                )
        params = tuple(sym.parameters) if sym is not None else ()
        for name, comp in self.components.items():
            if not truth and comp.faults:
                raise fail(f"components.{name}.faults", "truth faults need an aircraft")
            for e in comp.equations:
                if e not in faults:
                    raise fail(
                        f"components.{name}.equations",
                        f"'{e}' is not a fault-susceptible equation of '{model.name}'{did_you_mean(e, faults)}",
                    )
            for kind, targets in comp.faults.items():
                if kind not in FAULT_KINDS:
                    raise fail(
                        f"components.{name}.faults",
                        f"unknown fault kind '{kind}'{did_you_mean(kind, FAULT_KINDS)}",
                    )
                allowed = FAULT_KINDS[kind].allowed_targets()
                for t in targets:
                    if t not in allowed:
                        raise fail(
                            f"components.{name}.faults.{kind}",
                            f"unknown target '{t}'{did_you_mean(t, allowed)}; allowed: {', '.join(allowed)}",
                        )
            em = comp.emulate
            if em is not None:
                for pattern in em.parameters:
                    if not fnmatch.filter(params, pattern):
                        raise fail(
                            f"components.{name}.emulate.parameters",
                            f"'{pattern}' matches no parameter of '{model.name}'{did_you_mean(pattern, params)}",
                        )
                if em.jam is not None and em.jam not in knowns:
                    raise fail(
                        f"components.{name}.emulate.jam",
                        f"'{em.jam}' is not a known variable of '{model.name}'{did_you_mean(em.jam, knowns)}",
                    )
            est = comp.estimate
            if est is not None:
                for pattern in est.parameters:
                    if not fnmatch.filter(params, pattern):
                        raise fail(
                            f"components.{name}.estimate.parameters",
                            f"'{pattern}' matches no parameter of '{model.name}'{did_you_mean(pattern, params)}",
                        )
                if est.input is not None and est.input not in knowns:
                    raise fail(
                        f"components.{name}.estimate.input",
                        f"'{est.input}' is not a known variable of '{model.name}'{did_you_mean(est.input, knowns)}",
                    )
                if est.reference is not None and not comp.faults:
                    raise fail(
                        f"components.{name}.estimate.reference",
                        "a reference fault needs a truth fault kind in 'faults' to fly",
                    )
        groups = {model.equation(f).group or "" for f in model.faults}
        for g in self.groups:
            if g not in groups:
                raise fail(
                    f"groups.{g}",
                    f"model '{model.name}' has no fault in group '{g}'{did_you_mean(g, groups)}",
                )
        for e in self.angle_residuals:
            if e not in eqs:
                raise fail(
                    "angle_residuals", f"'{e}' is not an equation of '{model.name}'{did_you_mean(e, eqs)}"
                )
        if self.highlight is not None:
            for e in (self.highlight.residual, *self.highlight.requires):
                if e not in eqs:
                    raise fail(
                        "highlight", f"'{e}' is not an equation of '{model.name}'{did_you_mean(e, eqs)}"
                    )


def same_unit(a: str, b: str) -> bool:
    """Do two unit strings name the same unit (``-``, ``1`` and the empty string: dimensionless)?"""

    def norm(u: str) -> str:
        u = u.replace(" ", "")
        return "" if u in ("-", "1") else u

    return norm(a) == norm(b)


def sensor_channels(spec: FaultSpec) -> tuple[str, ...] | None:
    """The channels a sensor fault corrupts (every channel of a named sensor); None for a
    physical fault."""
    from testbed.truth.faults import SensorFault, fault_class
    from testbed.truth.sensors import SENSOR_TYPES

    if not issubclass(fault_class(spec.kind), SensorFault):
        return None
    if spec.target in SENSOR_TYPES:
        return SENSOR_TYPES[spec.target].channels
    return (spec.target,)


def binding_file(model: Path) -> Path:
    """The binding file of a model: ``<model>.binding.yaml`` next to the model file."""
    return model.with_name(f"{model.stem}.binding.yaml")


def binding_digest(model_file: Path) -> str:
    """Digest of a model's binding file (part of every cache key built on the binding)."""
    import hashlib

    p = binding_file(Path(model_file))
    return hashlib.sha256(p.read_bytes() if p.is_file() else b"").hexdigest()[:16]


def parse_binding(path: Path) -> ModelBinding:
    """Parse a binding file (no model check; see :func:`load_binding`)."""
    doc = read_document(path, "binding")
    b = build(ModelBinding, doc)
    object.__setattr__(b, "source", str(path))  # provenance, not content (init=False)
    return b


def load_binding(
    model: StructuralModel, model_file: Path, path: Path | None = None, *, truth: bool = False
) -> ModelBinding:
    """Read and check the binding of ``model`` (default: the file beside ``model_file``).

    ``truth=True`` asks for a binding to a truth aircraft (one a scenario can fly); by default a
    binding of recorded logs only (no ``aircraft``, ``testbed replay``) is accepted too.

    Raises
    ------
    ScenarioError
        A missing or malformed binding file, or one that does not fit the model or the aircraft.
    """
    p = Path(path) if path is not None else binding_file(Path(model_file))
    if not p.is_file():
        raise ScenarioError(
            f"model '{model.name}' has no binding file {p}: it declares which flight-log channel feeds "
            "each known variable and which equations each fault violates (see docs/binding.md)"
        )
    b = parse_binding(p)
    b.check(model)
    if truth and b.aircraft is None:
        raise ScenarioError(
            f"{p}: model '{model.name}' is bound to recorded logs only (no aircraft): it cannot fly a "
            "scenario; replay its logs with `testbed replay`"
        )
    return b
