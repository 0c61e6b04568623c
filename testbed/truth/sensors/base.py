"""Sensor models: seeded, vectorised, applied to the truth log after (or during) a flight.

A sensor samples truth at its own rate and adds, per error term, non-zero-mean Gaussian
errors (the paper's measurement model):

    y_j = ideal(t_j - delay) + b_j + w_j,        w_j ~ N(0, noise^2) white,
    b_j = b_0 constant with b_0 ~ N(0, bias^2)   (turn-on bias, drawn per run), or
    b_j = Gauss-Markov with stationary std ``bias`` and correlation time ``bias_tau``.

Sensor faults are then applied channel by channel at the sensor's sample times, and the
samples are held (zero-order) onto the uniform log clock. All random numbers of a sensor
come from its own stream, drawn for the whole configured flight at once, so a sensor's
noise does not depend on the other sensors, on the faults or on where a run stopped.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, ClassVar

import numpy as np

from fdi.errors import did_you_mean
from testbed.errors import ScenarioError
from testbed.fields import Spec, check_fields

if TYPE_CHECKING:  # pragma: no cover
    from ..faults.base import SensorFault


@dataclass(frozen=True)
class ErrorModel:
    """Error of one term: white-noise std, turn-on bias std, optional bias correlation time."""

    noise: Annotated[float, Spec(ge=0, unit="term unit", doc="white-noise standard deviation")]
    bias: Annotated[float, Spec(ge=0, unit="term unit", doc="turn-on bias standard deviation")]
    bias_tau: Annotated[float | None, Spec(gt=0, unit="s", doc="bias correlation time (Gauss-Markov)")] = None

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class SensorSpec:
    """Configuration of one sensor: its rate, delay and the error model of each term."""

    name: str
    rate: Annotated[float, Spec(gt=0, unit="Hz", doc="sample rate, at most the log rate")]
    errors: tuple[tuple[str, ErrorModel], ...]
    delay: Annotated[float, Spec(ge=0, le=2, unit="s", doc="measurement delay")] = 0.0

    def __post_init__(self) -> None:
        cls = sensor_type(self.name)
        check_fields(self)
        terms = [t for t, _ in self.errors]
        if sorted(terms) != sorted(cls.terms):
            raise ScenarioError(f"sensor '{self.name}': error terms must be {', '.join(cls.terms)}")

    def error(self, term: str) -> ErrorModel:
        for name, model in self.errors:
            if name == term:
                return model
        raise KeyError(term)


class Sensor(ABC):
    """A sensor type. Subclasses declare their channels, error terms and defaults.

    Subclasses implement :meth:`ideal` (noise-free term values from truth) and, when the
    terms are not the output channels themselves, :meth:`to_channels`.
    """

    name: ClassVar[str]
    channels: ClassVar[tuple[str, ...]]
    #: Error terms; by default one per channel.
    terms: ClassVar[tuple[str, ...]] = ()
    default_rate: ClassVar[float]
    default_errors: ClassVar[Mapping[str, ErrorModel]]
    #: Channels that are angles to wrap to (-pi, pi].
    wrapped: ClassVar[tuple[str, ...]] = ()
    description: ClassVar[str] = ""

    def __init_subclass__(cls, **kwargs: object) -> None:
        super().__init_subclass__(**kwargs)
        if not cls.terms and getattr(cls, "channels", None):
            cls.terms = cls.channels

    def __init__(self, spec: SensorSpec, constants: Mapping[str, float]) -> None:
        self.spec = spec
        self.constants = constants

    @classmethod
    def default_spec(cls) -> SensorSpec:
        return SensorSpec(
            name=cls.name, rate=cls.default_rate, errors=tuple((t, cls.default_errors[t]) for t in cls.terms)
        )

    @abstractmethod
    def ideal(self, truth: Mapping[str, np.ndarray], idx: np.ndarray) -> dict[str, np.ndarray]:
        """Noise-free value of each error term at log indices ``idx``."""

    def to_channels(
        self, terms: dict[str, np.ndarray], truth: Mapping[str, np.ndarray], idx: np.ndarray
    ) -> dict[str, np.ndarray]:
        """Map (corrupted) term values to output channels; identity by default."""
        return terms

    # ------------------------------------------------------------------ pipeline
    def sample_times(self, duration: float) -> np.ndarray:
        """Sensor sample times over a flight of ``duration`` seconds."""
        n = int(np.floor(duration * self.spec.rate + 1e-9)) + 1
        return np.arange(n) / self.spec.rate

    def draw_errors(self, n: int, rng: np.random.Generator) -> tuple[dict[str, np.ndarray], dict[str, float]]:
        """Error sequences of every term for ``n`` samples and the drawn turn-on biases."""
        dt = 1.0 / self.spec.rate
        errors: dict[str, np.ndarray] = {}
        biases: dict[str, float] = {}
        for term in self.terms:
            model = self.spec.error(term)
            b0 = rng.standard_normal()
            innov = rng.standard_normal(n)
            white = rng.standard_normal(n)
            if model.bias_tau is None:
                bias = np.full(n, model.bias * b0)
            else:
                a = np.exp(-dt / model.bias_tau)
                drive = np.empty(n)
                drive[0] = model.bias * b0
                drive[1:] = model.bias * np.sqrt(1.0 - a * a) * innov[1:]
                from scipy.signal import lfilter  # here: scipy.signal takes ~0.5 s to import

                bias = lfilter([1.0], [1.0, -a], drive)
            errors[term] = bias + model.noise * white
            biases[term] = float(bias[0])
        return errors, biases

    def measure(
        self,
        truth: Mapping[str, np.ndarray],
        log_rate: float,
        duration: float,
        n_log: int,
        rng: np.random.Generator,
        faults: Sequence[tuple[str, SensorFault, np.random.Generator]] = (),
    ) -> tuple[dict[str, np.ndarray], dict[str, float]]:
        """Measured channels on the log clock (first ``n_log`` samples) and the turn-on biases.

        ``faults`` holds ``(channel, fault, rng)`` for the faults targeting this sensor.
        """
        t_s = self.sample_times(duration)
        errors, biases = self.draw_errors(len(t_s), rng)
        log_t = np.arange(n_log) / log_rate
        # sensor samples that exist in the (possibly truncated) log
        n_s = int(np.searchsorted(t_s, log_t[-1] + 1e-9, side="right")) if n_log else 0
        t_s = t_s[:n_s]
        idx = np.floor(np.maximum(t_s - self.spec.delay, 0.0) * log_rate + 1e-9).astype(np.intp)
        ideal = self.ideal(truth, idx)
        corrupted = {term: ideal[term] + errors[term][:n_s] for term in self.terms}
        values = self.to_channels(corrupted, truth, idx)
        for channel, fault, frng in faults:
            values[channel] = fault.apply(t_s, values[channel], frng)
        for channel in self.wrapped:
            values[channel] = np.angle(np.exp(1j * values[channel]))
        hold = np.floor(log_t * self.spec.rate + 1e-9).astype(np.intp)
        hold = np.minimum(hold, n_s - 1)
        return {c: values[c][hold] for c in self.channels}, biases


class SensorStream:
    """One sensor read online, log sample by log sample, equal to :meth:`Sensor.measure`.

    The error sequences (and every fault's random draws) are drawn up front for the whole
    configured flight from the same streams :meth:`Sensor.measure` uses; each new sensor
    sample is computed from the derived truth row it looks at (``truth_row(i)``, one-element
    arrays) with the same arithmetic, so the online and the batch measurements are the same
    numbers.
    """

    def __init__(
        self,
        sensor: Sensor,
        log_rate: float,
        duration: float,
        rng: np.random.Generator,
        faults: Sequence[tuple[str, SensorFault, np.random.Generator]] = (),
    ) -> None:
        self.sensor = sensor
        self.log_rate = log_rate
        self.t = sensor.sample_times(duration)
        self.errors, self.biases = sensor.draw_errors(len(self.t), rng)
        delay = sensor.spec.delay
        self.idx = np.floor(np.maximum(self.t - delay, 0.0) * log_rate + 1e-9).astype(np.intp).tolist()
        self.faults = [(ch, f.stream(self.t, frng)) for ch, f, frng in faults]
        self.samples: dict[str, list[float]] = {c: [] for c in sensor.channels}
        self._zero = np.zeros(1, dtype=np.intp)

    def at(self, k: int, truth_row: Callable[[int], Mapping[str, np.ndarray]]) -> dict[str, float]:
        """The channels as logged at log sample ``k`` (the newest sensor sample, held)."""
        rate = self.sensor.spec.rate
        j = min(int(np.floor(k / self.log_rate * rate + 1e-9)), len(self.t) - 1)
        s = self.sensor
        while len(self.samples[s.channels[0]]) <= j:
            n = len(self.samples[s.channels[0]])
            truth = truth_row(self.idx[n])
            ideal = s.ideal(truth, self._zero)
            corrupted = {term: ideal[term] + self.errors[term][n : n + 1] for term in s.terms}
            values = s.to_channels(corrupted, truth, self._zero)
            out = {c: float(values[c][0]) for c in s.channels}
            for channel, fault in self.faults:
                out[channel] = fault(n, out[channel])
            for channel in s.wrapped:
                out[channel] = float(np.angle(np.exp(1j * np.array([out[channel]])))[0])
            for c in s.channels:
                self.samples[c].append(out[c])
        return {c: self.samples[c][j] for c in s.channels}


class DirectSensor(Sensor):
    """A sensor whose channels measure truth signals one to one (``sources``)."""

    sources: ClassVar[Mapping[str, str]]

    def ideal(self, truth: Mapping[str, np.ndarray], idx: np.ndarray) -> dict[str, np.ndarray]:
        return {c: truth[self.sources[c]][idx] for c in self.channels}


#: name -> sensor class, filled by the sensor modules.
SENSOR_TYPES: dict[str, type[Sensor]] = {}


def register(cls: type[Sensor]) -> type[Sensor]:
    """Class decorator adding a sensor type to :data:`SENSOR_TYPES`."""
    SENSOR_TYPES[cls.name] = cls
    return cls


def sensor_type(name: str) -> type[Sensor]:
    """The sensor class called ``name`` (ScenarioError with a suggestion if unknown)."""
    from .. import sensors as _package  # noqa: F401  (importing the package registers every sensor)

    try:
        return SENSOR_TYPES[name]
    except KeyError:
        raise ScenarioError(
            f"unknown sensor '{name}'{did_you_mean(name, SENSOR_TYPES)}; allowed: {', '.join(SENSOR_TYPES)}"
        ) from None


def channel_owner(channel: str) -> str | None:
    """Name of the sensor producing ``channel`` (None if no sensor does)."""
    from .. import sensors as _package  # noqa: F401

    for name, cls in SENSOR_TYPES.items():
        if channel in cls.channels:
            return name
    return None
