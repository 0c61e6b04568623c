"""YAML documents -> frozen, validated dataclasses, with every error located in the file.

One path for every configuration file (scenarios, campaigns, binding files). The
dataclasses declare their fields, bounds and units (:mod:`testbed.fields`) and their
cross-field rules (``__post_init__``); :func:`build` validates a node of a
:class:`~fdi.yamlio.YamlDoc` against them with pydantic, in strict JSON mode (numbers stay
numbers, text stays text, mappings become dataclasses, lists become tuples), and turns the
first problem into one line::

    scenario.yaml:12: flight.wind.nroth: unknown key 'nroth' (did you mean 'north'?); allowed: north, east, down

:func:`json_schema` gives the JSON Schema (draft 2020-12) of the same dataclasses.

References
----------
pydantic 2 (validation of standard-library dataclasses through ``TypeAdapter``).
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import types
import typing
from collections.abc import Callable, Hashable, Mapping
from functools import cache
from pathlib import Path
from typing import Any, Literal, TypeVar, Union, cast, get_args, get_origin, overload

from fdi.errors import did_you_mean
from fdi.yamlio import KeyPath, YamlDoc, load_yaml
from testbed.errors import ScenarioError
from testbed.fields import FieldError

T = TypeVar("T")

#: How pydantic error types read in a message (the input is appended where it helps).
_EXPECTED = {
    "float_type": "expected a number",
    "float_parsing": "expected a number",
    "int_type": "expected an integer",
    "int_parsing": "expected an integer",
    "int_from_float": "expected an integer",
    "bool_type": "expected true or false",
    "bool_parsing": "expected true or false",
    "string_type": "expected text",
    "dict_type": "expected a mapping",
    "dataclass_type": "expected a mapping",
    "model_type": "expected a mapping",
    "tuple_type": "expected a list",
    "list_type": "expected a list",
    "none_required": "expected nothing (null)",
}


def shorthand(fn: Callable[[Any], Any], input_type: Any = None) -> Any:
    """Annotation metadata: ``fn`` rewrites a file's short form (``turbulence: light``) into
    the dataclass's full form before validation; ``input_type`` is what the JSON Schema shows
    (default: the full form). ``fn``'s result leaves JSON, so its lists become tuples (what
    strict validation of tuple fields accepts) before it is validated."""
    from pydantic import BeforeValidator

    def full_form(value: Any) -> Any:
        return _tuples(fn(value))

    if input_type is None:
        return BeforeValidator(full_form)
    return BeforeValidator(full_form, json_schema_input_type=input_type)


def _tuples(x: Any) -> Any:
    """Lists as tuples, recursively: what strict validation of tuple fields accepts once a
    value has left JSON (a short form's rewrite)."""
    if isinstance(x, list | tuple):
        return tuple(_tuples(v) for v in x)
    if isinstance(x, dict):
        return {k: _tuples(v) for k, v in x.items()}
    return x


@dataclasses.dataclass(frozen=True)
class SchemaPatch:
    """Annotation metadata: ``patch`` edits the JSON Schema of the annotated dataclass in place
    (for short forms a plain type cannot state, such as an optional target). Applied once."""

    patch: Callable[[dict[str, Any]], None]

    def __get_pydantic_json_schema__(self, schema: Any, handler: Any) -> Any:
        js = handler(schema)
        target = handler.resolve_ref_schema(js)
        if not target.get("x-shorthand"):
            self.patch(target)
            target["x-shorthand"] = True
        return js


# A class or type form is hashable, but mypy takes a type[...] for unhashable (python/mypy#11470),
# so the callers cast to Hashable for the cache.
@cache
def _adapter(cls: Any) -> Any:
    from pydantic import TypeAdapter

    return TypeAdapter(cls)


def read_document(path: str | Path, what: str, error: type[ScenarioError] = ScenarioError) -> YamlDoc:
    """Read the YAML file of a ``what`` (``scenario``, ``campaign``...) safely, with its lines.

    Raises
    ------
    ScenarioError
        (or ``error``) A folder, a missing or unreadable file, malformed YAML.
    """
    p = Path(path)
    if p.is_dir():
        raise error(f"{p}: is a folder, expected a {what} YAML file")
    return load_yaml(p, error=error)


def node(doc: YamlDoc, path: KeyPath) -> Any:
    """The value at ``path`` of ``doc`` (None where the path does not exist)."""
    value: Any = doc.data
    for part in path:
        if isinstance(part, int):
            if not isinstance(value, list) or not 0 <= part < len(value):
                return None
        elif not isinstance(value, dict) or part not in value:
            return None
        value = value[part]
    return value


def _plain(doc: YamlDoc, value: Any, path: KeyPath, error: type[ScenarioError]) -> Any:
    """Check that ``value`` holds only what a configuration file may (mappings with text
    keys, lists, text, finite numbers, booleans, null) and return it unchanged."""
    if isinstance(value, dict):
        for k, v in value.items():
            if not isinstance(k, str):
                raise doc.fail(error, path, f"keys must be text, got {k!r}")
            _plain(doc, v, (*path, k), error)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _plain(doc, v, (*path, i), error)
    elif isinstance(value, float) and not math.isfinite(value):
        raise doc.fail(error, path, f"{value!r} is not allowed (numbers must be finite)")
    elif isinstance(value, (datetime.date, datetime.datetime)):
        raise doc.fail(error, path, f"a date is not allowed here (quote it if it is text): {value}")
    elif not (value is None or isinstance(value, (str, int, float, bool))):
        raise doc.fail(error, path, f"unsupported YAML value {value!r}")
    return value


@overload
def build(
    cls: type[T],
    doc: YamlDoc,
    path: KeyPath = (),
    *,
    value: Any = dataclasses.MISSING,
    error: type[ScenarioError] = ScenarioError,
    default: Callable[[], Any] | None = None,
) -> T: ...


@overload
def build(
    cls: Any,
    doc: YamlDoc,
    path: KeyPath = (),
    *,
    value: Any = dataclasses.MISSING,
    error: type[ScenarioError] = ScenarioError,
    default: Callable[[], Any] | None = None,
) -> Any: ...


def build(
    cls: type[T] | Any,
    doc: YamlDoc,
    path: KeyPath = (),
    *,
    value: Any = dataclasses.MISSING,
    error: type[ScenarioError] = ScenarioError,
    default: Callable[[], Any] | None = None,
) -> T | Any:
    """Validate the node at ``path`` of ``doc`` (or ``value``, standing at ``path``) as ``cls``.

    A missing or null node gives ``default()`` when a default is given, else it is
    validated as an empty mapping (every field at its default).

    Raises
    ------
    ScenarioError
        (or ``error``) ``file:line: key.path: message`` for the first problem.
    """
    from pydantic import ValidationError

    data = node(doc, path) if value is dataclasses.MISSING else value
    if data is None:
        if default is not None:
            return default()
        data = {}
    _plain(doc, data, path, error)
    try:
        return _adapter(cast(Hashable, cls)).validate_json(json.dumps(data), strict=True)
    except ValidationError as exc:
        raise _located(doc, path, data, cls, exc, error) from None
    except FieldError as exc:  # raised outside pydantic's reach (a validator calling a constructor)
        raise doc.fail(error, (*path, *exc.path), exc.reason) from None


def _doc_path(data: Any, loc: tuple[Any, ...]) -> tuple[KeyPath, Any]:
    """The part of a pydantic error location that exists in the data (union tags and
    validator names dropped), the rest (a missing or unknown key), and the node there."""
    out: list[str | int] = []
    current = data
    rest: list[Any] = []
    for part in loc:
        if isinstance(current, dict) and isinstance(part, str) and part in current:
            out.append(part)
            current = current[part]
        elif isinstance(current, list) and isinstance(part, int) and 0 <= part < len(current):
            out.append(part)
            current = current[part]
        else:
            rest.append(part)
    return tuple(out), (rest, current)


def _unwrap(hint: Any) -> list[Any]:
    """The document types a hint accepts (Annotated input types, union members)."""
    origin = get_origin(hint)
    if origin is typing.Annotated:
        base, *meta = get_args(hint)
        for m in meta:
            given = getattr(m, "json_schema_input_type", None)
            if given is not None and given is not Any and type(given).__name__ != "PydanticUndefinedType":
                return _unwrap(given)
        return _unwrap(base)
    if origin in (Union, types.UnionType):
        return [t for a in get_args(hint) for t in _unwrap(a)]
    return [hint]


def _types_at(cls: Any, path: KeyPath) -> list[Any]:
    """Every type the document may hold at ``path`` under ``cls``."""
    current = _unwrap(cls)
    for part in path:
        nxt: list[Any] = []
        for t in current:
            origin = get_origin(t)
            if dataclasses.is_dataclass(t) and isinstance(part, str):
                hints = typing.get_type_hints(t, include_extras=True)
                if part in hints:
                    nxt += _unwrap(hints[part])
            elif origin in (dict, Mapping) and isinstance(part, str):
                nxt += _unwrap(get_args(t)[1])
            elif origin in (tuple, list) and isinstance(part, int):
                args = get_args(t)
                if (len(args) == 2 and args[1] is Ellipsis) or origin is list:
                    nxt += _unwrap(args[0])
                elif part < len(args):
                    nxt += _unwrap(args[part])
        current = nxt
    return current


def allowed_keys(cls: Any, path: KeyPath) -> list[str]:
    """The keys a mapping at ``path`` may have (fields of the dataclasses it may be)."""
    keys: list[str] = []
    for t in _types_at(cls, path):
        if dataclasses.is_dataclass(t):
            keys += [f.name for f in dataclasses.fields(t) if f.init and f.name not in keys]
    return keys


def _key_literals(cls: Any, path: KeyPath) -> list[str]:
    """The allowed keys of a mapping whose key type is a literal (``dict[Literal[...], X]``)."""
    vals: list[str] = []
    for t in _types_at(cls, path):
        if get_origin(t) in (dict, Mapping):
            for k in _unwrap(get_args(t)[0]):
                if get_origin(k) is Literal:
                    vals += [str(a) for a in get_args(k)]
    return vals


def _literal_values(cls: Any, path: KeyPath) -> list[str]:
    vals: list[str] = []
    for t in _types_at(cls, path):
        if get_origin(t) is Literal:
            vals += [str(a) for a in get_args(t)]
    return vals


def _message(
    err: Mapping[str, Any], cls: Any, path: KeyPath, rest: list[Any], here: Any
) -> tuple[KeyPath, str]:
    """(path, message) of one pydantic error."""
    kind = err["type"]
    ctx = err.get("ctx") or {}
    if kind in ("missing", "missing_argument"):
        key = str(rest[-1]) if rest else "?"
        return path, f"missing required key '{key}'"
    if rest and rest[-1] == "[key]" and path:  # a mapping key outside its allowed names
        key = str(path[-1])
        allowed = _key_literals(cls, path[:-1])
        return path, f"unknown key '{key}'{did_you_mean(key, allowed)}; allowed: {', '.join(allowed)}"
    if kind in ("extra_forbidden", "unexpected_keyword_argument"):
        key = str(err["loc"][-1])
        allowed = allowed_keys(cls, path[:-1] if path and path[-1] == key else path)
        where = path if path and path[-1] == key else (*path, key)
        hint = did_you_mean(key, allowed)
        listing = f"; allowed: {', '.join(allowed)}" if allowed else ""
        return where, f"unknown key '{key}'{hint}{listing}"
    if kind in ("value_error", "assertion_error"):
        exc = ctx.get("error")
        if isinstance(exc, FieldError):
            return path, exc.reason
        return path, str(exc) if exc is not None else err["msg"]
    if kind == "literal_error":
        allowed = _literal_values(cls, path)
        return path, (
            f"unknown value {here!r}{did_you_mean(str(here), allowed)}; allowed: {', '.join(allowed)}"
            if allowed
            else err["msg"]
        )
    if kind == "union_tag_invalid":
        tags = [t.strip(" '") for t in str(ctx.get("expected_tags", "")).split(",")]
        tag = ctx.get("tag")
        return (*path, str(ctx.get("discriminator", "kind")).strip("'")), (
            f"unknown kind {tag!r}{did_you_mean(str(tag), tags)}; allowed: {', '.join(tags)}"
        )
    if kind == "union_tag_not_found":
        return path, f"missing required key {ctx.get('discriminator', 'kind')}"
    if kind in _EXPECTED:
        shown = type(here).__name__ if isinstance(here, (dict, list)) else repr(here)
        return path, f"{_EXPECTED[kind]}, got {shown}"
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        return path, f"{err['msg'].lower().replace('input should be', 'must be')}, got {here!r}"
    return path, str(err["msg"])


def _located(
    doc: YamlDoc, base: KeyPath, data: Any, cls: Any, exc: Any, error: type[ScenarioError]
) -> ScenarioError:
    problems = []
    for err in exc.errors(include_url=False):
        loc = tuple(err["loc"])
        raised = (err.get("ctx") or {}).get("error")
        if isinstance(raised, FieldError):  # the rule names the field (and index) it is about
            loc = (*loc, *raised.path)
        rel, (rest, here) = _doc_path(data, loc)
        where, message = _message(err, cls, rel, rest, here)
        full = (*base, *where)
        unknown = err["type"] in ("extra_forbidden", "unexpected_keyword_argument")
        problems.append((doc.line(full) or 0, not unknown, -len(full), full, message))
    # the first problem in document order (an inner error before the outer rule it blocks;
    # on one line, an unknown key before the missing key it was probably meant to be, then
    # the deepest: the union member that got furthest says most)
    problems.sort(key=lambda p: p[:3])
    *_, where, message = problems[0]
    return doc.fail(error, where, message)  # type: ignore[return-value]


def json_schema(cls: Any, *, title: str | None = None) -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of files of ``cls``, as the loader validates them."""
    schema = dict(_adapter(cls).json_schema(mode="validation"))
    schema = {"$schema": "https://json-schema.org/draft/2020-12/schema", **schema}
    if title:
        schema["title"] = title
    return schema


# --------------------------------------------------------------------------- stored results


def jsonable(value: Any) -> Any:
    """A dataclass (or mapping, sequence, number) as JSON data: dataclasses as mappings,
    tuples as lists, non-finite numbers as the text ``"inf"``, ``"-inf"``, ``"nan"`` (which
    :func:`from_data` reads back)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: jsonable(getattr(value, f.name)) for f in dataclasses.fields(value) if f.init}
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [jsonable(v) for v in value]
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return jsonable(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return value


def from_data(cls: type[T], data: Any) -> T:
    """Stored JSON data (written by :func:`jsonable`) -> ``cls``, validated by its type hints
    (the typed result objects of the pipeline: calibrations, detectors).

    Raises
    ------
    ValueError
        When the data do not fit ``cls`` (the first problem, with its location).
    """
    from pydantic import ValidationError

    try:
        return _adapter(cast(Hashable, cls)).validate_python(data)  # lax: "inf" text is the number
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        where = ".".join(str(p) for p in err["loc"]) or "(top)"
        raise ValueError(f"{where}: {err['msg']}") from None
