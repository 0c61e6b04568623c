"""The one gate through which text from a model reaches generated C.

Generated C (the C backend's kernel, ``testbed codegen``'s bank and detector) must stay the
code we wrote, whatever a model file or a Python caller names things. The rule:

* **No user text ever becomes a C symbol.** Functions and tables have fixed names
  (``bank_*``, ``rb_*``, ``detector_*``, ``rd_*``); variables are array slots (``u[3]``,
  ``p[0]``, ``v[12]``). The only user-chosen token in C is the export's base name, which names
  the files and the header guard: :func:`check_c_identifier` whitelists it.
* **Names in string literals** (the name tables) go through :func:`c_string`. The literal
  holds the name's exact UTF-8 bytes; every byte outside a small safe set (letters, digits,
  space and ``!#%&'()+,-.:;<=>[]^_{|}~``) is written as a three-digit octal escape, so no
  quote, backslash, newline, trigraph (``??/``) or comment delimiter can appear in the source.
  NUL, which a C string cannot hold, is written as the two characters ``\\0``. A name longer
  than 4,095 bytes (the longest string literal an ISO C99 compiler must accept) is refused.
* **Names in comments** go through :func:`c_comment`: the same escaping, shortened to at
  most 200 characters.
* **Numbers** go through :func:`c_double` (``INFINITY``, ``NAN`` and round-trip literals).
* **Expressions** printed by sympy are checked by :func:`check_c_expression`: only slots,
  numbers, operators and the C99 math functions may appear.

References
----------
ISO/IEC 9899:1999, sections 5.1.1.2 (translation phases: trigraphs and line splicing come
before comments are removed), 5.2.4.1 (translation limits) and 6.4.4.4 (escape sequences).
"""

from __future__ import annotations

import math
import re

from ..errors import SolverError

#: Bytes written verbatim in literals and comments: C's basic source characters minus
#: ``"``, ``\``, ``?`` (trigraphs), ``*`` and ``/`` (comment delimiters).
_SAFE = frozenset(b"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 !#%&'()+,-.:;<=>[]^_{|}~")
#: The longest string literal ISO C99 compilers must support (section 5.2.4.1).
MAX_STRING_BYTES = 4095
#: Comments quote at most this many characters of a name.
MAX_COMMENT_CHARS = 200
#: Export base names: a letter, then letters, digits or ``_``; at most 64 characters.
_EXPORT_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,63}")


def _escape(text: str) -> str:
    raw = text.encode("utf-8", errors="surrogatepass").replace(b"\0", b"\\0")
    return "".join(chr(b) if b in _SAFE else f"\\{b:03o}" for b in raw)


def c_string(name: str, error: type[Exception] = SolverError) -> str:
    """``name`` as a C string literal holding its exact UTF-8 bytes (NUL as ``\\0``).

    Raises
    ------
    error
        When ``name`` is not a string or is longer than :data:`MAX_STRING_BYTES` bytes.

    Examples
    --------
    >>> print(c_string('gyro "p" */ ??/'))
    "gyro \\042p\\042 \\052\\057 \\077\\077\\057"
    >>> print(c_string("α"))
    "\\316\\261"
    """
    if not isinstance(name, str):
        raise error(f"a name in the C tables must be a string, got {type(name).__name__}")
    size = len(name.encode("utf-8", errors="surrogatepass")) + name.count("\0")
    if size > MAX_STRING_BYTES:
        raise error(
            f"name {name[:40]!r}... is {size} bytes long; C99 string literals hold at most {MAX_STRING_BYTES}"
        )
    return '"' + _escape(name) + '"'


def c_comment(text: str) -> str:
    """``text`` made safe inside ``/* ... */``: escaped, at most 200 characters quoted.

    Examples
    --------
    >>> c_comment("dc */ int evil; /* motor")
    'dc \\\\052\\\\057 int evil; \\\\057\\\\052 motor'
    """
    text = str(text)
    if len(text) > MAX_COMMENT_CHARS:
        text = text[:MAX_COMMENT_CHARS] + "..."
    return _escape(text)


def c_double(x: float) -> str:
    """A C99 literal for the double ``x`` (``INFINITY`` and ``NAN`` from ``<math.h>``).

    Examples
    --------
    >>> c_double(0.1), c_double(-float("inf")), c_double(3)
    ('0.1', '-INFINITY', '3.0')
    """
    v = float(x)
    if math.isnan(v):
        return "NAN"
    if math.isinf(v):
        return "INFINITY" if v > 0 else "-INFINITY"
    return repr(v)


def check_c_identifier(name: str, error: type[Exception] = SolverError) -> None:
    """Raise ``error`` unless ``name`` can name the exported files and their header guard.

    A letter, then letters, digits or ``_``; at most 64 characters (so never a reserved
    identifier such as ``_MATH_H`` and always a portable file name).

    Examples
    --------
    >>> check_c_identifier("my_bank")
    >>> check_c_identifier("bank\\n")
    Traceback (most recent call last):
    ...
    fdi.errors.SolverError: export name 'bank\\n' is not a C identifier (a letter, then letters, digits or _; at most 64 characters)
    """
    if not isinstance(name, str) or not _EXPORT_NAME.fullmatch(name):
        raise error(
            f"export name {name!r} is not a C identifier "
            "(a letter, then letters, digits or _; at most 64 characters)"
        )


#: Identifiers sympy's C99 printer may emit: array slots, CSE temporaries, <math.h>.
_C_WORDS = frozenset(
    "u p v x INFINITY NAN HUGE_VAL double "
    "sin cos tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh sqrt cbrt exp exp2 expm1 "
    "log log2 log10 log1p pow fabs fmax fmin floor ceil fmod hypot copysign erf erfc tgamma lgamma".split()
)
_C_TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_C_NUMBER = re.compile(r"(?<![A-Za-z0-9_])(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_C_CHARS = re.compile(r"[A-Za-z0-9_ \n.()\[\]+\-*/,<>=!&|?:]*")


def check_c_expression(code: str) -> str:
    """Return ``code`` (a printed expression) after checking it uses only allowed tokens.

    Raises
    ------
    SolverError
        When the expression mentions anything but slots, temporaries ``t_<k>``, numbers,
        operators and C99 math functions (e.g. a sympy function without a C equivalent).
    """
    if not _C_CHARS.fullmatch(code):
        bad = sorted({ch for ch in code if not _C_CHARS.fullmatch(ch)})
        raise SolverError(f"generated C expression holds unexpected characters {bad!r}")
    for word in _C_TOKEN.findall(_C_NUMBER.sub(" ", code)):
        if word not in _C_WORDS and not re.fullmatch(r"t_\d+", word):
            raise SolverError(f"generated C expression uses '{word}', which has no C99 equivalent here")
    return code
