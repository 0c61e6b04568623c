"""Names and sizes the native loader accepts (issue 17, findings 1 and 10, model side)."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest
from hypothesis import given, settings

from fdi.errors import ModelError
from fdi.model import load_model, native_model_from_text
from fdi.model.native import _EQUATION_ID, MAX_EQUATIONS, load_native_model
from fdi.mso import mso_sets
from fdi.numeric.export import API_SYMBOLS
from fdi.resgen import residual_generators
from fdi.resgen.bankspec import write_bank_spec
from fdi.testing.cdriver import compiler
from testbed.cli import main
from tests.strategies import hostile_names

ROOT = Path(__file__).resolve().parents[2]
DC_MOTOR = (ROOT / "fdi" / "models" / "examples" / "dc_motor.yaml").read_text(encoding="utf-8")


@settings(max_examples=200, deadline=None, derandomize=True)
@given(hostile_names(max_long=300))
def test_hostile_equation_ids_are_refused_at_load_time(eq_id: str) -> None:
    text = (
        f"variables: {{unknown: [x], measured: [y]}}\nequations:\n  - id: {_quoted(eq_id)}\n    eq: y = x\n"
    )
    if _EQUATION_ID.fullmatch(eq_id):
        assert native_model_from_text(text).equations[0].name == eq_id
    else:
        with pytest.raises(ModelError, match="is not allowed: ids are 1 to 64 characters"):
            native_model_from_text(text)


def _quoted(s: str) -> str:
    """A YAML double-quoted scalar for any string (NUL and all)."""
    return '"' + "".join(c if c.isalnum() or c in " _.-*/?#" else f"\\U{ord(c):08x}" for c in s) + '"'


@pytest.mark.parametrize(
    "bad", ["dc */ int evil; /* motor", "x\ny", "a\0b", "\x1b[2J", "../up", "n" * 101, "", "-m", "a b"]
)
def test_model_names_are_portable(bad: str) -> None:
    text = f"name: {_quoted(bad)}\nvariables: {{unknown: [x], measured: [y]}}\nequations: [{{id: e, eq: 'y = x'}}]\n"
    with pytest.raises(ModelError, match=r"model name .* is not allowed: 1 to 100 characters"):
        native_model_from_text(text)
    assert native_model_from_text(text.replace(_quoted(bad), "fixed-wing_v2.1")).name == "fixed-wing_v2.1"


@pytest.mark.parametrize(
    ("var", "why"),
    [
        ("x" * 65, "longer than 64"),
        ("ﬁ", "NFKC"),
        ("sin", "reserved"),
        ("_x", "starts with '_'"),
        ("a b", "identifier"),
    ],
)
def test_variable_names(var: str, why: str) -> None:
    text = f"variables: {{unknown: [{_quoted(var)}], measured: [y]}}\nequations: [{{id: e, eq: 'y = x'}}]\n"
    with pytest.raises(ModelError, match=why):
        native_model_from_text(text)


@pytest.mark.skipif(compiler() is None or shutil.which("nm") is None, reason="no cc/nm")
def test_codegen_of_hostile_bank_file_names_defines_no_symbol(tmp_path) -> None:
    """End to end through ``testbed codegen``: a bank file's residual names are free text."""
    path = tmp_path / "motor.yaml"
    path.write_text(DC_MOTOR, encoding="utf-8")
    model = load_model(path)
    gens = [g for s in mso_sets(model) for g in residual_generators(model, s) if g.valid]
    bank_file = tmp_path / "motor.bank.json"
    write_bank_spec(model, gens, bank_file)
    data = json.loads(bank_file.read_text(encoding="utf-8"))
    hostile = ["dc */ int evil; /* motor", "x\n#error injected", 'q??/"; int evil2; "']
    for entry, name in zip(data["generators"], hostile, strict=False):
        entry["name"] = name
    bank_file.write_text(json.dumps(data), encoding="utf-8")
    assert main(["codegen", str(path), "--out", str(tmp_path / "c")]) == 0
    obj = tmp_path / "bank.o"
    flags = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-c"]
    proc = subprocess.run(
        [compiler(), *flags, "-o", str(obj), str(tmp_path / "c" / "residual_bank.c")],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    nm = subprocess.run(["nm", "-g", "--defined-only", str(obj)], capture_output=True, text=True, check=True)
    assert {ln.split()[-1] for ln in nm.stdout.splitlines()} == API_SYMBOLS


def test_equation_count_is_bounded(tmp_path) -> None:
    n = MAX_EQUATIONS + 1
    eqs = "".join(f"  - {{id: e{k}, eq: 'y = x'}}\n" for k in range(n))
    path = tmp_path / "huge.yaml"
    path.write_text(f"variables: {{unknown: [x], measured: [y]}}\nequations:\n{eqs}", encoding="utf-8")
    with pytest.raises(ModelError, match=f"{n:,} equations; a model file holds at most {MAX_EQUATIONS:,}"):
        load_model(path)


def test_long_loads_show_progress(tmp_path, capsys) -> None:
    path = tmp_path / "m.yaml"
    path.write_text(DC_MOTOR, encoding="utf-8")
    load_native_model(path, progress=True)
    err = capsys.readouterr().err
    assert "parsing dc_motor" in err and "solvability of dc_motor" in err and "/7 " in err
    load_native_model(path, progress=False)
    load_native_model(path)  # default: only on a terminal (pytest's stderr is not one)
    assert capsys.readouterr().err == ""
