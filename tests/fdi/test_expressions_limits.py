"""Long and deep equations: legitimate ones parse, absurd ones are refused with their column,
nothing raises RecursionError (issue 17, finding 7)."""

from __future__ import annotations

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from fdi.errors import ExpressionError
from fdi.model import native_model_from_text
from fdi.model.expressions import MAX_DEPTH, MAX_TEXT, parse_equation, parse_expression

X, Y = sp.symbols("x y", real=True)
SYMS = sp.symbols("x0:7", real=True)


def test_a_500_term_sum_parses() -> None:
    text = "y = " + " + ".join(f"{k % 9 + 1}*x{k % 7}" for k in range(500))
    assert 2000 < len(text) < MAX_TEXT
    eq = parse_equation(text)
    want = sum((k % 9 + 1) * SYMS[k % 7] for k in range(500))
    assert sp.expand(eq.rhs - want) == 0 and eq.lhs == Y


def test_long_products_and_differences_parse() -> None:
    assert parse_expression(" - ".join(["x"] * 900)) == -898 * X
    assert parse_expression("*".join(["x"] * 60) + "/x" * 58) == X**2


def test_a_500_term_equation_loads_as_a_model() -> None:
    rhs = " + ".join(f"{k % 9 + 1}*x" for k in range(500))
    m = native_model_from_text(
        f'variables: {{unknown: [x], measured: [y]}}\nequations: [{{id: e1, eq: "y = {rhs}"}}]\n'
    )
    assert m.equations[0].solvable == ("x",)


def _refused(text: str) -> str:
    with pytest.raises(ExpressionError, match=f"nested deeper than {MAX_DEPTH} levels at column") as info:
        parse_equation(text, source="m.yaml:3")
    return str(info.value)


def test_3900_unary_minuses_are_refused_with_their_column() -> None:
    message = _refused("y = " + "-" * 3900 + "x")
    assert f"at column {4 + MAX_DEPTH + 1}" in message and message.startswith("m.yaml:3")


def test_a_600_level_power_tower_is_refused() -> None:
    _refused("y = " + "**".join(["x"] * 600))


@pytest.mark.parametrize(
    "wrap",
    [
        lambda e: f"-{e}",
        lambda e: f"({e})",
        lambda e: f"sin({e})",
        lambda e: f"x**{e}",
        lambda e: f"a + b*({e})",
        lambda e: f"atan2(y, -{e})",
    ],
    ids=["unary", "parens", "call", "power", "sum-product", "call-unary"],
)
def test_depth_limit_is_exact_for_each_kind(wrap) -> None:
    def nest(k: int) -> str:
        e = "x"
        for _ in range(k):
            e = wrap(e)
        return e

    levels = next(k for k in range(1, 200) if _depth_ok(nest(k)) is False) - 1
    assert MAX_DEPTH // 2 <= levels <= MAX_DEPTH  # a kind may count two levels per wrap
    parse_expression(nest(levels))


def _depth_ok(text: str) -> bool:
    try:
        parse_expression(text)
    except ExpressionError as exc:
        assert "nested deeper" in str(exc)
        return False
    return True


def test_infinite_literals_are_refused() -> None:
    with pytest.raises(ExpressionError, match="floating-point range"):
        parse_equation("y = 1e999*x")


@st.composite
def expressions(draw: st.DrawFn, depth: int = 0) -> tuple[str, sp.Expr]:
    """(text, the sympy expression it spells), built side by side."""
    if depth > 6 or draw(st.integers(0, 3)) == 0:
        if draw(st.booleans()):
            k = draw(st.integers(0, 6))
            return f"x{k}", SYMS[k]
        n = draw(st.integers(1, 9))
        return str(n), sp.Integer(n)
    kind = draw(st.sampled_from(["add", "sub", "mul", "div", "neg", "pow", "sin", "chain"]))
    a, ea = draw(expressions(depth + 1))
    if kind == "neg":
        return f"-({a})", -ea
    if kind == "sin":
        return f"sin({a})", sp.sin(ea)
    if kind == "pow":
        n = draw(st.integers(2, 3))
        return f"({a})**{n}", ea**n
    if kind == "chain":
        parts = draw(st.lists(expressions(depth + 2), min_size=2, max_size=30))
        return " + ".join(f"({t})" for t, _ in parts), sp.Add(*(e for _, e in parts))
    b, eb = draw(expressions(depth + 1))
    op = {"add": "+", "sub": "-", "mul": "*", "div": "/"}[kind]
    ref = {"add": ea + eb, "sub": ea - eb, "mul": ea * eb, "div": ea / eb}[kind]
    return f"({a}) {op} ({b})", ref


@settings(max_examples=150, deadline=None, derandomize=True)
@given(expressions(), st.integers(0, 70), st.sampled_from(["-", "+", "sin(", "("]))
def test_random_expressions_parse_to_their_meaning_or_are_refused(pair, extra: int, wrap: str) -> None:
    text, ref = pair
    nested = wrap * extra + f"({text})" + (")" * extra if wrap.endswith("(") else "")
    try:
        got = parse_expression(nested)
    except ExpressionError as exc:
        assert "nested deeper" in str(exc) or "longer than" in str(exc)
        assert extra > 0 or len(nested) > MAX_TEXT
        return
    if ref.has(sp.zoo, sp.nan, sp.oo):  # a division by zero among the integers
        assert got.has(sp.zoo, sp.nan, sp.oo)
        return
    if wrap == "-" and extra % 2:
        ref = -ref
    elif wrap == "sin(":
        for _ in range(extra):
            ref = sp.sin(ref)
    assert sp.simplify(got - ref) == 0 if wrap == "sin(" else sp.expand(got - ref) == 0
