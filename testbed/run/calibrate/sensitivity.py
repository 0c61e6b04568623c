"""Numerical fault sensitivity: which residuals respond first to each fault hypothesis.

The fault signature matrix says which residuals *can* respond to a fault; with noise and
10 % parameter errors, many respond so weakly that they never alarm. To exonerate a
hypothesis from the silence of its residuals, only the residuals that respond *most* to it
may count. They are found by emulating the fault on a fault-free calibration flight and
re-evaluating the bank, as the model's binding file says (:mod:`testbed.config.binding`):

* a sensor fault: a bias of the binding's reference size (``sensors.<channel>.fault_size``)
  on the variables its channel feeds, from the start of detection on;
* a component with ``emulate.jam``: the surface jammed at the start of detection: the FDI
  sees ``2 u(t) - u(t0)`` while the surface follows ``u(t)`` (the mismatch of a jam);
* a component with ``emulate.parameters``: the FDI parameters scaled by the given factors,
  the model mismatch of the reference fault (e.g. C_T and C_P over 0.8 for 20 % blade damage).

For each residual the response is the 90th percentile, after ``live_from``, of
``|r_emulated - r_healthy| / (J std)`` (threshold units). The *first responders* of a
hypothesis are the residuals whose response is at least ``KAPPA`` times the largest one
and above ``MIN_RESPONSE``: if the hypothesis were true, they would be the first to alarm.
"""

from __future__ import annotations

import fnmatch
from collections.abc import Callable, Mapping

import numpy as np

from testbed.config import ThresholdPolicy
from testbed.signals.flight import Flight

from ..unit import FdiUnit
from .calibration import Calibration

KAPPA = 0.5
MIN_RESPONSE = 0.25  #: below a quarter of a threshold, a residual is not a responder at all


def parameter_faults(fdi: FdiUnit) -> dict[str, dict[str, float]]:
    """Hypothesis -> the FDI parameter changes that emulate it (binding ``emulate.parameters``)."""
    p = fdi.parameters
    out = {}
    for name, comp in fdi.declared.components.items():
        em = comp.emulate
        if em is None or not em.parameters:
            continue
        changes: dict[str, float] = {}
        for pattern, factor in em.parameters.items():
            for k in fnmatch.filter(p, pattern):
                changes[k] = p[k] * factor
        if changes:
            out[name] = changes
    return out


def one_way(fdi: FdiUnit) -> frozenset[str]:
    """Hypotheses emulated in their only physical direction (binding ``emulate.one_way``);
    the others (biases, jams) may have either sign."""
    return frozenset(
        n for n, c in fdi.declared.components.items() if c.emulate is not None and c.emulate.one_way
    )


def _response(
    healthy: Mapping[str, np.ndarray],
    faulty: Mapping[str, np.ndarray],
    live: np.ndarray,
    cal: Calibration,
    angles: frozenset[str] = frozenset(),
    unit: float | None = None,
) -> dict[str, float]:
    out = {}
    for n, c in cal.residuals.items():
        if c.excluded:
            out[n] = 0.0
            continue
        diff = np.asarray(faulty[n])[live] - np.asarray(healthy[n])[live]
        if n in angles:
            diff = np.angle(np.exp(1j * diff))
        # threshold units: the band's half-width, or for the sequential test a shift of twice
        # the CUSUM drift in innovation standard deviations (one that alarms within frames)
        d = np.abs(diff) / (c.threshold * c.std if unit is None else unit * c.std)
        ok = np.isfinite(d)
        d = d[ok]
        sign = 1.0 if float(np.median(diff[ok])) >= 0 else -1.0 if len(d) else 1.0
        out[n] = round(sign * float(np.quantile(d, 0.9)), 4) if len(d) else 0.0
    return out


def emulate(
    fdi: FdiUnit,
    flight: Flight,
    cal: Calibration,
    policy: ThresholdPolicy,
    *,
    progress: Callable[[str], None] | None = None,
) -> dict[str, dict[str, float]]:
    """Hypothesis name -> residual -> response (threshold units) of the emulated fault.

    The one fault-sensitivity entry point of single runs and campaigns: each fault starts
    where detection starts (``policy.live_from``), on a fault-free calibration flight of
    the FDI unit.
    """
    live = flight.time >= policy.live_from
    unit = 2.0 * policy.sequential.drift if policy.sequential is not None else None
    base = fdi.evaluate(flight)
    healthy = base.residuals
    inputs = set(fdi.bank.inputs)
    angles = fdi.angle_residuals
    out: dict[str, dict[str, float]] = {}
    sig = flight.inputs(fdi.bank.inputs)
    for channel, entry in fdi.declared.sensors.items():
        fed = [v for v in fdi.bank.inputs if v in fdi.declared.variables_of(channel)]
        if not fed:
            continue
        biased = {v: np.where(live, sig[v] + entry.fault_size, sig[v]) for v in fed}
        res = fdi.bank.run(flight.time, {**sig, **biased})
        out[f"sensor:{channel}"] = _response(healthy, res.residuals, live, cal, angles, unit)
    k0 = int(np.argmax(live)) if live.any() else 0
    for name, comp in fdi.declared.components.items():
        var = comp.emulate.jam if comp.emulate is not None else None
        if var is not None and var in inputs:
            u = sig[var]
            jam = np.where(live, 2.0 * u - u[k0], u)
            res = fdi.bank.run(flight.time, {**sig, var: jam})
            out[name] = _response(healthy, res.residuals, live, cal, angles, unit)
    for h, changes in parameter_faults(fdi).items():
        bank = fdi.bank_with(changes)
        out[h] = _response(healthy, bank.run(flight.time, sig).residuals, live, cal, angles, unit)
    if progress:
        progress(f"fault sensitivity: {len(out)} hypotheses emulated on a calibration flight")
    return out


def first_responders(sensitivity: Mapping[str, Mapping[str, float]]) -> dict[str, frozenset[str]]:
    """Hypothesis -> the residuals that respond most (see the module docstring)."""
    out: dict[str, frozenset[str]] = {}
    for h, resp in sensitivity.items():
        top = max((abs(v) for v in resp.values()), default=0.0)
        if top < MIN_RESPONSE:
            out[h] = frozenset()
            continue
        out[h] = frozenset(r for r, v in resp.items() if abs(v) >= KAPPA * top and abs(v) >= MIN_RESPONSE)
    return out


def direction_consistent(
    hypothesis: str,
    sensitivity: Mapping[str, Mapping[str, float]],
    observed: Mapping[str, float],
    one_way: frozenset[str] = frozenset(),
) -> bool:
    """Do the observed deviation signs of the triggered first responders match the emulated
    ones (exactly for ``one_way`` hypotheses, up to one global sign otherwise)?"""
    resp = sensitivity.get(hypothesis, {})
    first = first_responders({hypothesis: resp})[hypothesis]
    pairs = [(np.sign(resp[r]), np.sign(observed[r])) for r in first if r in observed and observed[r] != 0]
    if not pairs:
        return True
    same = all(a == b for a, b in pairs)
    if hypothesis in one_way:
        return same
    return same or all(a == -b for a, b in pairs)
