"""The native YAML model format: loading, derived structure, and clear errors on bad input."""

from __future__ import annotations

from pathlib import Path

import pytest

from fdi.errors import ExpressionError, ModelError
from fdi.model import load_model, native_model_from_text

GOOD = """
name: tiny
parameters:
  values: {k: 2.0}
variables:
  unknown: [x, {name: y, range: [1, 5]}]
  measured: [z1, z2]
  parameter: [k]
derivatives: {dx: x}
equations:
  - {id: e1, eq: "dx = -k*x + y", fault: true}
  - {id: e2, eq: "z1 = x"}
  - {id: e3, eq: "z2 = y*x", group: sensors}
"""


def test_structure_is_derived_from_the_expressions() -> None:
    m = native_model_from_text(GOOD)
    assert m.equation_names == ("e1", "e2", "e3", "d_x")
    assert m.equation("e1").unknowns == ("x", "y", "dx")
    assert m.equation("e3").knowns == ("z2",)
    assert m.equation("d_x").derivative_of == ("x", "dx")
    assert m.faults == ("e1",)
    # var_s derived: z2 = y*x can be solved for x since y in [1, 5] never vanishes, not for y
    assert set(m.equation("e3").solvable) == {"x"}
    assert m.symbolic is not None and "x may vanish" in m.symbolic.solvability["e3"]["y"].reason.replace(
        "coefficient -x", "x"
    )


def test_declared_solvable_overrides() -> None:
    m = native_model_from_text(
        GOOD.replace('{id: e3, eq: "z2 = y*x", group: sensors}', '{id: e3, eq: "z2 = y*x", solvable: [y]}')
    )
    assert m.equation("e3").solvable == ("y",)


def test_parameter_file(tmp_path: Path) -> None:
    (tmp_path / "p.yaml").write_text("group:\n  k: 3.5\n")
    text = GOOD.replace("values: {k: 2.0}", "file: p.yaml")
    (tmp_path / "m.yaml").write_text(text)
    m = load_model(tmp_path / "m.yaml")
    assert m.symbolic.parameters == {"k": 3.5}


def test_exponent_notation_that_yaml_reads_as_a_string_is_a_number() -> None:
    # YAML 1.1 (PyYAML) resolves 2e3 and 6.4e6 to strings; the loader reads the number they spell
    m = native_model_from_text(GOOD.replace("values: {k: 2.0}", "values: {k: 6.4e6}"))
    assert m.symbolic.parameters == {"k": 6.4e6}
    assert native_model_from_text(
        GOOD.replace("values: {k: 2.0}", "values: {k: -1E-3}")
    ).symbolic.parameters == {"k": -1e-3}
    assert "expected a number, got '6.4e6x'" in _err(GOOD.replace("values: {k: 2.0}", "values: {k: 6.4e6x}"))


def _err(text: str) -> str:
    with pytest.raises(ModelError) as info:
        native_model_from_text(text, source="bad.yaml")
    return str(info.value)


def test_undeclared_variable_names_line_and_suggests() -> None:
    msg = _err(GOOD.replace('"z1 = x"', '"z1 = xx"'))
    assert "bad.yaml:12" in msg and "undeclared variable 'xx'" in msg and "did you mean 'x'" in msg


def test_duplicate_id() -> None:
    assert "duplicate equation id 'e1'" in _err(GOOD.replace("id: e2", "id: e1"))


def test_solvable_variable_not_in_equation() -> None:
    msg = _err(GOOD.replace('{id: e2, eq: "z1 = x"}', '{id: e2, eq: "z1 = x", solvable: [y]}'))
    assert "'y' is not an unknown of equation e2" in msg and "bad.yaml:12" in msg


def test_derivative_without_base_variable() -> None:
    msg = _err(GOOD.replace("derivatives: {dx: x}", "derivatives: {dx: q}"))
    assert "derivative 'dx' of undeclared variable 'q'" in msg


def test_malformed_yaml() -> None:
    msg = _err("name: x\nequations: [\n")
    assert "malformed YAML" in msg and "bad.yaml:" in msg


def test_syntax_error_shows_text_and_column() -> None:
    with pytest.raises(ExpressionError) as info:
        native_model_from_text(GOOD.replace('"z1 = x"', '"z1 = (x +"'), source="bad.yaml")
    msg = str(info.value)
    assert "bad.yaml:12" in msg and "column" in msg and "z1 = (x +" in msg


def test_unknown_key_suggestion() -> None:
    msg = _err(GOOD.replace("fault: true", "falut: true"))
    assert "unknown key 'falut'" in msg and "did you mean 'fault'" in msg


def test_missing_parameter_value() -> None:
    assert "no value given for parameter(s) ['k']" in _err(GOOD.replace("values: {k: 2.0}", "values: {}"))


def test_missing_file_is_model_error(tmp_path: Path) -> None:
    with pytest.raises(ModelError, match="file not found"):
        load_model(tmp_path / "none.yaml")
