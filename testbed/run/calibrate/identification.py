"""Identification of an FDI unit's parameters on fault-free flights: the one entry point.

:func:`identify_unit` fits the parameters that carry a prior standard deviation
(:func:`fdi.identify.identify`: regularised prediction error, each flight's sensor turn-on
biases as nuisance) on fault-free flights of any producer (simulated or recorded), and returns
the unit with its informed parameters replaced. What to fit is one :class:`IdentifySpec`, built
from a scenario's ``fdi.identify`` and parameter error (:func:`scenario_spec`) or from a
binding's ``logs.identify`` (:func:`log_spec`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from fdi.identify import Identification, identify
from testbed.config import Identify, Scenario, ThresholdPolicy
from testbed.config.binding import LogIdentify
from testbed.errors import SimulationError

from ..detect.bands import condition
from ..unit import FdiUnit
from .bands import drift_ratio

if TYPE_CHECKING:  # pragma: no cover
    from testbed.signals.flight import Flight

Progress = Callable[[str], None]


@dataclass(frozen=True)
class IdentifySpec:
    """What to identify and how: the one configuration of :func:`identify_unit`.

    ``prior_std``: parameter -> prior standard deviation (the unit's values are the prior
    means); ``skip``: seconds left out at the start of every flight; ``residuals``: only the
    generators of these residual equations are fitted (None: all), and for the residual
    equations in ``smallest`` only those with the fewest equations (a chain through another
    model's prediction attenuates the estimates: errors in variables); ``bounded``: only the
    residuals that stay bounded on the fit flights (the calibration's drift rule) are fitted.
    """

    prior_std: dict[str, float]
    skip: float = 0.0
    decimate: int = 10
    iterations: int = 6
    informed: float = 0.5
    max_shift: float = 3.0
    residuals: tuple[str, ...] | None = None
    smallest: tuple[str, ...] = ()
    bounded: bool = False
    solver: Literal["lm", "scipy"] = "lm"  #: fdi.identify's solver


def scenario_spec(unit: FdiUnit, scenario: Scenario, cfg: Identify) -> IdentifySpec:
    """A scenario's identification: every parameter the draw moved, with the parameter error
    margin ``e`` of a factor U[1 - e, 1 + e] as prior (a standard deviation of ``e / sqrt(3)``).

    Raises
    ------
    SimulationError
        When no prior uncertainty is declared (``parameter_error`` 0): nothing to identify.
    """
    e = scenario.fdi.parameter_error
    nominal = unit.nominal
    prior = {
        p: e / math.sqrt(3.0) * abs(float(nominal[p]))
        for p, f in unit.factors.items()
        if f != 1.0 and p in nominal and nominal[p] != 0
    }
    if not prior:
        raise SimulationError(
            "fdi.identify: the unit has no uncertain parameter (fdi.parameter_error is 0): nothing to identify"
        )
    return IdentifySpec(
        prior_std=prior,
        skip=scenario.fdi.thresholds.settling,
        decimate=cfg.decimate,
        iterations=cfg.iterations,
        informed=cfg.informed,
        max_shift=cfg.max_shift,
        bounded=True,
    )


def log_spec(cfg: LogIdentify, policy: ThresholdPolicy) -> IdentifySpec | None:
    """A binding's identification on recorded logs (``logs.identify``); None when it gives no
    parameter a prior standard deviation."""
    prior = {p: s for p, s in cfg.prior_std.items() if s > 0}
    if not prior:
        return None
    return IdentifySpec(
        prior_std=prior,
        skip=max(cfg.skip, policy.settling),
        max_shift=cfg.max_shift,
        residuals=cfg.residuals,
        smallest=cfg.smallest,
    )


def fitted_residuals(unit: FdiUnit, spec: IdentifySpec) -> list[str] | None:
    """The residuals the spec's equation filters leave (None: every residual)."""
    if spec.residuals is None:
        return None
    pairs = [(n, g) for n, g in zip(unit.names, unit.generators, strict=True) if g.residual in spec.residuals]
    if spec.smallest:
        least = {
            e: min(len(g.mso) for _, g in pairs if g.residual == e) for e in {g.residual for _, g in pairs}
        }
        pairs = [
            (n, g) for n, g in pairs if g.residual not in spec.smallest or len(g.mso) == least[g.residual]
        ]
    return [n for n, _ in pairs]


def identify_unit(
    unit: FdiUnit,
    flights: Sequence[Flight],
    spec: IdentifySpec,
    policy: ThresholdPolicy,
    *,
    held_out: Sequence[Flight] = (),
    progress: Progress | None = None,
) -> tuple[FdiUnit, Identification]:
    """The unit with its parameters identified on fault-free flights (module docstring).

    Every sensor with a datasheet bias gets a bias per flight as nuisance.

    Raises
    ------
    AnalysisError
        When the fit has nothing to work on (no residual finite and varying on the flights).
    """
    inputs = tuple(unit.bank.inputs)
    segments = [(np.asarray(f.time), f.inputs(inputs)) for f in flights if len(f.time) > 10]
    chosen = fitted_residuals(unit, spec)
    if spec.bounded:
        chosen = [n for n in (unit.names if chosen is None else chosen) if _bounded(unit, n, flights, policy)]
    with np.errstate(all="ignore"):
        out = identify(
            unit.bank,
            segments,
            prior_std=spec.prior_std,
            held_out=[(np.asarray(f.time), f.inputs(inputs)) for f in held_out],
            skip=spec.skip,
            wrap=sorted(unit.angle_residuals),
            decimate=spec.decimate,
            iterations=spec.iterations,
            informed=spec.informed,
            max_shift=spec.max_shift,
            residuals=chosen,
            segment_biases={b.variable: b.std for b in unit.biases},
            solver=spec.solver,
            progress=progress,
        )
    values = {p: e.estimate for p, e in out.estimates.items() if e.informed}
    return unit.with_parameters(values), out


def _bounded(unit: FdiUnit, name: str, flights: Sequence[Flight], policy: ThresholdPolicy) -> bool:
    series, tare = [], None
    inputs = tuple(unit.bank.inputs)
    for f in flights:
        r = condition(
            unit.bank.run(f.time, f.inputs(inputs)).residuals[name],
            f.time,
            settling=policy.settling,
            baseline=policy.baseline,
            angle=name in unit.angle_residuals,
        )
        settled = f.time >= policy.settling
        series.append(r[settled])
        tare = f.time[settled] < policy.live_from
    if tare is None or not all(np.isfinite(s).mean() > 0.99 for s in series):
        return False
    return drift_ratio(series, tare) <= policy.drift_limit
