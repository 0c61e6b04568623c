"""Isolation: fault candidates consistent with the triggered residuals.

Single-fault hypotheses are the components of the model's binding file (each physical
component violates its equations together, each sensor channel its sensor equation;
:mod:`testbed.config.binding`) and every other structural fault of the model as itself,
attributed to a component by its equation group. The signature of a hypothesis is the set
of residuals structurally sensitive to any of its equations (the bank's fault signature
matrix, columns OR-ed).

With ``T`` the residuals that have alarmed so far, a hypothesis ``h`` *explains* the alarms
when ``T`` is a subset of ``sig(h)`` (the fault signature matrix). Its *first responders*
are the residuals that respond most strongly to an emulated fault of ``h``
(:mod:`testbed.run.calibrate.sensitivity`); if ``h`` were true they would alarm first. The candidates
are, in order of preference (the first non-empty rule wins):

1. ``confirmed``: hypotheses that explain the alarms, whose first responders have all
   alarmed, and moved in the emulated direction (exactly for the components whose faults
   have one physical sign, ``emulate.one_way``; up to a global sign for biases and jams);
2. ``consistent``: hypotheses that explain the alarms and are not exonerated (a first
   responder that stayed silent exonerates; a hypothesis that cannot be emulated, e.g. an
   aerodynamic coefficient, is never exonerated);
3. ``structural``: hypotheses that explain the alarms;
4. ``best-cover``: if none explains every alarm (a multiple fault, or an alarm that is not
   due to the fault), the hypotheses explaining the most alarms. The candidate set is recomputed at every new alarm; the isolation time
is when it last changed.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from fdi.model import StructuralModel

if TYPE_CHECKING:  # pragma: no cover
    from testbed.config import ModelBinding

    from ..detect.validity import ValidityAlarm


@dataclass(frozen=True)
class Hypothesis:
    """A single-fault hypothesis: a name, the equations it violates, its component."""

    name: str
    equations: tuple[str, ...]
    component: str


def hypotheses(model: StructuralModel, binding: ModelBinding) -> tuple[Hypothesis, ...]:
    """The binding's components and sensors plus every other structural fault of ``model``."""
    out: list[Hypothesis] = []
    covered: set[str] = set()
    faults = set(model.faults)
    for name, comp in binding.components.items():
        eqs = tuple(e for e in comp.equations if e in faults)
        if eqs:
            out.append(Hypothesis(name, eqs, name))
            covered.update(eqs)
    for channel, entry in binding.sensors.items():
        if entry.equation in faults:
            out.append(Hypothesis(f"sensor:{channel}", (entry.equation,), f"sensor:{channel}"))
            covered.add(entry.equation)
    for f in model.faults:
        if f not in covered:
            group = model.equation(f).group or ""
            out.append(Hypothesis(f, (f,), binding.groups.get(group, group or f)))
    return tuple(out)


@dataclass(frozen=True)
class Isolation:
    """Isolation result of a run."""

    candidates: tuple[str, ...]  #: hypothesis names
    equations: tuple[str, ...]  #: structural faults of the candidates
    components: tuple[str, ...]
    time: float | None  #: when the candidate set settled [s]
    #: "confirmed", "consistent", "structural" or "best-cover"; after fault estimation
    #: "estimated", "ambiguous" or "estimated-structural" (testbed.run.isolate.estimation); "" if no alarm
    rule: str
    history: tuple[tuple[float, tuple[str, ...]], ...]  #: (time, candidates) at every change


def signatures(
    hyps: Sequence[Hypothesis], sensitivity: Mapping[str, Sequence[str]]
) -> dict[str, frozenset[str]]:
    """Hypothesis -> residuals structurally sensitive to it."""
    out = {}
    for h in hyps:
        eqs = set(h.equations)
        out[h.name] = frozenset(r for r, faults in sensitivity.items() if eqs & set(faults))
    return out


def candidates(
    triggered: frozenset[str],
    hyps: Sequence[Hypothesis],
    sigs: Mapping[str, frozenset[str]],
    first: Mapping[str, frozenset[str]] | None = None,
    direction: Callable[[str], bool] | None = None,
) -> tuple[tuple[str, ...], str]:
    """(candidate hypothesis names, rule used) for a set of triggered residuals.

    ``direction(h)`` says whether the observed deviation signs agree with ``h``'s emulated
    ones; a hypothesis whose first responders moved the wrong way is not confirmed.
    """
    if not triggered:
        return (), ""
    first = first or {}
    explain = [h.name for h in hyps if triggered <= sigs[h.name]]
    confirmed = [
        h for h in explain if first.get(h) and first[h] <= triggered and (direction is None or direction(h))
    ]
    if confirmed:
        return tuple(confirmed), "confirmed"
    consistent = [h for h in explain if first.get(h, frozenset()) <= triggered]
    if consistent:
        return tuple(consistent), "consistent"
    if explain:
        return tuple(explain), "structural"
    best = max(len(triggered & sigs[h.name]) for h in hyps)
    if best == 0:
        return (), "best-cover"
    return tuple(h.name for h in hyps if len(triggered & sigs[h.name]) == best), "best-cover"


def isolate(
    first_alarms: Mapping[str, float | None],
    hyps: Sequence[Hypothesis],
    sensitivity: Mapping[str, Sequence[str]],
    first: Mapping[str, frozenset[str]] | None = None,
    direction: Callable[[str], bool] | None = None,
) -> Isolation:
    """Candidates after every new alarm; the result is the final set and when it settled."""
    sigs = signatures(hyps, sensitivity)
    by_name = {h.name: h for h in hyps}
    events = sorted({t for t in first_alarms.values() if t is not None})
    history: list[tuple[float, tuple[str, ...]]] = []
    current: tuple[str, ...] = ()
    rule = ""
    settled: float | None = None
    for t in events:
        trig = frozenset(r for r, ta in first_alarms.items() if ta is not None and ta <= t)
        cand, rule = candidates(trig, hyps, sigs, first, direction)
        if cand != current or not history:
            history.append((t, cand))
            current = cand
            settled = t
    eqs = sorted({e for c in current for e in by_name[c].equations}, key=_eq_key)
    comps = sorted({by_name[c].component for c in current})
    return Isolation(
        candidates=current,
        equations=tuple(eqs),
        components=tuple(comps),
        time=settled,
        rule=rule,
        history=tuple(history),
    )


def _eq_key(e: str) -> tuple[str, int]:
    digits = "".join(ch for ch in e if ch.isdigit())
    return (e.rstrip("0123456789"), int(digits) if digits else 0)


def isolation_verdict(
    iso: Isolation,
    injected: Sequence[str],
    hyps: Sequence[Hypothesis],
    sensitivity: Mapping[str, Sequence[str]],
) -> dict[str, object]:
    """Is the injected fault isolated to the right component?

    ``injected`` are hypothesis names. Correct means: an injected hypothesis is a candidate,
    and every candidate is either in an injected hypothesis's component or structurally
    indistinguishable from one by this bank (same signature).
    """
    sigs = signatures(hyps, sensitivity)
    by_name = {h.name: h for h in hyps}
    inj_components = {by_name[h].component for h in injected if h in by_name}
    inj_sigs = {sigs[h] for h in injected if h in sigs}
    hit = any(h in iso.candidates for h in injected)
    others = [
        c for c in iso.candidates if by_name[c].component not in inj_components and sigs[c] not in inj_sigs
    ]
    return {
        "correct": bool(hit and not others),
        "injected_is_candidate": bool(hit),
        "other_components": others,
    }


def validity_isolation(alarms: Sequence[ValidityAlarm], hyps: Sequence[Hypothesis]) -> Isolation | None:
    """The isolation a validity alarm gives: the sensors whose channels alarmed (in order of
    first alarm, rule ``validity``); None without an alarm on a channel with a hypothesis."""
    by_name = {h.name: h for h in hyps}
    history: list[tuple[float, tuple[str, ...]]] = []
    current: tuple[str, ...] = ()
    for a in sorted(alarms, key=lambda a: a.first_alarm if a.first_alarm is not None else np.inf):
        if a.first_alarm is None or a.hypothesis not in by_name or a.hypothesis in current:
            continue
        current = (*current, a.hypothesis)
        history.append((a.first_alarm, current))
    if not current:
        return None
    return Isolation(
        candidates=current,
        equations=tuple(sorted({e for c in current for e in by_name[c].equations}, key=_eq_key)),
        components=tuple(sorted({by_name[c].component for c in current})),
        time=history[-1][0],
        rule="validity",
        history=tuple(history),
    )
