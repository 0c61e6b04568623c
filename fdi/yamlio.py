"""Safe, bounded YAML reading that remembers where every key was written.

Every model, scenario, campaign and parameter file is read here. Data files are read with
``yaml.safe_load`` semantics only (plain data: no ``!!python/...`` tags, nothing executed).
Alongside the data, a :class:`YamlDoc` keeps the 1-based line of every key path, so
validation errors can say
``scenario.yaml:12: flight.wind.nroth: unknown key (did you mean 'north'?)``.

Inputs are bounded before any of them is built (:class:`YamlLimits`; each breach is a one-line
error of the class the caller passes, which the CLI turns into exit code 2):

* **size**: at most 8 MiB per document;
* **depth**: mappings and sequences nested at most 64 levels;
* **nodes**: at most 500,000 scalars, mappings and sequences, counting each alias as the
  whole subtree it stands for (so an alias "bomb", ``&a [*b, *b, ...]`` nested a few levels,
  is refused at once instead of expanding into gigabytes);
* **aliases**: at most 100 alias references (``*name``) per document; an alias inside the
  node it names (a recursive document) is refused;
* **duplicate keys** in a mapping are refused, naming both lines (YAML says keys are unique;
  PyYAML silently keeps the last one).

One YAML 1.2 rule is adopted: exponent notation without a dot or without an exponent sign
(``1e-3``, ``6.4e6``, ``1.0e5``), which YAML 1.1 (and PyYAML) reads as a string, is a float.

References
----------
YAML Ain't Markup Language, version 1.2.2 (2021), sections 3.2.1.1 (keys are unique),
6.9.2 (anchors and aliases) and 10.2.1.4 (the core schema's floats).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import TestbedError, did_you_mean

KeyPath = tuple[str | int, ...]


@dataclass(frozen=True)
class YamlLimits:
    """Bounds on one YAML document (see the module docstring)."""

    max_bytes: int = 8 * 1024 * 1024
    max_depth: int = 64
    max_nodes: int = 500_000
    max_aliases: int = 100


DEFAULT_LIMITS = YamlLimits()

#: Exponent notation YAML 1.1 leaves as a string (``1e-3``, ``6.4e6``, ``1.0e5``).
_EXPONENT = re.compile(r"[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)[eE][-+]?[0-9]+")

_BaseLoader: type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml when available


class _Loader(_BaseLoader):
    """The safe loader (libyaml's when installed) with YAML 1.2 exponent floats."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(f"^(?:{_EXPONENT.pattern})$"), list("-+.0123456789")
)


def format_path(path: KeyPath) -> str:
    """Render a key path as ``a.b[2].c`` (a key that is empty, not printable or padded with
    spaces is quoted, ``a.'x\\ny'``, so a message stays on one line)."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            text = str(part)
            if not text or not text.isprintable() or text != text.strip():
                text = repr(text)
            out += f".{text}" if out else text
    return out or "<top level>"


@dataclass(frozen=True)
class YamlDoc:
    """Parsed YAML data plus the line of each key path."""

    data: Any
    source: str
    lines: Mapping[KeyPath, int] = field(default_factory=dict)

    def line(self, path: KeyPath) -> int | None:
        """Line of ``path``, or of its nearest ancestor that has one."""
        p = tuple(path)
        while p:
            if p in self.lines:
                return self.lines[p]
            p = p[:-1]
        return self.lines.get((), None)

    def where(self, path: KeyPath) -> str:
        """``file:line: key.path`` prefix for messages."""
        line = self.line(path)
        loc = f"{self.source}:{line}" if line else self.source
        return f"{loc}: {format_path(path)}" if path else loc

    def fail(self, error: type[TestbedError], path: KeyPath, message: str) -> TestbedError:
        """Build (not raise) an error of class ``error`` located at ``path``."""
        return error(f"{self.where(path)}: {message}")


class _Refused(Exception):
    """A document breaks a limit (internal; becomes the caller's error class)."""

    def __init__(self, mark: Any, message: str) -> None:
        super().__init__(message)
        self.mark = mark


def _scan(text: str, limits: YamlLimits) -> None:
    """Check depth, expanded node count and aliases on the event stream, before composing."""
    open_nodes: list[tuple[str | None, int]] = []  # (anchor, count before the node)
    sizes: dict[str, int] = {}  # anchor -> nodes it stands for
    count = aliases = 0
    for ev in yaml.parse(text, Loader=_Loader):
        if isinstance(ev, yaml.CollectionStartEvent):
            if len(open_nodes) >= limits.max_depth:
                raise _Refused(ev.start_mark, f"nested deeper than {limits.max_depth} levels")
            open_nodes.append((ev.anchor, count))
            count += 1
        elif isinstance(ev, yaml.CollectionEndEvent):
            anchor, before = open_nodes.pop()
            if anchor is not None:
                sizes[anchor] = count - before
        elif isinstance(ev, yaml.ScalarEvent):
            count += 1
            if ev.anchor is not None:
                sizes[ev.anchor] = 1
        elif isinstance(ev, yaml.AliasEvent):
            aliases += 1
            if aliases > limits.max_aliases:
                raise _Refused(ev.start_mark, f"more than {limits.max_aliases} aliases")
            if any(a == ev.anchor for a, _ in open_nodes):
                raise _Refused(ev.start_mark, f"alias *{ev.anchor} refers to a node that contains it")
            count += sizes.get(ev.anchor, 1)  # an undefined alias is the composer's error
        else:
            continue
        if count > limits.max_nodes:
            raise _Refused(ev.start_mark, f"more than {limits.max_nodes:,} nodes (aliases counted expanded)")


def _walk(loader: Any, node: yaml.Node, path: KeyPath, lines: dict[KeyPath, int], checked: set[int]) -> None:
    """Record the line of every key path; refuse duplicate keys (each mapping checked once)."""
    lines.setdefault(path, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        first: dict[Any, int] = {}
        check = id(node) not in checked
        checked.add(id(node))
        for key_node, value_node in node.value:
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else str(key_node.value)
            sub = (*path, key)
            line = key_node.start_mark.line + 1
            if check and isinstance(key_node, yaml.ScalarNode):
                value = loader.construct_object(key_node)
                if value in first:
                    raise _Refused(
                        key_node.start_mark,
                        f"{format_path(sub)}: duplicate key {key!r} (first at line {first[value]})",
                    )
                first[value] = line
            lines[sub] = line
            _walk(loader, value_node, sub, lines, checked)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            sub = (*path, i)
            lines[sub] = item.start_mark.line + 1
            _walk(loader, item, sub, lines, checked)


def _one_line(text: object) -> str:
    return " ".join(str(text).split())


def parse_yaml(
    text: str, source: str, *, error: type[TestbedError], limits: YamlLimits = DEFAULT_LIMITS
) -> YamlDoc:
    """Parse YAML text safely within ``limits``.

    Malformed YAML, a breached limit or a duplicate key raises ``error`` with a one-line
    message ``source:line:column: ...``.
    """
    size = len(text.encode("utf-8", errors="surrogatepass"))
    if size > limits.max_bytes:
        raise error(
            f"{source}: {size:,} bytes, more than the {limits.max_bytes:,}-byte limit for a YAML file"
        )
    lines: dict[KeyPath, int] = {}
    loader = None
    try:
        _scan(text, limits)
        loader = _Loader(text)
        node = loader.get_single_node()
        data = None
        if node is not None:
            _walk(loader, node, (), lines, set())
            data = loader.construct_document(node)
    except _Refused as exc:
        mark = exc.mark
        raise error(f"{source}:{mark.line + 1}:{mark.column + 1}: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark else source
        parts = [getattr(exc, "context", None), getattr(exc, "problem", None)]
        problem = " ".join(p for p in parts if p) or str(exc)
        raise error(f"{where}: malformed YAML: {_one_line(problem)}") from None
    except (ValueError, TypeError, OverflowError, AttributeError, KeyError, IndexError) as exc:
        # PyYAML's constructors raise these on values they cannot build: 2020-13-45, a
        # 5000-digit int, "!!timestamp x", "!!bool maybe"
        why = (
            _one_line(exc)
            if isinstance(exc, (ValueError, OverflowError))
            else "a value does not match its tag"
        )
        raise error(f"{source}: malformed YAML value: {why}") from None
    finally:
        if loader is not None:
            loader.dispose()
    return YamlDoc(data=data, source=source, lines=lines)


def load_yaml(path: str | Path, *, error: type[TestbedError], limits: YamlLimits = DEFAULT_LIMITS) -> YamlDoc:
    """Read a YAML file safely within ``limits``; a missing or unreadable file raises ``error``."""
    p = Path(path)
    try:
        with p.open("rb") as f:
            raw = f.read(limits.max_bytes + 1)
    except FileNotFoundError:
        raise error(f"{p}: file not found") from None
    except OSError as exc:
        raise error(f"{p}: cannot read: {exc.strerror or exc}") from None
    if len(raw) > limits.max_bytes:
        raise error(f"{p}: more than the {limits.max_bytes:,}-byte limit for a YAML file")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{p}: not UTF-8 text (byte {exc.start})") from None
    return parse_yaml(text, str(p), error=error, limits=limits)


def check_mapping(
    doc: YamlDoc,
    value: Any,
    path: KeyPath,
    *,
    allowed: Iterable[str],
    required: Iterable[str] = (),
    error: type[TestbedError],
) -> dict[str, Any]:
    """Check that ``value`` is a mapping with only ``allowed`` keys and all ``required`` ones."""
    if value is None:
        value = {}
    if not isinstance(value, dict):
        raise doc.fail(error, path, f"expected a mapping, got {type(value).__name__}")
    allowed = list(allowed)
    for key in value:
        if not isinstance(key, str):
            raise doc.fail(error, path, f"keys must be strings, got {key!r}")
        if key not in allowed:
            raise doc.fail(
                error,
                (*path, key),
                f"unknown key '{key}'{did_you_mean(key, allowed)}; allowed: {', '.join(allowed)}",
            )
    for key in required:
        if key not in value:
            raise doc.fail(error, path, f"missing required key '{key}'")
    return value


def expect_number(
    doc: YamlDoc,
    value: Any,
    path: KeyPath,
    *,
    error: type[TestbedError],
    minimum: float | None = None,
    maximum: float | None = None,
    strict_min: bool = False,
) -> float:
    """Check that ``value`` is a real number within bounds and return it as float.

    The loader already reads exponent notation (``6.4e6``, ``1e-3``) as floats; a string
    spelling one (quoted in the file, or from a Python caller) is accepted too.
    """
    if isinstance(value, str) and _EXPONENT.fullmatch(value.strip()):
        value = float(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise doc.fail(error, path, f"expected a number, got {value!r}")
    x = float(value)
    if x != x:
        raise doc.fail(error, path, "NaN is not allowed")
    if minimum is not None and (x < minimum or (strict_min and x == minimum)):
        op = ">" if strict_min else ">="
        raise doc.fail(error, path, f"must be {op} {minimum:g}, got {x:g}")
    if maximum is not None and x > maximum:
        raise doc.fail(error, path, f"must be <= {maximum:g}, got {x:g}")
    return x
