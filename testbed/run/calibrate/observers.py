"""Observer gains of an FDI unit, designed on one fault-free flight (scenario ``fdi.observer``).

For every dynamic generator of the unit's bank (built in observer form, :func:`build_unit`
with ``observers=True``):

1. its states are integrated open loop over the flight (:meth:`ResidualBank.states`) and the
   generator is linearised in the middle of the flight; the residual's white-noise density
   comes from its sample-to-sample differences; a first gain is designed
   (:func:`fdi.numeric.observer.design_observer`);
2. with that gain the states are integrated again (an observer tracks the measurements, so
   the operating points are the flight's, not a drifted open loop's), the generator is
   linearised at ``points`` samples and designed at each (Kalman and gradient injection,
   :func:`fdi.numeric.observer.design_observer`); the gain kept is the one that holds at every
   point with the smallest drift bound (:func:`_choose`), its fault retention reported as the
   worst over the points and the faults.

A generator whose linearisation is stable, whose drift the residual cannot see, or for which
no injection keeps the policy's share of a fault stays open loop (K = 0), with the reason.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from fdi.errors import SolverError
from fdi.numeric.observer import (
    LinearGenerator,
    Linearizer,
    ObserverDesign,
    design_observer,
    drift_gain,
    fast_enough,
    fault_retention,
    observer_gain,
    seen_stable,
)
from testbed.config import Observer
from testbed.signals.flight import Flight

from ..unit import FdiUnit


@dataclass(frozen=True)
class ObserverReport:
    """One residual's observer, as the calibration stores it.

    Attributes
    ----------
    gain : tuple of float
        K per state (zeros: open loop).
    reason : str
    kept_1s, kept_5s : float
        The least share of a fault's open-loop step response kept 1 s and 5 s after its onset,
        over the faults and the operating points (NaN for open loop).
    drift_open, drift_closed : float
        Residual after 60 s per unit constant error in one state equation, open loop and
        with the gain (the bound on the fault-free drift).
    """

    gain: tuple[float, ...]
    reason: str
    kept_1s: float = math.nan
    kept_5s: float = math.nan
    drift_open: float = math.nan
    drift_closed: float = math.nan

    @property
    def used(self) -> bool:
        return any(k != 0.0 for k in self.gain)


@dataclass(frozen=True)
class ObserverCalibration:
    """The observers of a unit: residual -> its report (every residual with states)."""

    flight: str = ""
    residuals: dict[str, ObserverReport] = field(default_factory=dict)

    @property
    def gains(self) -> dict[str, tuple[float, ...]]:
        return {n: r.gain for n, r in self.residuals.items()}

    @property
    def used(self) -> tuple[str, ...]:
        return tuple(n for n, r in self.residuals.items() if r.used)


def _noise(r: np.ndarray, dt: float) -> float:
    d = np.diff(r[np.isfinite(r)])
    sd = float(np.std(d)) / math.sqrt(2.0) if len(d) > 2 else 0.0
    return max(sd, 1e-9) ** 2 * dt


def design_observers(unit: FdiUnit, flight: Flight, policy: Observer) -> ObserverCalibration:
    """Design the observer gains of ``unit`` on the fault-free ``flight`` (module docstring)."""
    bank = unit.bank
    why = unit.evaluable(flight)
    names = [n for n in bank.observers if not why.get(n)]
    if not names:
        return ObserverCalibration(flight.name)
    t = flight.time
    sig = flight.inputs(tuple(bank.inputs))
    dt = float(np.median(np.diff(t)))
    plans = {p.name: p for p in bank.plans if p.name in names}
    with np.errstate(all="ignore"):
        open_res = bank.run(t, sig, only=names)
        open_states = bank.states(t, sig, only=names)
    noise = {name: _noise(open_res[name], dt) for name in names}
    n = len(t)
    mid = n // 2
    points = np.unique(np.linspace(int(0.2 * n), int(0.95 * n) - 1, policy.points).astype(int))
    reports: dict[str, ObserverReport] = {}
    lin_of = {name: Linearizer(unit.model, plans[name]) for name in names}
    values = {**bank.parameters, **dict.fromkeys(bank.gains, 0.0)}  # linearised open loop

    def at(k: int, states: dict[str, np.ndarray], name: str) -> LinearGenerator:
        p = plans[name]
        sample = {i: float(sig[i][k]) for i in p.inputs}
        return lin_of[name](values, sample, [float(states[s][k]) for s in p.states])

    def open_loop(name: str, reason: str, drift: float = math.nan) -> ObserverReport:
        return ObserverReport(tuple(0.0 for _ in plans[name].states), reason, drift_open=drift)

    first: dict[str, tuple[LinearGenerator, ObserverDesign]] = {}
    for name in names:
        try:
            lin = at(mid, open_states[name], name)
            d = design_observer(lin, noise=noise[name], keep=policy.keep, at=policy.at, dt=dt)
        except SolverError as exc:
            reports[name] = open_loop(name, f"open loop: {exc}")
            continue
        if d.use:
            first[name] = (lin, d)
        else:
            reports[name] = open_loop(name, d.reason, d.drift_open)
    if first:
        tracked = unit.with_observers({k: d.gain for k, (_, d) in first.items()}).bank
        with np.errstate(all="ignore"):
            closed_states = tracked.states(t, sig, only=list(first))
        for name, first_design in first.items():
            lins, designs = [], []
            for k in points:
                try:
                    lin = at(int(k), closed_states[name], name)
                except SolverError:
                    continue
                lins.append(lin)
                for form in ("kalman", "observable", "gradient"):
                    try:
                        d = design_observer(
                            lin, noise=noise[name], keep=policy.keep, at=policy.at, form=form, dt=dt
                        )
                    except SolverError:
                        continue
                    if d.use:
                        designs.append((lin, d))
            if not designs:
                designs, lins = [first_design], lins or [first_design[0]]
            reports[name] = _choose(designs, lins, noise[name], policy, dt)
    return ObserverCalibration(flight.name, {n: reports[n] for n in names if n in reports})


#: Process-noise multipliers tried on each point design: a stronger injection than the
#: strongest one keeping ``keep`` at one point may be needed to stay stable at every point.
ROBUST_STEPS = (1.0, 4.0, 16.0, 64.0, 256.0)


def _choose(
    designs: Sequence[tuple[LinearGenerator, ObserverDesign]],
    lins: Sequence[LinearGenerator],
    noise: float,
    policy: Observer,
    dt: float,
) -> ObserverReport:
    """A gain that holds at every operating point: among the point designs and their stronger
    variants (:data:`ROBUST_STEPS`) that keep the residual from diverging at every point
    (:func:`~fdi.numeric.observer.seen_stable`) and keep ``keep`` of every fault ``at`` s after
    its onset there, the one with the smallest bound on the fault-free drift
    (:func:`~fdi.numeric.observer.drift_gain` after 60 s, worst point); failing that, the
    stable one that keeps the most."""
    scored = []
    for lin, d in designs:
        for m in ROBUST_STEPS:
            try:
                K = observer_gain(lin, d.form, d.q * m, noise)
            except SolverError:
                continue
            if all(seen_stable(lin, K) and fast_enough(lin, K, dt) for lin in lins):
                kept = _worst(lins, K, (1.0, 5.0, policy.at))
                scored.append((d, K, kept, max(drift_gain(x, K) for x in lins)))
                if not kept[2] < policy.keep * (1 - 1e-3):
                    break  # a stronger one keeps less
    zero = tuple(0.0 for _ in designs[0][1].gain)
    d_open = max(drift_gain(lin, None) for lin in lins)
    if not scored:
        return ObserverReport(
            zero, "open loop: no designed gain is stable at every operating point", drift_open=d_open
        )
    good = [x for x in scored if not x[2][2] < policy.keep * (1 - 1e-3)]
    if good:
        d, K, kept, drift = min(good, key=lambda x: x[3])
    else:
        d, K, kept, drift = max(scored, key=lambda x: -math.inf if math.isnan(x[2][2]) else x[2][2])
    return ObserverReport(
        tuple(float(k) for k in K),
        d.reason
        if good
        else f"{d.reason.split(';')[0]}; stable everywhere only keeping {kept[2]:.2f} at {policy.at:g} s",
        kept_1s=kept[0],
        kept_5s=kept[1],
        drift_open=d_open,
        drift_closed=drift,
    )


def _worst(lins: Sequence[LinearGenerator], K: np.ndarray, times: Sequence[float]) -> tuple[float, ...]:
    """The least share kept at each of ``times``, over the faults and the points (NaN where
    no fault reaches the residual)."""
    worst = [math.inf] * len(times)
    for lin in lins:
        for vals in fault_retention(lin, K, times).values():
            for i, v in enumerate(vals):
                if math.isfinite(v):
                    worst[i] = min(worst[i], v)
    return tuple(w if math.isfinite(w) else math.nan for w in worst)
