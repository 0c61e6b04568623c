"""Fuzzing the native model loader (issue 17): a few thousand malformed documents, each ends in
the project's own error (a TestbedError), never another exception, a hang or a written file.

Deterministic: ``derandomize=True`` draws the same documents on every run. Termination is
guaranteed by the loader's bounds (:mod:`fdi.yamlio`, :mod:`fdi.model.expressions`,
:data:`fdi.model.native.MAX_EQUATIONS`); :func:`tests.strategies.watchdog` turns a hang into a
failure instead of a stuck CI job.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from fdi.errors import TestbedError
from fdi.model import StructuralModel, native_model_from_text
from testbed.cli import main
from tests.strategies import hostile_names, mutated_documents, watchdog, yaml_texts

BASE = {
    "description": "a small model using every section",
    "parameters": {"values": {"k": 2.0, "group": {"c": 0.5}}},
    "variables": {
        "unknown": ["x", {"name": "z", "unit": "m", "range": [0.0, 10.0]}],
        "measured": ["y1", "y2"],
        "input": ["u"],
        "parameter": ["k", "c"],
    },
    "derivatives": {"dx": "x"},
    "equations": [
        {"id": "e1", "eq": "dx = -k*x + c*u", "fault": True, "group": "g", "solvable": ["dx", "x"]},
        {"id": "e2", "eq": "y1 = x + z", "solvable": ["x", "z"]},
        {"id": "e3", "eq": "y2 = z**2"},
    ],
    "dependent_sets": [["e1", "e2"]],
    "name": "m",
}
FUZZ = settings(
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


def _load(text: str, base: Path) -> None:
    try:
        model = native_model_from_text(text, source="fuzz.yaml", base_dir=base)
    except TestbedError as exc:
        assert str(exc)
        return
    assert isinstance(model, StructuralModel)


@pytest.fixture(scope="module")
def base(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


def test_the_base_document_is_a_valid_model(base) -> None:
    import yaml

    model = native_model_from_text(yaml.safe_dump(BASE), base_dir=base)
    assert len(model.equations) == 4


@settings(FUZZ, max_examples=1000)
@given(text=mutated_documents(BASE))
def test_mutated_models(base, text: str) -> None:
    with watchdog(60):
        _load(text, base)
    assert list(base.iterdir()) == []


@settings(FUZZ, max_examples=1500)
@given(text=yaml_texts())
def test_raw_text(base, text: str) -> None:
    with watchdog(60):
        _load(text, base)


_EXPR_BITS = ["x", "z", "k", "u", "1", "2.5", "1e-3", "+", "-", "*", "/", "**", "(", ")", ",", " ",
              "sin(", "atan2(", "sqrt(", "pi", "=", "==", "[", "]", "'", ".", "_", "lambda", "__import__",
              "9" * 400, "-" * 60, "-" * 1000, "**x" * 60, "**x" * 400, "+x" * 600, "((((", "))))", "\n", "\t", "\0", "é", "#", "x.y"]  # fmt: skip


@settings(FUZZ, max_examples=600)
@example(eq="dx = " + "-" * 3900 + "x", slot=0)
@example(eq="y1 = " + "**".join(["z"] * 600), slot=1)
@example(eq="y2 = " + " + ".join(["z"] * 500), slot=2)
@given(
    eq=st.one_of(
        st.lists(st.sampled_from(_EXPR_BITS), max_size=40).map("".join), hostile_names(max_long=5000)
    ),
    slot=st.integers(0, 2),
)
def test_hostile_equation_texts(base, eq: str, slot: int) -> None:
    import yaml

    doc = {**BASE, "equations": [dict(e) for e in BASE["equations"]]}
    doc["equations"][slot]["eq"] = eq
    with watchdog(60):
        _load(yaml.safe_dump(doc, allow_unicode=True), base)


@settings(FUZZ, max_examples=40)
@given(text=st.one_of(mutated_documents(BASE), yaml_texts()))
def test_cli_answers_exit_2_without_a_traceback(tmp_path_factory, capsys, text: str) -> None:
    d = tmp_path_factory.mktemp("cli")
    path = d / "model.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    with watchdog(120):
        code = main(["lint", str(path)])
    err = capsys.readouterr().err
    assert code in (0, 1, 2) and "Traceback" not in err
    if code == 2:
        assert err.startswith("testbed lint: error: ")
    assert sorted(p.name for p in d.iterdir()) == ["model.yaml"]  # nothing written
