"""``testbed codegen``: the shipped UAV bank as standalone C that compiles warning-free."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from fdi.testing.cdriver import build, compile_object, compiler
from testbed.cli import main

ROOT = Path(__file__).resolve().parents[2]

CC = compiler()


@pytest.mark.skipif(CC is None, reason="no C compiler")
def test_uav_bank_exports_and_compiles(tmp_path, capsys) -> None:
    assert main(["codegen", "fdi/models/fixed_wing_uav.yaml", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "43 residuals" in out and "integrator rk4" in out
    proc = compile_object(tmp_path / "rb.o", tmp_path / "residual_bank.c")
    assert proc.returncode == 0, proc.stderr
    src = (tmp_path / "residual_bank.c").read_text(encoding="utf-8")
    assert set(re.findall(r'#include [<"]([^>"]+)[>"]', src)) == {"residual_bank.h", "math.h", "string.h"}
    assert not re.search(r"\b(malloc|calloc|realloc|free|printf|fprintf|fopen|exit)\s*\(", src)
    # file-scope data are constant tables only: nothing global is written
    data = re.findall(r"^[A-Za-z][^\n(=]*\[[^\]\n]*\] =", src, flags=re.M)
    assert data and all("const" in d for d in data), data
    # and it links into a program (every declared function is defined)
    (tmp_path / "main.c").write_text(
        '#include "residual_bank.h"\nint main(void) { return bank_size() > 0 && bank_nstates() == RB_NSTATES ? 0 : 1; }\n',
        encoding="utf-8",
    )
    exe = tmp_path / "main"
    link = build(exe, [tmp_path / "main.c", tmp_path / "rb.o"])
    assert link.returncode == 0, link.stderr
    assert subprocess.run([str(exe)]).returncode == 0


def test_missing_bank_file_is_exit_2(tmp_path, capsys) -> None:
    assert main(["codegen", "fdi/models/examples/dc_motor.yaml", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "no bank file" in err and "dc_motor.bank.json" in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())  # nothing half-written


def test_bad_name_is_exit_2(tmp_path, capsys) -> None:
    args = ["codegen", "fdi/models/fixed_wing_uav.yaml", "--out", str(tmp_path), "--name", "9bank"]
    assert main(args) == 2
    assert "not a C identifier" in capsys.readouterr().err


def test_export_is_identical_across_processes(tmp_path) -> None:
    """Byte-identical C whatever the interpreter's hash seed (reviewable diffs, stable builds)."""
    texts = []
    for seed in ("1", "2"):
        out = tmp_path / seed
        code = f"from testbed.cli import main; raise SystemExit(main(['codegen', 'fdi/models/fixed_wing_uav.yaml', '--out', {str(out)!r}]))"
        env = dict(os.environ, PYTHONHASHSEED=seed)
        subprocess.run([sys.executable, "-c", code], check=True, env=env, capture_output=True)
        texts.append(((out / "residual_bank.c").read_bytes(), (out / "residual_bank.h").read_bytes()))
    assert texts[0] == texts[1]


@pytest.mark.skipif(CC is None, reason="no C compiler")
def test_scenario_export_writes_bank_and_detector(
    tmp_path, capsys, monkeypatch: pytest.MonkeyPatch, session_cache: Path
) -> None:
    """Issue 28 item 11: the calibration comes from the cache folder (the session's: flown
    once), its progress goes to stderr, and nothing is written outside --out."""
    out = tmp_path / "unit"
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    args = ["codegen", "--scenario", str(ROOT / "scenarios" / "prop_blade.yaml"), "--out", str(out)]
    assert main(args) == 0
    captured = capsys.readouterr()
    text = captured.out
    assert "calibrated detector of 43 residuals" in text and "buffer 1502 samples" in text
    assert "calibration" not in text.replace("calibrated detector", "")  # progress: stderr only
    assert "calibration:" in captured.err
    assert list(work.iterdir()) == []  # no ./results/.calibration
    assert list((session_cache / "calibrations").glob("calibration-*.json"))
    header = (out / "residual_detector.h").read_text()
    assert "persistence 25 of 50" in header and "#define RD_NRESIDUALS 43" in header
    # the unit's perturbed parameters (each within 10 %), not the nominal ones, are the defaults
    src = (out / "residual_bank.c").read_text()

    def table(name: str) -> list[str]:
        body = re.search(name + r"\[RB_NPARAMETERS\] = \{(.*?)\};", src, flags=re.S).group(1)
        return [x.strip().strip('"') for x in body.split(",")]

    from fdi.model import load_model

    nominal = load_model(ROOT / "fdi" / "models" / "fixed_wing_uav.yaml").symbolic.parameters
    exported = dict(zip(table("rb_parameter_names"), map(float, table("rb_parameter_values")), strict=True))
    ratios = [v / nominal[k] for k, v in exported.items() if nominal[k] != 0]
    assert all(0.9 - 1e-12 <= r <= 1.1 + 1e-12 for r in ratios)
    assert sum(abs(r - 1.0) > 1e-6 for r in ratios) > len(ratios) // 2
    proc = compile_object(out / "d.o", out / "residual_detector.c")
    assert proc.returncode == 0, proc.stderr


def test_model_or_scenario_not_both(tmp_path, capsys) -> None:
    assert main(["codegen", "--out", str(tmp_path)]) == 2
    assert "needs a MODEL file or --scenario" in capsys.readouterr().err
    both = ["codegen", "fdi/models/fixed_wing_uav.yaml", "--scenario", "scenarios/prop_blade.yaml"]
    assert main([*both, "--out", str(tmp_path)]) == 2
    assert "not both" in capsys.readouterr().err
