"""Isolation by fault estimation: each consistent hypothesis's fault fitted after the alarm.

The structural rules of :mod:`testbed.run.isolate.isolation` say which hypotheses *can* explain the
alarms; with noise, parameter errors and a propeller whose fault moves the same residuals as
a current-sensor bias, several can. Here each structurally consistent hypothesis gets its
fault parameter, declared in the model's binding file (``sensors.<channel>.estimate``,
``components.<name>.estimate``; :mod:`testbed.config.binding`):

* a sensor: a bias on its reading (and a relative gain error where the binding lists it);
* a component: FDI parameters scaled (blade damage: C_T and C_P times ``1 - d``; a winding
  resistance: ``R_m`` times ``1 + x``), or a surface input stuck at a constant deflection.

The parameter is fitted by least squares over every residual on the window
``[t_a, t_a + WINDOW]`` after the first alarm ``t_a`` (from ``result.detection``, so it works
after the band and the sequential policy alike), with each residual tared over the
``REFERENCE`` seconds before ``t_a - LEAD`` and weighted by its noise level and correlation
time (:class:`fdi.fault_estimation.FaultFit`). Hypotheses are ranked by their GLR cost; the
verdict is the best one when every other's margin, scaled by the residuals' noise
correlation, reaches the *level* and its raw margin the model-error floor; otherwise the
ambiguity set with the margins.

The noise levels, their correlation and the level are calibrated once per FDI unit, on its
first fault-free calibration flight (:func:`calibrate_estimation`): the residuals' spread over
the fit windows of several pseudo alarms, and the largest scaled margin by which a wrong
hypothesis beat the true one (or any hypothesis beat the others without a fault) when the
binding's reference faults are emulated there (sensor biases of ``fault_size``; components as
``emulate`` says), ranked in the linearised fit. The model-error floor is ``e^2`` of what the
best hypothesis explains, with ``e`` the unit's parameter error margin
(:func:`fdi.fault_estimation.verdict`): a winding resistance and a voltage-sensor bias both
shift the back-EMF by about ``I dR``, and at a steady current they differ by less than what
10 % parameter errors leave unexplained.

An ambiguity set is narrowed by the structural rules' own evidence when they used any (rule
``confirmed`` or ``consistent``: the hypothesis's emulated first responders fired, in the
right direction, or at least none that should have fired stayed silent): the verdict is
then the members of the set the rules keep (rule ``estimated-structural``). A structurally
consistent hypothesis without a declared fault parameter cannot be ranked, so it stays in
the set. In consistency-based diagnosis a hypothesis is a diagnosis only if no test rejects it (Reiter
1987); the estimation and the first-responder test are two such tests. The estimation
block of the result keeps the full ranking and its margins.

References
----------
M. Basseville and I. Nikiforov, *Detection of Abrupt Changes: Theory and Application*,
Prentice Hall, 1993 (the GLR test and isolation among fault hypotheses).
R. Isermann, *Fault-Diagnosis Systems*, Springer, 2006, Ch. 10 (parameter estimation for
fault diagnosis).
R. Reiter, "A theory of diagnosis from first principles", Artificial Intelligence 32(1), 1987.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from fdi.errors import AnalysisError
from fdi.fault_estimation import (
    FaultFit,
    FaultModel,
    NoiseLevel,
    Ranking,
    ResidualCorrelation,
    verdict,
    with_parameter_uncertainty,
)
from fdi.identify import autocorrelation_time
from testbed.errors import ScenarioError

from ..calibrate.calibration import EstimationCalibration, EstimationTrial
from .isolation import Hypothesis, Isolation, _eq_key, candidates, signatures

if TYPE_CHECKING:  # pragma: no cover
    from testbed.config import Scenario, ThresholdPolicy
    from testbed.signals.flight import Flight

    from ..calibrate.calibration import Calibration
    from ..unit import FdiUnit

REFERENCE = 5.0  #: tare window before the fault [s]
LEAD = 0.5  #: the fault is taken to start this long before the first alarm [s]
WINDOW = 8.0  #: fit window after the first alarm [s]
MIN_WINDOW = 1.0  #: shortest fit window worth estimating on [s]
DECIMATE = 5
PSEUDO_ALARMS = 3  #: pseudo alarm times per calibration flight
MIN_LEVEL = 10.0  #: the margin level never goes below this (2 log LR: odds of about 150:1)
SETTLE = 10.0  #: the bank runs from this long before the reference window [s]


def fault_models(fdi: FdiUnit) -> dict[str, tuple[FaultModel, ...]]:
    """Hypothesis -> its fault models, from the binding (those the bank sees at all).

    Raises
    ------
    ScenarioError
        A component's declared fault parameter that the bank cannot express (a parameter no
        generator of the bank uses, an input the bank does not read).
    """
    declared = fdi.declared
    bank = fdi.bank
    inputs = set(bank.inputs)
    out: dict[str, tuple[FaultModel, ...]] = {}
    for channel, entry in declared.sensors.items():
        fed = tuple(v for v in declared.variables_of(channel) if v in inputs)
        if not fed:
            continue  # no residual reads this sensor: never a candidate
        out[f"sensor:{channel}"] = tuple(
            FaultModel(
                f"sensor:{channel}",
                kind,
                fed,
                entry.fault_size if kind == "bias" else 0.05,
                label=f"{channel} {kind}",
                bounds=(-0.9, 10.0) if kind == "gain" else (-math.inf, math.inf),
            )
            for kind in entry.estimate
        )
    for name, comp in declared.components.items():
        est = comp.estimate
        if est is None:
            continue
        bounds = (
            cast("tuple[float, float]", tuple(est.range)) if est.range is not None else (-math.inf, math.inf)
        )
        if est.input is not None:
            model = FaultModel(name, "constant", (est.input,), est.size, label=est.label, bounds=bounds)
        else:
            sign = -1.0 if est.effect == "loss" else 1.0
            model = FaultModel(
                name, "scale", est.parameters, est.size, label=est.label, sign=sign, bounds=bounds
            )
        try:
            model.resolve(bank)
        except AnalysisError as exc:
            raise ScenarioError(f"{declared.source}: components.{name}.estimate: {exc}") from None
        out[name] = (model,)
    return out


def turn_on_biases(fdi: FdiUnit) -> dict[str, tuple[tuple[str, ...], float]]:
    """Sensor -> (the bank inputs it feeds, its datasheet turn-on bias std): the nuisance
    biases every hypothesis is fitted with (binding ``sensors.<channel>.bias_std``)."""
    declared = fdi.declared
    inputs = set(fdi.bank.inputs)
    out = {}
    for channel, entry in declared.sensors.items():
        fed = tuple(v for v in declared.variables_of(channel) if v in inputs)
        if fed and entry.bias_std:
            out[f"sensor:{channel}"] = (fed, float(entry.bias_std))
    return out


def _pseudo_alarms(time: np.ndarray, live_from: float) -> list[float]:
    lo = live_from + REFERENCE + LEAD
    hi = float(time[-1]) - WINDOW
    if hi <= lo:
        return []
    return [float(x) for x in np.linspace(lo, hi, PSEUDO_ALARMS)]


def _emulated_data(
    fdi: FdiUnit, flight: Flight, h: str, t_fault: float, sig: dict[str, np.ndarray]
) -> tuple[dict[str, float], dict[str, np.ndarray]] | None:
    """(parameter changes from ``t_fault``, signals) with hypothesis ``h``'s reference fault
    from ``t_fault``, or None."""
    from ..calibrate.sensitivity import parameter_faults

    after = flight.time >= t_fault
    declared = fdi.declared
    if h.startswith("sensor:"):
        ch = h.removeprefix("sensor:")
        entry = declared.sensors[ch]
        fed = [v for v in declared.variables_of(ch) if v in sig]
        return {}, {**sig, **{v: np.where(after, sig[v] + entry.fault_size, sig[v]) for v in fed}}
    comp = declared.components.get(h)
    if comp is None or comp.emulate is None:
        return None
    if comp.emulate.jam is not None and comp.emulate.jam in sig:
        u = sig[comp.emulate.jam]
        k0 = int(np.argmax(after))
        return {}, {**sig, comp.emulate.jam: np.where(after, 2.0 * u - u[k0], u)}
    changes = parameter_faults(fdi).get(h)
    if not changes:
        return None
    return changes, sig


def reference_onset(flight: Flight, policy: ThresholdPolicy) -> float | None:
    """Where calibration starts its reference faults on a calibration flight [s]: the middle
    pseudo alarm less the lead; None on a flight too short to calibrate estimation."""
    times = _pseudo_alarms(np.asarray(flight.time), policy.live_from)
    return times[len(times) // 2] - LEAD if times else None


def fly_reference_faults(scenario: Scenario, fdi: FdiUnit, seed: int, onset: float) -> dict[str, Flight]:
    """The calibration flight of ``seed`` flown again in the truth model with each component's
    reference fault (binding ``components.<name>.estimate.reference``: the first truth fault
    kind and target of the component) from ``onset``; hypothesis -> its flight. Flights
    that diverge are left out."""
    from testbed.truth import FaultSpec

    from ..flights import fly_flight

    out: dict[str, Flight] = {}
    base = scenario.fault_free()
    for name, comp in fdi.declared.components.items():
        est = comp.estimate
        if est is None or est.reference is None or not comp.faults:
            continue
        kind, targets = next(iter(comp.faults.items()))
        spec = FaultSpec(kind=kind, target=targets[0], start=float(onset), magnitude=float(est.reference))
        flight = fly_flight(replace(base, truth=replace(base.truth, faults=(spec,))), fdi, seed)
        if not flight.diverged:
            out[name] = flight
    return out


def estimation_for_unit(
    scenario: Scenario, fdi: FdiUnit, flight: Flight, cal: Calibration, seed: int
) -> EstimationCalibration:
    """The estimation block of a unit's calibration as runs and campaigns make it: on its
    calibration flight ``flight`` (flown with ``seed``), with the components' reference faults
    flown again in the truth model (:func:`fly_reference_faults`)."""
    from .isolation import hypotheses

    policy = scenario.fdi.thresholds
    onset = reference_onset(flight, policy)
    truth = fly_reference_faults(scenario, fdi, seed, onset) if onset is not None else {}
    est = calibrate_estimation(
        fdi, flight, cal, policy, hypotheses(fdi.model, fdi.declared),
        model_error=scenario.fdi.parameter_error, truth=truth,
    )  # fmt: skip
    return replace(est, reference_flights=tuple(sorted(truth)))


def calibrate_estimation(
    fdi: FdiUnit,
    flight: Flight,
    cal: Calibration,
    policy: ThresholdPolicy,
    hyps: Sequence[Hypothesis],
    *,
    model_error: float,
    truth: Mapping[str, Flight] | None = None,
) -> EstimationCalibration:
    """The estimation block of a calibration: noise levels, their correlation, the margin
    level and the model error (module docstring), from a fault-free calibration flight of
    the unit; ``model_error`` is the unit's parameter error margin; ``truth``: the same
    flight with reference faults flown in the truth model (:func:`fly_reference_faults`),
    ranked like the emulated ones."""
    models = fault_models(fdi)
    times = _pseudo_alarms(np.asarray(flight.time), policy.live_from)
    if not times or not models:
        why = "flight too short to calibrate estimation" if models else "no hypothesis has a fault parameter"
        return EstimationCalibration(level=math.inf, model_error=model_error, note=why)
    time = np.asarray(flight.time)
    sig = flight.inputs(fdi.bank.inputs)
    healthy = fdi.bank.run(time, sig).residuals
    angles = fdi.angle_residuals
    usable = [n for n, c in cal.residuals.items() if not c.excluded]
    noise: dict[str, list[float]] = {}
    normalised: dict[str, np.ndarray] = {}
    for n in usable:
        parts = []
        for ta in times:
            t_f = ta - LEAD
            ref = (time >= t_f - REFERENCE) & (time < t_f)
            win = (time >= ta) & (time <= ta + WINDOW)
            x = np.asarray(healthy[n], dtype=float)
            d = x[win] - _mean(x[ref])
            parts.append(np.angle(np.exp(1j * d)) if n in angles else d)
        allx = np.concatenate(parts)
        if not np.isfinite(allx).all():
            continue
        std = float(np.sqrt(np.mean(allx**2)))
        if std > 0:
            tau = float(np.median([autocorrelation_time(p) for p in parts]))
            noise[n] = [std, tau]
            normalised[n] = allx / std
    levels = {n: NoiseLevel(s, t) for n, (s, t) in noise.items()}
    corr = ResidualCorrelation.estimate(normalised)
    sigs = signatures(hyps, fdi.sensitivity)
    flat = [m for ms in models.values() for m in ms]
    # the flight's own turn-on biases are fitted out of the truth-flown trials only (the
    # emulated ones are many, and a level set without them errs on the cautious side)
    nuisance = turn_on_biases(fdi)
    trials: list[EstimationTrial] = []
    worst = 0.0
    for i, ta in enumerate(times):
        fit = FaultFit(
            fdi.bank, time, sig, onset=ta - LEAD, window=(ta, ta + WINDOW),
            reference=REFERENCE, settle=SETTLE, noise=levels, wrap=sorted(angles), decimate=DECIMATE,
            correlation=corr,
        )  # fmt: skip
        # fault-free: how decisively does noise alone pick a hypothesis?
        ff = _Linear(fit, flat).ranking(fit.base, list(models))
        if len(ff) >= 2:
            m = min(fit.scaled_margins([v for _, _, v in ff])[1:])
            worst = max(worst, m)
            trials.append(EstimationTrial(alarm=ta, best=ff[0][0], margin=round(m, 3)))
        if i != len(times) // 2:
            continue
        # reference faults at the middle pseudo alarm, emulated in the FDI bank and flown in
        # the truth model, ranked as a run ranks them
        trial_data = [(h, "emulated", _emulated_data(fdi, flight, h, ta - LEAD, sig)) for h in models]
        trial_data += [
            (h, "truth", ({}, tl.inputs(fdi.bank.inputs)))
            for h, tl in (truth or {}).items()
            if h in models and len(tl.time) == len(time)
        ]
        for h, source, data in trial_data:
            if data is None:
                continue
            changes, fsig = data
            raw = _run(fdi.bank, fit, fsig, changes)
            trig = frozenset(n for n in usable if _alarms(raw[n], fit, cal.residuals[n], ta, n in angles))
            if not trig:
                continue  # the reference fault is not detected here: nothing to isolate
            pool = [g for g in candidates(trig, hyps, sigs)[0] if g in models]
            if h not in pool:
                trials.append(
                    EstimationTrial(alarm=ta, truth=h, source=source, note="not structurally consistent")
                )
                continue
            emulated = FaultFit(
                fdi.bank, time, fsig, onset=ta - LEAD, window=(ta, ta + WINDOW),
                reference=REFERENCE, settle=SETTLE, noise=levels, wrap=sorted(angles), decimate=DECIMATE,
                correlation=corr, changes=changes, nuisance=nuisance if source == "truth" else None,
            )  # fmt: skip
            ranking = emulated.rank([m for g in pool for m in models[g]], iterations=3, local=0)
            ranked = ranking.estimates
            # by how much (scaled) the best wrong hypothesis beat the true one
            confident_error = ranking.margins()[h] if ranked[0].hypothesis != h else 0.0
            worst = max(worst, confident_error)
            trials.append(
                EstimationTrial(
                    alarm=ta,
                    truth=h,
                    source=source,
                    best=ranked[0].hypothesis,
                    pool=len(pool),
                    margin=round(ranking.margin(), 3) if len(ranked) > 1 else None,
                    confident_error=round(confident_error, 3),
                )
            )
    stored = corr.to_json()  # the matrix to 4 decimals: what a cached calibration holds
    return EstimationCalibration(
        level=max(MIN_LEVEL, worst),
        model_error=model_error,
        noise={n: (float(a), float(b)) for n, (a, b) in noise.items()},
        correlation_names=tuple(stored["names"]),
        correlation=tuple(tuple(float(x) for x in row) for row in stored["matrix"]),
        effective_residuals=round(corr.effective(), 3),
        trials=tuple(trials),
        window={"reference": REFERENCE, "lead": LEAD, "fit": WINDOW},
    )


def _mean(x: np.ndarray) -> float:
    """The mean of the finite samples (NaN when there is none: the residual cannot run there)."""
    x = x[np.isfinite(x)]
    return float(x.mean()) if len(x) else math.nan


def _alarms(x: np.ndarray, fit: FaultFit, c: Any, ta: float, angle: bool) -> bool:
    """Does residual ``x`` (tared before the onset) leave its calibrated band for a tenth of
    the fit window?"""
    if not math.isfinite(c.threshold):
        return False
    w = (fit.time >= ta) & (fit.time <= ta + WINDOW)
    ref = (fit.time >= fit.onset - REFERENCE) & (fit.time < fit.onset)
    d = x[w] - _mean(x[ref])
    if angle:
        d = np.angle(np.exp(1j * d))
    return bool(len(d)) and bool(np.mean(np.abs(d) > c.threshold * c.std) > 0.1)


def _run(
    bank: Any, fit: FaultFit, signals: Mapping[str, np.ndarray], changes: Mapping[str, float]
) -> dict[str, np.ndarray]:
    window = {k: np.asarray(v)[fit.keep] for k, v in signals.items() if k in bank.inputs}
    if bank is fit.bank and not fit.changes:  # only the residuals the fault moves are run again
        return fit.residuals(window, changes)
    res = bank.run(fit.time, window, changes_from=(fit.onset, changes) if changes else None)
    return {n: np.asarray(res.residuals[n], dtype=float) for n in bank.names}


class _Linear:
    """Each model's effect linearised at its nominal parameter on one flight window: the
    ranking of many emulated faults for one bank run per model."""

    def __init__(self, fit: FaultFit, models: Sequence[FaultModel]) -> None:
        self.effects: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
        for m in models:
            targets = fit.targets_of(m)
            if m.kind == "constant":
                theta0 = float(np.mean([fit.signals[v][fit.k0] for v in targets]))
                d0 = fit.evaluate(m, targets, theta0) - fit.base
            else:
                theta0, d0 = 0.0, np.zeros_like(fit.base)
            lo, hi = m.bounds
            theta1 = float(np.clip(theta0 + m.step, lo, hi))
            g = (fit.evaluate(m, targets, theta1) - fit.base - d0) / (theta1 - theta0)
            self.effects.setdefault(m.hypothesis, []).append((d0, g))

    def ranking(self, observed: np.ndarray, pool: Sequence[str]) -> list[tuple[str, float, np.ndarray]]:
        """(hypothesis, cost, fitted residual vector), best first."""
        out = []
        for h in pool:
            best: tuple[float, np.ndarray] | None = None
            for d0, g in self.effects.get(h, ()):
                a = observed + d0
                gg = float(g @ g)
                e = a - g * (float(g @ a) / gg) if gg > 0 else a
                if best is None or float(e @ e) < best[0]:
                    best = (float(e @ e), e)
            if best is not None:
                out.append((h, best[0], best[1]))
        return sorted(out, key=lambda x: (x[1], x[0]))


@dataclass(frozen=True)
class EstimatedIsolation:
    """What estimation added to a run's isolation."""

    isolation: Isolation
    ranking: Ranking | None
    pool: tuple[str, ...]  #: the structurally consistent hypotheses
    unestimated: tuple[str, ...]  #: ... of which the binding declares no fault parameter
    level: float
    window: tuple[float, float] | None
    note: str = ""
    structural: Isolation | None = None  #: the structural isolation it started from
    floor: float = 0.0  #: the model-error floor of the raw margins
    ambiguity: tuple[str, ...] = ()  #: the estimation's verdict before the structural rules

    def to_json(self) -> dict[str, Any]:
        r = self.ranking
        # the estimate of the verdict: the best-ranked hypothesis among the candidates
        chosen = [e for e in r.estimates if e.hypothesis in self.isolation.candidates] if r else []
        best = chosen[0] if chosen else (r.estimates[0] if r and r.estimates else None)
        margins = r.margins() if r else {}
        raw = r.raw_margins() if r else {}
        return {
            "level": self.level if math.isfinite(self.level) else None,
            "floor": round(self.floor, 3),
            "window_s": list(self.window) if self.window else None,
            "pool": list(self.pool),
            "unestimated": list(self.unestimated),
            "margin": (round(r.margin(), 3) if r and math.isfinite(r.margin()) else None),
            "best": best.to_json() if best else None,
            "estimates": [
                {
                    **e.to_json(),
                    "margin": round(margins[e.hypothesis], 3),
                    "raw_margin": round(raw[e.hypothesis], 3),
                }
                for e in r.estimates
            ]
            if r
            else [],
            "note": self.note,
            "structural": list(self.structural.candidates) if self.structural else None,
            "structural_rule": self.structural.rule if self.structural else None,
            "ambiguity": list(self.ambiguity),
        }


def estimate_isolation(
    fdi: FdiUnit,
    flight: Flight,
    cal: Calibration,
    first_alarms: Mapping[str, float | None],
    hyps: Sequence[Hypothesis],
    fallback: Isolation,
) -> EstimatedIsolation:
    """Isolation by fault estimation after the first alarm (module docstring). Without an
    alarm, a calibrated estimation block, or an estimable consistent hypothesis, the
    structural isolation ``fallback`` stands (and the note says why)."""
    est = cal.estimation
    level = float(est.level) if est is not None else math.inf
    times = [t for t in first_alarms.values() if t is not None]
    if not times:
        return EstimatedIsolation(fallback, None, (), (), level, None, "no alarm")
    if est is None:
        return EstimatedIsolation(
            fallback, None, (), (), level, None, "the calibration has no estimation block"
        )
    if not est.noise:
        why = est.note or "the calibration has no residual noise levels"
        return EstimatedIsolation(fallback, None, (), (), level, None, why)
    ta = min(times)
    t_end = min(ta + WINDOW, float(flight.time[-1]))
    if t_end - ta < MIN_WINDOW:
        return EstimatedIsolation(
            fallback, None, (), (), level, None, f"less than {MIN_WINDOW:g} s after the alarm"
        )
    trig = frozenset(r for r, t in first_alarms.items() if t is not None and t <= t_end)
    sigs = signatures(hyps, fdi.sensitivity)
    pool, _ = candidates(trig, hyps, sigs)
    # with an alarm that is not the fault's, the structural rules' own candidates stay in
    pool = (*pool, *(h for h in fallback.candidates if h not in pool))
    models = fault_models(fdi)
    estimable = [h for h in pool if h in models]
    unestimated = tuple(h for h in pool if h not in models)
    if not estimable:
        return EstimatedIsolation(
            fallback,
            None,
            tuple(pool),
            unestimated,
            level,
            (ta, t_end),
            "no consistent hypothesis is estimable",
        )
    sig = flight.inputs(fdi.bank.inputs)
    try:
        fit = FaultFit(
            fdi.bank, np.asarray(flight.time), sig, onset=ta - LEAD, window=(ta, t_end), reference=REFERENCE,
            settle=SETTLE, noise=est.levels, wrap=sorted(fdi.angle_residuals), decimate=DECIMATE,
            correlation=est.residual_correlation, nuisance=turn_on_biases(fdi),
        )  # fmt: skip
    except AnalysisError as exc:  # no usable residual or no reference window before the alarm
        return EstimatedIsolation(
            fallback,
            None,
            tuple(pool),
            unestimated,
            level,
            (ta, t_end),
            str(exc).removeprefix("fault estimation: "),
        )
    flat = [m for h in estimable for m in models[h]]
    e = float(est.model_error)
    ranking = with_parameter_uncertainty(fit.rank(flat), flat, e / math.sqrt(3.0))
    v = verdict(ranking, level, model_error=e)
    by_name = {h.name: h for h in hyps}
    # a hypothesis the binding gives no fault parameter is not ranked, so not ruled out
    chosen = (*v.candidates, *unestimated)
    unique = len(chosen) == 1
    ambiguity = chosen
    rule = "estimated" if unique else "ambiguous"
    if not unique and fallback.rule in ("confirmed", "consistent"):
        kept = tuple(c for c in chosen if c in fallback.candidates)
        if kept and len(kept) < len(chosen):
            chosen, rule = kept, ("estimated-structural" if len(kept) == 1 else "ambiguous")
    settled = max(
        (e.settled for e in ranking.estimates if e.hypothesis in chosen and e.settled), default=t_end
    )
    iso = Isolation(
        candidates=chosen,
        equations=tuple(sorted({e for c in chosen for e in by_name[c].equations}, key=_eq_key)),
        components=tuple(sorted({by_name[c].component for c in chosen})),
        time=float(settled),
        rule=rule,
        history=(*fallback.history, (float(settled), chosen)),
    )
    return EstimatedIsolation(
        iso, ranking, tuple(pool), unestimated, level, (ta, t_end), structural=fallback, floor=v.floor,
        ambiguity=ambiguity,
    )  # fmt: skip


__all__ = [
    "EstimatedIsolation",
    "calibrate_estimation",
    "estimate_isolation",
    "estimation_for_unit",
    "fault_models",
    "fly_reference_faults",
    "reference_onset",
]
