"""The FDI unit on board: the residual bank and its calibrated detector, sample by sample.

:class:`OnlineFdi` is what a flight computer runs: at each log sample it reads the known
signals from the observation (through the model's binding), steps the residual bank, and
conditions and tests every residual exactly as the batch pipeline does on a whole log
(:func:`testbed.run.detect.bands.condition` and :func:`~testbed.run.detect.bands.detect`):

1. until ``settling + baseline`` each residual is buffered (angles wrapped); at that sample
   it is tared (the median of the baseline window, the circular mean for angles) and the
   buffer is replayed through the low-pass to set its state;
2. from then on: tare, wrap, low-pass (``y_k = a x_k + (1 - a) y_(k-1)``), ``u = |y - mean| /
   (std J)``, and the temporal filter (persistence k-of-n on ``u > 1``, or CUSUM);
3. an alarm is a rising edge of the filtered alarm.

On the uniform time grid of a truth flight the alarms and conditioned residuals are the
batch pipeline's, sample for sample (tested). :func:`fly_online` flies a scenario with the
unit in the loop, so a controller can act on its alarms while the aircraft flies.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from testbed.config import Cusum, Persistence, Scenario, ThresholdPolicy
from testbed.errors import ScenarioError

from .calibrate.calibration import Calibration
from .unit import FdiUnit


def _wrap(x: float) -> float:
    return float(np.angle(np.exp(1j * np.array([x])))[0])


@dataclass(frozen=True)
class OnlineSample:
    """What the unit says at one sample."""

    time: float
    residuals: dict[str, float]  #: conditioned (tared, filtered); NaN before detection starts
    alarms: frozenset[str]  #: residuals whose filtered alarm is on
    new_alarms: tuple[str, ...]  #: residuals whose alarm rose at this sample


class OnlineFdi:
    """One FDI unit (bank, binding, calibration, policy) stepped sample by sample.

    Parameters
    ----------
    fdi
        The unit's model, binding and residual bank (:func:`testbed.run.unit.scenario_unit`).
    calibration
        Its thresholds (:func:`testbed.run.calibrate.calibration.calibrate_from`).
    policy
        The threshold policy the calibration was made with (tare, low-pass, filter).
    """

    def __init__(self, fdi: FdiUnit, calibration: Calibration, policy: ThresholdPolicy) -> None:
        self.names = tuple(fdi.names)
        self.policy = policy
        self._angle = [n in fdi.angle_residuals for n in self.names]
        self._stream = fdi.bank.stream()
        if fdi.binding is None:
            raise ScenarioError(f"model '{fdi.model.name}' is bound to recorded logs only: it cannot fly")
        mapping = fdi.binding.mapping
        self._inputs = [(v, mapping[v]) for v in fdi.bank.inputs]
        table = calibration.table()
        self._mean = [table[n][0] for n in self.names]
        self._scale = [table[n][1] * table[n][2] for n in self.names]  # std * J, as the batch divides
        self._buffer: list[tuple[float, list[float]]] = []
        self._tare: list[float] | None = None
        self._y = [math.nan] * len(self.names)  # low-pass states
        self._a: float | None = None
        self._times: list[float] = []
        flt = policy.filter
        self._n = flt.n if isinstance(flt, Persistence) else 0
        self._window = [[False] * self._n for _ in self.names]
        self._count = [0] * len(self.names)
        self._pos = 0
        self._g = [0.0] * len(self.names)
        self._on = [False] * len(self.names)

    # ----------------------------------------------------------------- conditioning
    def _tared(self, i: int, x: float) -> float:
        assert self._tare is not None
        if self._angle[i]:
            return _wrap(x - self._tare[i])
        return x - self._tare[i]

    def _lowpass(self, i: int, x: float) -> float:
        if not self.policy.lowpass > 0:
            return x
        if not math.isfinite(x):
            return math.nan
        a = self._a if self._a is not None else 1.0
        if self._y[i] != self._y[i]:
            self._y[i] = x
        self._y[i] = a * x + (1.0 - a) * self._y[i]
        return self._y[i]

    def _go_live(self) -> None:
        p = self.policy
        window = [(t, r) for t, r in self._buffer if p.settling <= t < p.live_from]
        tare = []
        for i in range(len(self.names)):
            w = np.array([r[i] for _, r in window if math.isfinite(r[i])])
            if p.baseline > 0 and len(w):
                tare.append(
                    float(np.angle(np.mean(np.exp(1j * w)))) if self._angle[i] else float(np.median(w))
                )
            else:
                tare.append(0.0)
        self._tare = tare
        for _, r in self._buffer:  # replay: the low-pass state at the start of detection
            for i, x in enumerate(r):
                self._lowpass(i, self._tared(i, x))
        self._buffer = []

    # ----------------------------------------------------------------- the step
    def step(self, t: float, observation: Mapping[str, float]) -> OnlineSample:
        """Evaluate the bank on one observation (log channel -> value) at log time ``t`` [s]."""
        sample = {v: float(observation[c]) for v, c in self._inputs}
        raw, _flags = self._stream.step(t, sample)
        x = [(_wrap(v) if self._angle[i] else float(v)) for i, v in enumerate(raw.tolist())]
        self._times.append(float(t))
        if self._a is None and len(self._times) == 2 and self.policy.lowpass > 0:
            h0 = self._times[1] - self._times[0]
            self._a = h0 / (self.policy.lowpass + h0)
        p = self.policy
        if self._tare is None:
            if t < p.live_from:
                self._buffer.append((float(t), x))
                self._advance_filter([0.0] * len(x))
                return OnlineSample(float(t), dict.fromkeys(self.names, math.nan), frozenset(), ())
            self._go_live()
        y = [self._lowpass(i, self._tared(i, v)) for i, v in enumerate(x)]
        u = []
        for i, v in enumerate(y):
            ratio = abs(v - self._mean[i]) / self._scale[i]
            u.append(ratio if math.isfinite(ratio) else 0.0)
        rose = self._advance_filter(u)
        return OnlineSample(
            float(t),
            dict(zip(self.names, y, strict=True)),
            frozenset(n for n, on in zip(self.names, self._on, strict=True) if on),
            tuple(self.names[i] for i in rose),
        )

    def _advance_filter(self, u: list[float]) -> list[int]:
        """Feed one sample of exceedance ratios to the temporal filters; the indices whose
        alarm rose."""
        flt = self.policy.filter
        rose = []
        if isinstance(flt, Persistence):
            pos = self._pos
            for i, ui in enumerate(u):
                e = ui > 1.0
                self._count[i] += int(e) - int(self._window[i][pos])
                self._window[i][pos] = e
                on = self._count[i] >= flt.k
                if on and not self._on[i]:
                    rose.append(i)
                self._on[i] = on
            self._pos = (pos + 1) % self._n
        else:
            assert isinstance(flt, Cusum)
            dt = self._times[1] - self._times[0] if len(self._times) > 1 else 1.0
            for i, ui in enumerate(u):
                g = self._g[i] + (ui - flt.drift) * dt
                self._g[i] = 0.0 if g < 0.0 else g
                on = self._g[i] > flt.h
                if on and not self._on[i]:
                    rose.append(i)
                self._on[i] = on
        return rose


@dataclass
class OnlineRun:
    """A flight with the FDI unit in the loop: the log and what the unit said at each sample."""

    log: Any  #: the :class:`~testbed.truth.FlightLog`
    samples: list[OnlineSample] = field(default_factory=list)

    @property
    def time(self) -> np.ndarray:
        return np.array([s.time for s in self.samples])

    @property
    def alarms(self) -> dict[str, np.ndarray]:
        """Residual -> its filtered alarm at every sample."""
        names = self.samples[0].residuals if self.samples else {}
        return {n: np.array([n in s.alarms for s in self.samples]) for n in names}

    @property
    def residuals(self) -> dict[str, np.ndarray]:
        """Residual -> its conditioned value at every sample (NaN before detection starts)."""
        names = self.samples[0].residuals if self.samples else {}
        return {n: np.array([s.residuals[n] for s in self.samples]) for n in names}

    @property
    def first_alarm(self) -> float | None:
        """Time of the first alarm of any residual [s], None without one."""
        return next((s.time for s in self.samples if s.new_alarms), None)

    def to_pandas(self) -> Any:
        """A DataFrame indexed by time: each residual ``r_<id>`` and its alarm ``alarm_<id>``."""
        import pandas as pd

        data: dict[str, Any] = {f"r_{n}": v for n, v in self.residuals.items()}
        data.update({f"alarm_{n}": v for n, v in self.alarms.items()})
        return pd.DataFrame(data, index=pd.Index(self.time, name="time_s"))


def fly_online(
    scenario: Scenario,
    fdi: FdiUnit,
    calibration: Calibration,
    *,
    seed: int,
    controller: Callable[[OnlineSample], Mapping[str, float] | None] | None = None,
) -> OnlineRun:
    """Fly ``scenario`` with the FDI unit running in the loop.

    After each sample, ``controller`` (if given) sees what the unit said and may return
    autopilot commands (:meth:`testbed.truth.TruthModel.step`), e.g. to climb away when an
    alarm rises.
    """
    from testbed.truth import TruthModel

    unit = OnlineFdi(fdi, calibration, scenario.fdi.thresholds)
    run = OnlineRun(log=None)
    with TruthModel(scenario.truth) as model:
        obs, info = model.reset(seed=seed)
        sample = unit.step(info.time, obs)
        run.samples.append(sample)
        done = False
        while not done:
            step = model.step(controller(sample) if controller else None)
            sample = unit.step(step.time, step.observation)
            run.samples.append(sample)
            done = step.done
        run.log = model.flight_log()
    return run
