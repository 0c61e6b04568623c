"""Fault specification and the two families of fault models.

A fault is data (:class:`FaultSpec`: kind, target, start, magnitude, profile, end) plus a
model class chosen by its kind:

* :class:`PhysicalFault` changes the aircraft. It contributes, per log sample, increments
  to writable JSBSim properties (the fault hooks of the generated systems); the model
  writes them between frames, only when they change.
* :class:`SensorFault` corrupts one measured channel after the fact, vectorised over the
  sensor's own sample times.

Each kind lives in its own module and registers itself in :data:`FAULT_KINDS`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Annotated, ClassVar

import numpy as np

from fdi.errors import did_you_mean
from testbed.fields import CONFIG, FieldError, Spec, check_fields, fail

from .profiles import Profile


@dataclass(frozen=True)
class FaultSpec:
    """One injected fault.

    Parameters
    ----------
    kind
        A key of :data:`FAULT_KINDS`, e.g. ``"propeller_damage"`` or ``"sensor_bias"``.
    target
        What the fault acts on (a surface, ``propeller``, ``motor``, ``battery``, a sensor
        name or a sensor channel); kinds with a single target fill it in.
    start
        Onset time [s] on the log clock (0 = end of the warm-up).
    magnitude
        Size of the fault in the kind's unit (see each kind); ``None`` where the kind
        allows it (``surface_stuck``/``sensor_stuck`` hold the value at the onset).
    profile
        Time shape, :class:`Profile` (step by default).
    end
        Optional time [s] at which the fault disappears.
    """

    __pydantic_config__ = CONFIG
    kind: str
    target: str
    start: Annotated[float, Spec(ge=0, unit="s", doc="onset on the log clock")]
    magnitude: Annotated[float | None, Spec(unit="the kind's unit")] = None
    profile: Profile = field(default_factory=Profile)
    end: Annotated[float | None, Spec(unit="s", doc="the fault disappears at this time")] = None

    def __post_init__(self) -> None:
        if self.kind not in FAULT_KINDS:
            fault_class(self.kind)  # registers every kind; raises for an unknown one
        check_fields(self)
        FAULT_KINDS[self.kind].validate(self)

    @property
    def label(self) -> str:
        """Short name used for log columns, e.g. ``propeller_damage:propeller``."""
        return f"{self.kind}:{self.target}"

    def active(self, t: np.ndarray) -> np.ndarray:
        """Boolean mask of the times at which the fault is present."""
        return self.profile.active(t, self.start, self.end)

    def level(self, t: np.ndarray) -> np.ndarray:
        """Profile level in [0, 1]."""
        return self.profile.level(t, self.start, self.end)

    def value(self, t: np.ndarray) -> np.ndarray:
        """Current magnitude ``magnitude * level`` (the level itself when magnitude is None)."""
        m = 1.0 if self.magnitude is None else self.magnitude
        return m * self.level(t)


class Fault(ABC):
    """Behaviour shared by all fault kinds (class-level metadata plus validation)."""

    kind: ClassVar[str]
    #: Allowed targets; empty means "decided by :meth:`targets_for`".
    targets: ClassVar[tuple[str, ...]] = ()
    default_target: ClassVar[str | None] = None
    unit: ClassVar[str] = "-"
    magnitude_min: ClassVar[float | None] = None
    magnitude_max: ClassVar[float | None] = None
    magnitude_optional: ClassVar[bool] = False
    shapes: ClassVar[tuple[str, ...]] = ("step", "ramp", "intermittent")
    description: ClassVar[str] = ""

    def __init__(self, spec: FaultSpec) -> None:
        self.spec = spec

    @classmethod
    def allowed_targets(cls) -> Sequence[str]:
        return cls.targets

    @classmethod
    def validate(cls, spec: FaultSpec) -> None:
        """Raise a :class:`~testbed.fields.FieldError` for a spec this kind cannot represent."""
        allowed = cls.allowed_targets()
        if allowed and spec.target not in allowed:
            raise fail(
                spec,
                "target",
                f"unknown target '{spec.target}' for '{cls.kind}'{did_you_mean(spec.target, allowed)}; "
                f"allowed: {', '.join(allowed)}",
            )
        if spec.magnitude is None:
            if not cls.magnitude_optional:
                raise fail(spec, (), f"fault '{cls.kind}' needs a magnitude [{cls.unit}]")
        else:
            if cls.magnitude_min is not None and spec.magnitude < cls.magnitude_min:
                raise fail(
                    spec, "magnitude", f"fault '{cls.kind}': magnitude must be >= {cls.magnitude_min:g}"
                )
            if cls.magnitude_max is not None and spec.magnitude > cls.magnitude_max:
                raise fail(
                    spec, "magnitude", f"fault '{cls.kind}': magnitude must be <= {cls.magnitude_max:g}"
                )
        if spec.profile.shape not in cls.shapes:
            raise fail(
                spec,
                "profile",
                f"fault '{cls.kind}' does not support a '{spec.profile.shape}' profile; "
                f"allowed: {', '.join(cls.shapes)}",
            )
        if spec.end is not None and spec.end <= spec.start:
            raise fail(spec, "end", f"must be after start ({spec.start:g} s), got {spec.end:g}")


class PhysicalFault(Fault):
    """A fault of the aircraft itself, injected through writable JSBSim properties."""

    @abstractmethod
    def increments(self, t: np.ndarray) -> dict[str, np.ndarray]:
        """Per-sample increments of adapter write hooks (keys of ``adapter.WRITES``).

        The model adds the increments of all faults to each hook's healthy value.
        """

    def hold_hooks(self) -> dict[str, str]:
        """Hooks whose value must be copied from a JSBSim property at the onset.

        Maps a write hook to the property read at onset (used for "stuck where it is").
        """
        return {}


class SensorFault(Fault):
    """A fault of a measured channel, applied to the sensor's samples."""

    @classmethod
    def allowed_targets(cls) -> Sequence[str]:
        from ..sensors import SENSOR_TYPES

        names = list(SENSOR_TYPES)
        for s in SENSOR_TYPES.values():
            names.extend(s.channels)
        return names

    @abstractmethod
    def apply(self, t: np.ndarray, y: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Return the corrupted samples ``y`` taken at times ``t`` (do not modify ``y``)."""

    @abstractmethod
    def stream(self, t: np.ndarray, rng: np.random.Generator) -> Callable[[int, float], float]:
        """The same fault sample by sample: ``f(j, y_j)`` corrupts sample ``j`` (taken at
        ``t[j]``, called for ``j = 0, 1, ...`` in order) exactly as :meth:`apply` does on the
        whole series; random draws for every sample of ``t`` are made here, up front."""


#: kind -> fault class, filled by the kind modules.
FAULT_KINDS: dict[str, type[Fault]] = {}


def register(cls: type[Fault]) -> type[Fault]:
    """Class decorator adding a fault kind to :data:`FAULT_KINDS`."""
    FAULT_KINDS[cls.kind] = cls
    return cls


def fault_class(kind: str) -> type[Fault]:
    """The model class of a fault kind (ScenarioError with a suggestion if unknown)."""
    from .. import faults as _package  # noqa: F401  (importing the package registers every kind)

    try:
        return FAULT_KINDS[kind]
    except KeyError:
        raise FieldError(
            "FaultSpec",
            "kind",
            f"unknown fault kind {str(kind)!r}{did_you_mean(str(kind), FAULT_KINDS)}; allowed: {', '.join(FAULT_KINDS)}",
        ) from None


def build_fault(spec: FaultSpec) -> Fault:
    """Instantiate the model of ``spec``."""
    return fault_class(spec.kind)(spec)
