"""No code injection into generated C (issue 17, finding 1).

Whatever the model, its variables, equations and residuals are called, the exported bank
compiles under ``-std=c99 -Wall -Wextra -pedantic -Werror``, defines exactly its documented
global symbols (``nm``), holds no preprocessor line of its own, and its name tables give back
the names byte for byte (NUL, which a C string cannot hold, as ``\\0``).
"""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import replace
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import HealthCheck, example, given, settings

from fdi.errors import SolverError
from fdi.model.expressions import ParsedEquation
from fdi.model.solve import Isolation
from fdi.model.structural import Equation, StructuralModel
from fdi.model.symbolic import SymbolicData
from fdi.numeric import ResidualBank
from fdi.numeric.ctext import MAX_STRING_BYTES, c_comment, c_string, check_c_identifier
from fdi.numeric.export import API_SYMBOLS, export_c
from fdi.resgen import residual_generator
from fdi.testing.cdriver import compiler
from tests.strategies import C_WORDS, hostile_names

pytestmark = pytest.mark.skipif(compiler() is None or shutil.which("nm") is None, reason="no cc/nm")

FLAGS = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror"]
DRIVER = r"""#include <stdio.h>
#include <string.h>
#include "residual_bank.h"
static void dump(const char *const *t, int n) {
  for (int i = 0; i < n; i++) printf("%lu:%s", (unsigned long)strlen(t[i]), t[i]);
  printf("|");
}
int main(void) {
  dump(rb_input_names, RB_NINPUTS);
  dump(rb_parameter_names, RB_NPARAMETERS);
  dump(rb_residual_names, RB_NRESIDUALS);
  dump(rb_state_names, RB_NSTATES);
  return 0;
}
"""
DIRECTIVE = re.compile(
    r'#include (<math\.h>|<string\.h>|"residual_bank\.h")|#ifndef RESIDUAL_BANK_H|#endif'
    r"|#define (RESIDUAL_BANK_H|RB_N[A-Z]+ \d+|[A-Z_0-9]+ [-+0-9.e]+)"
)


def renamed(model: StructuralModel, new: dict[str, str], name: str) -> StructuralModel:
    """``model`` with variables and equations renamed (what a Python caller may build)."""
    sym = model.symbolic
    assert sym is not None
    r = new.get
    sub = {sp.Symbol(o, real=True): sp.Symbol(n, real=True) for o, n in new.items()}

    def names(xs):
        return None if xs is None else tuple(r(x, x) for x in xs)

    variables = {
        r(k, k): replace(v, name=r(v.name, v.name), derivative_of=r(v.derivative_of, v.derivative_of))
        for k, v in sym.variables.items()
    }
    equations = {
        r(k, k): ParsedEquation(
            pe.text, pe.lhs.xreplace(sub), pe.rhs.xreplace(sub), frozenset(r(n, n) for n in pe.names)
        )
        for k, pe in sym.equations.items()
    }
    solvability = {
        r(e, e): {
            r(v, v): Isolation(
                r(i.variable, i.variable), None if i.solution is None else i.solution.xreplace(sub), i.reason
            )
            for v, i in d.items()
        }
        for e, d in sym.solvability.items()
    }
    eqs = tuple(
        Equation(
            name=r(e.name, e.name),
            unknowns=names(e.unknowns),
            knowns=names(e.knowns),
            faults=names(e.faults),
            solvable=names(e.solvable),
            derivative_of=names(e.derivative_of),
            group=e.group,
        )
        for e in model.equations
    )
    data = SymbolicData(
        variables=variables,
        equations=equations,
        parameters={r(k, k): v for k, v in sym.parameters.items()},
        solvability=solvability,
        declared_solvable={r(k, k): names(v) for k, v in sym.declared_solvable.items()},
        source=sym.source,
    )
    return StructuralModel(eqs, name=name, symbolic=data)


def _tables(out: bytes) -> list[list[bytes]]:
    tables, rest = [], out
    for _ in range(4):
        row = []
        while not rest.startswith(b"|"):
            n, rest = rest.split(b":", 1)
            row.append(rest[: int(n)])
            rest = rest[int(n) :]
        tables.append(row)
        rest = rest[1:]
    return tables


def _c_bytes(name: str) -> bytes:
    return name.encode("utf-8").replace(b"\0", b"\\0")


def _hostile_bank(dc_motor: StructuralModel, hostile: str) -> ResidualBank:
    sym = dc_motor.symbolic
    assert sym is not None
    old = [*sym.variables, *(e.name for e in dc_motor.equations)]
    # the hostile text at the end of some names and at the start of others, all distinct
    new = {o: (f"{hostile}{k}" if k % 2 else f"{k}{hostile}") for k, o in enumerate(old)}
    model = renamed(dc_motor, new, hostile)
    gens = [
        residual_generator(model, [new[e] for e in mso], new[res])
        for mso, res in (
            (("d_I", "d_w", "e1", "e3", "e5", "e7"), "e5"),
            (("d_w", "e3", "e6", "e7"), "e6"),
        )
    ]
    assert all(g.valid for g in gens)
    return ResidualBank(model, gens, names=[f"{hostile}r0", f"r1{hostile}"], backend="python")


def _check(tmp: Path, bank: ResidualBank) -> None:
    program = bank.program
    states = [f"{g.name}.{s}" for g in program.generators for s in g.state_names]
    longest = max(len(_c_bytes(n)) for n in (*program.inputs, *program.parameters, *bank.names, *states))
    if longest > MAX_STRING_BYTES:  # a C99 compiler need not accept such a literal
        with pytest.raises(SolverError, match="C99 string literals hold at most 4095"):
            export_c(bank, tmp)
        return
    out = export_c(bank, tmp)
    c_text = out.source.read_text(encoding="utf-8") + out.header.read_text(encoding="utf-8")
    directives = [ln.strip() for ln in c_text.splitlines() if ln.lstrip().startswith("#")]
    assert all(DIRECTIVE.fullmatch(d) for d in directives), [
        d for d in directives if not DIRECTIVE.fullmatch(d)
    ]
    obj = tmp / "bank.o"
    cc = compiler()
    proc = subprocess.run([cc, *FLAGS, "-c", "-o", str(obj), str(out.source)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-3000:]
    nm = subprocess.run(["nm", "-g", "--defined-only", str(obj)], capture_output=True, text=True, check=True)
    assert {ln.split()[-1] for ln in nm.stdout.splitlines() if ln.strip()} == API_SYMBOLS
    (tmp / "driver.c").write_text(DRIVER, encoding="utf-8")
    exe = tmp / "driver"
    proc = subprocess.run(
        [cc, *FLAGS, "-I", str(tmp), "-o", str(exe), str(tmp / "driver.c"), str(obj), "-lm"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    got = _tables(subprocess.run([str(exe)], capture_output=True, check=True).stdout)
    want = [out.inputs, out.parameters, out.residuals, out.states]
    assert got == [[_c_bytes(n) for n in t] for t in want]  # readable: the names, byte for byte


@settings(
    max_examples=12,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(hostile=hostile_names(max_long=1200))
@example(hostile="dc */ int evil; /* motor")
@example(hostile="x\n#error injected")
@example(hostile="a\0b")
@example(hostile='a??/"b')
@example(hostile='\\"); int evil; ("')
@example(hostile="x" * 1500)
@example(hostile="static")
def test_hostile_names_reach_c_only_as_escaped_text(dc_motor, tmp_path_factory, hostile: str) -> None:
    _check(tmp_path_factory.mktemp("hostile"), _hostile_bank(dc_motor, hostile))


def test_the_issues_model_name_defines_no_symbol(dc_motor, tmp_path) -> None:
    """The reported attack: ``name: "dc */ int evil; /* motor"`` gave a global ``evil``."""
    bank = _hostile_bank(dc_motor, "x")
    _check(tmp_path, replace_model_name(bank, "dc */ int evil; /* motor"))


def replace_model_name(bank: ResidualBank, name: str) -> ResidualBank:
    model = StructuralModel(bank.model.equations, name=name, symbolic=bank.model.symbolic)
    return ResidualBank(model, bank.generators, names=bank.names, backend="python")


def test_names_beyond_the_c99_string_limit_are_refused(dc_motor, tmp_path) -> None:
    bank = _hostile_bank(dc_motor, "n" * (MAX_STRING_BYTES + 1))
    with pytest.raises(SolverError, match="4095"):
        export_c(bank, tmp_path)


@pytest.mark.parametrize("word", C_WORDS)
def test_c_keywords_stay_strings(word: str) -> None:
    assert c_string(word) == f'"{word}"'


def test_escaping_rules() -> None:
    assert c_string('a"b\\c') == '"a\\042b\\134c"'
    assert c_string("??/") == '"\\077\\077\\057"'  # no trigraph survives
    assert c_string("a\nb") == '"a\\012b"'
    assert c_string("a\0b") == '"a\\1340b"'  # the two characters \0
    assert "*/" not in c_comment("*/ x /*") and "/*" not in c_comment("*/ x /*")
    assert len(c_comment("z" * 10_000)) == 203


@pytest.mark.parametrize("name", ["bank\n", "_math", "my-bank", "a" * 65, "1x", "", "x y", "int\0"])
def test_bad_export_names(name: str) -> None:
    with pytest.raises(SolverError, match="not a C identifier"):
        check_c_identifier(name)
