"""Sensor faults, applied to one measured channel (or every channel of a sensor).

All are vectorised over the sensor's own sample times ``t``; ``y`` is the healthy
measurement (noise included). Magnitudes are in the channel's unit. Each also runs sample by
sample (:meth:`~testbed.truth.faults.base.SensorFault.stream`, for flying with the sensors
read online), bit for bit the same as its vectorised form.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .base import SensorFault, register


@register
class SensorBias(SensorFault):
    """Adds ``magnitude * level`` (a bias step, or a bias ramp with a ramp profile)."""

    kind = "sensor_bias"
    unit = "channel unit"
    description = "additive bias"

    def apply(self, t: np.ndarray, y: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        return y + self.spec.value(t)

    def stream(self, t: np.ndarray, rng: np.random.Generator) -> Callable[[int, float], float]:
        v = self.spec.value(t).tolist()
        return lambda j, y: y + v[j]


@register
class SensorDrift(SensorFault):
    """Adds an offset growing at ``magnitude`` [unit/s] while the fault is active."""

    kind = "sensor_drift"
    unit = "channel unit per s"
    description = "offset growing at magnitude per second"

    def apply(self, t: np.ndarray, y: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        rate = self.spec.value(t)
        dt = np.diff(t, prepend=t[0])
        return y + np.cumsum(rate * dt)

    def stream(self, t: np.ndarray, rng: np.random.Generator) -> Callable[[int, float], float]:
        inc = (self.spec.value(t) * np.diff(t, prepend=t[0])).tolist()
        offset = [0.0]

        def drift(j: int, y: float) -> float:
            offset[0] = offset[0] + inc[j] if j else inc[0]  # the running sum cumsum makes
            return y + offset[0]

        return drift


@register
class SensorStuck(SensorFault):
    """Output frozen while active: at ``magnitude`` or, without one, at the last healthy sample."""

    kind = "sensor_stuck"
    unit = "channel unit"
    magnitude_optional = True
    shapes = ("step", "intermittent")
    description = "output stuck at magnitude (or at the last value before the onset)"

    def apply(self, t: np.ndarray, y: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        on = self.spec.active(t)
        out = y.copy()
        if self.spec.magnitude is not None:
            out[on] = self.spec.magnitude
            return out
        idx = np.arange(len(y))
        # index of the last sample that was not stuck, carried forward
        last_free = np.maximum.accumulate(np.where(on, -1, idx))
        keep = on & (last_free >= 0)
        out[keep] = y[last_free[keep]]
        return out

    def stream(self, t: np.ndarray, rng: np.random.Generator) -> Callable[[int, float], float]:
        on = self.spec.active(t).tolist()
        held = self.spec.magnitude
        last: list[float | None] = [None]

        def stuck(j: int, y: float) -> float:
            if not on[j]:
                last[0] = y
                return y
            if held is not None:
                return float(held)
            return y if last[0] is None else last[0]

        return stuck


@register
class SensorNoise(SensorFault):
    """Extra white noise of standard deviation ``magnitude * level``."""

    kind = "sensor_noise"
    unit = "channel unit (1 sigma)"
    magnitude_min = 0.0
    description = "additional Gaussian white noise"

    def apply(self, t: np.ndarray, y: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        return y + self.spec.value(t) * rng.standard_normal(len(t))

    def stream(self, t: np.ndarray, rng: np.random.Generator) -> Callable[[int, float], float]:
        v = (self.spec.value(t) * rng.standard_normal(len(t))).tolist()
        return lambda j, y: y + v[j]


@register
class SensorDropout(SensorFault):
    """No data while active: the samples are NaN. ``magnitude`` is not used."""

    kind = "sensor_dropout"
    unit = "-"
    magnitude_optional = True
    shapes = ("step", "intermittent")
    description = "samples missing (NaN)"

    def apply(self, t: np.ndarray, y: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        out = y.copy()
        out[self.spec.active(t)] = np.nan
        return out

    def stream(self, t: np.ndarray, rng: np.random.Generator) -> Callable[[int, float], float]:
        on = self.spec.active(t).tolist()
        return lambda j, y: math.nan if on[j] else y


@register
class SensorScale(SensorFault):
    """Scale-factor error: ``y (1 + magnitude * level)``."""

    kind = "sensor_scale"
    unit = "relative"
    description = "scale-factor error"

    def apply(self, t: np.ndarray, y: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        return y * (1.0 + self.spec.value(t))

    def stream(self, t: np.ndarray, rng: np.random.Generator) -> Callable[[int, float], float]:
        g = (1.0 + self.spec.value(t)).tolist()
        return lambda j, y: y * g[j]
