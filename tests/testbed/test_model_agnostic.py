"""The testbed knows no model by heart: every model-specific name comes from a binding file.

Scans the testbed's sources for the equation ids and the variable and parameter names of
every shipped model (fdi/models/*.yaml). No equation id may be a string literal anywhere in
testbed/, and code-like ids (c93, s22) may not appear at all, not even in comments or
docstrings (descriptive ids such as ``gas_law`` read like prose there). Variable and
parameter names may not appear as string literals
outside testbed/truth/ (the truth aircraft names its own log channels and parameters, which
the shipped models reuse by design; the binding files map one onto the other); names of one
or two letters without an underscore (p, q, m, g) are too generic to check.
"""

from __future__ import annotations

import ast
import io
import re
import tokenize
from pathlib import Path

import pytest

from fdi.model import load_model

ROOT = Path(__file__).resolve().parents[2]
MODELS = sorted(p for p in (ROOT / "fdi" / "models").glob("*.yaml") if not p.name.endswith(".binding.yaml"))
SOURCES = sorted((ROOT / "testbed").rglob("*.py"))


@pytest.fixture(scope="module")
def names() -> tuple[set[str], set[str]]:
    eqs: set[str] = set()
    variables: set[str] = set()
    for path in MODELS:
        m = load_model(path)
        eqs |= set(m.equation_names)
        variables |= set(m.unknowns) | set(m.knowns)
        assert m.symbolic is not None
        variables |= set(m.symbolic.parameters)
    return eqs, variables


def test_there_is_more_than_one_shipped_model() -> None:
    assert len(MODELS) >= 2, MODELS


def test_no_equation_id_appears_in_the_testbed(names: tuple[set[str], set[str]]) -> None:
    eqs, _ = names
    coded = {e for e in eqs if re.fullmatch(r"[a-z]{1,2}\d+", e)}
    assert {"c93", "s22"} <= coded  # the check has teeth: the paper's ids are code-like
    # a whole word, not an XML tag such as <c1> in the generated JSBSim systems
    pattern = re.compile(
        r"(?<![<\w/])(" + "|".join(sorted(map(re.escape, coded), key=len, reverse=True)) + r")\b"
    )
    hits = []
    for path in SOURCES:
        text = path.read_text(encoding="utf-8")
        for tok in tokenize.generate_tokens(io.StringIO(text).readline):
            if tok.type in (tokenize.NAME, tokenize.STRING, tokenize.COMMENT) or tok.type == getattr(
                tokenize, "FSTRING_MIDDLE", -1
            ):
                for m in pattern.finditer(tok.string):
                    hits.append(
                        f"{path.relative_to(ROOT)}:{tok.start[0]}: {m.group(0)} in {tok.string[:60]!r}"
                    )
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in eqs:
                hits.append(f"{path.relative_to(ROOT)}:{node.lineno}: literal {node.value!r}")
    assert not hits, "\n".join(hits)


def _docstrings(tree: ast.AST) -> set[int]:
    ids = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                ids.add(id(body[0].value))
    return ids


def test_no_model_variable_or_parameter_name_is_a_literal_outside_the_truth_aircraft(
    names: tuple[set[str], set[str]],
) -> None:
    _, variables = names
    # one- and two-letter names (p, q, m, g, S, pn) are too generic to say anything
    variables = {v for v in variables if len(v) >= 3 or "_" in v}
    prefixes = {v[: i + 1] for v in variables for i, ch in enumerate(v) if ch == "_" and i >= 2}
    hits = []
    for path in SOURCES:
        if "truth" in path.relative_to(ROOT).parts:
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        docs = _docstrings(tree)
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docs:
                if node.value in variables or node.value in prefixes:
                    hits.append(f"{path.relative_to(ROOT)}:{node.lineno}: {node.value!r}")
    assert not hits, "\n".join(hits)
