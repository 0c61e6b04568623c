"""Whitelisted parsing of equation text into sympy, without executing anything.

Equations are written in plain math, ``lhs = rhs``. Each side is parsed by :mod:`ast` and
translated node by node into sympy objects. Only numbers, names, ``+ - * / **``, unary signs
and calls to the functions in :data:`FUNCTIONS` are accepted; anything else (attributes,
subscripts, strings, lambdas, keyword arguments, ...) is rejected with the offending text and
column. Nothing is ever passed to ``eval`` or ``sympify``.

Limits, each breach an :class:`~fdi.errors.ExpressionError` with its column (never a
``RecursionError``):

* an equation holds at most :data:`MAX_TEXT` (4,000) characters;
* sums and products may have any number of terms within that length (``a + b - c + ...``
  is flattened, not recursed into);
* everything else nests at most :data:`MAX_DEPTH` (50) levels: parentheses, function calls,
  unary signs (``- - x`` is two levels) and powers (``x**y**z`` is two levels, since ``**``
  groups to the right);
* integer exponents lie within ±:data:`MAX_POWER`, number literals are finite.

The depth is measured on the tokens before :func:`ast.parse` runs, because Python's own parser
recurses on such nesting and can itself raise ``RecursionError`` or ``MemoryError``.
"""

from __future__ import annotations

import ast
import io
import math
import tokenize
from dataclasses import dataclass

import sympy as sp

from ..errors import ExpressionError

FUNCTIONS: dict[str, tuple[object, int]] = {
    "sin": (sp.sin, 1),
    "cos": (sp.cos, 1),
    "tan": (sp.tan, 1),
    "asin": (sp.asin, 1),
    "acos": (sp.acos, 1),
    "atan": (sp.atan, 1),
    "atan2": (sp.atan2, 2),
    "sinh": (sp.sinh, 1),
    "cosh": (sp.cosh, 1),
    "tanh": (sp.tanh, 1),
    "sqrt": (sp.sqrt, 1),
    "exp": (sp.exp, 1),
    "log": (sp.log, 1),
    "abs": (sp.Abs, 1),
    "sign": (sp.sign, 1),
}
CONSTANTS: dict[str, sp.Expr] = {"pi": sp.pi}
RESERVED = frozenset(FUNCTIONS) | frozenset(CONSTANTS)

MAX_TEXT = 4000
MAX_POWER = 64
MAX_DEPTH = 50

_UNARY_AFTER = frozenset("( [ { , + - * / // % ** @ < > <= >= == != = ~ & | ^ << >>".split())


@dataclass(frozen=True)
class ParsedEquation:
    """An equation ``lhs = rhs`` in sympy form.

    Attributes
    ----------
    text : str
        The source text.
    lhs, rhs : sympy.Expr
        Both sides.
    names : frozenset of str
        Every symbol name the equation mentions.
    """

    text: str
    lhs: sp.Expr
    rhs: sp.Expr
    names: frozenset[str]

    @property
    def residual(self) -> sp.Expr:
        """``lhs - rhs``, zero when the equation holds."""
        return self.lhs - self.rhs


class _Translator:
    def __init__(self, text: str, offset: int, source: str, symbols: dict[str, sp.Symbol]) -> None:
        self.text = text
        self.offset = offset
        self.source = source
        self.symbols = symbols
        self.depth = 0

    def fail(self, node: ast.AST | None, message: str) -> ExpressionError:
        col = self.offset + (getattr(node, "col_offset", 0) if node is not None else 0)
        return _error(self.text, col, message, self.source)

    def __call__(self, node: ast.AST) -> sp.Expr:
        self.depth += 1
        try:
            if self.depth > 3 * MAX_DEPTH:  # the token scan bounds this (a level costs <= 3 here)
                raise self.fail(node, f"expression nested deeper than {MAX_DEPTH} levels")
            return self._translate(node)
        finally:
            self.depth -= 1

    def _chain(self, node: ast.BinOp) -> sp.Expr:
        """A left-leaning chain ``a + b - c ...`` or ``a * b / c ...``, without recursion."""
        additive = isinstance(node.op, (ast.Add, ast.Sub))
        family = (ast.Add, ast.Sub) if additive else (ast.Mult, ast.Div)
        rights: list[tuple[ast.operator, ast.expr]] = []
        head: ast.expr = node
        while isinstance(head, ast.BinOp) and isinstance(head.op, family):
            rights.append((head.op, head.right))
            head = head.left
        terms = [self(head)]
        for op, right in reversed(rights):
            value = self(right)
            if isinstance(op, ast.Sub):
                value = -value
            elif isinstance(op, ast.Div):
                value = sp.Pow(value, -1)
            terms.append(value)
        return sp.Add(*terms) if additive else sp.Mul(*terms)

    def _translate(self, node: ast.AST) -> sp.Expr:
        if isinstance(node, ast.Expression):
            return self(node.body)
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise self.fail(node, f"only numeric literals are allowed, not {node.value!r}")
            if isinstance(node.value, int):
                return sp.Integer(node.value)
            if not math.isfinite(node.value):
                raise self.fail(node, "number literal out of the floating-point range")
            return sp.Float(node.value)
        if isinstance(node, ast.Name):
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            if node.id in FUNCTIONS:
                raise self.fail(node, f"'{node.id}' is a function and must be called")
            if node.id.startswith("_"):
                raise self.fail(node, f"names may not start with '_': '{node.id}'")
            return self.symbols.setdefault(node.id, sp.Symbol(node.id, real=True))
        if isinstance(node, ast.UnaryOp):
            operand = self(node.operand)
            if isinstance(node.op, ast.USub):
                return -operand
            if isinstance(node.op, ast.UAdd):
                return operand
            raise self.fail(node, f"operator '{type(node.op).__name__}' is not allowed")
        if isinstance(node, ast.BinOp):
            op = node.op
            if isinstance(op, (ast.Add, ast.Sub, ast.Mult, ast.Div)):
                return self._chain(node)
            if isinstance(op, ast.Pow):
                left, right = self(node.left), self(node.right)
                if right.is_number and (not right.is_real or abs(float(right)) > MAX_POWER):
                    raise self.fail(node, f"exponent {right} is outside the allowed range ±{MAX_POWER}")
                return left**right
            raise self.fail(node, f"operator '{type(op).__name__}' is not allowed")
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name):
                raise self.fail(node, "only calls of plain function names are allowed")
            name = node.func.id
            if name not in FUNCTIONS:
                allowed = ", ".join(sorted(FUNCTIONS))
                raise self.fail(node, f"unknown function '{name}' (allowed: {allowed})")
            if node.keywords:
                raise self.fail(node, "keyword arguments are not allowed")
            func, arity = FUNCTIONS[name]
            if len(node.args) != arity:
                raise self.fail(node, f"'{name}' takes {arity} argument(s), got {len(node.args)}")
            return func(*(self(a) for a in node.args))  # type: ignore[operator]
        raise self.fail(node, f"'{type(node).__name__}' expressions are not allowed")


def _error(full: str, col: int, message: str, source: str) -> ExpressionError:
    return ExpressionError(f"{message} at column {col + 1}\n    {full}\n    {' ' * col}^", source=source)


def _too_deep(text: str) -> int | None:
    """Column (0-based) where ``text`` nests deeper than :data:`MAX_DEPTH`, or None.

    A single pass over the tokens: every open bracket is a level, and within a bracket each
    unary sign and each ``**`` nests its operand one level deeper, until a comma or a binary
    operator other than ``**`` starts a sibling operand.
    """
    chains = [0]  # per open bracket: unary signs and powers pending since the last sibling
    depth = 0  # len(chains) - 1 + sum(chains)
    prev: str | None = None
    starts = [0]
    for line in io.StringIO(text):
        starts.append(starts[-1] + len(line))
    try:
        for tok in tokenize.generate_tokens(io.StringIO(text).readline):
            if tok.type != tokenize.OP:
                if tok.type in (tokenize.NAME, tokenize.NUMBER, tokenize.STRING):
                    prev = "atom"
                continue
            s = tok.string
            if s in "([{":
                chains.append(0)
                depth += 1
            elif s in ")]}":
                if len(chains) > 1:
                    depth -= 1 + chains.pop()
                prev = "atom"
                continue
            elif s == "**" or (s in ("-", "+", "~") and (prev is None or prev in _UNARY_AFTER)):
                chains[-1] += 1
                depth += 1
            else:  # a comma or a binary operator: the next operand is a sibling
                depth -= chains[-1]
                chains[-1] = 0
            prev = s
            if depth > MAX_DEPTH:
                return starts[tok.start[0] - 1] + tok.start[1]
    except (tokenize.TokenError, SyntaxError):
        return None  # unbalanced or malformed: ast.parse reports it with its column
    return None


def _split(text: str, source: str) -> tuple[str, str, int]:
    positions = [
        i
        for i, ch in enumerate(text)
        if ch == "=" and (i + 1 >= len(text) or text[i + 1] != "=") and (i == 0 or text[i - 1] not in "=<>!")
    ]
    if len(positions) != 1:
        found = "no '='" if not positions else f"{len(positions)} '=' signs"
        raise ExpressionError(f"an equation needs exactly one '=', found {found}: {text!r}", source=source)
    i = positions[0]
    return text[:i], text[i + 1 :], i + 1


def parse_expression(
    text: str, *, source: str = "<expression>", symbols: dict[str, sp.Symbol] | None = None, offset: int = 0
) -> sp.Expr:
    """Parse one side of an equation (a plain math expression) into sympy.

    Parameters
    ----------
    text : str
        The expression, e.g. ``"r*v - q*w + Fx/m"``.
    source : str
        Where the text comes from, for error messages.
    symbols : dict, optional
        Symbol cache shared between calls, so equal names give equal symbols.
    offset : int
        Column of ``text`` within the full line, for error messages.

    Raises
    ------
    ExpressionError
        On a syntax error or a construct outside the whitelist.

    Examples
    --------
    >>> parse_expression("2*x + sin(y)")
    2*x + sin(y)
    """
    if len(text) > MAX_TEXT:
        raise ExpressionError(f"expression longer than {MAX_TEXT} characters", source=source)
    return _parse_side(text, text, offset, source, {} if symbols is None else symbols)


def parse_equation(
    text: str, *, source: str = "<equation>", symbols: dict[str, sp.Symbol] | None = None
) -> ParsedEquation:
    """Parse ``lhs = rhs`` into a :class:`ParsedEquation`.

    Examples
    --------
    >>> eq = parse_equation("du = r*v - q*w + Fx/m")
    >>> sorted(eq.names)
    ['Fx', 'du', 'm', 'q', 'r', 'v', 'w']
    """
    if not isinstance(text, str):
        raise ExpressionError(f"an equation must be a string, got {type(text).__name__}", source=source)
    if len(text) > MAX_TEXT:
        raise ExpressionError(f"equation longer than {MAX_TEXT} characters", source=source)
    symbols = {} if symbols is None else symbols
    lhs_text, rhs_text, rhs_start = _split(text, source)
    lhs = _parse_side(text, lhs_text, 0, source, symbols)
    rhs = _parse_side(text, rhs_text, rhs_start, source, symbols)
    names = frozenset(str(s) for s in (lhs - rhs).free_symbols | lhs.free_symbols | rhs.free_symbols)
    return ParsedEquation(text=text, lhs=lhs, rhs=rhs, names=names)


def _parse_side(full: str, part: str, start: int, source: str, symbols: dict[str, sp.Symbol]) -> sp.Expr:
    if not part.strip():
        raise ExpressionError(f"empty side of equation\n    {full}\n    {' ' * start}^", source=source)
    stripped = part.strip()
    lead = start + (len(part) - len(part.lstrip()))
    deep = _too_deep(stripped)
    if deep is not None:
        raise _error(full, lead + deep, f"expression nested deeper than {MAX_DEPTH} levels", source)
    try:
        tree = ast.parse(stripped, mode="eval")
    except (RecursionError, MemoryError):  # Python's parser gave up (guarded above; kept as a net)
        raise _error(full, lead, "expression too deeply nested for the parser", source) from None
    except SyntaxError as exc:
        col = lead + (exc.offset or 1) - 1
        raise ExpressionError(
            f"syntax error at column {col + 1}: {exc.msg}\n    {full}\n    {' ' * col}^", source=source
        ) from None
    return _Translator(text=full, offset=lead, source=source, symbols=symbols)(tree)
