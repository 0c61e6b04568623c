"""Frozen, validated objects of a scenario file.

A :class:`Scenario` is parsed once, at the boundary (:func:`testbed.scenario.load_scenario`);
nothing inward sees a raw dict. The truth part is a :class:`~testbed.truth.TruthConfig`;
the FDI part is a :class:`FdiConfig`: the parameter error margin, the residual bank, the
threshold policy (calibration and temporal filter), the integrator and the signal binding.
All values are SI (m, s, rad, m/s, Hz).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Literal, get_args

from fdi.errors import did_you_mean
from testbed.errors import ScenarioError
from testbed.truth import TruthConfig

BankKind = Literal["selected", "all", "list"]
BANK_KINDS: tuple[str, ...] = get_args(BankKind)
QuantileMethod = Literal["empirical", "gaussian"]
QUANTILE_METHODS: tuple[str, ...] = get_args(QuantileMethod)
FilterKind = Literal["persistence", "cusum"]
FILTER_KINDS: tuple[str, ...] = get_args(FilterKind)
#: Integrators the residual bank accepts (``fdi.numeric.ResidualBank(integrator=...)``).
INTEGRATORS: tuple[str, ...] = ("rk4", "euler", "trapezoidal", "backward-euler")


@dataclass(frozen=True)
class Persistence:
    """k-of-n persistence: alarm while at least ``k`` of the last ``n`` samples exceed the threshold."""

    k: int = 25
    n: int = 50
    kind: Literal["persistence"] = field(default="persistence", init=False)

    def __post_init__(self) -> None:
        if not (isinstance(self.k, int) and isinstance(self.n, int)) or not 1 <= self.k <= self.n:
            raise ScenarioError(f"persistence needs integers 1 <= k <= n, got k={self.k!r}, n={self.n!r}")
        if self.n > 100_000:
            raise ScenarioError(f"persistence window n={self.n} is absurdly long")


@dataclass(frozen=True)
class Cusum:
    """One-sided CUSUM of the threshold-normalised residual ``u = |z| / J``.

    ``g_k = max(0, g_{k-1} + (u_k - drift) * dt)``; the alarm is on while ``g_k > h``.
    ``drift`` is in units of the per-sample threshold (1 = the band edge); ``h`` is in
    threshold-seconds (how long, times how far, the residual must stay out of its band).
    """

    drift: float = 1.0
    h: float = 0.25
    kind: Literal["cusum"] = field(default="cusum", init=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.drift) and self.drift > 0):
            raise ScenarioError(f"cusum drift must be > 0, got {self.drift!r}")
        if not (math.isfinite(self.h) and self.h > 0):
            raise ScenarioError(f"cusum h must be > 0, got {self.h!r}")


TemporalFilter = Persistence | Cusum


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

    false_alarm_budget: float = 0.01
    calibration_flights: int = 16
    quantile: QuantileMethod = "empirical"
    margin: float = 1.5
    settling: float = 5.0
    baseline: float = 10.0
    drift_limit: float = 25.0
    filter: TemporalFilter = field(default_factory=Persistence)
    lowpass: float = 0.0

    @property
    def live_from(self) -> float:
        """Start of detection [s]: after the settling transient and the tare window."""
        return self.settling + self.baseline

    def __post_init__(self) -> None:
        if not 0 < self.false_alarm_budget < 1:
            raise ScenarioError(f"false_alarm_budget must be in (0, 1), got {self.false_alarm_budget!r}")
        if not isinstance(self.calibration_flights, int) or not 1 <= self.calibration_flights <= 200:
            raise ScenarioError(
                f"calibration_flights must be an integer in [1, 200], got {self.calibration_flights!r}"
            )
        if self.quantile not in QUANTILE_METHODS:
            raise ScenarioError(
                f"unknown quantile method '{self.quantile}'{did_you_mean(str(self.quantile), QUANTILE_METHODS)}"
            )
        if not (math.isfinite(self.margin) and 1.0 <= self.margin <= 10.0):
            raise ScenarioError(f"margin must be within [1, 10], got {self.margin!r}")
        if not (math.isfinite(self.settling) and self.settling >= 0):
            raise ScenarioError(f"settling must be >= 0, got {self.settling!r}")
        if not (math.isfinite(self.baseline) and self.baseline >= 0):
            raise ScenarioError(f"baseline must be >= 0, got {self.baseline!r}")
        if not (math.isfinite(self.drift_limit) and self.drift_limit > 0):
            raise ScenarioError(f"drift_limit must be > 0, got {self.drift_limit!r}")
        if not (math.isfinite(self.lowpass) and 0 <= self.lowpass <= 60):
            raise ScenarioError(f"lowpass must be within [0, 60] s, got {self.lowpass!r}")


@dataclass(frozen=True)
class InlineGenerator:
    """A residual generator given in the scenario by its equation set and residual equation."""

    mso: tuple[str, ...]
    residual: str
    name: str | None = None

    def __post_init__(self) -> None:
        if self.residual not in self.mso:
            raise ScenarioError(f"residual equation '{self.residual}' is not in its mso {list(self.mso)}")


@dataclass(frozen=True)
class BankChoice:
    """Which residual generators form the bank.

    * ``selected``: the generators of the model's shipped bank file (test selection);
    * ``all``: every generator of that file and of the extra bank files next to it;
    * ``list``: ``names`` picked from the shipped bank file plus ``inline`` generators.
    """

    kind: BankKind = "selected"
    names: tuple[str, ...] = ()
    inline: tuple[InlineGenerator, ...] = ()

    def __post_init__(self) -> None:
        if self.kind not in BANK_KINDS:
            raise ScenarioError(f"unknown bank '{self.kind}'{did_you_mean(str(self.kind), BANK_KINDS)}")
        if self.kind == "list" and not (self.names or self.inline):
            raise ScenarioError("a bank list needs at least one generator")
        if self.kind != "list" and (self.names or self.inline):
            raise ScenarioError(f"bank '{self.kind}' takes no generator list")
        if len(set(self.names)) != len(self.names):
            raise ScenarioError("bank list names a generator twice")


@dataclass(frozen=True)
class FdiConfig:
    """The FDI side of a scenario.

    Parameters
    ----------
    parameter_error
        Margin of the FDI model's parameters: each nominal value is scaled by a factor
        drawn from U[1 - e, 1 + e] (the paper's 10 %: 0.1), once per FDI unit (root seed).
    bank
        The residual bank.
    thresholds
        Calibration and temporal filter.
    integrator
        Integrator of the dynamic residual generators.
    binding
        Overrides of the declared signal binding: model known variable -> log channel.
    """

    parameter_error: float = 0.1
    bank: BankChoice = field(default_factory=BankChoice)
    thresholds: ThresholdPolicy = field(default_factory=ThresholdPolicy)
    integrator: str = "rk4"
    binding: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        if not (math.isfinite(self.parameter_error) and 0 <= self.parameter_error < 1):
            raise ScenarioError(f"parameter_error must be in [0, 1), got {self.parameter_error!r}")
        if self.integrator not in INTEGRATORS:
            raise ScenarioError(
                f"unknown integrator '{self.integrator}'{did_you_mean(self.integrator, INTEGRATORS)}; "
                f"allowed: {', '.join(INTEGRATORS)}"
            )


@dataclass(frozen=True)
class Scenario:
    """A complete, validated scenario (see :mod:`testbed.scenario`).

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
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ScenarioError(f"seed must be a non-negative integer, got {self.seed!r}")
        live = self.fdi.thresholds.live_from
        if live >= self.truth.duration:
            raise ScenarioError(
                f"the FDI settling and tare windows ({live:g} s) cover the whole flight ({self.truth.duration:g} s)"
            )
        for i, f in enumerate(self.truth.faults):
            if f.start < live:
                raise ScenarioError(
                    f"faults[{i}] ({f.kind}) starts at {f.start:g} s, inside the FDI settling and tare "
                    f"windows ({live:g} s): no detection can be scored there"
                )

    @property
    def faults(self) -> tuple:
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
        return _jsonable(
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


def _jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    if isinstance(x, (str, int, float, bool)) or x is None:
        return x
    return str(x)
