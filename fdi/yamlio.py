"""Safe YAML reading that remembers where every key was written.

Data files are read with ``yaml.safe_load`` semantics only. Alongside the data, a
:class:`YamlDoc` keeps the 1-based line of every key path, so validation errors can say
``scenario.yaml:12: flight.wind.nroth: unknown key (did you mean 'north'?)``.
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


def format_path(path: KeyPath) -> str:
    """Render a key path as ``a.b[2].c``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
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


def _walk(node: yaml.Node, path: KeyPath, lines: dict[KeyPath, int]) -> None:
    lines.setdefault(path, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        for key_node, value_node in node.value:
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else str(key_node.value)
            sub = (*path, key)
            lines[sub] = key_node.start_mark.line + 1
            _walk(value_node, sub, lines)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            sub = (*path, i)
            lines[sub] = item.start_mark.line + 1
            _walk(item, sub, lines)


def parse_yaml(text: str, source: str, *, error: type[TestbedError]) -> YamlDoc:
    """Parse YAML text safely; malformed YAML raises ``error`` with line and column."""
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark else source
        problem = getattr(exc, "problem", None) or str(exc)
        raise error(f"{where}: malformed YAML: {problem}") from None
    lines: dict[KeyPath, int] = {}
    if node is not None:
        _walk(node, (), lines)
    return YamlDoc(data=data, source=source, lines=lines)


def load_yaml(path: str | Path, *, error: type[TestbedError]) -> YamlDoc:
    """Read a YAML file safely; a missing file or malformed YAML raises ``error``."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{p}: file not found") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as exc:
        raise error(f"{p}: cannot read: {exc}") from None
    return parse_yaml(text, str(p), error=error)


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


#: Exponent notation YAML 1.1 leaves as a string (``1e-3``, ``6.4e6``).
_EXPONENT = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+")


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

    Exponent notation without a dot or sign (``6.4e6``, ``1e-3``), which YAML 1.1 reads as a
    string, is accepted as the number it spells.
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
