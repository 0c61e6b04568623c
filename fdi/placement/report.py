"""Result objects of placement, and the evaluation of a sensor set in both causalities."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from .oracle import PlacementOracle
from .requirements import Requirement, SensorCandidate
from .sets import cost_of


@dataclass(frozen=True)
class SensorGain:
    """What one sensor adds to the model on its own.

    Attributes
    ----------
    sensor : str
    cost : float
    detectable : dict of str to tuple of str
        Per causality (``mixed``, ``int``), faults it makes detectable.
    isolable_pairs : dict of str to int
        Per causality, ordered fault pairs it makes isolable.
    """

    sensor: str
    cost: float
    detectable: Mapping[str, tuple[str, ...]]
    isolable_pairs: Mapping[str, int]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "sensor": self.sensor,
            "cost": self.cost,
            "newly_detectable": {k: list(v) for k, v in self.detectable.items()},
            "isolable_pairs_gained": dict(self.isolable_pairs),
        }


@dataclass(frozen=True)
class SensorSet:
    """A minimal sensor set and what it gives, in mixed and in integral causality.

    Attributes
    ----------
    sensors : tuple of str
    cost : float
    detectable : dict of str to tuple of str
        Per causality, the detectable faults of the model with these sensors.
    isolable_pairs : dict of str to int
        Per causality, ordered pairs ``(f, g)`` with ``f`` isolable from ``g``.
    gain : dict of str to int
        Per causality, isolable ordered pairs gained over the model as it is.
    per_sensor : tuple of SensorGain
        Each sensor on its own.
    needed_for : dict of str to tuple of Requirement
        Per sensor, the requirements (among those whose families were computed) that the set
        without it misses: why the sensor is in the set.
    realizable : bool or None
        True if every requirement the set is meant to serve gets a valid residual generator
        (None: not checked).
    served : int or None
        How many of those requirements get one.
    unserved : tuple of Requirement
        The requirements it meets structurally but not with a valid residual generator.
    """

    sensors: tuple[str, ...]
    cost: float
    detectable: Mapping[str, tuple[str, ...]]
    isolable_pairs: Mapping[str, int]
    gain: Mapping[str, int]
    per_sensor: tuple[SensorGain, ...]
    realizable: bool | None = None
    served: int | None = None
    unserved: tuple[Requirement, ...] = ()
    needed_for: Mapping[str, tuple[Requirement, ...]] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "sensors": list(self.sensors),
            "cost": self.cost,
            "detectable": {k: list(v) for k, v in self.detectable.items()},
            "isolable_pairs": dict(self.isolable_pairs),
            "isolable_pairs_gained": dict(self.gain),
            "per_sensor": [
                {**g.to_dict(), "needed_for": [r.to_dict() for r in self.needed_for.get(g.sensor, ())]}
                for g in self.per_sensor
            ],
            "realizable": self.realizable,
            "served_by_valid_generators": self.served,
            "unserved_by_valid_generators": [r.to_dict() for r in self.unserved],
        }


@dataclass(frozen=True)
class SensorPlacement:
    """The minimal sensor sets of one goal on one basis.

    Attributes
    ----------
    model : str
    goal : {"detectability", "isolability"}
    basis : {"mixed", "int", "realizable"}
    candidates : tuple of SensorCandidate
    requirements : tuple of Requirement
        The requirements of the goal that the model as it is does not meet.
    unreachable : tuple of Requirement
        Those that no set of candidates meets (left out of the goal).
    families : dict of Requirement to tuple of tuple of str
        Minimal sensor sets per requirement (as far as they were computed: on the realizable
        basis a family is the integral one until a proposed set fails it).
    sets : tuple of SensorSet
        Minimal sets meeting every reachable requirement, cheapest first.
    complete : bool
        True if ``sets`` holds every minimal set (``objective="all"``) or every cheapest one.
    baseline : dict
        Detectable faults and isolable pairs of the model as it is, per causality.
    stats : dict
        Seconds, steps (DM tests and ILP solves), ILP solves, families computed; after a
        budget stop also ``cost_lower_bound``, a cost below which no unlisted set exists.
    stopped : str
        Empty when the search finished; else why it stopped (its budget), with ``sets`` the
        sets accepted until then.
    """

    model: str
    goal: str
    basis: str
    candidates: tuple[SensorCandidate, ...]
    requirements: tuple[Requirement, ...]
    unreachable: tuple[Requirement, ...]
    families: Mapping[Requirement, tuple[tuple[str, ...], ...]]
    sets: tuple[SensorSet, ...]
    complete: bool
    baseline: Mapping[str, Any] = field(default_factory=dict)
    stats: Mapping[str, Any] = field(default_factory=dict)
    stopped: str = ""

    @property
    def sensor_sets(self) -> list[frozenset[str]]:
        """The sets as frozensets, cheapest first."""
        return [frozenset(s.sensors) for s in self.sets]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (what ``testbed analyze --sensor-placement --json`` prints)."""
        return {
            "model": self.model,
            "goal": self.goal,
            "basis": self.basis,
            "candidates": len(self.candidates),
            "requirements": [r.to_dict() for r in self.requirements],
            "unreachable": [r.to_dict() for r in self.unreachable],
            "complete": self.complete,
            "baseline": dict(self.baseline),
            "sets": [s.to_dict() for s in self.sets],
            "stats": dict(self.stats),
            "stopped": self.stopped or None,
        }

    def summary(self, *, max_sets: int = 20) -> str:
        """Readable lines: the requirements and every set with its cost and gain."""
        req = [r for r in self.requirements if r not in self.unreachable]
        n_det = sum(not r.decoupled for r in req)
        lines = [
            f"sensor placement for {self.goal} ({self.basis}): {len(self.candidates)} candidate locations, "
            f"{n_det} faults to make detectable, {len(req) - n_det} fault pairs to make isolable"
        ]
        if self.stopped:
            bound = self.stats.get("cost_lower_bound")
            lines.append(
                f"  STOPPED: {self.stopped}; the {len(self.sets)} set(s) below are the ones found so far"
                + (f", and any other minimal set costs at least {bound:g}" if bound is not None else "")
                + f" ({len(self.requirements)} requirements listed so far)"
            )
        if self.unreachable:
            lines.append(f"  out of reach with these candidates: {_labels(self.unreachable)}")
        if not req and not self.stopped:
            lines.append("  nothing to add: the model already meets the goal")
            return "\n".join(lines)
        more = "" if self.complete else " (more exist)"
        lines.append(f"  {len(self.sets)} minimal sensor set(s){more}, cheapest first:")
        notes = {c.variable: c.note for c in self.candidates}
        n_faults = self.baseline.get("faults", "?")
        for s in self.sets[:max_sets]:
            gain = ", ".join(f"{k} +{v}" for k, v in s.gain.items())
            det = ", ".join(f"{k} {len(v)}/{n_faults}" for k, v in s.detectable.items())
            lines.append(
                f"    {{{', '.join(s.sensors)}}} cost {s.cost:g}: detectable {det}; isolable pairs {gain}"
            )
            if s.realizable is not None:
                lines.append(
                    f"      valid residual generators for {s.served} of {len(req)} requirements"
                    + ("" if s.realizable else f"; none for {_labels(s.unserved)}")
                )
            for g in s.per_sensor:
                gains = ", ".join(f"{k} +{v}" for k, v in g.isolable_pairs.items())
                found = sorted(set().union(*g.detectable.values())) if g.detectable else []
                what = f" ({notes[g.sensor]})" if notes.get(g.sensor) else ""
                need = s.needed_for.get(g.sensor, ())
                lines.append(
                    f"      {g.sensor}{what}, cost {g.cost:g}, alone: pairs {gains}"
                    + (f"; detects {', '.join(found)}" if found else "")
                    + (f"; needed for {_labels(need, 6)}" if need else "")
                )
        if len(self.sets) > max_sets:
            lines.append(f"    ... {len(self.sets) - max_sets} more (see --json)")
        return "\n".join(lines)


def _labels(reqs: Iterable[Requirement], cap: int = 12) -> str:
    reqs = list(reqs)
    txt = ", ".join(r.label for r in reqs[:cap])
    return txt + (f" and {len(reqs) - cap} more" if len(reqs) > cap else "")


class SetEvaluator:
    """Detectability and isolability of the model plus sensors, cached per sensor set."""

    def __init__(self, oracle: PlacementOracle) -> None:
        self.oracle = oracle
        self._cache: dict[frozenset[str], dict[str, tuple[tuple[str, ...], int]]] = {}

    def of(self, sensors: frozenset[str]) -> dict[str, tuple[tuple[str, ...], int]]:
        """Per causality: the detectable faults and the number of isolable ordered pairs of
        the model with ``sensors`` (the same as :func:`~fdi.diagnosability.isolability` of
        :func:`~fdi.placement.add_sensors`, from the oracle's cached DM tests)."""
        if sensors not in self._cache:
            o = self.oracle
            faults = o.model.faults
            out = {}
            for c in ("mixed", "int"):
                found = o.detected("", sensors, c)
                pairs = sum(len(o.detected(g, sensors, c) - {g}) for g in faults)
                out[c] = (tuple(f for f in faults if f in found), pairs)
            self._cache[sensors] = out
        return self._cache[sensors]

    def sensor_set(self, sensors: frozenset[str]) -> SensorSet:
        base, now = self.of(frozenset()), self.of(sensors)
        per = []
        for x in sorted(sensors):
            alone = self.of(frozenset([x]))
            per.append(
                SensorGain(
                    x,
                    self.oracle.cost[x],
                    {c: tuple(f for f in alone[c][0] if f not in base[c][0]) for c in alone},
                    {c: alone[c][1] - base[c][1] for c in alone},
                )
            )
        return SensorSet(
            tuple(sorted(sensors)),
            cost_of(sensors, self.oracle.cost),
            {c: v[0] for c, v in now.items()},
            {c: v[1] for c, v in now.items()},
            {c: now[c][1] - base[c][1] for c in now},
            tuple(per),
        )


@dataclass(frozen=True)
class PlacementComparison:
    """Where the realizable answer differs from a structural one (same goal and candidates).

    Attributes
    ----------
    structural, realizable : SensorPlacement
    without_valid_generator : tuple of tuple of str
        Structural sets that give some requirement no valid residual generator.
    realizable_only : tuple of tuple of str
        Realizable sets that are not minimal structural sets (they need more sensors).
    lost : tuple of Requirement
        Requirements reachable structurally, out of reach of valid generators.
    """

    structural: SensorPlacement
    realizable: SensorPlacement
    without_valid_generator: tuple[tuple[str, ...], ...]
    realizable_only: tuple[tuple[str, ...], ...]
    lost: tuple[Requirement, ...]

    @property
    def differs(self) -> bool:
        """True if the two answers are not the same family of sets."""
        return set(self.structural.sensor_sets) != set(self.realizable.sensor_sets) or bool(self.lost)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "differs": self.differs,
            "structural_basis": self.structural.basis,
            "structural_sets_without_valid_generator": [list(s) for s in self.without_valid_generator],
            "realizable_sets_not_structurally_minimal": [list(s) for s in self.realizable_only],
            "lost_requirements": [r.to_dict() for r in self.lost],
        }

    def summary(self) -> str:
        """One paragraph."""
        if not self.differs:
            return (
                f"realizable placement = {self.structural.basis} placement (every set gives valid generators)"
            )
        lines = [f"realizable placement differs from {self.structural.basis} placement:"]
        if set(self.structural.sensor_sets) == set(self.realizable.sensor_sets):
            lines.append("  the same sets, and each gives valid generators for what it serves")
        for s in self.without_valid_generator:
            lines.append(f"  {{{', '.join(s)}}} gives no valid residual generator for some requirement")
        for s in self.realizable_only:
            lines.append(f"  {{{', '.join(s)}}} is needed instead (realizable only)")
        if self.lost:
            lines.append(f"  out of reach of valid generators: {_labels(self.lost)}")
        return "\n".join(lines)
