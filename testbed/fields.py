"""Field rules of the frozen configuration dataclasses, declared once in the annotation.

A field states its bounds, unit and meaning in one :class:`Spec`::

    @dataclass(frozen=True)
    class Wind:
        __pydantic_config__ = CONFIG
        north: Annotated[float, Spec(unit="m/s", doc="air-mass velocity north")] = 0.0

        def __post_init__(self) -> None:
            check_fields(self)            # bounds and scalar types, from the annotations
            ...                           # cross-field rules, by hand

The same declaration serves three readers: :func:`check_fields` enforces it when a
dataclass is built in Python; the configuration loader (:mod:`testbed.config`) validates
files against the dataclasses with pydantic, which runs ``__post_init__``; and the JSON
Schema generated from the dataclasses carries the bounds, units and descriptions
(``Spec.__get_pydantic_json_schema__``). This module imports nothing heavy, so
:mod:`testbed.truth` can use it without knowing any file format.
"""

from __future__ import annotations

import math
import numbers
import types
import typing
from dataclasses import dataclass, fields
from functools import cache
from typing import Any, Literal, Union, get_args, get_origin

from testbed.errors import ScenarioError

#: ``__pydantic_config__`` of every configuration dataclass: unknown keys are errors.
CONFIG: dict[str, Any] = {"extra": "forbid"}


class FieldError(ScenarioError):
    """A field of a configuration dataclass violates a rule.

    ``path`` locates the offending value inside the dataclass (a field name, or a field
    then indices and keys such as ``("faults", 2, "start")``), so a file loader can point
    at its line; ``reason`` says what is wrong.
    """

    def __init__(self, owner: str, path: str | tuple[str | int, ...], reason: str) -> None:
        self.owner = owner
        self.path: tuple[str | int, ...] = (path,) if isinstance(path, str) else tuple(path)
        self.reason = reason
        where = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in self.path)
        super().__init__(f"{owner}{where}: {reason}")


def fail(obj: Any, path: str | tuple[str | int, ...], reason: str) -> FieldError:
    """A :class:`FieldError` of ``obj`` (a dataclass instance) at ``path``; raise it."""
    return FieldError(type(obj).__name__, path, reason)


@dataclass(frozen=True)
class Spec:
    """Bounds, unit and description of one field (``Annotated[float, Spec(...)]``).

    Bounds apply to numbers (each element of a tuple of numbers); ``None`` values of an
    optional field are not checked. ``finite`` (the default) refuses infinities and NaN.
    """

    ge: float | None = None
    gt: float | None = None
    le: float | None = None
    lt: float | None = None
    unit: str = ""
    doc: str = ""
    finite: bool = True

    def violation(self, x: float) -> str | None:
        """Why ``x`` breaks the rule (None if it does not)."""
        if x != x:
            return "NaN is not allowed"
        if self.finite and not math.isfinite(x):
            return f"must be finite, got {x!r}"
        ok = (
            (self.ge is None or x >= self.ge)
            and (self.gt is None or x > self.gt)
            and (self.le is None or x <= self.le)
            and (self.lt is None or x < self.lt)
        )
        return None if ok else f"must be {self.describe()}, got {x:g}"

    def describe(self) -> str:
        """The allowed range in words: ``within [0, 1]``, ``> 0``, ``<= 30``."""
        lo = self.ge if self.ge is not None else self.gt
        hi = self.le if self.le is not None else self.lt
        if lo is not None and hi is not None:
            left = "[" if self.ge is not None else "("
            right = "]" if self.le is not None else ")"
            return f"within {left}{lo:g}, {hi:g}{right}"
        if lo is not None:
            return f"{'>=' if self.ge is not None else '>'} {lo:g}"
        if hi is not None:
            return f"{'<=' if self.le is not None else '<'} {hi:g}"
        return "a number"

    def __get_pydantic_json_schema__(self, schema: Any, handler: Any) -> dict[str, Any]:
        js = dict(handler(schema))
        target = js["items"] if js.get("type") == "array" and isinstance(js.get("items"), dict) else js
        for key, value in (
            ("minimum", self.ge),
            ("exclusiveMinimum", self.gt),
            ("maximum", self.le),
            ("exclusiveMaximum", self.lt),
        ):
            if value is not None:
                target[key] = value
        text = self.doc + (f" [{self.unit}]" if self.unit else "")
        if text:
            js["description"] = text.strip()
        if self.unit:
            js["x-unit"] = self.unit
        return js


@cache
def _rules(cls: type) -> tuple[tuple[str, Any, Spec | None], ...]:
    hints = typing.get_type_hints(cls, include_extras=True)
    out = []
    for f in fields(cls):
        hint = hints[f.name]
        spec = None
        if get_origin(hint) is typing.Annotated:
            base, *meta = get_args(hint)
            spec = next((m for m in meta if isinstance(m, Spec)), None)
            hint = base
        out.append((f.name, hint, spec))
    return tuple(out)


def _scalar_problem(value: Any, hint: Any) -> str | None:
    """Why ``value`` is not of the scalar type ``hint`` (None if it is, or if ``hint`` is not
    a plain scalar type this checker knows)."""
    origin = get_origin(hint)
    if origin in (Union, types.UnionType):
        options = get_args(hint)
        if value is None and type(None) in options:
            return None
        problems = [_scalar_problem(value, o) for o in options if o is not type(None)]
        return None if any(p is None for p in problems) else problems[0]
    if origin is Literal:
        allowed = get_args(hint)
        return None if value in allowed else f"must be one of {', '.join(map(repr, allowed))}, got {value!r}"
    if hint is bool:
        return None if isinstance(value, bool) else f"expected true or false, got {value!r}"
    if hint is int:
        ok = isinstance(value, numbers.Integral) and not isinstance(value, bool)
        return None if ok else f"expected an integer, got {value!r}"
    if hint is float:
        ok = isinstance(value, numbers.Real) and not isinstance(value, bool)
        return None if ok else f"expected a number, got {value!r}"
    if hint is str:
        return None if isinstance(value, str) else f"expected text, got {value!r}"
    return None


def check_fields(obj: Any) -> None:
    """Check every field of a dataclass instance against its annotation.

    Scalar types (bool, int, float, str, literals, optionals of those) and the bounds of a
    :class:`Spec`. Raises :class:`FieldError` (a ``ScenarioError``) naming the first
    offending field.
    """
    cls: type = type(obj)  # plain ``type``: mypy takes a type[...] for unhashable (python/mypy#11470)
    owner = cls.__name__
    for name, hint, spec in _rules(cls):
        value = getattr(obj, name)
        problem = _scalar_problem(value, hint)
        if problem is None and spec is not None and value is not None:
            values = value if isinstance(value, tuple) else (value,)
            for x in values:
                if isinstance(x, numbers.Real) and not isinstance(x, bool):
                    problem = spec.violation(float(x))
                    if problem:
                        break
        if problem:
            raise FieldError(owner, name, problem)
