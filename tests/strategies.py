"""Hypothesis strategies shared by the hardening tests: hostile names and malformed documents.

* :func:`hostile_names`: strings built to break generated code or file names (comment
  delimiters, newlines, NUL, trigraphs, quotes, backslashes, C keywords, very long names).
* :func:`yaml_texts`: raw text that is mostly not valid YAML, or valid YAML of odd shapes.
* :func:`mutated_documents`: a valid document (a dict) with random edits, dumped as YAML, so
  a loader sees every key with wrong types, missing or extra keys and hostile strings.

Used by ``tests/fdi/test_fuzz_model_loader.py``; the scenario and campaign loaders can reuse
them: ``mutated_documents(valid_scenario_dict)``.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from typing import Any

import yaml
from hypothesis import strategies as st

#: C keywords (C99/C11) and names of the exported API: harmless as strings, deadly as symbols.
C_WORDS = (
    "auto break case char const continue default do double else enum extern float for goto if "
    "inline int long register restrict return short signed sizeof static struct switch typedef "
    "union unsigned void volatile while _Bool _Complex _Imaginary main NULL errno bank_step "
    "rb_input_names detector_step"
).split()

#: Hand-picked names from real attacks and accidents.
HOSTILE = (
    "dc */ int evil; /* motor",
    "*/",
    "/*",
    "// x",
    "x\n#error injected",
    "x\r\n#define bank_step evil",
    "a\0b",
    "??/",
    'a??/"b',
    "??=define x 1",
    "\\",
    '"',
    "'",
    '\\"); int evil; ("',
    "%s%n",
    "\t\v\f",
    "\x7f\x1b[2J",
    "é",
    "Δω_ref",
    "名前",
    "\U0001f6eb",
    "\u202eevil",
    "../../etc/passwd",
    " ",
)

_NASTY_CHARS = [*"*/\\\"'?\n\r\t\0#{};()%<>=:,. ", "??/", "*/", "/*", "a", "é", "\u2215"]


def hostile_names(*, max_long: int = 5000) -> st.SearchStrategy[str]:
    """Non-empty strings that must never break generated C (or be silently accepted as ids)."""
    return st.one_of(
        st.sampled_from(HOSTILE + tuple(C_WORDS)),
        st.lists(st.sampled_from(_NASTY_CHARS), min_size=1, max_size=12).map("".join),
        st.text(min_size=1, max_size=24),
        st.builds(
            lambda unit, n: unit * n,
            st.sampled_from(["a", "*/", "é", "\\", "?"]),
            st.integers(min(1000, max_long), max_long),
        ),
    )


#: YAML fragments that parsers find hard: aliases, tags, flow/block mixes, odd scalars.
_YAML_BITS = [
    "&a ",
    "*a",
    "!!python/object/apply:os.system ['true']",
    "!!binary AAAA",
    "!!set {a, b}",
    "!!timestamp 2020-13-45",
    "<<: *a",
    "? [a, b]\n: c",
    "---\n",
    "...\n",
    "%YAML 1.1\n",
    "[",
    "]",
    "{",
    "}",
    ": ",
    "- ",
    "  ",
    "\n",
    "\t",
    "#",
    "'",
    '"',
    "|\n  x\n",
    ">-\n  y\n",
    "1e-3",
    ".inf",
    ".nan",
    "0x1F",
    "0o17",
    "1_000",
    "9" * 5000,
    "~",
    "null",
    "yes",
    "2020-01-01",
    "\0",
    "\ufeff",
    "é",
    "\x85",
    "\u2028",
    "name: m",
    "equations:",
    "variables:",
    "  unknown: [x]",
    "  measured: [y]",
    '  - {id: e1, eq: "y = x"}',
    "eq: ",
    "id: ",
]


def yaml_texts() -> st.SearchStrategy[str]:
    """Raw documents: concatenations of YAML fragments, or arbitrary text."""
    return st.one_of(
        st.lists(st.sampled_from(_YAML_BITS), min_size=1, max_size=30).map("".join),
        st.text(max_size=200),
    )


def _values(leaf: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    return st.recursive(
        leaf,
        lambda inner: st.one_of(
            st.lists(inner, max_size=4),
            st.dictionaries(st.one_of(st.text(max_size=8), leaf), inner, max_size=4),
        ),
        max_leaves=8,
    )


def scalars() -> st.SearchStrategy[Any]:
    """Scalars of every YAML type, hostile strings included."""
    return st.one_of(
        st.none(),
        st.booleans(),
        st.integers(),
        st.floats(allow_nan=True, allow_infinity=True),
        hostile_names(max_long=1200),
        st.text(max_size=20),
    )


def _paths(doc: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, (*prefix, i))
    return out


def _edit(doc: Any, path: tuple, action: str, value: Any) -> Any:
    """A copy of ``doc`` with one edit at ``path``."""
    if not path:
        return [doc] if action == "wrap" else value
    head, rest = path[0], path[1:]
    doc = dict(doc) if isinstance(doc, dict) else list(doc)
    if rest:
        doc[head] = _edit(doc[head], rest, action, value)
    elif action == "set":
        doc[head] = value
    elif action == "wrap":
        doc[head] = [doc[head]]
    elif action == "delete":
        del doc[head]
    elif isinstance(doc, dict):
        doc[f"{head}_x"] = value
    else:
        doc.insert(head, value)
    return doc


_VALUES: list[st.SearchStrategy[Any]] = []  # built once: strategies are costly to validate
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def _edit_values() -> st.SearchStrategy[Any]:
    if not _VALUES:
        _VALUES.append(_values(scalars()))
    return _VALUES[0]


@st.composite
def mutated_documents(draw: st.DrawFn, base: dict[str, Any], *, max_edits: int = 3) -> str:
    """``base`` with 1..``max_edits`` random edits (set a value, delete, add a key, wrap in a
    list, duplicate a key), dumped as YAML text."""
    doc: Any = base
    for _ in range(draw(st.integers(1, max_edits))):
        paths = _paths(doc)[1:] or [()]  # the root itself is the raw-text strategy's job
        path = draw(st.sampled_from(paths))
        action = draw(st.sampled_from(["set", "set", "delete", "extra", "wrap"]))
        value = draw(_edit_values())
        doc = _edit(doc, path, action, value)
    text = yaml.dump(doc, Dumper=_DUMPER, sort_keys=False, allow_unicode=draw(st.booleans()), width=10_000)
    if draw(st.integers(0, 9)) == 7 and isinstance(doc, dict) and doc:
        key = next(iter(doc))
        text += f"{key}: 1\n"  # a duplicate top-level key
    return text


@contextlib.contextmanager
def watchdog(seconds: int) -> Iterator[None]:
    """Fail (``TimeoutError``) instead of hanging when the body runs past ``seconds``.

    A guard against hangs only, far above any normal run time (so never a timed test);
    uses SIGALRM, so it works in the main thread on POSIX and is a no-op elsewhere.
    """
    if not hasattr(signal, "SIGALRM") or threading.current_thread() is not threading.main_thread():
        yield
        return

    def _hung(signum: int, frame: Any) -> None:
        raise TimeoutError(f"still running after {seconds} s: a hang")

    previous = signal.signal(signal.SIGALRM, _hung)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
