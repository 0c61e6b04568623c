"""What placement works on: candidate locations, new sensor equations and requirements."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Literal

from ..errors import AnalysisError, did_you_mean
from ..model.sensors import SensorCandidate
from ..model.structural import Equation, StructuralModel

Basis = Literal["mixed", "int", "realizable"]
BASES: tuple[str, ...] = ("mixed", "int", "realizable")
Goal = Literal["detectability", "isolability"]
SENSOR_GROUP = "new sensors"


@dataclass(frozen=True, order=True)
class Requirement:
    """Detect ``fault``; with ``decoupled`` set, isolate ``fault`` from that fault."""

    fault: str
    decoupled: str = ""

    @property
    def label(self) -> str:
        """``"f"`` or ``"f|g"`` (f isolated from g)."""
        return f"{self.fault}|{self.decoupled}" if self.decoupled else self.fault

    def to_dict(self) -> dict[str, str]:
        """JSON-ready form."""
        return {"fault": self.fault, **({"isolated_from": self.decoupled} if self.decoupled else {})}


def sensor_candidates(
    model: StructuralModel,
    candidates: Mapping[str, float] | Iterable[str | SensorCandidate] | None = None,
) -> tuple[SensorCandidate, ...]:
    """Validated candidate locations; ``None`` means every unknown at cost 1 (FDT's default).

    Raises
    ------
    AnalysisError
        For a variable that is not an unknown of the model, a duplicate, or a negative or
        non-finite cost.
    """
    if candidates is None:
        return tuple(SensorCandidate(x) for x in model.unknowns)
    if isinstance(candidates, Mapping):
        items: list[SensorCandidate] = [SensorCandidate(str(k), v) for k, v in candidates.items()]
    else:
        items = [c if isinstance(c, SensorCandidate) else SensorCandidate(str(c)) for c in candidates]
    known = set(model.unknowns)
    seen: set[str] = set()
    for c in items:
        if c.variable not in known:
            what = "a known signal" if c.variable in model.knowns else "not a variable of the model"
            raise AnalysisError(
                f"sensor candidate '{c.variable}' is {what}; candidates must be unknowns of model "
                f"'{model.name}'{did_you_mean(c.variable, model.unknowns)}"
            )
        if c.variable in seen:
            raise AnalysisError(f"sensor candidate '{c.variable}' is listed twice")
        seen.add(c.variable)
        if isinstance(c.cost, bool) or not isinstance(c.cost, (int, float)) or not math.isfinite(c.cost):
            raise AnalysisError(
                f"sensor candidate '{c.variable}': cost must be a finite number, got {c.cost!r}"
            )
        if c.cost < 0:
            raise AnalysisError(f"sensor candidate '{c.variable}': cost must be >= 0, got {c.cost:g}")
    return tuple(items)


def sensor_equation_name(model: StructuralModel, variable: str) -> tuple[str, str]:
    """``(equation, signal)`` names of a new sensor on ``variable``, unused in ``model``."""
    return _free_name(set(model.equation_names) | set(model.knowns) | set(model.unknowns), variable)


def add_sensors(model: StructuralModel, variables: Iterable[str]) -> StructuralModel:
    """The model with a fault-free sensor equation ``y_x = x`` (var_s ``{x}``) per variable.

    The equations are appended in the given order, named by :func:`sensor_equation_name`.

    Examples
    --------
    >>> from fdi.model.structural import model_from_rows
    >>> m = add_sensors(model_from_rows([["x", "z"]]), ["z"])
    >>> m.equations[-1]
    Equation(name='new_z', unknowns=('z',), knowns=('y_new_z',), faults=(), solvable=('z',), derivative_of=None, group='new sensors')
    """
    eqs = list(model.equations)
    taken = set(model.equation_names) | set(model.knowns) | set(model.unknowns)
    for x in variables:
        if x not in model.var_index:
            raise AnalysisError(f"cannot measure '{x}': not an unknown{did_you_mean(x, model.unknowns)}")
        name, signal = _free_name(taken, x)
        taken |= {name, signal}
        eqs.append(Equation(name, (x,), (signal,), (), (x,), None, SENSOR_GROUP))
    return StructuralModel(tuple(eqs), name=model.name, symbolic=model.symbolic)


def _free_name(taken: set[str], variable: str) -> tuple[str, str]:
    k = 0
    while True:
        suffix = f"_{k}" if k else ""
        eq, sig = f"new_{variable}{suffix}", f"y_new_{variable}{suffix}"
        if eq not in taken and sig not in taken:
            return eq, sig
        k += 1


def requirements(
    model: StructuralModel,
    goal: Goal = "detectability",
    *,
    faults: Iterable[str] | None = None,
    pairs: Iterable[tuple[str, str]] | None = None,
) -> tuple[Requirement, ...]:
    """The requirements of a goal: detect every fault of ``faults`` (default: all) and, for
    ``"isolability"``, isolate every ordered pair of ``pairs`` (default: all pairs of
    ``faults``)."""
    if goal not in ("detectability", "isolability"):
        raise AnalysisError(f"unknown goal '{goal}'; use detectability or isolability")
    fs = list(model.faults if faults is None else faults)
    for f in fs:
        if f not in model.fault_equations:
            raise AnalysisError(f"unknown fault '{f}'{did_you_mean(str(f), model.faults)}")
    out = [Requirement(f) for f in dict.fromkeys(fs)]
    if goal == "isolability":
        ps = [(a, b) for a in fs for b in fs if a != b] if pairs is None else list(pairs)
        for a, b in ps:
            for f in (a, b):
                if f not in model.fault_equations:
                    raise AnalysisError(f"unknown fault '{f}'{did_you_mean(str(f), model.faults)}")
            if a == b:
                raise AnalysisError(f"a fault cannot be isolated from itself ('{a}')")
        out += [Requirement(a, b) for a, b in dict.fromkeys(ps)]
    return tuple(out)
