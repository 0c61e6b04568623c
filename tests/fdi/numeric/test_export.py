"""The exported standalone C, compiled with a plain driver, reproduces the reference backend."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from fdi.errors import SolverError
from fdi.mso import mso_sets
from fdi.numeric import ResidualBank
from fdi.numeric.export import export_c
from fdi.resgen import residual_generators
from fdi.testing.cdriver import build, compiler, driver_source, write_log

from . import simulate

pytestmark = pytest.mark.skipif(compiler() is None, reason="no C compiler")

DRIVER = driver_source(
    r"""
  Bank *b = malloc(bank_size());
  bank_init(b, rb_initial_state);
  double r[RB_NRESIDUALS];
  unsigned char fl[RB_NRESIDUALS];
  FILE *o = fopen(argv[2], "wb");
  for (int k = 0; k < n; k++) {
    bank_step(b, t[k], U + (size_t)k * RB_NINPUTS, rb_parameter_values, r, fl);
    fwrite(r, sizeof(double), RB_NRESIDUALS, o);
    fwrite(fl, 1, RB_NRESIDUALS, o);
  }
  fclose(o);
  for (int i = 0; i < RB_NINPUTS; i++) printf("%s\n", rb_input_names[i]);
  return 0;"""
)


def _build(tmp: Path, bank: ResidualBank) -> Path:
    export_c(bank, tmp)
    (tmp / "driver.c").write_text(DRIVER, encoding="utf-8")
    exe = tmp / "driver"
    proc = build(exe, [tmp / "driver.c", tmp / "residual_bank.c"])
    assert proc.returncode == 0, proc.stderr
    return exe


@pytest.mark.parametrize("integrator", ["rk4", "trapezoidal"])
@pytest.mark.parametrize("name", ["three_tank", "pd_mass_fixed"])
def test_exported_c_gives_the_reference_numbers(request, tmp_path, name, integrator) -> None:
    model = request.getfixturevalue(name)
    gens = [g for s in mso_sets(model) for g in residual_generators(model, s) if g.valid]
    t, sig = getattr(simulate, "pd_mass" if name == "pd_mass_fixed" else name)(model.symbolic.parameters)
    rng = np.random.default_rng(5)
    sig = {k: v + 0.01 * rng.standard_normal(len(v)) for k, v in sig.items()}
    bank = ResidualBank(model, gens, integrator=integrator, backend="python")
    ref = bank.run(t, sig)
    exe = _build(tmp_path, bank)
    n, ng = len(t), len(bank.names)
    data = tmp_path / "in.bin"
    write_log(data, t, np.array([sig[k] for k in bank.program.inputs]).T)
    proc = subprocess.run([str(exe), str(data), str(tmp_path / "out.bin")], capture_output=True, text=True)
    assert proc.returncode == 0
    assert proc.stdout.split() == list(bank.program.inputs)  # the table names the inputs in order
    raw = np.frombuffer((tmp_path / "out.bin").read_bytes(), dtype=np.uint8).reshape(n, 8 * ng + ng)
    r = raw[:, : 8 * ng].copy().view("<f8").reshape(n, ng).T
    flags = raw[:, 8 * ng :].T
    for i, rn in enumerate(bank.names):
        scale = 1.0 + np.abs(ref[rn]).max()
        np.testing.assert_allclose(r[i], ref[rn], rtol=0, atol=1e-9 * scale, err_msg=rn)
        np.testing.assert_array_equal(flags[i], ref.flags[rn])


def test_header_tables_match_the_bank(dc_motor, tmp_path) -> None:
    gens = [g for s in mso_sets(dc_motor) for g in residual_generators(dc_motor, s) if g.valid]
    bank = ResidualBank(dc_motor, gens, backend="python", initial={"I": 1.5})
    out = export_c(bank, tmp_path, name="motor_bank")
    h = out.header.read_text(encoding="utf-8")
    c = out.source.read_text(encoding="utf-8")
    assert out.header.name == "motor_bank.h" and "#ifndef MOTOR_BANK_H" in h
    assert f"#define RB_NRESIDUALS {len(bank.names)}" in h
    assert f"#define RB_NINPUTS {len(bank.program.inputs)}" in h
    for k, v in bank.parameters.items():
        assert f'"{k}"' in c and repr(float(v)) in c
    assert all(f'"{n}"' in c for n in bank.names)
    i_states = [s for s in out.states if s.endswith(".I")]
    assert i_states and "1.5" in c


def test_bad_export_name(dc_motor, tmp_path) -> None:
    gens = [g for s in mso_sets(dc_motor) for g in residual_generators(dc_motor, s) if g.valid]
    with pytest.raises(SolverError, match="not a C identifier"):
        export_c(ResidualBank(dc_motor, gens, backend="python"), tmp_path, name="my-bank")
