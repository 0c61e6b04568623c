"""The binding file of a model: how an FDI model meets a truth aircraft, declared once.

A model ``<name>.yaml`` ships with ``<name>.binding.yaml`` beside it. It declares, by name:

* ``signals``: the flight-log channel (and its unit) that feeds each known variable;
* ``sensors``: each measured channel's sensor equation and the reference fault size used
  to emulate a bias of that sensor (hypothesis ``sensor:<channel>``);
* ``components``: each physical component's equations, the truth faults that act on it
  and how its fault is emulated (scaled FDI parameters, or a jammed input);
* ``groups``: the component of every other fault-susceptible equation, by model group;
* ``angle_residuals``, ``exact_parameter_groups`` and the ``highlight`` residual.

:func:`load_binding` parses it once into a frozen :class:`ModelBinding` and checks it
against the model and the aircraft: every known variable bound, every channel in the
flight log with the same unit, every equation in the model, every fault kind and target
injectable, every emulated parameter a model parameter. After that the testbed code knows
no model by name; everything model-specific is read from here.
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

from fdi.errors import did_you_mean
from testbed.errors import ScenarioError
from testbed.fields import CONFIG, Spec, check_fields

from .loader import build, read_document

if TYPE_CHECKING:  # pragma: no cover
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
class Component:
    """A physical component: the equations its fault violates and the truth faults on it."""

    __pydantic_config__ = CONFIG
    equations: tuple[str, ...]
    faults: dict[str, tuple[str, ...]] = field(default_factory=dict)
    emulate: Emulation | None = None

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


@dataclass(frozen=True)
class ModelBinding:
    """A model's binding file, parsed and checked (see the module docstring)."""

    __pydantic_config__ = CONFIG
    model: str
    aircraft: str
    signals: dict[str, Signal]
    sensors: dict[str, SensorEntry] = field(default_factory=dict)
    components: dict[str, Component] = field(default_factory=dict)
    groups: dict[str, str] = field(default_factory=dict)
    angle_residuals: tuple[str, ...] = ()
    exact_parameter_groups: tuple[str, ...] = ()
    highlight: Highlight | None = None
    source: str = field(default="", init=False, compare=False)  #: the file it was read from

    # ----------------------------------------------------------------- lookups
    @property
    def channels(self) -> dict[str, str]:
        """Known variable -> log channel."""
        return {v: s.channel for v, s in self.signals.items()}

    def variables_of(self, channel: str) -> tuple[str, ...]:
        """The known variables fed by a log channel."""
        return tuple(v for v, s in self.signals.items() if s.channel == channel)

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
        """Check the binding against ``model`` and the truth aircraft's flight log.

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
        knowns = tuple(model.knowns)
        for var in knowns:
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
            if channel not in SENSOR_CHANNELS:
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
        params = tuple(sym.parameters) if sym is not None else ()
        for name, comp in self.components.items():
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


def load_binding(model: StructuralModel, model_file: Path, path: Path | None = None) -> ModelBinding:
    """Read and check the binding of ``model`` (default: the file beside ``model_file``).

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
    return b
